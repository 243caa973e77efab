"""The arena as a PettingZoo environment: learning agents, optionally against bots the arena plays.

    from robozoo import arena
    env = arena.parallel_env(num_robots=2, render_mode="rgb_array")     # two learning agents
    env = robozoo.parallel_env(opponents=["walls"], action_type="normalized", max_cycles=2000)  # bots by name
    aec = arena.env(max_cycles=500)                                      # the AEC form

``opponents`` are played by the arena through the same loop as tournaments (``robozoo.arena.battle``):
each is a controller (``robozoo.arena.controller.Controller``, e.g. ``robozoo.bots.driver.BotDriver``) or a
zero-argument callable that builds one (rebuilt for every new battle, i.e. every
``reset(seed=...)``). The arena resolves no names: for bots by name (``"walls"``,
``path/file.py:Class``) use ``robozoo.parallel_env``, the same env from the bots layer. Only the other
robots are agents. One episode is one round; ``reset()`` without a seed plays the battle's next round,
``reset(seed=s)`` starts a new battle. ``env.result`` is the battle so far (``BattleResult``):
with a bot's driver playing the agent, the scores are exactly ``run_battle``'s for the same seed.

=====================  ===============================================================
Import                 ``from robozoo import arena`` (``arena.parallel_env``, ``arena.env``, ``arena.raw_env``);
                       bots by name: ``from robozoo.bots.envs import parallel_env``
Actions                ``Box(6)`` (raw or normalized) or ``Discrete(5)``
Parallel API           yes (``parallel_env``); AEC through ``env`` / ``raw_env``
Manual control         no
Agents                 ``names`` or ``robot_0 .. robot_{n-1}``; opponents are not agents
Observation shape      ``(33,)``, float32, see ``OBS_FIELDS``
Observation values     each in ``OBS_LOW .. OBS_HIGH`` (at most [-1, 2]; angles as sin/cos)
State shape            ``(12 * robots,)``, ``state()``: every robot's ``STATE_FIELDS``
Average total reward   depends on opponents; ``reward="score"`` pays Robocode's score
=====================  ===============================================================

Arguments (all keywords):

==================  ==========  ====================================================================
argument            default     meaning
==================  ==========  ====================================================================
num_robots          2 (1 with   learning agents (ignored when ``names`` is given)
                    opponents)
names               None        agent names (unique); default ``robot_0 ..``
opponents           ()          bots the arena plays: controllers or factories of them
opponent_names      None        their robot names; default the bot name (duplicates get `` (2)``)
width, height       800, 600    battlefield, px
advanced            True        agents are AdvancedRobots (wall damage) or basic Robots
action_type         "normalized"  ``"raw"``: ``Box(6)`` in Robocode units, ``ACTION_LOW..ACTION_HIGH``;
                                ``"normalized"``: ``Box(6)`` in [-1, 1], scaled by ``NORMALIZED_SCALE``;
                                ``"commands"``: ``Discrete(5)``, the paper's actions ``PAPER_ACTIONS`` as
                                one-tick commands (``"discrete"``, the paper's blocking calls, is the
                                Gymnasium and vector envs'; here it is refused with a pointer)
action_repeat       1           ticks per step; the action is re-issued on every one of them
reward              "score"     ``"score"``: change of the agent's Robocode score; ``"energy"``: the
                                paper's eq. 3, own energy change minus the rivals' (true energies);
                                a callable ``f(env, agent, events) -> float``, called after every tick
                                (``env.arena`` is the world: ``env.arena.by_name[agent].energy``, ...)
max_cycles          None        steps per episode; more truncates the round (None: the round decides)
finish_rounds       True        when every agent is dead, the opponents play the round out within
                                that step, so ``scores()`` and later rounds are exactly a battle's
num_rounds          1           the battle's length as bots see it (``RobotStatus.num_rounds``)
gun_cooling_rate    0.1         Robocode battle rule
inactivity_time     450         Robocode battle rule
turn_budget_ms      None        opponents' time per tick (``robozoo.arena.battle.play_battle``'s guard)
hang_timeout_s      10.0        an opponent tick this long is a crash
render_mode         None        ``"rgb_array"`` (H x W x 3 uint8) or ``"human"`` (a pygame window)
render_scale        1.0         picture px per arena px (0.5: an 800x600 field drawn 400x300)
nan                 "raise"     a NaN in a Box action raises (``"noop"``: it means no command); every
                                action is checked by ``robozoo.arena.validation`` (its table says how)
==================  ==========  ====================================================================

Actions. ``"raw"``: one tick's commands, Robocode's *remaining* amounts (``ACTION_FIELDS``):
distance (px, + ahead), body, gun and radar turn (deg, + clockwise), fire power (0 = hold, else
0.1..3) and max velocity (0..8). Out-of-range numbers are clipped, NaN means "no command", a
wrong shape raises ``ValueError`` naming the agent. ``"normalized"``: the same six in [-1, 1]:
distance x100 px, turns x10/x20/x45 deg (one tick's maximum rates), fire power ``<= 0``: hold,
else ``0.1 + 2.9 a``, max velocity ``4 (a + 1)``. ``"commands"``: ``PAPER_ACTIONS`` (Kayakoku et
al.): turn right 10 deg, turn left 10 deg, ahead 5 px, back 5 px, fire power 1, each a command
that replaces the last one and runs on as Robocode's remaining amounts. (``robozoo.bots.envs.ArenaEnv``,
the Gymnasium env, runs ``"discrete"`` actions as the paper's blocking calls and adds the DQN's macro
actions.) An ``arena.Intent`` is accepted in every mode (adjust flags, ``scan``, fire assist).

Observation (``OBS_FIELDS``): the robot's own status (position as a fraction of the field,
headings as sin/cos, velocity / 8, energy / 100 clipped to 2, gun heat / 3, remaining amounts
squashed by tanh, rivals alive as a fraction, time), what it knows of its rival (the most recently
scanned robot still alive: whether one was seen, the scan's age, bearing from the gun and from the
body as sin/cos, distance / field diagonal, energy, heading, velocity; the bearing is recomputed
every tick from the rival's last scanned position), and the step's events as 0/1 flags.
``infos[agent]``: ``status`` (``RobotStatus``), ``events`` (the step's Robocode events) and, with
``"commands"``, ``action_mask`` (every action allowed: Robocode refuses no command),
what plugin bots consume, and on the agent's last step ``won`` (it outlived every other robot).
``state()`` is the true state of every robot (``STATE_FIELDS``).

Episodes. A robot that dies is terminated and leaves ``agents``; at the round end (about 150
ticks after the last death) the survivors are terminated too; ``max_cycles`` steps truncate.
SuperSuit's ``black_death_v3`` (3.11) never ends such an episode: use ``robozoo.arena.wrappers.black_death``.
Copies. An env that has not started a battle can be copied and pickled; mid-battle ``copy``,
``deepcopy`` and ``pickle`` raise one ``TypeError`` saying why (the bots' programs are running
generators) and how to branch instead (a new env, the same seed and actions).
"""
from __future__ import annotations

