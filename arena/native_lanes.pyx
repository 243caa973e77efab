# cython: language_level=3, boundscheck=False, wraparound=False
"""The thin Python face of ``native_lanes.h``: many lanes of one learner against a native sample bot.

``NativeLanes`` has the interface of ``robozoo.arena.vector.Lanes`` that the vector env uses
(``new_battle``, ``restart``, ``step``, the result arrays), for the battles the C core plays:
a Box-action learner against one of the sample bots in ``BOTS``. Each battle's
``random.Random(seed)`` state is drawn here, in Python, and handed to the core, so a lane's
battle is the battle ``run_battle`` plays with the same seed (``tests/test_native_lanes.py``).
"""
import random

import numpy as np
from robozoo.arena.vector import result_arrays
from libc.stdint cimport uint8_t, uint32_t, int64_t, uint64_t
from libc.stdlib cimport calloc, free
from cython.parallel cimport prange

cdef extern from "native_lanes.h":
    ctypedef struct Score:
        double survival, last_survivor_bonus, bullet_damage, bullet_kill_bonus, ram_damage, ram_kill_bonus
        long firsts, seconds, thirds
    ctypedef struct RoundRecord:
        Score scores[2]
        int ticks
        int survivors[2]
    ctypedef struct Bullet:
        pass
    ctypedef struct Body:
        double x, y, heading_rad, gun_heading_rad, radar_heading_rad, velocity, energy, gun_heat, distance
        int alive
    ctypedef struct Arena:
        int round_num, time, end_timer, inactive_turns, n_bullets
        double inactivity_energy
        Body bodies[2]
        Bullet *bullets
    ctypedef struct Lane:
        Arena arena
        RoundRecord *rounds
        int n_rounds
        int in_round
    ctypedef struct Lanes:
        int n, action_repeat, reward_energy, max_cycles, finish_rounds, bot_kind, learner_advanced, first_kind
        double width, height, cooling_rate
        long inactivity_time
        int rounds
        double diagonal
        Lane *lanes
        float *obs
        double *rewards
        uint8_t *terminated
        uint8_t *truncated
        uint8_t *won
        double *episode_return
        int64_t *episode_length
        int64_t *episode_ticks
    ctypedef struct MT:
        uint32_t mt[624]
        int index
    void mt_seed(MT *r, uint64_t seed) nogil
    double py_hypot(double x, double y) nogil
    void box_command(const double *inp, int normalized, double *out) nogil
    void lane_new_battle(Lanes *L, int i, const uint32_t *mt, int index) nogil
    int lane_restart_round(Lanes *L, int i) nogil
    int lane_step(Lanes *L, int i, const double *act) nogil
    int lane_play_battle(Lanes *L, int i) nogil

BOTS = {"sittingduck": 0, "walls": 1, "spinbot": 2, "myfirstrobot": 3, "ramfire": 4, "trackfire": 5, "fire": 6, "crazy": 7, "target": 8, "tracker": 9, "corners": 10, "velocirobot": 11}
_ERRORS = {-1: "out of memory for bullets", -2: "more events in one tick than the core holds",
           -3: "the native opponent's event queue or handlers overflowed"}


cdef inline int _step_one(Lanes *L, long i, const double *row, int convert, int normalized) noexcept nogil:
    cdef double cmd[6]
    if convert:
        box_command(row, normalized, cmd)
        return lane_step(L, i, cmd)
    return lane_step(L, i, row)


