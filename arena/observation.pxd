# Types for compiling observation.py into the native core (setup.py); the fields are observation.py.
cimport cython
from robozoo.arena cimport engine, libm, rules

cdef double TIME_SCALE, AGE_SCALE, _RAD


cdef class _Rival:
    cdef public double x, y, heading, velocity, energy
    cdef public long time


cdef class Knowledge:
    cdef public dict rivals
    cdef public object seen

    @cython.locals(a=double, r=_Rival)
    cpdef learn(self, engine.Body body, events)
    @cython.locals(b=engine.Body, o=engine.Body, r=_Rival, hr=double, gr=double, rr=double, dx=double,
                   dy=double, ab=double, rh=double, others=long, n_others=long, flags=list)
    cpdef tuple values(self, engine.Arena arena, engine.Body body, events=*)


@cython.locals(j=Py_ssize_t, k=long, v=double, low=list, high=list)
cpdef void store_rows(float[:, ::1] obs, list rows)
