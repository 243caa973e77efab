"""Debian's real Robocode 1.9.3.9, in one place: the engine, its battles, and robozoo bots inside it.

``tournament robocode`` and the research tools (``tools.fidelity``, ``tools.golden``,
``tools.replay_real``, ``tools.real_robocode``, ``tools.bench``) all run the real engine through
these modules:

* ``engine.py``: find Java and the engine, prepare a working folder, the headless command line;
* ``robots.py``: the robots the engine plays beside a bridged bot (Robocode's samples by their
  robozoo names), and Robocode's robot names mapped back to robozoo's;
* ``battle.py``: one battle: write its ``.battle`` file, run the engine, read its ``-results``
  file and its ``-recordXML`` record;
* ``bridge.py``: the Java bridge robot's build, the decision server that plays a robozoo bot
  through the bot protocol, one bridged battle, and the ``tournament robocode`` command;
* ``java/robozoo/``: the bridge robot's Java source (package data, compiled at set-up with the
  machine's ``javac`` into the working folder).

Robocode's file formats themselves (``.battle``, ``-results``) are ``robozoo.tournament.robocode_files``,
which ``tournament run --battle-file`` and ``--results`` use too.
"""