cdef class NativeLanes:
    """``n`` lanes of one learner (Box commands) against the native ``opponent``."""

    cdef Lanes L
    cdef public object obs, rewards, terminated, truncated, episode_return, episode_length, episode_ticks, won
    cdef public object names, config, engine, opponent, first, max_cycles, reward, action_repeat, finish_rounds
    cdef public long n
    cdef public int threads
    cdef list _seeds

    def __cinit__(self):
        self.L.lanes = NULL

    def __init__(self, long n, names, str opponent, config, *, long action_repeat=1, str reward="score",
                 max_cycles=None, bint finish_rounds=True, int threads=1, str first=None):
        if n < 1:
            raise ValueError(f"num_envs must be at least 1, got {n}")
        if threads < 1:
            raise ValueError(f"num_threads must be at least 1, got {threads}")
        self.threads = threads
        for bot in (opponent, first):
            if bot is not None and bot not in BOTS:
                raise ValueError(f"the native lanes play {', '.join(BOTS)}, not {bot!r}")
        self.L.first_kind = -1 if first is None else BOTS[first]
        self.n = n
        self.max_cycles, self.reward, self.action_repeat, self.finish_rounds = max_cycles, reward, action_repeat, finish_rounds
        self.names = list(names)
        self.config = config
        self.engine = "native"
        self.opponent, self.first = opponent, first
        self.L.n = n
        self.L.action_repeat = action_repeat
        self.L.reward_energy = reward == "energy"
        self.L.max_cycles = 0 if max_cycles is None else int(max_cycles)
        self.L.finish_rounds = finish_rounds
        self.L.bot_kind = BOTS[opponent]
        self.L.learner_advanced = 1
        self.L.width, self.L.height = config.width, config.height
        self.L.cooling_rate = config.gun_cooling_rate
        self.L.inactivity_time = config.inactivity_time
        self.L.rounds = config.rounds
        self.L.diagonal = py_hypot(config.width, config.height)
        self.L.lanes = <Lane *>calloc(n, sizeof(Lane))
        if self.L.lanes == NULL:
            raise MemoryError
        for i in range(n):
            self.L.lanes[i].rounds = <RoundRecord *>calloc(config.rounds, sizeof(RoundRecord))
            if self.L.lanes[i].rounds == NULL:
                raise MemoryError
        for name, array in result_arrays(n).items():    # the loop core's arrays, shared with the C side
            setattr(self, name, array)
        cdef float[:, ::1] obs = self.obs
        cdef double[::1] rewards = self.rewards, ret = self.episode_return
        cdef uint8_t[::1] term = self.terminated.view(np.uint8), trunc = self.truncated.view(np.uint8)
        cdef uint8_t[::1] won = self.won.view(np.uint8)
        cdef int64_t[::1] length = self.episode_length, ticks = self.episode_ticks
        self.L.obs = &obs[0, 0]
        self.L.rewards = &rewards[0]
        self.L.terminated = &term[0]
        self.L.truncated = &trunc[0]
        self.L.won = &won[0]
        self.L.episode_return = &ret[0]
        self.L.episode_length = &length[0]
        self.L.episode_ticks = &ticks[0]
        self._seeds = [None] * n

    def __dealloc__(self):
        if self.L.lanes != NULL:
            for i in range(self.L.n):
                free(self.L.lanes[i].rounds)
                free(self.L.lanes[i].arena.bullets)
            free(self.L.lanes)

    def __reduce__(self):
        # fresh lanes of the same kind (the env refuses to copy itself mid-battle: robozoo.arena.pettingzoo_env.NoCopy)
        return _rebuild, ((self.n, self.names, self.opponent, self.config),
                          dict(action_repeat=self.action_repeat, reward=self.reward, max_cycles=self.max_cycles,
                               finish_rounds=self.finish_rounds, threads=self.threads, first=self.first))

    def new_battle(self, long i, seed):
        """Lane ``i`` starts a new battle with ``seed`` (its arena's ``random.Random(seed)``, seeded
        in C for an int of at most 64 bits, by Python's own ``random`` for any other seed)."""
        cdef MT r
        self._seeds[i] = seed
        if type(seed) is int and -2 ** 64 < seed < 2 ** 64:
            mt_seed(&r, <uint64_t>abs(seed))
        else:
            state = random.Random(seed).getstate()[1]
            for k in range(624):
                r.mt[k] = state[k]
            r.index = state[624]
        lane_new_battle(&self.L, i, r.mt, r.index)

    def restart(self, long i, next_seed):
        """Lane ``i``'s next episode: the battle's next round, or a new battle after its last."""
        if not lane_restart_round(&self.L, i):
            self.new_battle(i, next_seed())

    def step(self, actions, active=None, str action_type=None):
        """One step of every lane: ``actions`` is ``(n, 6)`` commands in Robocode units (float64), or
        with ``action_type`` ("raw" or "normalized") the env's checked Box actions, converted here as
        ``pettingzoo_env.box_commands`` converts them; ``active[i]`` False leaves lane i as it is."""
        arr = np.ascontiguousarray(actions, dtype=np.float64)
        if arr.ndim != 2 or arr.shape[0] != self.n or arr.shape[1] != 6:
            raise ValueError(f"actions of shape {np.shape(actions)}, expected ({self.n}, 6)")
        cdef double[:, ::1] view = arr
        cdef double *acts = &view[0, 0]
        cdef uint8_t *act_mask = NULL
        cdef uint8_t[::1] mask
        if active is not None:
            mask = np.ascontiguousarray(active, dtype=np.bool_).view(np.uint8)
            act_mask = &mask[0]
        cdef long i
        cdef int rc = 0
        cdef Lanes *L = &self.L
        cdef int convert = action_type is not None, normalized = action_type == "normalized"
        if convert and action_type not in ("raw", "normalized"):
            raise ValueError(f"action_type {action_type!r}: the batch core converts 'raw' and 'normalized' actions")
        if self.threads == 1:
            with nogil:
                for i in range(L.n):
                    if act_mask == NULL or act_mask[i]:
                        rc = _step_one(L, i, acts + 6 * i, convert, normalized)
                        if rc:
                            break
            if rc:
                raise RuntimeError(f"native lanes: {_ERRORS.get(rc, rc)} (lane {i})")
            return
        # the lanes are independent: the threads take contiguous shares of them (each lane's battle is
        # the same whichever thread plays it)
        errs = np.zeros(L.n, dtype=np.int32)
        cdef int[::1] codes = errs
        for i in prange(L.n, nogil=True, num_threads=self.threads, schedule="static"):
            if act_mask == NULL or act_mask[i]:
                codes[i] = _step_one(L, i, acts + 6 * i, convert, normalized)
        _raise_first(errs)

    def play_battles(self, seeds):
        """Bot-vs-bot lanes (``first`` given): lane ``i`` plays a whole battle of ``seeds[i]``, as
        ``play_battle`` plays it; the rounds are then in ``rounds_played(i)``."""
        if self.L.first_kind < 0:
            raise ValueError("play_battles needs lanes of two native bots: give first=<bot name>")
        if len(seeds) != self.n:
            raise ValueError(f"{len(seeds)} seeds for {self.n} lanes")
        cdef long i
        cdef Lanes *L = &self.L
        for k, seed in enumerate(seeds):
            self.new_battle(k, seed)
        errs = np.zeros(self.n, dtype=np.int32)
        cdef int[::1] codes = errs
        for i in prange(L.n, nogil=True, num_threads=self.threads, schedule="dynamic"):
            codes[i] = lane_play_battle(L, i)
        _raise_first(errs)

    def rounds_played(self, long i):
        """Lane ``i``'s battle so far: one ``(scores, ticks, survivors)`` per finished round, scores as
        two dicts of Robocode's score fields (frozen at the last death, as ``RoundLoop.finish``)."""
        cdef Lane *lane = &self.L.lanes[i]
        out = []
        for r in range(lane.n_rounds):
            rec = lane.rounds[r]
            scores = []
            for k in range(2):
                s = rec.scores[k]
                scores.append(dict(survival=s.survival, last_survivor_bonus=s.last_survivor_bonus,
                                   bullet_damage=s.bullet_damage, bullet_kill_bonus=s.bullet_kill_bonus,
                                   ram_damage=s.ram_damage, ram_kill_bonus=s.ram_kill_bonus,
                                   firsts=s.firsts, seconds=s.seconds, thirds=s.thirds))
            out.append((scores, rec.ticks, [bool(rec.survivors[0]), bool(rec.survivors[1])]))
        return out

    def state(self, long i):
        """Lane ``i``'s world now, as ``arena_state`` reads a loop lane's arena (the differential test)."""
        cdef Arena *a = &self.L.lanes[i].arena
        bodies = tuple((b.x, b.y, b.heading_rad, b.gun_heading_rad, b.radar_heading_rad, b.velocity, b.energy,
                        b.gun_heat, b.distance, bool(b.alive)) for b in a.bodies)
        return (a.time, a.round_num, a.end_timer, a.inactive_turns, a.inactivity_energy, a.n_bullets, bodies)

    def battle_result(self, long i, bots=None):
        """Lane ``i``'s battle so far as ``run_battle`` reports it: a ``BattleResult`` of its finished
        rounds (``bots``: the bots behind the robots, their names by default)."""
        from robozoo.arena.results import BattleResult, RoundResult
        from robozoo.arena.scoring import Score
        names = list(self.names)
        result = BattleResult(names=names, bots=list(bots or names), seed=self._seeds[i],
                              crashes=dict.fromkeys(names, 0), skipped_turns=dict.fromkeys(names, 0), engine="native")
        for scores, ticks, alive in self.rounds_played(i):
            result.rounds.append(RoundResult(scores={n: Score(**sc) for n, sc in zip(names, scores)}, ticks=ticks,
                                             survivors=[n for n, a in zip(names, alive) if a]))
        return result


def _raise_first(errs):
    """The first lane's error of a parallel step, as one line."""
    if errs.any():
        bad = int(np.flatnonzero(errs)[0])
        raise RuntimeError(f"native lanes: {_ERRORS.get(int(errs[bad]), int(errs[bad]))} (lane {bad})")


def _rebuild(args, kwargs):
    return NativeLanes(*args, **kwargs)


def arena_state(arena):
    """An engine ``Arena``'s world in ``NativeLanes.state``'s layout."""
    bodies = tuple((b.x, b.y, b.heading_rad, b.gun_heading_rad, b.radar_heading_rad, b.velocity, b.energy,
                    b.gun_heat, b.distance, bool(b.alive)) for b in arena.bodies)
    return (arena.time, arena.round_num, arena.end_timer, arena.inactive_turns, arena.inactivity_energy,
            len(arena.bullets), bodies)
