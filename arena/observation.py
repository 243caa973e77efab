"""The ``Box(33)`` observation of one robot: its own status, what its scans told it of a rival, and
the step's events as flags. One home for the vector observation: the PettingZoo env, the
Gymnasium env and the vector env all write it through ``Knowledge``.

=========================  ====================================================================
fields                     value
=========================  ====================================================================
x, y                       position as a fraction of the field's width and height
heading/gun/radar sin cos  the three headings as sin and cos (Robocode degrees, 0 = north)
velocity                   velocity / 8
energy                     energy / 100, clipped to 2
gun_heat                   gun heat / 3
*_remaining                tanh of the remaining distance / 100 px and turns / 45 deg
others                     rivals alive as a fraction of all rivals
time                       tanh(tick / ``TIME_SCALE``)
rival_seen                 1 once a rival still alive has been scanned, else 0
rival_age                  tanh(ticks since that scan / ``AGE_SCALE``)
rival_gun_bearing sin cos  bearing of the rival's last scanned position from the gun ...
rival_bearing sin cos      ... and from the body, recomputed every tick
rival_distance             distance to that position / the field's diagonal
rival_energy, _heading,    the scan's energy / 100, heading as sin and cos, velocity / 8
_velocity
hit_by_bullet ..           1 when the step brought such an event (``EVENT_FLAGS``)
bullet_missed
=========================  ====================================================================

The rival is the most recently scanned robot still alive; a ``RobotDeathEvent`` forgets it.
"""
from __future__ import annotations

import math

import numpy as np

from robozoo.arena import libm, rules
from robozoo.arena.events import (BulletHitEvent, BulletMissedEvent, HitByBulletEvent, HitRobotEvent,
                                  HitWallEvent, RobotDeathEvent, ScannedRobotEvent)

OBS_FIELDS = (
    "x", "y", "heading_sin", "heading_cos", "gun_sin", "gun_cos", "radar_sin", "radar_cos",
    "velocity", "energy", "gun_heat", "distance_remaining", "turn_remaining", "gun_turn_remaining",
    "radar_turn_remaining", "others", "time",
    "rival_seen", "rival_age", "rival_gun_bearing_sin", "rival_gun_bearing_cos",
    "rival_bearing_sin", "rival_bearing_cos", "rival_distance", "rival_energy",
    "rival_heading_sin", "rival_heading_cos", "rival_velocity",
    "hit_by_bullet", "hit_wall", "hit_robot", "bullet_hit", "bullet_missed",
)
_LOW = {"velocity": -1.0, "rival_velocity": -1.0, "distance_remaining": -1.0, "turn_remaining": -1.0,
        "gun_turn_remaining": -1.0, "radar_turn_remaining": -1.0}
_HIGH = {"energy": 2.0, "rival_energy": 2.0}
OBS_LOW = np.array([-1.0 if f.endswith(("_sin", "_cos")) else _LOW.get(f, 0.0) for f in OBS_FIELDS],
                   dtype=np.float32)
OBS_HIGH = np.array([_HIGH.get(f, 1.0) for f in OBS_FIELDS], dtype=np.float32)
TIME_SCALE = 1000.0        # time is tanh(t / TIME_SCALE)
AGE_SCALE = 20.0           # rival_age is tanh(ticks since its scan / AGE_SCALE)

EVENT_FLAGS = (HitByBulletEvent, HitWallEvent, HitRobotEvent, BulletHitEvent, BulletMissedEvent)
_FLAG_OF = {cls: i for i, cls in enumerate(EVENT_FLAGS)}
_UNSEEN = (0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0)
_RAD = libm.pi / 180.0


class _Rival:
    __slots__ = ("x", "y", "heading", "velocity", "energy", "time")

    def __init__(self, x, y, heading, velocity, energy, time):
        self.x, self.y, self.heading, self.velocity, self.energy, self.time = x, y, heading, velocity, energy, time


