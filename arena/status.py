"""What a robot knows about itself after a tick (Robocode's ``RobotStatus``)."""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(slots=True)
class RobotStatus:
    name: str
    x: float
    y: float
    heading: float
    gun_heading: float
    radar_heading: float
    velocity: float
    energy: float
    gun_heat: float
    distance_remaining: float
    turn_remaining: float
    gun_turn_remaining: float
    radar_turn_remaining: float
    others: int
    time: int
    round_num: int
    num_rounds: int
    battlefield_width: float
    battlefield_height: float
    gun_cooling_rate: float
    alive: bool = True
