"""The value rules of the engine's input boundary: what a command's number, flag and fire-assist
heading may be (the whole rule is in ``robozoo.arena.commands``' docstring). Compiled into the
native core with the tick (``setup.py``), so the engine checks each field at C speed.
"""
from __future__ import annotations

import math

_inf = math.inf

# Exact types whose float() cannot run user code. Subclasses are ignored on purpose.
_NUMBER_TYPES: set[type] = {float, int}
_FLAG_TYPES: set[type] = {bool}
try:  # numpy scalars (actions of the env, bots that compute with numpy)
    import numpy as _np
    _NUMBER_TYPES.update({_np.float64, _np.float32, _np.float16, _np.longdouble, _np.int8, _np.int16,
                          _np.int32, _np.int64, _np.uint8, _np.uint16, _np.uint32, _np.uint64})
    _FLAG_TYPES.add(_np.bool_)
except ImportError:  # pragma: no cover
    pass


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