class Knowledge:
    """What one robot knows of its rivals, from its own scans, and its observation row."""

    __slots__ = ("rivals", "seen")

    def __init__(self) -> None:
        self.rivals: dict[str, _Rival] = {}
        self.seen: str | None = None

    def learn(self, body, events) -> None:
        """What ``body`` learns of its rivals from one tick's ``events``."""
        rivals = self.rivals
        for e in events:
            if isinstance(e, ScannedRobotEvent):
                a = (body.heading + e.bearing) * _RAD
                rivals[e.name] = _Rival(body.x + e.distance * libm.sin(a), body.y + e.distance * libm.cos(a), e.heading,
                                        e.velocity, e.energy, e.time)
                self.seen = e.name
            elif isinstance(e, RobotDeathEvent):
                rivals.pop(e.name, None)
                if self.seen == e.name:               # the most recently scanned of the rest
                    latest = None
                    for name, r in rivals.items():
                        if latest is None or r.time > rivals[latest].time:
                            latest = name
                    self.seen = latest

    def values(self, arena, body, events=()) -> tuple:
        """The observation's 33 numbers (``OBS_FIELDS``, unclipped) for ``body`` in ``arena`` now,
        with ``events`` (the step's) as the flags."""
        cfg = arena.config
        b = body
        hr, gr, rr = b.heading * _RAD, b.gun_heading * _RAD, b.radar_heading * _RAD
        n_others = len(arena.bodies) - 1
        others = 0
        for o in arena.bodies:
            if o.alive and o is not b:
                others += 1
        seen = self.seen
        if seen is not None:
            r = self.rivals[seen]
            dx, dy = r.x - b.x, r.y - b.y
            ab = libm.atan2(dx, dy)
            rh = r.heading * _RAD
            rival = (1.0, libm.tanh((arena.time - r.time) / AGE_SCALE), libm.sin(ab - gr), libm.cos(ab - gr),
                     libm.sin(ab - hr), libm.cos(ab - hr), math.hypot(dx, dy) / math.hypot(cfg.width, cfg.height),
                     r.energy / 100.0, libm.sin(rh), libm.cos(rh), r.velocity / rules.MAX_VELOCITY)
        else:
            rival = _UNSEEN
        flags = [0.0] * 5
        for e in events:
            k = _FLAG_OF.get(type(e))
            if k is not None:
                flags[k] = 1.0
        return ((b.x / cfg.width, b.y / cfg.height, libm.sin(hr), libm.cos(hr), libm.sin(gr), libm.cos(gr), libm.sin(rr), libm.cos(rr),
                 b.velocity / rules.MAX_VELOCITY, b.energy / 100.0, b.gun_heat / rules.START_GUN_HEAT,
                 libm.tanh(b.distance / 100.0), libm.tanh(b.body_turn / 45.0), libm.tanh(b.gun_turn / 45.0),
                 libm.tanh(b.radar_turn / 45.0), others / n_others, libm.tanh(arena.time / TIME_SCALE))
                + rival + tuple(flags))


_LOW_LIST, _HIGH_LIST = [float(x) for x in OBS_LOW], [float(x) for x in OBS_HIGH]


def store_rows(obs, rows) -> None:
    """``obs[j] = rows[j]`` clipped to ``OBS_LOW .. OBS_HIGH`` (float32 rows of ``OBS_FIELDS``; a None row
    leaves ``obs[j]`` as it is): the same floats as ``clip(np.array(rows, np.float32))``, since the
    bounds are floats and rounding to float keeps order."""
    low, high = _LOW_LIST, _HIGH_LIST
    for j in range(len(rows)):
        row = rows[j]
        if row is None:
            continue
        for k in range(33):
            v = row[k]
            if v < low[k]:
                v = low[k]
            elif v > high[k]:
                v = high[k]
            obs[j, k] = v


def clip(obs: np.ndarray) -> np.ndarray:
    """Observations (one row or a batch) clipped to ``OBS_LOW .. OBS_HIGH``, in place."""
    return np.clip(obs, OBS_LOW, OBS_HIGH, out=obs)
