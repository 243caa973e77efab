"""Tournaments of robozoo bots: scheduling, runner backends, storage, tables, ratings, statistics.

The command line is ``tournament`` (``robozoo.tournament.cli:main``); ``python -m robozoo.tournament`` is the same.

Modules:

* ``cli.py``: the ``tournament`` command and its subcommands; ``__main__.py``: ``python -m``;
* ``schedule.py``: a tournament's settings, entrants and battles with their seeds;
* ``session.py``: one run: resume from the database, play what is missing, write the outputs;
* ``runner.py``: the runner backends (local worker processes, Ray tasks);
* ``storage.py``: the SQLite database of finished battles;
* ``tables.py``: the leaderboards (Robocode's results table, the RoboRumble view);
* ``views.py``: the rich views (live progress, the tables);
* ``ratings.py``: Glicko-2 and OpenSkill ratings; ``stats.py``: Welch's t-test;
* ``ttest.py``: the paper's t-test evaluation (``tournament ttest``);
* ``rumble.py``: the persistent RoboRumble-style rumble (``tournament rumble``);
* ``site.py``: the static web leaderboard (``tournament site``);
* ``replay.py``: ``tournament replay`` and ``tournament watch``;
* ``robocode_files.py``: Robocode's ``.battle`` and ``-results`` file formats;
* ``robocode/``: Debian's real Robocode engine, its battles and the Java bridge robot
  (``tournament robocode``); its module map is ``robocode/__init__.py``.
"""
