"""Many arenas stepped together: the core of the vector env (``robozoo.bots.vector_env``).

Each lane is one battle: robot 0 is the learner, played from outside, and the others are
controllers (``robozoo.arena.controller.Controller``), stepped by the same ``RoundLoop`` as
``play_battle`` and the PettingZoo env, so a lane plays exactly the battle ``play_battle`` plays
with the same controllers, settings and seed (``tests/test_vector_env.py``). One step of every
lane is one call, ``Lanes.step``; observations, rewards, terminations and truncations are written
into the arrays the caller owns (``obs``, ``rewards``, ``terminated``, ``truncated``), and the
episode statistics into ``episode_return``, ``episode_length``, ``episode_ticks`` and ``won``.

The learner's action per lane is either an ``Intent`` (the Box action types, one command a
step, re-issued for ``action_repeat`` ticks) or an action number for a learner *program* (an
object with ``start(status)``, ``act(a) -> Intent`` and ``step(status, events) -> Intent | None``,
the discrete modes' blocking calls and macros; ``robozoo.bots.envs._LearnerProgram``).
An episode is one round; when it ends the lane plays the round out (``finish_rounds``), scores
it, and ``restart`` begins the next round of the battle, or a new battle after ``num_rounds``.
"""
from __future__ import annotations

from typing import Callable, Sequence

import numpy as np

from robozoo.arena.battle import RoundLoop, _TickGuard
from robozoo.arena.commands import Intent
from robozoo.arena.settings import BattleSettings
from robozoo.arena.engines import arena_class, engine_name
from robozoo.arena.observation import Knowledge, store_rows
from robozoo.arena.results import BattleResult
from robozoo.arena import rules
from robozoo.arena.rewards import energy_reward
from robozoo.arena.settings import HANG_TIMEOUT_S

REWARDS = ("score", "energy")
# the arrays a vector core writes each step: one row per lane (the batch core, robozoo.arena.native_lanes, too)
RESULT_ARRAYS = {"obs": ((33,), np.float32), "rewards": ((), np.float64), "terminated": ((), np.bool_),
                 "truncated": ((), np.bool_), "episode_return": ((), np.float64), "episode_length": ((), np.int64),
                 "episode_ticks": ((), np.int64), "won": ((), np.bool_)}


def result_arrays(n: int) -> dict:
    """Zeroed ``RESULT_ARRAYS`` for ``n`` lanes."""
    return {name: np.zeros((n, *shape), dtype=dtype) for name, (shape, dtype) in RESULT_ARRAYS.items()}


class Lane:
    """One battle of the batch: its arena, its round loop and the learner's knowledge."""

    __slots__ = ("arena", "result", "guard", "round", "knowledge", "drivers", "program", "intent",
                 "steps", "total_turns", "last_score", "last_energy", "done", "ep_return", "ep_ticks")

    def __init__(self) -> None:
        self.arena = None
        self.round = None
        self.done = True
        self.intent = Intent()


