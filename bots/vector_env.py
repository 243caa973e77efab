"""The arena as a batched Gymnasium vector env: ``num_envs`` battles, one learner each, one call a step.

    import gymnasium
    envs = gymnasium.make_vec("robozoo:robozoo/Arena-v0", num_envs=64,
                              vectorization_mode="vector_entry_point",
                              opponent="walls", action_type="normalized")
    obs, infos = envs.reset(seed=0)                    # env i plays battle seed 0 + i
    obs, rewards, terminated, truncated, infos = envs.step(envs.action_space.sample())

It takes the keyword arguments of the single env (``robozoo.bots.envs.ArenaEnv``, whose table
says what they mean) and these:

==============  ============  ==================================================================
argument        default       meaning
==============  ============  ==================================================================
num_envs        1             battles stepped together
autoreset_mode  "NextStep"    Gymnasium's ``AutoresetMode``: ``NEXT_STEP`` (the step after an
                              episode's end resets that env and ignores its action) or
                              ``SAME_STEP`` (it resets at once; the last observation is in
                              ``infos["final_obs"]``, an object array, as Gymnasium's)
infos           "stats"       ``"stats"``: flat numbers only (below); ``"rich"``: also each env's
                              ``status`` (``RobotStatus``) and the step's ``events``
copy            True          return copies of the observation and reward buffers (False: the
                              env's own arrays, overwritten by the next step)
engine          None          ``"native"`` or ``"python"`` (None: ``robozoo.arena.engines.ENGINE``)
num_workers     1             processes that step the envs (each a share of them, in shared
                              memory; one per core pays): 1 steps them in this process
core            "auto"        ``"batch"``: the C core of ``robozoo.arena.native_lanes`` steps
                              every env in one call, with the opponent played natively (a Box
                              ``action_type``, one opponent: any of the 12 sample bots, infos
                              ``"stats"``); ``"loop"``: each env's round loop with the bot's own
                              Python code (any bot, any action type); ``"auto"``: ``"batch"``
                              where it applies and is built, else ``"loop"``. Both play the same
                              battles to the bit (``tests/test_native_lanes.py``)
num_threads     1             the batch core's threads: each takes a share of the envs inside the
                              one native call (the GIL released), so one process uses several
                              cores without the workers' copies; the battles do not depend on it
==============  ============  ==================================================================

Spaces: ``single_observation_space`` is the single env's ``Box(33)``; ``single_action_space``
its ``Box(6)`` (``"normalized"``, ``"raw"``) or ``Discrete`` (``"discrete"``, the paper's
blocking calls or the tactics macros). Actions are checked as a batch by
``robozoo.arena.validation`` (``box_batch``, ``discrete_batch``): the error names the env.
``action_masks()`` gives the discrete modes' masks (every action is always allowed: a
blocking call on a hot gun waits, as in Robocode), shape ``(num_envs, n)``.

Episodes. One episode is one round, as in the single env; after the battle's ``num_rounds``
rounds the env starts a new battle whose seed comes from that env's own generator (seeded with its
first battle's seed, so the battles do not depend on ``num_workers``).
``reset(seed=s)`` starts battle ``s + i`` in env ``i``; the rounds an env plays are exactly
``run_battle``'s with the same bots, settings and seed, the learner playing the same actions
(``tests/test_vector_env.py``).

Infos (``"stats"``): when episodes end, ``infos["episode"]`` holds ``r`` (return), ``l``
(length in steps), ``t`` (length in ticks) and ``won`` (the learner outlived every rival), each an
array over envs, with the mask ``infos["_episode"]``, as Gymnasium's ``RecordEpisodeStatistics``
lays it out.
"""
from __future__ import annotations

import gc
from typing import Sequence

import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from robozoo.arena import pettingzoo_env as _pz
from robozoo.arena import validation
from robozoo.arena.observation import OBS_HIGH, OBS_LOW
from robozoo.arena.engines import arena_class, compiled, engine_name
from robozoo.arena.vector import REWARDS
from robozoo.arena.settings import DEFAULT, HANG_TIMEOUT_S, BattleSettings
from robozoo.bots.envs import _LearnerProgram, _opponents, learner_args
from robozoo.bots.registry import native_twin

INFOS = ("stats", "rich")
CORES = ("auto", "batch", "loop")
# up to this many envs, a step converts its Box actions row by row in Python floats
# (``pettingzoo_env.box_command``, bit for bit ``box_commands``): numpy's calls cost about 27 us a
# step whatever the batch, Python about 2.5 us a row
SCALAR_ROWS = 8


