"""The intent a robot submits for one tick: what Robocode calls a robot's commands.

Everything a controller hands the engine passes through ``number``/``flag``/``heading`` (the
engine's boundary, ``Arena._load``) and everything an RL user hands the env through
``intent_from_values``: a bad value is never an error and never reaches the physics. The rule is
the same everywhere:

* a field must be a real number of a built-in or numpy type (``bool``, strings, bytes, complex
  numbers and arbitrary objects are *ignored*: the field falls back to its default, and no user
  code such as ``__float__`` or ``__bool__`` is ever called);
* NaN is ignored (the default); +-inf is allowed for ``distance`` only (Robocode's endless move),
  anywhere else it is ignored;
* finite values are clipped to the field's range (``LIMITS``; the velocity and turn-rate caps
  then take the absolute value, as Robocode's ``setMaxVelocity`` does);
* a flag must be a ``bool`` (or a numpy bool / an int 0 or 1); anything else is False;
* the fire-assist heading must be a finite number, else None (no assist).
"""
from __future__ import annotations

from dataclasses import dataclass

from robozoo.arena.values import flag, heading, number


MAX_AMOUNT = 1e12   # px / deg: any remaining amount beyond this is clipped (no honest bot gets near)

# field -> (low, high) for finite values; distance also takes +-inf
LIMITS: dict[str, tuple[float, float]] = {
    "distance": (-MAX_AMOUNT, MAX_AMOUNT),
    "body_turn": (-MAX_AMOUNT, MAX_AMOUNT),
    "gun_turn": (-MAX_AMOUNT, MAX_AMOUNT),
    "radar_turn": (-MAX_AMOUNT, MAX_AMOUNT),
    "fire_power": (0.0, 3.0),
    "max_velocity": (-8.0, 8.0),      # Robocode's setMaxVelocity: |value|, at most 8
    "max_turn_rate": (-10.0, 10.0),   # setMaxTurnRate: |value|, at most 10
}


@dataclass(slots=True)
class Intent:
    """One tick's commands of one robot.

    The ``*_remaining`` style fields overwrite the robot's pending amounts; the engine then
    executes as much of them as the rules allow this tick and reports what is left in the
    robot's status (``distance_remaining``, ``turn_remaining``, ...).
    """

    distance: float = 0.0          # px still to move; + ahead, - back, +-inf allowed
    body_turn: float = 0.0         # deg still to turn the body; + clockwise
    gun_turn: float = 0.0          # deg still to turn the gun
    radar_turn: float = 0.0        # deg still to turn the radar
    fire_power: float = 0.0        # 0 = hold fire; otherwise clamped to [0.1, 3] and to energy
    max_velocity: float = 8.0      # cap on |velocity|, 0..8
    max_turn_rate: float = 10.0    # cap on the body turn rate, 0..10 deg/tick
    adjust_gun_for_body: bool = False     # gun keeps its world heading while the body turns
    adjust_radar_for_body: bool = False   # radar keeps its world heading while the body turns
    adjust_radar_for_gun: bool = False    # radar keeps its world heading while the gun turns
    scan: bool = False             # scan this tick even without movement
    fire_assist_heading: float | None = None  # basic Robot's fire assist (see rules); engine-checked

    def copy(self) -> "Intent":
        return Intent(self.distance, self.body_turn, self.gun_turn, self.radar_turn,
                      self.fire_power, self.max_velocity, self.max_turn_rate,
                      self.adjust_gun_for_body, self.adjust_radar_for_body,
                      self.adjust_radar_for_gun, self.scan, self.fire_assist_heading)


NUMBER_FIELDS = ("distance", "body_turn", "gun_turn", "radar_turn", "fire_power", "max_velocity",
                 "max_turn_rate")
FLAG_FIELDS = ("adjust_gun_for_body", "adjust_radar_for_body", "adjust_radar_for_gun", "scan")
DEFAULTS = Intent()


def action_values(action: object, size: int) -> list[float]:
    """A flat action of exactly ``size`` real numbers as floats (an env action's boundary).

    Refused with a one-line ``ValueError``: anything of another shape (``(2, 3)`` is not six
    numbers), complex, boolean, string or object dtypes, and ragged input. NaN and +-inf pass
    (the env maps them like the engine does: NaN is "no command")."""
    import numpy as np
    try:
        arr = np.asarray(action)
    except (TypeError, ValueError):
        raise ValueError("not numeric (ragged or mixed input)") from None
    if arr.dtype.kind not in "iuf":
        raise ValueError(f"not numeric: {arr.dtype} values, expected real numbers")
    if arr.shape != (size,):
        raise ValueError(f"shape {arr.shape}, expected {size} numbers in a flat array of shape ({size},)")
    return arr.astype(np.float64).tolist()


def sanitize(intent: object) -> Intent | None:
    """A clean copy of ``intent`` (None for anything that is not an ``Intent``: no command)."""
    if type(intent) is not Intent:
        return None
    d = DEFAULTS
    out = Intent()
    for f in NUMBER_FIELDS:
        low, high = LIMITS[f]
        value = number(getattr(intent, f), getattr(d, f), low, high, allow_inf=f == "distance")
        setattr(out, f, abs(value) if f in ("max_velocity", "max_turn_rate") else value)
    for f in FLAG_FIELDS:
        setattr(out, f, flag(getattr(intent, f)))
    out.fire_assist_heading = heading(intent.fire_assist_heading)
    return out
