"""The intent a robot submits for one tick: what Robocode calls a robot's commands."""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(slots=True)
class Intent:
    """One tick's commands of one robot.

    The ``*_remaining`` style fields overwrite the robot's pending amounts; the engine then
    executes as much of them as the rules allow this tick and reports what is left in the
    robot's status (``distance_remaining``, ``turn_remaining``, ...).
    """

    distance: float = 0.0          # px still to move; + ahead, - back, +-inf allowed
    body_turn: float = 0.0         # deg still to turn the body; + clockwise
    gun_turn: float = 0.0          # deg still to turn the gun
    radar_turn: float = 0.0        # deg still to turn the radar
    fire_power: float = 0.0        # 0 = hold fire; otherwise clamped to [0.1, 3] and to energy
    max_velocity: float = 8.0      # cap on |velocity|, 0..8
    max_turn_rate: float = 10.0    # cap on the body turn rate, 0..10 deg/tick
    adjust_gun_for_body: bool = False     # gun keeps its world heading while the body turns
    adjust_radar_for_body: bool = False   # radar keeps its world heading while the body turns
    adjust_radar_for_gun: bool = False    # radar keeps its world heading while the gun turns
    scan: bool = False             # scan this tick even without movement
    fire_assist_heading: float | None = None  # basic Robot's fire assist (see rules); engine-checked

    def copy(self) -> "Intent":
        return Intent(self.distance, self.body_turn, self.gun_turn, self.radar_turn,
                      self.fire_power, self.max_velocity, self.max_turn_rate,
                      self.adjust_gun_for_body, self.adjust_radar_for_body,
                      self.adjust_radar_for_gun, self.scan, self.fire_assist_heading)
