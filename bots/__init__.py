"""Robot API, events and the bot registry. A plugin starts with ``from robozoo.bots import Robot, AdvancedRobot``.

Modules:

* writing a bot: ``api`` (``Robot``, ``AdvancedRobot``: Robocode's API), ``ratecontrol``
  (``RateControlRobot``), ``actions`` (the DQN's action vocabularies), ``tactics`` (the tactics
  macros);
* the built-in bots: ``standard`` (Robocode's sample bots), ``community`` (the paper's learned
  RoboRumble stand-ins), ``table`` (the one table of built-in bots);
* playing bots: ``registry`` (built-ins, entry points and file plugins by name), ``driver`` (one bot
  through a battle), ``battle`` (``run_battle``, a battle of bots by name), ``console`` (a bot's
  prints and errors), ``hygiene`` (shared state put back after in-process bots), ``protocol`` (the
  bot protocol over a pipe), ``sandbox`` (the jail untrusted bots play in), ``sandbox_runner``
  (what plays a plugin bot inside its sandbox), ``wheels`` (``wheel:`` bots, installed into a
  folder of their own for the jail);
* for learners: ``learner`` (``LearnerRobot``, the one robot the ``dqn`` bot and the envs'
  discrete learner both are), ``envs`` (the PettingZoo and Gymnasium envs against bots by name),
  ``vector_env`` (the batched Gymnasium vector env), ``vector_workers`` (its worker processes).
"""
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
