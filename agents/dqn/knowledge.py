"""What the agent knows of the battle: built only from its own status and its events.

Used by the ``dqn`` bot (events arrive through its ``on_*`` handlers) and by the PettingZoo
observation wrapper (events arrive in ``infos[agent]["events"]``), so both draw the same frames.

* Own position and heading: the status, exactly.
* Rivals: position, heading and energy at their last scan (``ScannedRobotEvent``); energy also
  from ``BulletHitEvent``/``HitRobotEvent``; a ``RobotDeathEvent`` removes a rival.
* Enemy bullets: Robocode robots cannot see bullets, so they are *inferred*: a rival's energy drop
  of 0.1..3 between two consecutive scans, not explained by our hits or a ram, is taken as a shot
  of that power fired from its scanned position straight at us (head-on aim), drawn moving at
  20 - 3p px/tick until it would have passed us or left the field. Shots that lead the target are
  drawn wrong, and shots fired while the rival is unscanned are not drawn at all.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from robozoo.arena import rules
from robozoo.arena.events import (BulletHitEvent, HitByBulletEvent, HitRobotEvent, RobotDeathEvent,
                          ScannedRobotEvent, WinEvent)
from robozoo.agents.dqn.frames import RobotView, Scene


@dataclass
class EnemyInfo:
    x: float
    y: float
    heading: float
    energy: float
    time: int
    alive: bool = True
    seen: bool = True
    velocity: float = 0.0


@dataclass
class InferredBullet:
    x0: float
    y0: float
    dx: float
    dy: float
    speed: float
    t0: int
    reach: float    # distance after which the bullet is gone (past us, or off the field)

    def at(self, time: int) -> tuple[float, float]:
        d = self.speed * (time - self.t0)
        return self.x0 + self.dx * d, self.y0 + self.dy * d


class Knowledge:
    """The agent's picture of one round."""

    def __init__(self, infer_bullets: bool = True) -> None:
        self.infer_bullets = infer_bullets
        self.enemies: dict[str, EnemyInfo] = {}
        self.bullets: list[InferredBullet] = []
        self.last_shot: tuple[float, int] | None = None   # (power, time) of the latest inferred rival shot

    def handle(self, status, event) -> None:
        """Update from one event; ``status`` is the robot's status of the same tick."""
        if isinstance(event, ScannedRobotEvent):
            self._scanned(status, event)
        elif isinstance(event, BulletHitEvent):
            en = self.enemies.get(event.name)
            if en is not None:
                en.energy = event.energy
            else:   # hit a robot we have not scanned: its energy is known, its place is not
                self.enemies[event.name] = EnemyInfo(-1e3, -1e3, 0.0, event.energy, status.time, seen=False)
        elif isinstance(event, HitRobotEvent):
            en = self.enemies.get(event.name)
            if en is not None:
                en.energy = event.energy
        elif isinstance(event, HitByBulletEvent):
            if self.bullets:   # the nearest inferred bullet has arrived
                def dist(b: InferredBullet) -> float:
                    bx, by = b.at(status.time)
                    return math.hypot(status.x - bx, status.y - by)
                self.bullets.remove(min(self.bullets, key=dist))
        elif isinstance(event, RobotDeathEvent):
            en = self.enemies.get(event.name)
            if en is None:
                self.enemies[event.name] = EnemyInfo(-1e3, -1e3, 0.0, 0.0, status.time, alive=False, seen=False)
            else:
                en.alive, en.energy = False, 0.0
        elif isinstance(event, WinEvent):
            for en in self.enemies.values():
                en.alive, en.energy = False, 0.0

    def _scanned(self, status, e: ScannedRobotEvent) -> None:
        rad = math.radians(status.heading + e.bearing)
        x, y = status.x + e.distance * math.sin(rad), status.y + e.distance * math.cos(rad)
        old = self.enemies.get(e.name)
        fired = old is not None and old.alive and old.seen and 0.09 < old.energy - e.energy <= 3.01
        if fired:
            self.last_shot = (old.energy - e.energy, status.time)
        if fired and self.infer_bullets:
            dx, dy = status.x - x, status.y - y
            dist = math.hypot(dx, dy) or 1.0
            field = math.hypot(status.battlefield_width, status.battlefield_height)
            self.bullets.append(InferredBullet(x, y, dx / dist, dy / dist,
                                               rules.bullet_speed(old.energy - e.energy),
                                               status.time, min(dist + 40.0, field)))
        self.enemies[e.name] = EnemyInfo(x, y, e.heading, e.energy, status.time, velocity=e.velocity)

    def rival_energy(self, others: int) -> float:
        """R: the rivals' last known energies summed; an unseen living rival counts 100."""
        alive = [e for e in self.enemies.values() if e.alive]
        unseen = max(others - len(alive), 0)
        return sum(e.energy for e in alive) + unseen * rules.START_ENERGY

    def bearing_to_nearest(self, status) -> float | None:
        """Body turn (deg) that faces the nearest rival seen, or None."""
        seen = [e for e in self.enemies.values() if e.alive and e.seen]
        if not seen:
            return None
        e = min(seen, key=lambda e: math.hypot(e.x - status.x, e.y - status.y))
        return rules.normalize(math.degrees(math.atan2(e.x - status.x, e.y - status.y)) - status.heading)

    def scene(self, status) -> Scene:
        """What the agent knows now, as a drawable scene."""
        now, pts, keep = status.time, [], []
        for b in self.bullets:
            if b.speed * (now - b.t0) <= b.reach:
                keep.append(b)
                pts.append(b.at(now))
        self.bullets = keep
        enemies = [RobotView(e.x, e.y, e.heading) for e in self.enemies.values() if e.alive and e.seen]
        return Scene(RobotView(status.x, status.y, status.heading), enemies, pts,
                     status.battlefield_width, status.battlefield_height, status.gun_heading)
