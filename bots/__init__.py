"""Robot API, events and the bot registry. A plugin starts with ``from bots import Robot, AdvancedRobot``."""
from arena.events import (BulletHitBulletEvent, BulletHitEvent, BulletInfo, BulletMissedEvent, DeathEvent,
                          HitByBulletEvent, HitRobotEvent, HitWallEvent, RobotDeathEvent, RoundEndedEvent,
                          ScannedRobotEvent, SkippedTurnEvent, WinEvent)
from arena.rules import normalize, normalize_absolute
from bots.api import AdvancedRobot, Condition, CustomEvent, Robot
from bots.ratecontrol import RateControlRobot

__all__ = [
    "Robot", "AdvancedRobot", "RateControlRobot", "Condition", "CustomEvent", "normalize", "normalize_absolute",
    "BulletHitBulletEvent", "BulletHitEvent", "BulletInfo", "BulletMissedEvent", "DeathEvent",
    "HitByBulletEvent", "HitRobotEvent", "HitWallEvent", "RobotDeathEvent", "RoundEndedEvent",
    "ScannedRobotEvent", "SkippedTurnEvent", "WinEvent",
]
