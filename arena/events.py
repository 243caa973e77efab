"""Events the arena sends to robots, with Robocode's dispatch priorities.

Bearings are relative to the receiving robot's body heading, in (-180, 180]; headings are
absolute (0 = north, clockwise). ``time`` is the tick the event was created in.
"""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(slots=True)
class BulletInfo:
    """A robot's view of one bullet (Robocode's ``Bullet``)."""

    owner: str
    power: float
    heading: float
    x: float
    y: float
    victim: str | None = None
    active: bool = True


@dataclass(slots=True)
class Event:
    time: int = field(default=0, kw_only=True)
    priority = 0
    critical = False   # never dropped for being old

    @property
    def kind(self) -> str:
        return type(self).__name__


@dataclass(slots=True)
class ScannedRobotEvent(Event):
    name: str
    bearing: float
    distance: float
    energy: float
    heading: float
    velocity: float
    priority = 10


@dataclass(slots=True)
class HitByBulletEvent(Event):
    name: str            # the shooter
    power: float
    bearing: float       # direction the bullet came from, relative to the body
    heading: float       # the bullet's heading
    priority = 20


@dataclass(slots=True)
class HitWallEvent(Event):
    bearing: float
    priority = 30


@dataclass(slots=True)
class HitRobotEvent(Event):
    name: str
    bearing: float
    energy: float
    is_my_fault: bool
    priority = 40


@dataclass(slots=True)
class BulletHitEvent(Event):
    name: str            # the victim
    energy: float        # the victim's energy after the hit
    bullet: BulletInfo
    priority = 50


@dataclass(slots=True)
class BulletHitBulletEvent(Event):
    bullet: BulletInfo
    hit_bullet: BulletInfo
    priority = 55


@dataclass(slots=True)
class BulletMissedEvent(Event):
    bullet: BulletInfo
    priority = 60


@dataclass(slots=True)
class RobotDeathEvent(Event):
    name: str
    priority = 70


@dataclass(slots=True)
class WinEvent(Event):
    priority = 100
    critical = True


@dataclass(slots=True)
class SkippedTurnEvent(Event):
    skipped_turn: int = 0
    priority = 100
    critical = True


@dataclass(slots=True)
class RoundEndedEvent(Event):
    round: int = 0
    turns: int = 0
    total_turns: int = 0
    priority = 110
    critical = True


@dataclass(slots=True)
class DeathEvent(Event):
    priority = -1
    critical = True


EVENT_TYPES = (ScannedRobotEvent, HitByBulletEvent, HitWallEvent, HitRobotEvent, BulletHitEvent,
               BulletHitBulletEvent, BulletMissedEvent, RobotDeathEvent, WinEvent,
               SkippedTurnEvent, RoundEndedEvent, DeathEvent)