class ArenaVectorEnv(_pz.NoCopy, VectorEnv):
    """``num_envs`` arenas with one learner each, stepped as one batch; see the module docstring."""

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(self, num_envs: int = 1, opponent: str | Sequence = "walls", opponents: Sequence | None = None,
                 action_type: str = "normalized", actions: str | Sequence[str] = "paper",
                 action_repeat: int = 1, reward: str = "score", max_cycles: int | None = None,
                 name: str = "learner", width: int = DEFAULT.width, height: int = DEFAULT.height,
                 gun_cooling_rate: float = DEFAULT.gun_cooling_rate,
                 inactivity_time: int = DEFAULT.inactivity_time, num_rounds: int = 1,
                 finish_rounds: bool = True, turn_budget_ms: float | None = None, hang_timeout_s: float = HANG_TIMEOUT_S,
                 nan: str = "raise", autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
                 infos: str = "stats", copy: bool = True, engine: str | None = None,
                 num_workers: int = 1, core: str = "auto", num_threads: int = 1, render_mode: str | None = None):
        if render_mode is not None:
            raise ValueError(f"render_mode={render_mode!r}: the vector env does not draw; render one "
                             f"battle with gymnasium.make('robozoo:robozoo/Arena-v0', render_mode=...)")
        actions = learner_args(action_type, actions, action_repeat, max_cycles)
        if infos not in INFOS:
            raise ValueError(f"infos={infos!r} is not one of {', '.join(map(repr, INFOS))}")
        try:
            self.autoreset_mode = AutoresetMode(autoreset_mode)
        except ValueError:
            raise ValueError(f"autoreset_mode={autoreset_mode!r}: use AutoresetMode.NEXT_STEP or SAME_STEP") from None
        if self.autoreset_mode is AutoresetMode.DISABLED:
            raise ValueError("autoreset_mode=DISABLED is not supported: use NEXT_STEP or SAME_STEP")
        self.metadata = {**self.metadata, "autoreset_mode": self.autoreset_mode}
        self.nan = validation.check_nan(nan)
        self.discrete = action_type == "discrete"
        self.action_type = action_type
        self.actions = actions
        factories = _opponents(opponents if opponents is not None else opponent)
        names = _pz.robot_names([name] + [str(getattr(f, "name", None) or f"opponent_{i}")
                                          for i, f in enumerate(factories)])
        if names[0] != name:
            raise ValueError(f"the learner's name {name!r} clashes with an opponent's")
        config = BattleSettings(width, height, num_rounds, gun_cooling_rate, inactivity_time)
        self.num_envs = int(num_envs)
        self.num_workers = int(num_workers)
        if not 1 <= self.num_workers <= max(1, self.num_envs):
            raise ValueError(f"num_workers={num_workers!r}: give 1 (step in this process) up to num_envs "
                             f"({self.num_envs}) worker processes, one per core at most")
        if self.num_workers > 1 and infos == "rich":
            raise ValueError("infos='rich' needs num_workers=1: Python event objects stay in the process that plays them")
        lanes_class = compiled("vector", engine).Lanes        # refuses an engine that is not built
        self.engine = engine_name(arena_class(engine))
        self.core = _core(core, opponent if opponents is None else opponents, action_type, infos, self.engine)
        if int(num_threads) != 1 and self.core != "batch":
            raise ValueError(f"num_threads={num_threads!r} needs the batch core (core='batch'); the loop core "
                             f"steps its envs in one thread: use num_workers for more cores")
        self.lanes = self._pool = None
        if self.num_workers == 1 and self.core == "batch":
            if reward not in REWARDS:
                raise ValueError(f"reward {reward!r} is not one of {', '.join(REWARDS)} (a vector env computes "
                                 f"its reward natively)")
            from robozoo.arena.native_lanes import NativeLanes
            self.lanes = NativeLanes(self.num_envs, names, _native_bot(factories[0]), config,
                                     action_repeat=action_repeat, reward=reward, max_cycles=max_cycles,
                                     finish_rounds=finish_rounds, threads=int(num_threads))
        elif self.num_workers == 1:
            self.lanes = lanes_class(self.num_envs, names, factories, config,
                                     program=(lambda: _LearnerProgram(actions)) if self.discrete else None,
                                     action_repeat=action_repeat, reward=reward, max_cycles=max_cycles,
                                     finish_rounds=finish_rounds, turn_budget_ms=turn_budget_ms,
                                     hang_timeout_s=hang_timeout_s, engine=engine, rich=infos == "rich")
        else:
            if reward not in REWARDS:                             # checked here as Lanes checks it
                raise ValueError(f"reward {reward!r} is not one of {', '.join(REWARDS)} (a vector env computes "
                                 f"its reward natively)")
            kwargs = dict(opponent=opponent, opponents=opponents, action_type=action_type, actions=actions,
                          action_repeat=action_repeat, reward=reward, max_cycles=max_cycles, name=name,
                          width=width, height=height, gun_cooling_rate=gun_cooling_rate,
                          inactivity_time=inactivity_time, num_rounds=num_rounds, finish_rounds=finish_rounds,
                          turn_budget_ms=turn_budget_ms, hang_timeout_s=hang_timeout_s, nan=nan,
                          autoreset_mode=self.autoreset_mode.value, engine=engine, core=self.core)
            from robozoo.bots.vector_workers import WorkerPool
            self._pool = WorkerPool(self.num_envs, self.num_workers, kwargs, self.discrete)
        self.robot_names = names
        self.rich = infos == "rich"
        self.copy = copy
        self.single_observation_space = spaces.Box(OBS_LOW, OBS_HIGH, dtype=np.float32)
        if self.discrete:
            self.single_action_space = spaces.Discrete(len(actions))
        elif action_type == "raw":
            self.single_action_space = spaces.Box(_pz.ACTION_LOW, _pz.ACTION_HIGH, dtype=np.float32)
        else:
            self.single_action_space = spaces.Box(-1.0, 1.0, (len(_pz.ACTION_FIELDS),), dtype=np.float32)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._ended = np.zeros(self.num_envs, dtype=np.bool_)       # NEXT_STEP: reset on the next step
        self._lane_rng: list = []
        self._closed = False
        self._started = False

    # ------------------------------------------------------------------ Gymnasium's VectorEnv API
    def reset(self, *, seed: int | Sequence[int] | None = None, options: dict | None = None):
        self._check_open()
        super().reset(seed=seed if isinstance(seed, int) or seed is None else None)
        n = self.num_envs
        if seed is None:
            seeds = [self._next_seed() for _ in range(n)]
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(n)]
        else:
            seeds = [int(s) for s in seed]
            if len(seeds) != n:
                raise ValueError(f"reset(seed=...) got {len(seeds)} seeds for {n} envs: give one int or {n}")
        self._started = True
        if self._pool is not None:
            obs = self._pool.reset(seeds)
            return self._out(obs), {}
        self._lane_rng = [np.random.default_rng(s) for s in seeds]   # each env's later battles
        for i, s in enumerate(seeds):
            self.lanes.new_battle(i, s)
        self._ended[:] = False
        return self._out(self.lanes.obs), self._infos(None)

    def step(self, actions):
        collecting = gc.isenabled()
        gc.disable()           # a step makes many short-lived objects and no lasting cycles; a collection
        try:                   # in the middle of 1,000 battles would walk every one of them
            return self._step(actions)
        finally:
            if collecting:
                gc.enable()

    def _step(self, actions):
        self._check_open()
        if not self._started:
            raise RuntimeError("call reset() before step()")
        n = self.num_envs
        if self.discrete:
            values = np.asarray(validation.discrete_batch(actions, n, self.actions), dtype=np.int64)
        else:
            checked = validation.box_batch(actions, n, _pz.ACTION_FIELDS, self.nan)
            if self._pool is None and self.core == "batch":     # converted in C, bit for bit box_commands
                obs, rewards, term, trunc, infos = self.step_values(checked, self.action_type)
                return self._out(obs), self._out(rewards), term, trunc, infos
            if self._pool is None and n <= SCALAR_ROWS:       # the same doubles, row by row
                obs, rewards, term, trunc, infos = self.step_values(
                    [_pz.box_command(row, self.action_type) for row in checked.tolist()])
                return self._out(obs), self._out(rewards), term, trunc, infos
            values = _pz.box_commands(checked, self.action_type)
        if self._pool is not None:
            obs, rewards, term, trunc, infos = self._pool.step(values)
            return self._out(obs), self._out(rewards), term, trunc, infos
        obs, rewards, term, trunc, infos = self.step_values(values.tolist())
        return self._out(obs), self._out(rewards), term, trunc, infos

    def step_values(self, values, action_type: str | None = None):
        """``step`` with actions already checked and converted (one ``Intent``'s six numbers or an
        action number per env; with the batch core, an ``(n, 6)`` float64 array, or the checked Box
        actions themselves with their ``action_type``, converted in C): the in-process step, also what
        each worker runs on its envs."""
        kw = {} if action_type is None else {"action_type": action_type}
        lanes, n = self.lanes, self.num_envs
        same_step = self.autoreset_mode is AutoresetMode.SAME_STEP
        ended = self._ended
        if ended.any():                                   # NEXT_STEP: last step's ends reset now
            lanes.step(values, active=~ended, **kw)
            for i in np.flatnonzero(ended):
                lanes.restart(int(i), self._seed_of(int(i)))
                lanes.rewards[i] = 0.0
                lanes.terminated[i] = lanes.truncated[i] = False
        else:
            lanes.step(values, **kw)
        done = lanes.terminated | lanes.truncated
        infos = self._infos(done)
        if same_step and done.any():
            final = np.full(n, None, dtype=object)       # Gymnasium's layout: one array per env
            for i in np.flatnonzero(done):
                final[i] = lanes.obs[i].copy()
            infos["final_obs"], infos["_final_obs"] = final, done.copy()
            for i in np.flatnonzero(done):
                lanes.restart(int(i), self._seed_of(int(i)))
        self._ended = done if not same_step else np.zeros(n, dtype=np.bool_)
        return lanes.obs, lanes.rewards, lanes.terminated.copy(), lanes.truncated.copy(), infos

    def action_masks(self) -> np.ndarray:
        """The discrete modes' action masks, ``(num_envs, n)``: every action is always allowed."""
        if not self.discrete:
            raise ValueError("action masks are for action_type='discrete'; a Box action has none")
        return np.ones((self.num_envs, len(self.actions)), dtype=np.bool_)

    def close_extras(self, **kwargs) -> None:
        self._closed = True
        if self._pool is not None:
            self._pool.close()

    def results(self) -> list:
        """Each env's battle so far (``BattleResult``: its rounds' scores, as ``run_battle`` reports them)."""
        if self._pool is not None:
            raise ValueError("results() needs num_workers=1: the battles live in the worker processes")
        if self.core == "batch":
            return [self.lanes.battle_result(i) for i in range(self.num_envs)]
        return [lane.result for lane in self.lanes.lanes]

    # ------------------------------------------------------------------ helpers
    def _in_battle(self) -> bool:
        return self._started or self._pool is not None

    def _check_open(self) -> None:
        if self._closed:
            raise RuntimeError("this vector env is closed: close() ends it for good, so make a new one")

    def _next_seed(self) -> int:
        return int(self.np_random.integers(2 ** 31))

    def _seed_of(self, i: int):
        """Env ``i``'s next battle seed, from its own generator (seeded by its first battle's seed), so
        an env plays the same battles however the envs are split among workers."""
        rng = self._lane_rng[i]
        return lambda: int(rng.integers(2 ** 31))

    def _out(self, array: np.ndarray) -> np.ndarray:
        return array.copy() if self.copy else array

    def _infos(self, done: np.ndarray | None) -> dict:
        infos: dict = {}
        lanes = self.lanes
        if done is not None and done.any():
            infos["episode"] = {"r": np.where(done, lanes.episode_return, 0.0),
                                "l": np.where(done, lanes.episode_length, 0),
                                "t": np.where(done, lanes.episode_ticks, 0),
                                "won": done & lanes.won}
            infos["_episode"] = done.copy()
        if self.rich:
            infos["status"] = np.array(lanes.statuses + [None], dtype=object)[:-1]
            infos["events"] = np.array(lanes.events + [None], dtype=object)[:-1]
            infos["_status"] = infos["_events"] = np.ones(self.num_envs, dtype=np.bool_)
        return infos


