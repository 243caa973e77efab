"""Robocode's RateControlRobot: an AdvancedRobot steered by rates instead of distances."""
from __future__ import annotations

import math

from robozoo.bots.api import AdvancedRobot, Blocking


class RateControlRobot(AdvancedRobot):
    """Set per-tick rates; every ``execute()`` turns them into commands for the next tick.

    A velocity rate ``r`` means max velocity ``|r|`` and an endless move forward (r > 0) or
    back (r < 0); the turn, gun and radar rates are the degrees to turn in that tick. Only an
    explicit ``execute()`` re-applies the rates; the ticks of blocking calls (``fire`` ...) do not.
    """

    velocity_rate: float = 0.0
    turn_rate: float = 0.0
    gun_rotation_rate: float = 0.0
    radar_rotation_rate: float = 0.0

    def set_velocity_rate(self, rate: float) -> None:
        self.velocity_rate = float(rate)

    def set_turn_rate(self, degrees: float) -> None:
        self.turn_rate = float(degrees)

    def set_gun_rotation_rate(self, degrees: float) -> None:
        self.gun_rotation_rate = float(degrees)

    def set_radar_rotation_rate(self, degrees: float) -> None:
        self.radar_rotation_rate = float(degrees)

    def execute(self) -> Blocking:
        self.set_max_velocity(self.velocity_rate)
        if self.velocity_rate > 0:
            self.set_ahead(math.inf)
        elif self.velocity_rate < 0:
            self.set_back(math.inf)
        else:
            self.set_ahead(0)
        self.set_turn_gun_right(self.gun_rotation_rate)
        self.set_turn_radar_right(self.radar_rotation_rate)
        self.set_turn_right(self.turn_rate)
        yield from super().execute()
