"""The arena as a PettingZoo ParallelEnv: every robot is an agent, one step is one tick.

Action (per agent): ``Box(6)`` of float32, the tick's commands (Robocode's "remaining" amounts,
which the robot keeps executing on later ticks until they reach zero or are replaced)::

    0 distance      px to move, + ahead / - back           [-1000, 1000]
    1 body_turn     deg to turn the body, + clockwise       [-360, 360]
    2 gun_turn      deg to turn the gun                     [-360, 360]
    3 radar_turn    deg to turn the radar                   [-360, 360]
    4 fire_power    0 = hold fire, else 0.1..3              [0, 3]
    5 max_velocity  cap on speed                            [0, 8]

Out-of-range numbers are clipped, NaN becomes "no command" (0, or 8 for max_velocity), and an
action of the wrong shape raises ``ValueError`` naming the agent. An ``arena.Intent`` is accepted
too (it also carries the adjust flags, ``scan`` and the fire-assist heading).

Observation (per agent): ``Box(25)`` of float32, the robot's own status and a summary of the
tick's events (see ``OBS_FIELDS``); ``infos[agent]`` holds the full ``status`` and the list of
``events`` (ScannedRobotEvent, HitByBulletEvent, ...), which is what plugin bots consume.

Reward: the change of the agent's Robocode score this tick. An episode is one round: a robot
that dies is terminated; when the round ends (about 150 ticks after the last death) the
survivors are terminated too; ``max_ticks`` truncates a round early.
"""
from __future__ import annotations

import functools
import math

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from arena import rules
from arena.commands import Intent
from arena.engine import Arena, ArenaConfig
from arena.events import (BulletHitEvent, BulletMissedEvent, HitByBulletEvent, HitRobotEvent,
                          HitWallEvent, ScannedRobotEvent)

ACTION_FIELDS = ("distance", "body_turn", "gun_turn", "radar_turn", "fire_power", "max_velocity")
ACTION_LOW = np.array([-1000, -360, -360, -360, 0, 0], dtype=np.float32)
ACTION_HIGH = np.array([1000, 360, 360, 360, rules.MAX_BULLET_POWER, rules.MAX_VELOCITY], dtype=np.float32)
_NAN_DEFAULTS = (0.0, 0.0, 0.0, 0.0, 0.0, rules.MAX_VELOCITY)

OBS_FIELDS = ("x", "y", "heading", "gun_heading", "radar_heading", "velocity", "energy", "gun_heat",
              "distance_remaining", "turn_remaining", "gun_turn_remaining", "radar_turn_remaining",
              "others", "time",
              "scanned", "scan_bearing", "scan_distance", "scan_energy", "scan_heading", "scan_velocity",
              "hit_by_bullet", "hit_wall", "hit_robot", "bullet_hit", "bullet_missed")


def _obs_bounds(width: float, height: float) -> tuple[np.ndarray, np.ndarray]:
    big = 1e6     # remaining amounts may be infinite (ahead(inf)); the observation clips them
    low = [0, 0, 0, 0, 0, -8, 0, 0, -big, -big, -big, -big, 0, 0,
           0, -180, 0, 0, 0, -8, 0, 0, 0, 0, 0]
    high = [width, height, 360, 360, 360, 8, 1e4, 10, big, big, big, big, 1000, 1e7,
            1, 180, 2000, 1e4, 360, 8, 1000, 1, 1000, 1000, 1000]
    return np.array(low, dtype=np.float32), np.array(high, dtype=np.float32)