def _native_bot(factory) -> str | None:
    """The batch core's name for the bot a ``DriverFactory`` builds (``registry.native_twin``), or None."""
    cls = getattr(factory, "cls", None)
    return None if cls is None else native_twin(cls)


def _core(core: str, opponents, action_type: str, infos: str, engine: str) -> str:
    """Which core steps the envs ("batch" or "loop"), for ``core`` ("auto", "batch", "loop")."""
    if core not in CORES:
        raise ValueError(f"core={core!r} is not one of {', '.join(map(repr, CORES))}")
    if core == "loop":
        return "loop"
    factories = _opponents(opponents)
    try:
        from robozoo.arena import native_lanes  # noqa: F401
        why = None
    except ImportError:
        why = "the batch core, which is not built (reinstall with 'pip install -e .' and a C compiler)"
    if why is None and action_type == "discrete":
        why = "action_type='discrete' (the batch core plays Box actions)"
    elif why is None and (len(factories) != 1 or _native_bot(factories[0]) is None):
        why = "its opponents (the batch core plays one opponent, a sample bot it plays natively)"
    elif why is None and infos != "stats":
        why = "infos='rich' (the batch core makes no Python events)"
    elif why is None and engine != "native":
        why = "engine='python' (the batch core is native)"
    if why is None:
        return "batch"
    if core == "batch":
        raise ValueError(f"core='batch' does not take {why}: use core='loop' or 'auto'")
    return "loop"


def make_vec(num_envs: int = 1, **kwargs) -> ArenaVectorEnv:
    """``ArenaVectorEnv(num_envs, **kwargs)``: what ``gymnasium.make_vec("robozoo:robozoo/Arena-v0",
    vectorization_mode="vector_entry_point", ...)`` builds."""
    return ArenaVectorEnv(num_envs=num_envs, **kwargs)
