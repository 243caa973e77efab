"""Stand-ins for the paper's machine-learned RoboRumble robots (its Figs. 10-11).

``qbot`` (tabular Q-learning), ``net`` (a one-hidden-layer Q-network) and ``bl4ck`` (a genome
evolved by a genetic algorithm) share one body (``common``: radar lock, aiming, movement) and
differ in how they decide (each package: ``bot`` and ``train``). ``macro`` holds the
decide-every-k-ticks loop of qbot and net, ``training`` what the three trainers share. Shipped parameters are in ``params/``; ``tournament train
qbot|net|bl4ck`` retrains them (``robozoo.bots.community.train``); ``python -m tools.community_report``
writes ``leaderboards/community.md``.
"""