class Lanes:
    """``n`` lanes of one kind of battle (see the module docstring)."""

    def __init__(self, n: int, names: Sequence[str], opponents: Sequence[Callable[[], object]],
                 config: BattleSettings, *, program: Callable[[], object] | None = None,
                 action_repeat: int = 1, reward="score", max_cycles: int | None = None,
                 finish_rounds: bool = True, turn_budget_ms: float | None = None,
                 hang_timeout_s: float = HANG_TIMEOUT_S, engine: str | None = None, rich: bool = False,
                 on_tick: Callable[[int, object], None] | None = None):
        if n < 1:
            raise ValueError(f"num_envs must be at least 1, got {n}")
        if reward not in REWARDS:
            raise ValueError(f"reward {reward!r} is not one of {', '.join(REWARDS)} (a vector env computes its reward natively)")
        self.n = n
        self.names = list(names)
        self.opponents = list(opponents)
        self.config = config
        self.program = program
        self.action_repeat = int(action_repeat)
        self.reward = reward
        self.max_cycles = max_cycles
        self.finish_rounds = finish_rounds
        self.turn_budget_ms, self.hang_timeout_s = turn_budget_ms, hang_timeout_s
        self.arena_cls = arena_class(engine)
        self.engine = engine_name(self.arena_cls)
        self.rich = rich
        self.on_tick = on_tick          # on_tick(lane, arena) after every tick (recording, tests)
        self.lanes = [Lane() for _ in range(n)]
        for name, array in result_arrays(n).items():
            setattr(self, name, array)
        self.statuses: list = [None] * n       # rich infos: each lane's status and the step's events
        self.events: list = [None] * n
        # one watchdog for every lane's bots (robozoo.arena.battle._Watchdog): entered once a step
        self.guard = _TickGuard(turn_budget_ms, rules.MAX_SKIPPED_TURNS, hang_timeout_s)

    # ------------------------------------------------------------------ battles and rounds
    def new_battle(self, i: int, seed: int) -> None:
        """Lane ``i`` starts a new battle (fresh controllers) with ``seed``, and its first round."""
        lane = self.lanes[i]
        if lane.round is not None:
            self._end_round(lane)
        drivers = [None] + [make() for make in self.opponents]
        program = self.program() if self.program is not None else None
        # the learner: an AdvancedRobot played by its Box commands, or the program's robot (the discrete
        # modes' LearnerRobot, a basic Robot)
        advanced = [True if program is None else bool(program.advanced)] + [bool(getattr(d, "advanced", False))
                                                                            for d in drivers[1:]]
        lane.arena = self.arena_cls(self.names, advanced, self.config, seed)
        lane.result = BattleResult(names=list(self.names), bots=list(self.names), seed=seed,
                                   crashes=dict.fromkeys(self.names, 0),
                                   skipped_turns=dict.fromkeys(self.names, 0), engine=self.engine)
        lane.guard = _TickGuard(self.turn_budget_ms, rules.MAX_SKIPPED_TURNS, self.hang_timeout_s)
        lane.guard.use_alarm = False              # the batch's guard holds the watchdog
        lane.total_turns = 0
        lane.drivers = drivers
        lane.program = program
        with self.guard:
            self._start_round(i, lane)

    def restart(self, i: int, next_seed: Callable[[], int]) -> None:
        """Lane ``i``'s next episode: the battle's next round, or a new battle after its last."""
        lane = self.lanes[i]
        if lane.arena is None or lane.arena.round_num + 1 >= self.config.rounds:
            self.new_battle(i, next_seed())
            return
        if lane.round is not None:
            self._end_round(lane)
        with self.guard:
            self._start_round(i, lane)

    def _start_round(self, i: int, lane: Lane) -> None:
        lane.round = RoundLoop(lane.arena, lane.drivers, lane.guard, lane.result)
        lane.round.start()
        arena = lane.arena
        body = arena.bodies[0]
        lane.knowledge = Knowledge()
        lane.steps = 0
        lane.done = False
        lane.last_score = 0.0
        lane.last_energy = self._energies(arena)
        lane.ep_return = 0.0
        lane.ep_ticks = 0
        if lane.program is not None:
            lane.program.close()
            lane.program.start(arena.status(body))
        store_rows(self.obs[i:i + 1], [lane.knowledge.values(arena, body)])
        if self.rich:
            self.statuses[i], self.events[i] = arena.status(body), []

    def _end_round(self, lane: Lane) -> None:
        lane.total_turns += lane.arena.time
        with self.guard:
            lane.round.finish(lane.total_turns)
        lane.round = None
        if lane.program is not None:
            lane.program.close()

    @staticmethod
    def _energies(arena) -> tuple[float, float]:
        me = arena.bodies[0]
        rivals = 0.0
        for o in arena.bodies:
            if o is not me and o.alive:
                rivals += o.energy
        return me.energy, rivals

    # ------------------------------------------------------------------ the step
    def step(self, actions: list, active: Sequence[bool] | None = None) -> None:
        """One step of every lane (``active[i]`` False: lane i is left as it is). ``actions[i]`` is
        lane i's ``Intent`` values (six numbers, the Box modes) or its action number (a program)."""
        rows = []
        with self.guard:
            for i, lane in enumerate(self.lanes):
                if active is not None and not active[i]:
                    rows.append(None)                    # left as it is
                    continue
                rows.append(self._step_lane(i, lane, actions[i]))
        store_rows(self.obs, rows)

    def _step_lane(self, i, lane: Lane, action) -> tuple:
        arena, rnd = lane.arena, lane.round
        body = arena.bodies[0]
        know = lane.knowledge
        reward = 0.0
        events: list = []
        ticks = 0
        program = lane.program
        if program is None:
            intent = lane.intent
            (intent.distance, intent.body_turn, intent.gun_turn, intent.radar_turn,
             intent.fire_power, intent.max_velocity) = action
            rnd.intents[0] = intent
            repeat = self.action_repeat
        else:
            rnd.intents[0] = program.act(action)
            repeat = 0
        while True:
            tick_events = rnd.tick()
            if self.on_tick is not None:
                self.on_tick(i, arena)
            ticks += 1
            evs = tick_events[0]
            if evs:
                events.extend(evs)
                know.learn(body, evs)
            reward += self._reward(lane, arena)
            if arena.round_over or not body.alive:
                break
            if program is None:
                if ticks >= repeat:
                    break
            else:
                intent = program.step(arena.status(body), evs)
                if intent is None:
                    if ticks >= self.action_repeat:
                        break
                    intent = program.act(action)
                rnd.intents[0] = intent
        lane.steps += 1
        term = (not body.alive) or arena.round_over
        trunc = (not term) and self.max_cycles is not None and lane.steps >= self.max_cycles
        lane.ep_return += reward
        lane.ep_ticks += ticks
        self.rewards[i] = reward
        self.terminated[i] = term
        self.truncated[i] = trunc
        if self.rich:
            self.statuses[i], self.events[i] = arena.status(body), events
        values = know.values(arena, body, events)
        if term or trunc:
            lane.done = True
            rnd.intents[0] = None
            self.episode_return[i] = lane.ep_return
            self.episode_length[i] = lane.steps
            self.episode_ticks[i] = lane.ep_ticks
            won = body.alive
            for o in arena.bodies:
                if o is not body and o.alive:
                    won = False
            self.won[i] = won
            if term and not arena.round_over and self.finish_rounds:
                while not arena.round_over:          # the opponents play the round out
                    rnd.tick()
                    if self.on_tick is not None:
                        self.on_tick(i, arena)
            self._end_round(lane)
        return values

    def _reward(self, lane: Lane, arena) -> float:
        if self.reward == "score":
            total = arena.bodies[0].score.total
            r = total - lane.last_score
            lane.last_score = total
            return r
        a, r = self._energies(arena)
        a0, r0 = lane.last_energy
        lane.last_energy = (a, r)
        return energy_reward(a0, a, r0, r)
