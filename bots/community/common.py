"""What the three community stand-ins share: radar lock, enemy tracking, aiming and movement.

``CommunityBot`` is an AdvancedRobot whose ``run`` keeps a narrow radar lock on the opponent and
calls ``act()`` once per tick after the opponent has been seen. Subclasses decide *what* to do
(a Q-table, a small network, an evolved genome); the helpers here say *how*: ``aim_and_fire``
(linear targeting scaled by a lead factor), ``orbit`` (strafe around the enemy at a preferred
distance with wall smoothing), ``advance`` and ``retreat``.

Randomness comes only from ``self.rng``, seeded from the robot's name, the round number and its
start position (which the battle seed fixes), so a battle replays exactly.
"""
from __future__ import annotations

import json
import math
import random
import zlib
from dataclasses import dataclass
from pathlib import Path

from robozoo.arena import rules
from robozoo.bots.api import AdvancedRobot

PARAMS_DIR = Path(__file__).resolve().parent / "params"
WALL_MARGIN = 40.0      # keep the robot centre this far from the walls
WALL_STICK = 120.0      # how far ahead wall smoothing looks


def stable_seed(*parts: object) -> int:
    """A seed that is the same in every process (unlike ``hash`` of a str)."""
    return zlib.crc32("|".join(str(p) for p in parts).encode())


def load_json(path: Path, what: str) -> dict:
    """Read a shipped parameter file; a missing or corrupt one raises one clear line."""
    try:
        return json.loads(Path(path).read_text())
    except FileNotFoundError:
        raise ValueError(f"{what} parameters '{path}' are missing: run `tournament train {what}`") from None
    except (OSError, ValueError) as exc:
        raise ValueError(f"{what} parameters '{path}' are unreadable ({exc}); retrain with "
                         f"`tournament train {what}` or restore the file from git") from None


def bearing_to(x0: float, y0: float, x1: float, y1: float) -> float:
    """Absolute Robocode heading (0 = north, clockwise) from point 0 to point 1."""
    return math.degrees(math.atan2(x1 - x0, y1 - y0)) % 360.0


@dataclass
class Enemy:
    """The last radar sighting of the opponent, in absolute coordinates."""
    name: str = ""
    x: float = 0.0
    y: float = 0.0
    heading: float = 0.0
    velocity: float = 0.0
    energy: float = 100.0
    distance: float = 0.0
    bearing: float = 0.0       # relative to our body, (-180, 180]
    abs_bearing: float = 0.0
    time: int = -1
    fired: bool = False        # its energy dropped like a shot since the previous sighting
    fired_power: float = 0.0