class RobocodeParallelEnv(ParallelEnv):
    """Robocode 1.9 rules as a PettingZoo ParallelEnv (one round per episode)."""

    metadata = {"name": "robozoo_arena_v0", "render_modes": ["rgb_array"], "render_fps": 30,
                "is_parallelizable": True}

    def __init__(self, num_robots: int = 2, width: int = 800, height: int = 600,
                 names: list[str] | None = None, advanced: bool | list[bool] = True,
                 gun_cooling_rate: float = rules.DEFAULT_GUN_COOLING_RATE,
                 inactivity_time: int = rules.DEFAULT_INACTIVITY_TIME, max_ticks: int | None = None,
                 render_mode: str | None = None):
        if names is None:
            names = [f"robot_{i}" for i in range(num_robots)]
        if len(names) < 2:
            raise ValueError("the arena needs at least 2 robots (num_robots >= 2)")
        if render_mode not in (None, "rgb_array", "human"):
            raise ValueError(f"render_mode {render_mode!r} is not supported: use 'rgb_array' or None")
        self.possible_agents = list(names)
        self.agents: list[str] = []
        self.advanced = [advanced] * len(names) if isinstance(advanced, bool) else list(advanced)
        self.config = ArenaConfig(width, height, gun_cooling_rate, inactivity_time, num_rounds=1)
        self.max_ticks = max_ticks
        self.render_mode = render_mode
        self.arena: Arena | None = None
        self._intents = {a: Intent() for a in self.possible_agents}
        self._index = {a: i for i, a in enumerate(self.possible_agents)}
        low, high = _obs_bounds(width, height)
        self._obs_space = spaces.Box(low, high, dtype=np.float32)
        self._act_space = spaces.Box(ACTION_LOW, ACTION_HIGH, dtype=np.float32)

    @functools.lru_cache(maxsize=None)
    def observation_space(self, agent: str) -> spaces.Box:
        return self._obs_space

    @functools.lru_cache(maxsize=None)
    def action_space(self, agent: str) -> spaces.Box:
        return self._act_space

    def reset(self, seed: int | None = None, options: dict | None = None):
        if seed is not None or self.arena is None:
            if seed is None:
                seed = int(np.random.SeedSequence().entropy % (2 ** 31))
            self.arena = Arena(self.possible_agents, self.advanced, self.config, seed)
        self.arena.start_round()
        self.agents = list(self.possible_agents)
        self._score_total = {a: 0.0 for a in self.agents}
        observations = {a: self._observe(a, []) for a in self.agents}
        infos = {a: {"status": self.arena.status(self.arena.bodies[self._index[a]]), "events": []}
                 for a in self.agents}
        return observations, infos

    def step(self, actions: dict):
        if self.arena is None or not self.agents:
            raise RuntimeError("call reset() before step()")
        arena = self.arena
        intents: list[Intent | None] = [None] * len(self.possible_agents)
        for agent in self.agents:
            intents[self._index[agent]] = self._to_intent(agent, actions.get(agent))
        events = arena.tick(intents)
        truncate = self.max_ticks is not None and arena.time >= self.max_ticks
        obs, rewards, terms, truncs, infos = {}, {}, {}, {}, {}
        for agent in self.agents:
            i = self._index[agent]
            body = arena.bodies[i]
            total = body.score.total
            rewards[agent] = float(total - self._score_total[agent])
            self._score_total[agent] = total
            obs[agent] = self._observe(agent, events[i])
            terms[agent] = (not body.alive) or arena.round_over
            truncs[agent] = truncate and not terms[agent]
            infos[agent] = {"status": arena.status(body), "events": events[i]}
        self.agents = [a for a in self.agents if not (terms[a] or truncs[a])]
        return obs, rewards, terms, truncs, infos

    def render(self):
        if self.render_mode != "rgb_array" or self.arena is None:
            return None
        from arena.render import render_rgb
        return render_rgb(self.arena)

    def close(self) -> None:
        pass

    def scores(self) -> dict:
        """The current round's Robocode score components per agent."""
        return {} if self.arena is None else {k: v.as_dict() for k, v in self.arena.round_scores().items()}

    # ------------------------------------------------------------------ helpers
    def _to_intent(self, agent: str, action) -> Intent | None:
        if action is None:
            return None
        if isinstance(action, Intent):
            return action
        try:
            values = np.asarray(action, dtype=np.float64).reshape(-1)
        except (TypeError, ValueError):
            raise ValueError(f"action for {agent} is not numeric: give 6 numbers "
                             f"({', '.join(ACTION_FIELDS)}) or an arena.Intent") from None
        if values.shape != (len(ACTION_FIELDS),):
            raise ValueError(f"action for {agent} has {values.size} numbers, expected {len(ACTION_FIELDS)} "
                             f"({', '.join(ACTION_FIELDS)})")
        clean = [d if math.isnan(v) else v for v, d in zip(values.tolist(), _NAN_DEFAULTS)]
        clipped = np.clip(clean, ACTION_LOW, ACTION_HIGH).tolist()
        intent = self._intents[agent]
        (intent.distance, intent.body_turn, intent.gun_turn, intent.radar_turn,
         intent.fire_power, intent.max_velocity) = clipped
        return intent

    def _observe(self, agent: str, events: list) -> np.ndarray:
        b = self.arena.bodies[self._index[agent]]
        others = sum(1 for o in self.arena.bodies if o.alive and o is not b)
        scanned = next((e for e in events if isinstance(e, ScannedRobotEvent)), None)
        counts = {HitByBulletEvent: 0, HitWallEvent: 0, HitRobotEvent: 0, BulletHitEvent: 0, BulletMissedEvent: 0}
        for e in events:
            if type(e) in counts:
                counts[type(e)] += 1
        scan = ((1.0, scanned.bearing, scanned.distance, scanned.energy, scanned.heading, scanned.velocity)
                if scanned else (0.0, 0.0, 0.0, 0.0, 0.0, 0.0))
        obs = np.array((b.x, b.y, b.heading, b.gun_heading, b.radar_heading, b.velocity, b.energy, b.gun_heat,
                        b.distance, b.body_turn, b.gun_turn, b.radar_turn, others, self.arena.time) + scan
                       + (counts[HitByBulletEvent], min(counts[HitWallEvent], 1), counts[HitRobotEvent],
                          counts[BulletHitEvent], counts[BulletMissedEvent]), dtype=np.float32)
        return np.clip(obs, self._obs_space.low, self._obs_space.high)
