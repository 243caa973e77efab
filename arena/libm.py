"""The floating-point functions the tick calls, in one place.

Interpreted, these are Python's ``math`` functions, which call the C library's, and ``single``,
the rounding to single precision of Python's ``struct``. Compiled into the
native core (``setup.py``), ``libm.pxd`` binds the same names to the C library's functions
directly (and ``single`` to C's ``(double)(float)x``), so both engines compute every double the same way. Only functions whose C and Python
results agree for every finite argument belong here (``math.hypot`` does not: CPython computes
it its own way, so the engine keeps calling ``math.hypot``).
"""
import struct
from math import atan2, ceil, cos, degrees, fmod, inf, isfinite, pi, radians, sin, sqrt, tan, tanh

_F32 = struct.Struct("f")


def single(x: float) -> float:
    """``x`` rounded to the nearest single-precision float (Java's and C's ``(float) x``)."""
    return _F32.unpack(_F32.pack(x))[0]


__all__ = ["atan2", "ceil", "cos", "degrees", "fmod", "inf", "isfinite", "pi", "radians", "sin",
           "single", "sqrt", "tan", "tanh"]
