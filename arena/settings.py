"""Battle settings: the one home of the defaults and limits of a battle.

The engine (``robozoo.arena.engine.Arena`` takes a ``BattleSettings``), ``robozoo.bots.battle.run_battle``, the tournament CLI and
schedule, the ``.battle`` file reader and the trainers all take their defaults and their checks
from here, so a default changes in one place and the CLI accepts exactly what the engine does.

    from robozoo.arena.settings import DEFAULT, BattleSettings
    s = BattleSettings.from_field("1200x1200", rounds=10)     # validated: ValueError on bad values
    run_battle(["corners", "walls"], **s.run_kwargs())
"""
from __future__ import annotations

import numbers
import os
from dataclasses import asdict, dataclass, replace
from pathlib import Path

# Robocode's limits (robocode.control.BattlefieldSpecification: 400 <= width, height <= 5000)
MIN_FIELD = 400
MAX_FIELD = 5000
# a .battle file without robocode.battle.numRounds plays Robocode's default of 10 rounds
BATTLE_FILE_ROUNDS = 10
# a bot call that runs this long in one tick is a hang: the bot is disabled (robozoo.arena.battle's guard)
HANG_TIMEOUT_S = 10.0
# a tournament bot's thinking time, seconds a round (about 100x what the slowest shipped bot uses):
# past it the bot is disabled for the rest of its battle, so stalling costs only the staller
BOT_TIME_PER_ROUND_S = 2.0


@dataclass(frozen=True)
class BattleSettings:
    """Robocode's battle rules plus robozoo's default battle length (RoboRumble's 35 rounds)."""

    width: int = 800
    height: int = 600
    rounds: int = 35
    gun_cooling_rate: float = 0.1
    inactivity_time: int = 450

    def __post_init__(self) -> None:
        check_field(self.width, self.height)
        if not _whole(self.rounds) or self.rounds < 1:
            raise ValueError(f"rounds must be a whole number >= 1, got {self.rounds!r}")
        check_rules(self.gun_cooling_rate, self.inactivity_time)

    @property
    def field(self) -> str:
        return f"{self.width}x{self.height}"

    @classmethod
    def from_field(cls, field: str, **kw) -> "BattleSettings":
        w, h = parse_field(field)
        return cls(width=w, height=h, **kw)

    def replace(self, **kw) -> "BattleSettings":
        return replace(self, **kw)

    def as_dict(self) -> dict:
        return asdict(self)

    def run_kwargs(self) -> dict:
        """Keyword arguments of ``robozoo.bots.battle.run_battle``."""
        return self.as_dict()


def check_field(width: int, height: int) -> None:
    """Robocode's battlefield limits; ValueError names the allowed range."""
    for side, v in (("width", width), ("height", height)):
        if not _whole(v) or not MIN_FIELD <= v <= MAX_FIELD:
            raise ValueError(f"battlefield {side} must be a whole number {MIN_FIELD}..{MAX_FIELD}, got {v!r} "
                             f"(Robocode's limits; e.g. 800x600)")


def check_rules(gun_cooling_rate: float, inactivity_time: int) -> None:
    if isinstance(gun_cooling_rate, bool) or not (isinstance(gun_cooling_rate, numbers.Real) and gun_cooling_rate > 0):
        raise ValueError(f"gun cooling rate must be positive (Robocode's default is {DEFAULT.gun_cooling_rate}), "
                         f"got {gun_cooling_rate!r}")
    if not (_whole(inactivity_time) and inactivity_time >= 0):
        raise ValueError(f"inactivity time must be a whole number >= 0 (Robocode's default is "
                         f"{DEFAULT.inactivity_time}), got {inactivity_time!r}")


def check_positions(positions, width: int, height: int) -> tuple[tuple[float | None, float | None, float | None], ...]:
    """A battle's initial positions, one ``(x, y, heading)`` per robot in start order (a ``.battle``
    file's initialPositions; ``None`` for a value drawn at random, the file's ``?``), as a tuple of
    tuples. Each robot's body must lie inside the field; ValueError names the value and the range."""
    from robozoo.arena.rules import HALF_ROBOT
    out = []
    for i, spot in enumerate(positions, 1):
        spot = tuple(spot) if isinstance(spot, (tuple, list)) else (spot,)
        if len(spot) != 3:
            raise ValueError(f"initial position {i} is {spot!r}: give (x, y, heading) with numbers or ? (random)")
        for what, v, side in zip(("x", "y", "heading"), spot, (width, height, None)):
            if v is None:
                continue
            if isinstance(v, bool) or not isinstance(v, numbers.Real) or v != v or v in (float("inf"), float("-inf")):
                raise ValueError(f"initial position {i}: {what} {v!r} is not a number (write a number or ?)")
            if side is not None and not HALF_ROBOT <= v <= side - HALF_ROBOT:
                raise ValueError(f"initial position {i}: {what} {v:g} puts the robot outside the {width}x{height} "
                                 f"field: keep {what} within {HALF_ROBOT:g}..{side - HALF_ROBOT:g}")
        out.append(tuple(None if v is None else float(v) for v in spot))
    return tuple(out)


def _whole(v) -> bool:
    return isinstance(v, numbers.Real) and not isinstance(v, bool) and v == v and float(v).is_integer()


def parse_field(text: str) -> tuple[int, int]:
    """``"800x600"`` -> (800, 600), checked against Robocode's limits (ValueError otherwise)."""
    try:
        w, h = (int(v) for v in str(text).lower().split("x"))
    except ValueError:
        raise ValueError(f"field size '{text}' is not WIDTHxHEIGHT, e.g. {DEFAULT.field}") from None
    try:
        check_field(w, h)
    except ValueError:
        raise ValueError(f"field size '{text}' is out of range: width and height must be "
                         f"{MIN_FIELD}..{MAX_FIELD}, e.g. {DEFAULT.field}") from None
    return w, h



# ------------------------------------------------------------------------------------------------
# Where files go. One rule for every path robozoo's commands take or make:
#   * a path the user gives is relative to the working directory (as for any command);
#   * outputs nobody asked a place for go under ``runs_dir()``: ``$ROBOZOO_RUNS`` if set, else
#     ``runs/`` in the working directory (git-ignored in the checkout);
#   * files shipped with robozoo (checkpoints, parameters) are found from the package itself,
#     wherever the command runs; the curated reports in ``leaderboards/`` are the research tools'
#     (``tools.paths.curated``), never the installed package's.
# ------------------------------------------------------------------------------------------------
RUNS_ENV = "ROBOZOO_RUNS"


def runs_dir(*parts: str) -> Path:
    """Default home of generated outputs (databases, tables, training runs)."""
    base = Path(os.environ.get(RUNS_ENV) or "runs").expanduser()
    return base.joinpath(*parts)


def user_path(path: str | os.PathLike) -> Path:
    """A path the user gave: relative to the working directory, ``~`` expanded, made absolute."""
    return Path(path).expanduser().absolute()


DEFAULT = BattleSettings()