import functools
import math
from collections.abc import Sequence

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from pettingzoo import ParallelEnv
from pettingzoo.utils import wrappers
from pettingzoo.utils.conversions import parallel_to_aec_wrapper

from robozoo.arena import rules
from robozoo.arena.battle import RoundLoop, _TickGuard, robot_names
from robozoo.arena import validation
from robozoo.arena.commands import Intent
from robozoo.arena.engines import Arena, compiled
from robozoo.arena.observation import AGE_SCALE, OBS_FIELDS, OBS_HIGH, OBS_LOW, TIME_SCALE  # noqa: F401
from robozoo.arena.results import BattleResult
from robozoo.arena.rewards import energy_reward
from robozoo.arena.settings import DEFAULT, HANG_TIMEOUT_S, BattleSettings

metadata = {"name": "robozoo_arena_v0", "render_modes": ["human", "rgb_array"], "render_fps": 30,
            "is_parallelizable": True}

ACTION_FIELDS = ("distance", "body_turn", "gun_turn", "radar_turn", "fire_power", "max_velocity")
ACTION_LOW = np.array([-1000, -360, -360, -360, 0, 0], dtype=np.float32)
ACTION_HIGH = np.array([1000, 360, 360, 360, rules.MAX_BULLET_POWER, rules.MAX_VELOCITY], dtype=np.float32)
NORMALIZED_SCALE = (100.0, rules.MAX_TURN_RATE, rules.GUN_TURN_RATE, rules.RADAR_TURN_RATE)
_SCALE = tuple(float(k) for k in NORMALIZED_SCALE)
_NAN_DEFAULTS = (0.0, 0.0, 0.0, 0.0, 0.0, rules.MAX_VELOCITY)
_LOW_F64, _HIGH_F64 = ACTION_LOW.astype(np.float64), ACTION_HIGH.astype(np.float64)
_NAN_ROW = np.array(_NAN_DEFAULTS)
ACTION_TYPES = ("raw", "normalized", "commands")   # the Gymnasium and vector envs: raw, normalized, discrete

