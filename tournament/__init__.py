"""Tournaments of robozoo bots: scheduling, runner backends, storage, tables, ratings, statistics.

The command line is ``tournament`` (``tournament.cli:main``); ``python -m tournament`` is the same.
"""
