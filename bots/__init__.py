"""Robot API, events and the bot registry. A plugin starts with ``from robozoo.bots import Robot, AdvancedRobot``."""
from robozoo.arena.events import (BulletHitBulletEvent, BulletHitEvent, BulletInfo, BulletMissedEvent, DeathEvent,
                          HitByBulletEvent, HitRobotEvent, HitWallEvent, RobotDeathEvent, RoundEndedEvent,
                          ScannedRobotEvent, SkippedTurnEvent, WinEvent)
from robozoo.arena.rules import normalize, normalize_absolute
from robozoo.bots.api import AdvancedRobot, Condition, CustomEvent, Robot
from robozoo.bots.ratecontrol import RateControlRobot

__all__ = [
    "Robot", "AdvancedRobot", "RateControlRobot", "Condition", "CustomEvent", "normalize", "normalize_absolute",
    "BulletHitBulletEvent", "BulletHitEvent", "BulletInfo", "BulletMissedEvent", "DeathEvent",
    "HitByBulletEvent", "HitRobotEvent", "HitWallEvent", "RobotDeathEvent", "RoundEndedEvent",
    "ScannedRobotEvent", "SkippedTurnEvent", "WinEvent",
]