# the paper's five actions, as one tick's commands (the Gymnasium env runs them as blocking calls)
PAPER_ACTIONS = ("turn_right_10", "turn_left_10", "ahead_5", "back_5", "fire_1")
PAPER_COMMANDS = (Intent(body_turn=10.0), Intent(body_turn=-10.0), Intent(distance=5.0),
                  Intent(distance=-5.0), Intent(fire_power=1.0))

STATE_FIELDS = ("x", "y", "heading_sin", "heading_cos", "gun_sin", "gun_cos", "radar_sin", "radar_cos",
                "velocity", "energy", "gun_heat", "alive")
_STATE_LOW = np.array([0, 0, -1, -1, -1, -1, -1, -1, -1, 0, 0, 0], dtype=np.float32)
_STATE_HIGH = np.array([1, 1, 1, 1, 1, 1, 1, 1, 1, 2, 1, 1], dtype=np.float32)

_sin, _cos, _tanh, _hypot, _atan2 = math.sin, math.cos, math.tanh, math.hypot, math.atan2
_RAD = math.pi / 180.0


NO_COPY = ("robozoo envs cannot be copied or pickled: each bot's program is a running Python generator, "
           "which cannot be copied; to branch a battle, make a new env and replay it (reset(seed=s) and the "
           "same actions give the same battle, tick for tick)")


class NoCopy:
    """``copy.copy``, ``copy.deepcopy`` and ``pickle`` work on an env that has not started a battle
    (SuperSuit clones a fresh env so), and are refused in one line mid-battle (``NO_COPY`` says why)."""

    def _in_battle(self) -> bool:
        return getattr(self, "arena", None) is not None

    def __reduce_ex__(self, protocol):
        if self._in_battle():
            raise TypeError(NO_COPY)
        return super().__reduce_ex__(protocol)


def parallel_env(**kwargs) -> "RobocodeParallelEnv":
    """The arena as a PettingZoo ParallelEnv (arguments: the module docstring's table)."""
    return RobocodeParallelEnv(**kwargs)


def raw_env(**kwargs):
    """The AEC form without PettingZoo's order-enforcing wrapper."""
    return parallel_to_aec_wrapper(parallel_env(**kwargs))


def env(**kwargs):
    """The AEC form, wrapped as PettingZoo's own envs are."""
    e = raw_env(**kwargs)
    if kwargs.get("action_type") == "commands":
        e = wrappers.AssertOutOfBoundsWrapper(e)
    return wrappers.OrderEnforcingWrapper(e)


