"""Robocode ``.battle`` files: kept as a name for ``robozoo.tournament.robocode_files``, their one home."""
from robozoo.tournament.robocode_files import (DEFAULTS, KEYS, BattleFile, BattleFileError, load,  # noqa: F401
                                       parse_properties, read_battle, robot_name, write_battle)
