"""Robocode ``.battle`` files: kept as a name for ``tournament.robocode_files``, their one home."""
from tournament.robocode_files import (DEFAULTS, KEYS, BattleFile, BattleFileError, load,  # noqa: F401
                                       parse_properties, read_battle, robot_name, write_battle)