class RobocodeParallelEnv(NoCopy, ParallelEnv):
    """Robocode 1.9 rules as a PettingZoo ParallelEnv (one round per episode); see the module docstring."""

    metadata = metadata

    def __init__(self, num_robots: int | None = None, width: int = DEFAULT.width, height: int = DEFAULT.height,
                 names: list[str] | None = None, advanced: bool | list[bool] = True,
                 opponents=(), opponent_names: list[str] | None = None,
                 action_type: str = "normalized", action_repeat: int = 1, reward="score",
                 max_cycles: int | None = None, finish_rounds: bool = True, num_rounds: int = 1,
                 gun_cooling_rate: float = DEFAULT.gun_cooling_rate,
                 inactivity_time: int = DEFAULT.inactivity_time,
                 turn_budget_ms: float | None = None, hang_timeout_s: float = HANG_TIMEOUT_S,
                 render_mode: str | None = None, render_scale: float = 1.0, nan: str = "raise"):
        opponents = list(opponents or ())
        if names is None:
            n = num_robots if num_robots is not None else (1 if opponents else 2)
            names = [f"robot_{i}" for i in range(n)]
        if len(names) + len(opponents) < 2:
            raise ValueError("the arena needs at least 2 robots (agents plus opponents)")
        if len(set(names)) != len(names):
            raise ValueError(f"agent names must be unique, got {names}")
        if render_mode not in (None, "rgb_array", "human"):
            raise ValueError(f"render_mode {render_mode!r} is not supported: use 'rgb_array', 'human' or None")
        if action_type == "discrete":
            raise ValueError("action_type='discrete' means the paper's blocking calls, which the Gymnasium and "
                             "vector envs run; here the paper's actions are one-tick commands: "
                             "action_type='commands'")
        if action_type not in ACTION_TYPES:
            raise ValueError(f"action_type {action_type!r} is not one of {', '.join(ACTION_TYPES)}")
        if int(action_repeat) < 1:
            raise ValueError("action_repeat must be at least 1")
        if not (reward in ("score", "energy") or callable(reward)):
            raise ValueError("reward must be 'score', 'energy' or a function f(env, agent, events) -> float")
        if max_cycles is not None and max_cycles < 1:
            raise ValueError("max_cycles must be at least 1 (or None)")
        if not render_scale > 0:
            raise ValueError(f"render_scale must be above 0 (1.0: one picture px per arena px), got {render_scale!r}")
        self.nan = validation.check_nan(nan)
        self.possible_agents = list(names)
        self.agents: list[str] = []
        self._opp_specs = [_resolve_opponent(o) for o in opponents]
        if opponent_names is None:
            opponent_names = [str(getattr(spec, "name", None) or f"opponent_{i}")
                              for i, (_, spec) in enumerate(self._opp_specs)]
        all_names = robot_names(list(names) + list(opponent_names))
        if all_names[:len(names)] != list(names):
            raise ValueError(f"agent names {names} clash with the opponents' names {opponent_names}")
        self.robot_names = all_names
        self.opponent_names = all_names[len(names):]
        n_agents = len(names)
        adv = [advanced] * n_agents if isinstance(advanced, bool) else list(advanced)
        self.advanced = adv + [None] * len(opponents)        # opponents: from their controllers
        self.config = BattleSettings(width, height, num_rounds, gun_cooling_rate, inactivity_time)
        self.action_type = action_type
        self.action_repeat = int(action_repeat)
        self.reward_mode = reward
        self.max_cycles = max_cycles
        self.finish_rounds = finish_rounds
        self.turn_budget_ms, self.hang_timeout_s = turn_budget_ms, hang_timeout_s
        self.render_mode = render_mode
        self.render_scale = render_scale
        self._renderer = None
        self._closed = False
        self.arena: Arena | None = None
        self.result: BattleResult | None = None
        self.np_random, self._np_random_seed = seeding.np_random(None)
        self._seeded = False
        self._index = {a: i for i, a in enumerate(self.possible_agents)}
        self._intents = {a: Intent() for a in self.possible_agents}
        self._obs_space = spaces.Box(OBS_LOW, OBS_HIGH, dtype=np.float32)
        if action_type == "raw":
            self._act_space = spaces.Box(ACTION_LOW, ACTION_HIGH, dtype=np.float32)
        elif action_type == "normalized":
            self._act_space = spaces.Box(-1.0, 1.0, (len(ACTION_FIELDS),), dtype=np.float32)
        else:
            self._act_space = spaces.Discrete(len(PAPER_ACTIONS))
        n_all = len(all_names)
        self.state_space = spaces.Box(np.tile(_STATE_LOW, n_all), np.tile(_STATE_HIGH, n_all), dtype=np.float32)
        if render_mode == "human":
            from robozoo.arena.render import HumanWindow
            self._renderer = HumanWindow(width, height, render_scale, metadata["render_fps"])

    # ------------------------------------------------------------------ PettingZoo API
    @functools.lru_cache(maxsize=None)
    def observation_space(self, agent: str) -> spaces.Box:
        return self._obs_space

    @functools.lru_cache(maxsize=None)
    def action_space(self, agent: str) -> spaces.Space:
        return self._act_space

    @property
    def observation_spaces(self) -> dict[str, spaces.Box]:
        """Every agent's observation space, by agent (PettingZoo's dict form)."""
        return {a: self.observation_space(a) for a in self.possible_agents}

    @property
    def action_spaces(self) -> dict[str, spaces.Space]:
        """Every agent's action space, by agent."""
        return {a: self.action_space(a) for a in self.possible_agents}

    def _check_open(self) -> None:
        if self._closed:
            raise RuntimeError("this env is closed: close() ends it for good, so make a new one")

    def reset(self, seed: int | None = None, options: dict | None = None):
        self._check_open()
        if seed is not None or self.arena is None:
            if seed is not None:
                self.np_random, self._np_random_seed = seeding.np_random(seed)
            else:
                seed = int(self.np_random.integers(2 ** 31))
            self._new_battle(int(seed))
        elif self._round is not None:
            self._end_round()
        self._start_round()
        self.agents = list(self.possible_agents)
        self._cycles = 0
        observations = {a: self.observe(a) for a in self.agents}
        infos = {a: {"status": self.arena.status(self.arena.bodies[self._index[a]]), "events": []}
                 for a in self.agents}
        self._add_masks(infos)
        if self.render_mode == "human":
            self.render()
        return observations, infos

    def step(self, actions: dict):
        self._check_open()
        if self.arena is None or not self.agents or self._round is None:
            raise RuntimeError("call reset() before step(): the episode is over")
        arena, rnd = self.arena, self._round
        agents = self.agents
        index = self._index
        intents = rnd.intents
        validation.action_dict(actions, agents, self.possible_agents)
        for agent in agents:
            intents[index[agent]] = self._to_intent(agent, actions[agent])
        rewards = dict.fromkeys(agents, 0.0)
        events: dict[str, list] = {a: [] for a in agents}
        mode = self.reward_mode
        with self._guard:
            for _ in range(self.action_repeat):
                tick_events = rnd.tick()
                for agent in agents:
                    i = index[agent]
                    evs = tick_events[i]
                    if evs:
                        events[agent].extend(evs)
                        self._know(agent, evs)
                    if mode == "score":
                        total = arena.bodies[i].score.total
                        rewards[agent] += total - self._last_score[agent]
                        self._last_score[agent] = total
                    elif mode == "energy":
                        rewards[agent] += self._energy_reward(agent)
                    else:
                        rewards[agent] += float(mode(self, agent, evs))
                if arena.round_over or not any(arena.bodies[index[a]].alive for a in agents):
                    break
        self._cycles += 1
        truncate = self.max_cycles is not None and self._cycles >= self.max_cycles
        obs, terms, truncs, infos = {}, {}, {}, {}

        def others_dead(me) -> bool:
            return not any(b.alive for b in arena.bodies if b is not me)

        for agent in agents:
            i = index[agent]
            body = arena.bodies[i]
            obs[agent] = self.observe(agent, events[agent])
            terms[agent] = (not body.alive) or arena.round_over
            truncs[agent] = truncate and not terms[agent]
            infos[agent] = {"status": arena.status(body), "events": events[agent]}
            if not body.alive:
                intents[i] = None
            if terms[agent] or truncs[agent]:
                infos[agent]["won"] = body.alive and others_dead(body)
        self._add_masks(infos)
        self.agents = [a for a in agents if not (terms[a] or truncs[a])]
        if not self.agents:
            if not arena.round_over and self.finish_rounds and not truncate:
                with self._guard:                  # the opponents play the round out
                    while not arena.round_over:
                        rnd.tick()
            self._end_round()
        if self.render_mode == "human":
            self.render()
        return obs, rewards, terms, truncs, infos

    def _add_masks(self, infos: dict) -> None:
        """``"commands"``: each info's ``action_mask`` (int8, one per action; every command is always allowed)."""
        if self.action_type == "commands":
            for info in infos.values():
                info["action_mask"] = np.ones(len(PAPER_ACTIONS), dtype=np.int8)

    def render(self):
        if self.render_mode is None or self.arena is None:
            return None
        from robozoo.arena.render import render_rgb
        frame = render_rgb(self.arena, self.render_scale)
        if self.render_mode == "human":
            self._renderer.show(frame)
            return None
        return frame

    def state(self) -> np.ndarray:
        """Every robot's true state (``STATE_FIELDS``, agents first), as ``state_space``."""
        out = np.zeros(self.state_space.shape, dtype=np.float32)
        if self.arena is None:
            return out
        w, h = self.config.width, self.config.height
        k = len(STATE_FIELDS)
        for i, b in enumerate(self.arena.bodies):
            hr, gr, rr = b.heading * _RAD, b.gun_heading * _RAD, b.radar_heading * _RAD
            out[i * k:(i + 1) * k] = (b.x / w, b.y / h, _sin(hr), _cos(hr), _sin(gr), _cos(gr), _sin(rr), _cos(rr),
                                      b.velocity / rules.MAX_VELOCITY, min(b.energy / 100.0, 2.0),
                                      min(b.gun_heat / rules.START_GUN_HEAT, 1.0), float(b.alive))
        return np.clip(out, self.state_space.low, self.state_space.high)

    def close(self) -> None:
        """End the env: the window (if any) closes, and stepping or resetting it afterwards raises."""
        self._closed = True
        if self._renderer is not None:
            self._renderer.close()

    def scores(self) -> dict:
        """The current round's Robocode score components per robot."""
        return {} if self.arena is None else {k: v.as_dict() for k, v in self.arena.round_scores().items()}

    # ------------------------------------------------------------------ battle and rounds
    def _new_battle(self, seed: int) -> None:
        self._opponents = [spec() if kind == "factory" else spec for kind, spec in self._opp_specs]
        advanced = [a if a is not None else bool(getattr(c, "advanced", False))
                    for a, c in zip(self.advanced, [None] * len(self.possible_agents) + self._opponents)]
        self.arena = Arena(self.robot_names, advanced, self.config, seed)
        self.result = BattleResult(names=list(self.robot_names), bots=list(self.robot_names), seed=seed,
                                   crashes=dict.fromkeys(self.robot_names, 0),
                                   skipped_turns=dict.fromkeys(self.robot_names, 0))
        self._guard = _TickGuard(self.turn_budget_ms, rules.MAX_SKIPPED_TURNS, self.hang_timeout_s)
        self._total_turns = 0
        self._round: RoundLoop | None = None

    def _start_round(self) -> None:
        drivers = [None] * len(self.possible_agents) + list(self._opponents)
        self._round = RoundLoop(self.arena, drivers, self._guard, self.result)
        with self._guard:
            self._round.start()
        self._knowledge = {a: _OBSERVATION.Knowledge() for a in self.possible_agents}
        self._last_score = dict.fromkeys(self.possible_agents, 0.0)
        self._last_energy = {a: self._energies(a) for a in self.possible_agents}

    def _end_round(self) -> None:
        self._total_turns += self.arena.time
        with self._guard:
            self._round.finish(self._total_turns)
        self._round = None

    # ------------------------------------------------------------------ helpers
    def _to_intent(self, agent: str, action) -> Intent | None:
        if action is None:
            return None
        if isinstance(action, Intent):
            return action
        if self.action_type == "commands":
            return PAPER_COMMANDS[validation.discrete_action(agent, action, PAPER_ACTIONS)]
        v = validation.box_action(agent, action, ACTION_FIELDS, self.nan)   # exact shape, real dtype, NaN
        intent = self._intents[agent]
        (intent.distance, intent.body_turn, intent.gun_turn, intent.radar_turn,
         intent.fire_power, intent.max_velocity) = box_command(v, self.action_type)
        return intent

    def _know(self, agent: str, events: list) -> None:
        """What the agent learns of its rivals from one tick's events."""
        self._knowledge[agent].learn(self.arena.bodies[self._index[agent]], events)

    def observe(self, agent: str, events: list = ()) -> np.ndarray:
        """``agent``'s observation now, with ``events`` as the step's event flags (``robozoo.arena.observation``)."""
        body = self.arena.bodies[self._index[agent]]
        out = np.empty((1, len(OBS_FIELDS)), dtype=np.float32)
        _OBSERVATION.store_rows(out, [self._knowledge[agent].values(self.arena, body, events)])
        return out[0]

    def _energies(self, agent: str) -> tuple[float, float]:
        me = self.arena.bodies[self._index[agent]]
        return me.energy, sum(o.energy for o in self.arena.bodies if o is not me and o.alive)

    def _energy_reward(self, agent: str) -> float:
        a, r = self._energies(agent)
        a0, r0 = self._last_energy[agent]
        self._last_energy[agent] = (a, r)
        return energy_reward(a0, a, r0, r)


