"""Tournaments of robozoo bots: scheduling, runner backends, storage, tables, ratings, statistics.

The command line is ``tournament`` (``robozoo.tournament.cli:main``); ``python -m robozoo.tournament`` is the same.
"""
