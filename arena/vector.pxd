# Types for compiling vector.py into the native core (setup.py): the lanes as C classes over the
# native engine, its round loop and the observation. The stepping itself is vector.py.
cimport cython
from robozoo.arena cimport battle, engine as _engine, observation, rules


cdef class Lane:
    cdef public _engine.Arena arena
    cdef public battle.RoundLoop round
    cdef public battle._TickGuard guard
    cdef public observation.Knowledge knowledge
    cdef public object result, drivers, program, intent, last_energy
    cdef public long steps, total_turns, ep_ticks
    cdef public double last_score, ep_return
    cdef public bint done


cdef class Lanes:
    cdef public long n, action_repeat
    cdef public object names, opponents, config, program, reward, max_cycles, turn_budget_ms
    cdef public object hang_timeout_s, arena_cls, engine, on_tick, obs, rewards, terminated, truncated
    cdef public object episode_return, episode_length, episode_ticks, won
    cdef public bint finish_rounds, rich
    cdef public list lanes, statuses, events
    cdef public battle._TickGuard guard

    @cython.locals(lane=Lane, i=long)
    cpdef step(self, list actions, active=*)
    @cython.locals(arena=_engine.Arena, body=_engine.Body, know=observation.Knowledge, rnd=battle.RoundLoop,
                   reward=double, ticks=long, repeat=long, term=bint, trunc=bint, won=bint, o=_engine.Body)
    cdef tuple _step_lane(self, long i, Lane lane, object action)
    @cython.locals(total=double, r=double, a=double, a0=double, r0=double)
    cdef double _reward(self, Lane lane, _engine.Arena arena)