# the observation as the engine that plays computes it: with the native core, its compiled twin
# (the same observation.py), which writes the clipped row straight into the array
_OBSERVATION = compiled("observation")


def box_commands(values: np.ndarray, action_type: str) -> np.ndarray:
    """Box actions (float64, one row of ``ACTION_FIELDS`` per robot) as the commands they mean, in
    Robocode units: ``"normalized"`` rows are scaled (see the module docstring), then every row is
    clipped to ``ACTION_LOW .. ACTION_HIGH``, and a NaN field becomes that field's "no command"."""
    v = values
    if action_type == "normalized":
        v = np.clip(v, -1.0, 1.0)
        f, m = v[:, 4], v[:, 5]
        v = np.stack((v[:, 0] * _SCALE[0], v[:, 1] * _SCALE[1], v[:, 2] * _SCALE[2], v[:, 3] * _SCALE[3],
                      np.where(f <= 0, 0.0, 0.1 + 2.9 * f), 4.0 * (m + 1.0)), axis=1)
    out = np.clip(v, _LOW_F64, _HIGH_F64)
    nan = out != out
    if nan.any():
        out = np.where(nan, _NAN_ROW, out)
    return out


_LOW_ROW, _HIGH_ROW = tuple(_LOW_F64.tolist()), tuple(_HIGH_F64.tolist())


