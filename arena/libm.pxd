# The C library's functions under the names arena/libm.py gives Python's (see its docstring).
from libc.math cimport atan2, ceil, cos, fmod, isfinite, sin, sqrt, tan, tanh
from libc.math cimport INFINITY as inf, M_PI as pi


cdef inline double radians(double deg) noexcept:
    return deg * (pi / 180.0)      # CPython's math.radians: x * degToRad, degToRad = pi / 180


cdef inline double degrees(double rad) noexcept:
    return rad * (180.0 / pi)      # CPython's math.degrees: x * radToDeg, radToDeg = 180 / pi


ctypedef float c_float             # C's single precision (in Cython, a bare "float" can mean a double)


cdef inline double single(double x) noexcept:
    cdef c_float rounded = <c_float>x   # struct's 'f' packing: round to the nearest float
    return rounded
