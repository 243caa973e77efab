# Types for compiling battle.py into the native core (setup.py), for the vector env's lanes: the
# round loop and the guard as C classes over the native engine's arena. The loop itself is battle.py.
cimport cython
from robozoo.arena cimport engine, rules


cdef class RoundLoop:
    cdef public engine.Arena arena
    cdef public list drivers, intents, dead, crashed
    cdef public _TickGuard guard
    cdef public object result

    @cython.locals(i=long, b=engine.Body, bodies=list, events=list)
    cpdef list tick(self)


cdef class _TickGuard:
    cdef public object budget, battle_time
    cdef public long max_skipped
    cdef public double hard
    cdef public bint use_alarm
    cdef public list consecutive, pending_skips, skipped_total, disabled, spent, out_of_time