def _clip(x: float, lo: float, hi: float) -> float:
    """``np.clip`` of one float that is no NaN, to the bit (a -0.0 at a bound of 0.0 becomes 0.0)."""
    x = lo if lo >= x else x
    return hi if hi <= x else x


def box_command(values: Sequence[float], action_type: str) -> tuple[float, ...]:
    """One row of ``box_commands`` in Python floats, the same doubles to the bit
    (``tests/test_env_api.py``): the single env's step, where numpy's per-call cost on one row of
    six was a third of the step."""
    v = values
    if action_type == "normalized":
        v = [x if x != x else _clip(x, -1.0, 1.0) for x in v]
        f, m = v[4], v[5]
        v = (v[0] * _SCALE[0], v[1] * _SCALE[1], v[2] * _SCALE[2], v[3] * _SCALE[3],
             0.0 if f <= 0 else 0.1 + 2.9 * f, 4.0 * (m + 1.0))
    return tuple(d if x != x else _clip(x, lo, hi) for x, lo, hi, d in zip(v, _LOW_ROW, _HIGH_ROW, _NAN_DEFAULTS))


def _resolve_opponent(spec):
    """('instance', controller) or ('factory', callable) for one ``opponents`` entry. The arena takes
    controllers only: bot names are the bots layer's to resolve (``robozoo.parallel_env``)."""
    if isinstance(spec, str):
        raise ValueError(f"opponent {spec!r} is a bot name, which the arena does not resolve: use "
                         f"robozoo.parallel_env(opponents=[{spec!r}]) (or robozoo.bots.envs.parallel_env), "
                         f"or pass a controller")
    if hasattr(spec, "step") and hasattr(spec, "start_round"):
        return "instance", spec
    if callable(spec):
        return "factory", spec
    raise ValueError(f"opponent {spec!r} is not a controller (start_round/step/died/end_round) or a "
                     f"callable that builds one; bot names go to robozoo.parallel_env")