class CommunityBot(AdvancedRobot):
    """Radar lock + per-tick ``act()``; the shared body of qbot, net and bl4ck."""

    def __init__(self) -> None:
        self.enemy = Enemy()
        self.move_dir = 1            # +1 orbit clockwise, -1 counter-clockwise
        self.dealt = 0.0             # bullet damage dealt this round (reward bookkeeping)
        self.taken = 0.0             # damage taken this round (bullets, rams, walls)
        self._dealt_since_scan = 0.0
        self.rng = random.Random(0)

    # ---------------------------------------------------------------- main loop
    def run(self):
        self.set_adjust_gun_for_robot_turn(True)
        self.set_adjust_radar_for_gun_turn(True)
        self.rng = random.Random(stable_seed(type(self).__name__, self.name, self.round_num,
                                             round(self.x), round(self.y)))
        self.begin_round()
        while True:
            if self.enemy.time < 0 or self.time - self.enemy.time > 2:
                self.set_turn_radar_right(360.0)           # lost it: sweep
            else:
                turn = rules.normalize(self.enemy.abs_bearing - self.radar_heading)
                self.set_turn_radar_right(turn * 2.0 if turn else 1.0)   # overshoot keeps the lock
                self.act()
            yield from self.execute()

    def begin_round(self) -> None:
        """Per-round setup hook (parameters, tables); ``self.rng`` is ready."""

    def act(self) -> None:
        """Decide this tick's movement and firing; called while the radar holds the enemy."""

    # ---------------------------------------------------------------- events
    def on_scanned_robot(self, e) -> None:
        en = self.enemy
        drop = en.energy - e.energy - self._dealt_since_scan
        en.fired = en.time >= 0 and 0.09 < drop < 3.01
        en.fired_power = drop if en.fired else 0.0
        self._dealt_since_scan = 0.0
        en.name = e.name
        en.bearing = e.bearing
        en.abs_bearing = (self.heading + e.bearing) % 360.0
        en.distance = e.distance
        rad = math.radians(en.abs_bearing)
        en.x = self.x + math.sin(rad) * e.distance
        en.y = self.y + math.cos(rad) * e.distance
        en.heading = e.heading
        en.velocity = e.velocity
        en.energy = e.energy
        en.time = self.time

    def on_bullet_hit(self, e) -> None:
        dmg = rules.bullet_damage(e.bullet.power)
        self.dealt += dmg
        self._dealt_since_scan += dmg

    def on_hit_by_bullet(self, e) -> None:
        self.taken += rules.bullet_damage(e.power)

    def on_hit_robot(self, e) -> None:
        self.taken += rules.ROBOT_HIT_DAMAGE

    def on_hit_wall(self, e) -> None:
        self.move_dir = -self.move_dir

    # ---------------------------------------------------------------- targeting
    def aim_point(self, power: float, lead: float) -> tuple[float, float]:
        """Where to shoot: the enemy's straight-line path, ``lead`` of the way (0 = head-on)."""
        en = self.enemy
        speed = rules.bullet_speed(power)
        w, h = self.battlefield_width, self.battlefield_height
        rad = math.radians(en.heading)
        vx, vy = math.sin(rad) * en.velocity * lead, math.cos(rad) * en.velocity * lead
        px, py = en.x, en.y
        dt = self.time - en.time
        for t in range(1, 120):
            px = min(max(en.x + vx * (t + dt), 18.0), w - 18.0)
            py = min(max(en.y + vy * (t + dt), 18.0), h - 18.0)
            if math.hypot(px - self.x, py - self.y) <= speed * t:
                break
        return px, py

    def aim_gun(self, power: float, lead: float) -> float:
        """Turn the gun toward the lead point for ``power``; returns the turn still needed."""
        px, py = self.aim_point(power, lead)
        gun_turn = rules.normalize(bearing_to(self.x, self.y, px, py) - self.gun_heading)
        self.set_turn_gun_right(gun_turn)
        return gun_turn

    def aim_and_fire(self, power: float, lead: float, tolerance: float = 0.0) -> bool:
        """Aim; fire ``power`` if the gun is cool and on target. True when a shot was set."""
        power = min(max(power, rules.MIN_BULLET_POWER), rules.MAX_BULLET_POWER)
        power = min(power, max(self.energy - 0.2, 0.0))
        gun_turn = self.aim_gun(max(power, rules.MIN_BULLET_POWER), lead)
        # Robocode fires along the gun heading before this tick's gun turn.
        tol = tolerance or max(1.0, math.degrees(math.atan2(16.0, max(self.enemy.distance, 1.0))))
        if power >= rules.MIN_BULLET_POWER and self.gun_heat == 0.0 and abs(gun_turn) <= tol:
            self.set_fire(power)
            return True
        return False

    # ---------------------------------------------------------------- movement
    def near_wall(self, margin: float = 80.0) -> bool:
        return (self.x < margin or self.y < margin or self.x > self.battlefield_width - margin
                or self.y > self.battlefield_height - margin)

    def _safe(self, heading: float, stick: float) -> bool:
        rad = math.radians(heading)
        px, py = self.x + math.sin(rad) * stick, self.y + math.cos(rad) * stick
        return (WALL_MARGIN <= px <= self.battlefield_width - WALL_MARGIN
                and WALL_MARGIN <= py <= self.battlefield_height - WALL_MARGIN)

    def smooth(self, heading: float, turn_dir: int, stick: float = WALL_STICK) -> float:
        """Rotate ``heading`` in ``turn_dir`` steps until the path ahead stays inside the field."""
        for k in range(36):
            h = heading + turn_dir * 5.0 * k
            if self._safe(h, stick):
                return h % 360.0
        return heading % 360.0

    def drive(self, heading: float, distance: float = 100.0) -> None:
        """Head for ``heading``, driving backwards when that is the shorter turn."""
        turn = rules.normalize(heading - self.heading)
        if abs(turn) > 90.0:
            self.set_turn_right(rules.normalize(turn + 180.0))
            self.set_back(distance)
        else:
            self.set_turn_right(turn)
            self.set_ahead(distance)

    def orbit(self, distance: float, gain: float = 0.5, max_velocity: float = 8.0) -> None:
        """Strafe around the enemy in ``move_dir``, steering toward ``distance`` from it."""
        en = self.enemy
        offset = 90.0 - max(-50.0, min(50.0, (en.distance - distance) * gain))
        heading = en.abs_bearing + self.move_dir * offset
        # Smooth toward the enemy's side; if even that finds no room, flip direction.
        smoothed = self.smooth(heading, -self.move_dir)
        if abs(rules.normalize(smoothed - heading)) > 100.0:
            self.move_dir = -self.move_dir
            smoothed = self.smooth(en.abs_bearing + self.move_dir * offset, -self.move_dir)
        self.set_max_velocity(max_velocity)
        self.drive(smoothed)

    def advance(self, max_velocity: float = 8.0) -> None:
        """Close in, slightly off the straight line so as not to ram head-on."""
        self.set_max_velocity(max_velocity)
        self.drive(self.smooth(self.enemy.abs_bearing + self.move_dir * 25.0, -self.move_dir))

    def retreat(self, max_velocity: float = 8.0) -> None:
        """Back away from the enemy, sliding along walls."""
        self.set_max_velocity(max_velocity)
        self.drive(self.smooth(self.enemy.abs_bearing + 180.0 - self.move_dir * 30.0, self.move_dir))
