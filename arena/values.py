"""The value rules of the engine's input boundary: what a command's number, flag and fire-assist
heading may be (the whole rule is in ``robozoo.arena.commands``' docstring). Compiled into the
native core with the tick (``setup.py``), so the engine checks each field at C speed.
"""
from __future__ import annotations

import math

from robozoo.arena.lazy import when_imported

_inf = math.inf

# Exact types whose float() cannot run user code. Subclasses are ignored on purpose.
_NUMBER_TYPES: set[type] = {float, int}
_FLAG_TYPES: set[type] = {bool}


def _numpy_scalars(np) -> None:
    """NumPy's scalars (actions of the env, bots that compute with NumPy), added when NumPy is
    imported: a NumPy scalar exists only then, and a process without NumPy never imports it."""
    _NUMBER_TYPES.update({np.float64, np.float32, np.float16, np.longdouble, np.int8, np.int16,
                          np.int32, np.int64, np.uint8, np.uint16, np.uint32, np.uint64})
    _FLAG_TYPES.add(np.bool_)


when_imported("numpy", _numpy_scalars)


def number(value: object, default: float, low: float, high: float, allow_inf: bool = False) -> float:
    """A command number as the engine accepts it (the rule: ``robozoo.arena.commands``)."""
    if type(value) is not float:
        if type(value) not in _NUMBER_TYPES:
            return default
        try:
            value = float(value)
        except OverflowError:            # an int beyond float range (JSON allows 1e400 as 10**400)
            return high if value > 0 else low
    if value != value:
        return default
    if value == _inf or value == -_inf:
        return value if allow_inf else default
    if value < low:
        return low
    if value > high:
        return high
    return value


def flag(value: object) -> bool:
    """A command flag: True only for True (a numpy bool, or the ints 0/1 are read as such)."""
    if value is True:
        return True
    if value is False:
        return False
    t = type(value)
    if t in _FLAG_TYPES:
        return bool(value)
    if t is int:
        return value == 1
    return False


def heading(value: object) -> float | None:
    """The fire-assist heading: a finite number of degrees, or None."""
    if value is None:
        return None
    if type(value) is not float:
        if type(value) not in _NUMBER_TYPES:
            return None
        try:
            value = float(value)
        except OverflowError:
            return None
    if value != value or value == _inf or value == -_inf:
        return None
    return value
