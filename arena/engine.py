"""The Robocode tick: one round of robots and bullets, stepped in the order of ``Battle.runTurn``.

The engine knows nothing of bots or learning: each tick it takes one ``Intent`` per robot and
returns each robot's events. Plain Python floats on purpose: for a handful of robots they beat a
numpy call per robot per tick (see ``python -m tools.bench``).
"""
from __future__ import annotations

import math
import random
from dataclasses import dataclass, replace as _replace

from robozoo.arena import geometry, libm, rules, values
from robozoo.arena.commands import MAX_AMOUNT as _MAX_AMOUNT, Intent
from robozoo.arena.events import (BulletHitBulletEvent, BulletHitEvent, BulletInfo, BulletMissedEvent,
                          DeathEvent, Event, HitByBulletEvent, HitRobotEvent, HitWallEvent,
                          RobotDeathEvent, ScannedRobotEvent, WinEvent)
from robozoo.arena.scoring import Score
from robozoo.arena.settings import DEFAULT, BattleSettings, check_field, check_rules
from robozoo.arena.status import RobotStatus


# Robocode keeps every angle in radians and converts at the API: toRadians(deg) on the way in,
# 180 * rad / PI on the way out. Doing the same keeps robozoo's rounding identical to the real
# engine's (a 360-degree gun turn is 19 ticks there, not 18; headings snap to exact axes; ...).
_PI = libm.pi
_TWO_PI = 2.0 * libm.pi
_HALF_PI = libm.pi / 2.0
_MAX_TURN_RATE_RAD = rules.MAX_TURN_RATE_RAD
_GUN_TURN_RATE_RAD = libm.radians(rules.GUN_TURN_RATE)
_RADAR_TURN_RATE_RAD = libm.radians(rules.RADAR_TURN_RATE)
_HALF = rules.HALF_ROBOT


def _box(c: float) -> float:
    """Centre of Robocode's hit box around ``c``: the box is a ``Rectangle2D.Float``, so its corner
    c - 18 is rounded to single precision (and the far corner is that float + 36)."""
    return libm.single(c - _HALF) + _HALF


def _deg(rad: float) -> float:
    """Robocode's degree getters (getBearing, getTurnRemaining, ...): 180 * rad / PI."""
    return 180.0 * rad / _PI


def _deg_abs(rad: float) -> float:
    """Robocode's getHeading/getGunHeading/getRadarHeading: 180 * rad / PI wrapped to [0, 360)."""
    d = 180.0 * rad / _PI
    while d < 0.0:
        d += 360.0
    while d >= 360.0:
        d -= 360.0
    return d


def _abs_angle(a: float) -> float:
    """Utils.normalAbsoluteAngle: [0, 2 pi)."""
    a = libm.fmod(a, _TWO_PI)
    return a if a >= 0.0 else a + _TWO_PI


def _rel_angle(a: float) -> float:
    """Utils.normalRelativeAngle: [-pi, pi)."""
    a = libm.fmod(a, _TWO_PI)
    if a >= 0.0:
        return a if a < _PI else a - _TWO_PI
    return a if a >= -_PI else a + _TWO_PI


def _near_abs_angle(a: float) -> float:
    """Utils.normalNearAbsoluteAngle: like _abs_angle, snapping to an axis within 1e-5 rad."""
    a = _abs_angle(a)
    if abs(a - _PI) < 1e-5:
        return _PI
    if a < _PI:
        if abs(a) < 1e-5:
            return 0.0
        if abs(a - _HALF_PI) < 1e-5:
            return _HALF_PI
    else:
        if abs(a - 3.0 * _HALF_PI) < 1e-5:
            return 3.0 * _HALF_PI
        if abs(a - _TWO_PI) < 1e-5:
            return 0.0
    return a


class Body:
    """Engine-side state of one robot (Robocode's ``RobotPeer``)."""

    __slots__ = (
        "index", "name", "advanced", "x", "y", "heading", "gun_heading", "radar_heading",
        "velocity", "energy", "gun_heat", "distance", "body_turn", "gun_turn", "radar_turn",
        "max_velocity", "max_turn_rate", "adjust_gun", "adjust_radar_body", "adjust_radar_gun",
        "scan", "fire_power", "fire_assist_heading", "alive", "in_collision", "overdriving",
        "last_heading", "last_gun_heading", "last_radar_heading", "events", "score",
        "damage_to", "place", "scanned_headings", "halted", "box_x", "box_y",
        # the same angles in radians, as the engine steps them (the degree fields above are views)
        "heading_rad", "gun_heading_rad", "radar_heading_rad", "body_turn_rad", "gun_turn_rad", "radar_turn_rad", "max_turn_rate_rad", "last_heading_rad", "last_gun_heading_rad", "last_radar_heading_rad",
        "turned_radar_with_gun",
    )

    def __init__(self, index: int, name: str, advanced: bool):
        self.index = index
        self.name = name
        self.advanced = advanced
        self.events = []
        self.score = Score()
        self.damage_to = {}
        self.scanned_headings = []

    def reset(self, x: float, y: float, heading: float) -> None:
        self.x, self.y = x, y
        self.box_x, self.box_y = _box(x), _box(y)
        self.heading_rad = self.gun_heading_rad = self.radar_heading_rad = self.last_heading_rad = self.last_gun_heading_rad = self.last_radar_heading_rad = libm.radians(heading)
        self.heading = self.gun_heading = self.radar_heading = _deg_abs(self.heading_rad)
        self.last_heading = self.last_gun_heading = self.last_radar_heading = self.heading
        self.body_turn_rad = self.gun_turn_rad = self.radar_turn_rad = 0.0
        self.max_turn_rate_rad = _MAX_TURN_RATE_RAD
        self.turned_radar_with_gun = False
        self.velocity = 0.0
        self.energy = rules.START_ENERGY
        self.gun_heat = rules.START_GUN_HEAT
        self.distance = self.body_turn = self.gun_turn = self.radar_turn = 0.0
        self.max_velocity = rules.MAX_VELOCITY
        self.max_turn_rate = rules.MAX_TURN_RATE
        self.adjust_gun = self.adjust_radar_body = self.adjust_radar_gun = False
        self.scan = False
        self.fire_power = 0.0
        self.fire_assist_heading = None
        self.alive = True
        self.in_collision = False
        self.overdriving = False
        self.halted = False
        self.events = []
        self.score = Score()
        self.damage_to = {}
        self.place = 0
        self.scanned_headings = []


class Bullet:
    __slots__ = ("owner", "power", "heading", "heading_rad", "x", "y", "last_x", "last_y", "dx", "dy",
                 "active", "info")

    def __init__(self, owner: Body, power: float, heading_rad: float):
        self.owner = owner
        self.power = power
        self.heading_rad = heading_rad
        self.heading = _deg(heading_rad)
        self.x = self.last_x = owner.x
        self.y = self.last_y = owner.y
        speed = rules.bullet_speed(power)
        self.dx = speed * libm.sin(heading_rad)
        self.dy = speed * libm.cos(heading_rad)
        self.active = True
        self.info = BulletInfo(owner.name, power, self.heading, self.x, self.y)

    def sync_info(self, victim: str | None = None) -> BulletInfo:
        info = self.info
        info.x, info.y, info.active = self.x, self.y, self.active
        if victim is not None:
            info.victim = victim
        return info


class Arena:
    """One battle's world: robots, bullets and the rules that step them.

    ``start_round()`` places the robots; ``tick(intents)`` advances one turn and returns each
    robot's new events; ``round_over`` says when the round has ended (about 150 ticks after
    the last death, as in Robocode).
    """

    def __init__(self, names: list[str], advanced: list[bool], config: BattleSettings | None = None,
                 seed: int = 0):
        if len(names) < 1:
            raise ValueError("an arena needs at least one robot")
        if len(set(names)) != len(names):
            raise ValueError(f"robot names must be unique, got {names}")
        self.config = config or DEFAULT
        cfg = self.config          # the settings every tick reads, as plain fields (C fields, compiled)
        self.width, self.height = cfg.width, cfg.height
        self.cooling_rate, self.inactivity_time = cfg.gun_cooling_rate, cfg.inactivity_time
        self.rng = random.Random(seed)
        self.bodies = [Body(i, n, a) for i, (n, a) in enumerate(zip(names, advanced))]
        self.by_name = {b.name: b for b in self.bodies}
        self.bullets = []
        self.time = 0
        self.round_num = -1
        self.round_over = True
        self.end_timer = 0
        self.final_scores = None
        self.inactive_turns = 0
        self.inactivity_energy = 0.0

    # ------------------------------------------------------------------ round start
    def draw_positions(self, positions):
        """A battle's initial positions with every ``None`` (a ``?`` in a ``.battle`` file) drawn at
        random, once for the battle, as Robocode's ``Battle.computeInitialPositions`` draws them: an
        x, a y and a heading for every listed robot, each given value then taking its place."""
        cfg = self.config
        rand = self.rng.random
        out = []
        for spot in positions:
            x = rules.ROBOT_SIZE + rand() * (cfg.width - 2 * rules.ROBOT_SIZE)
            y = rules.ROBOT_SIZE + rand() * (cfg.height - 2 * rules.ROBOT_SIZE)
            heading = _deg(_TWO_PI * rand())
            out.append(tuple(drawn if given is None else given for drawn, given in zip((x, y, heading), spot)))
        return out

    def start_round(self, positions: list[tuple[float, float, float]] | None = None) -> None:
        """Place every robot for a new round: at ``positions[i]`` (x, y, heading) where one is given
        and free, else at random (Robocode's ``RobotPeer.initializeRound``: a robot past the list,
        or whose spot overlaps a robot placed before it, is placed at random)."""
        cfg = self.config
        self.round_num += 1
        self.time = 0
        self.bullets = []
        self.round_over = False
        self.end_timer = 0
        self.final_scores = None
        self.inactive_turns = 0
        # not self.inactivity_energy: Battle.initializeRound resets only the inactive-turn count, so
        # the energy spent toward the next 10 carries over from round to round for the whole battle
        placed: list[tuple[float, float]] = []
        rand = self.rng.random
        for i, body in enumerate(self.bodies):
            spot = positions[i] if positions is not None and i < len(positions) else None
            if spot is not None:
                x, y, heading = spot
            if spot is None or any(geometry.boxes_overlap(x, y, px, py) for px, py in placed):
                for _ in range(1000):
                    x = rules.ROBOT_SIZE + rand() * (cfg.width - 2 * rules.ROBOT_SIZE)
                    y = rules.ROBOT_SIZE + rand() * (cfg.height - 2 * rules.ROBOT_SIZE)
                    if not any(geometry.boxes_overlap(x, y, px, py) for px, py in placed):
                        break
                heading = _deg(_TWO_PI * rand())
            placed.append((x, y))
            body.reset(x, y, heading)

    # ------------------------------------------------------------------ the tick
    def tick(self, intents: list[Intent | None]) -> list[list[Event]]:
        """Advance one turn. ``intents[i]`` is robot i's commands (None keeps the last ones)."""
        if self.round_over:
            raise RuntimeError("the round is over: call start_round() first")
        self.time += 1
        bodies = self.bodies
        for b in bodies:
            b.events = []
        order = bodies[:]
        _shuffle(self.rng, order)
        for b in order:                              # 1. load commands, create shots
            if b.alive and not b.halted:
                intent = intents[b.index]
                if type(intent) is Intent:           # anything else (None included): no new command
                    self._load(b, intent)
                if b.fire_power > 0.0:
                    self._fire(b)
        if self.bullets:                             # 2. bullets
            self._move_bullets()
        zap = rules.INACTIVITY_ZAP if self.inactive_turns > self.inactivity_time else 0.0
        _shuffle(self.rng, order)
        for b in order:                              # 3. robots
            if b.alive:
                self._move_robot(b, zap)
        _shuffle(self.rng, order)
        for b in order:                              # 4. radar
            if b.alive:
                b.turned_radar_with_gun = False
                if b.scan:
                    self._scan(b)
        self._handle_deaths()                        # 5. deaths, places, survival
        alive = [b for b in bodies if b.alive]
        if len(alive) <= 1:                          # 6. round end bookkeeping
            self._shutdown_turn(alive)
        self.inactive_turns += 1                     # 7.
        return [b.events for b in bodies]

    def _load(self, b: Body, c: Intent) -> None:
        # the engine's input boundary: every field is checked by robozoo.arena.commands (type, NaN, range)
        b.distance = values.number(c.distance, 0.0, -_MAX_AMOUNT, _MAX_AMOUNT, True)
        # a command equal to the remaining amount the robot was told keeps the exact radians
        turn = values.number(c.body_turn, 0.0, -_MAX_AMOUNT, _MAX_AMOUNT)
        if turn != b.body_turn:
            b.body_turn, b.body_turn_rad = turn, libm.radians(turn)
        turn = values.number(c.gun_turn, 0.0, -_MAX_AMOUNT, _MAX_AMOUNT)
        if turn != b.gun_turn:
            b.gun_turn, b.gun_turn_rad = turn, libm.radians(turn)
        turn = values.number(c.radar_turn, 0.0, -_MAX_AMOUNT, _MAX_AMOUNT)
        if turn != b.radar_turn:
            b.radar_turn, b.radar_turn_rad = turn, libm.radians(turn)
        b.max_velocity = abs(values.number(c.max_velocity, rules.MAX_VELOCITY, -rules.MAX_VELOCITY, rules.MAX_VELOCITY))
        rate = abs(values.number(c.max_turn_rate, rules.MAX_TURN_RATE, -rules.MAX_TURN_RATE, rules.MAX_TURN_RATE))
        if rate != b.max_turn_rate:
            b.max_turn_rate, b.max_turn_rate_rad = rate, min(libm.radians(rate), _MAX_TURN_RATE_RAD)
        b.adjust_gun = values.flag(c.adjust_gun_for_body)
        b.adjust_radar_body = values.flag(c.adjust_radar_for_body)
        b.adjust_radar_gun = values.flag(c.adjust_radar_for_gun)
        b.scan = values.flag(c.scan)
        b.fire_power = values.number(c.fire_power, 0.0, 0.0, rules.MAX_BULLET_POWER)
        b.fire_assist_heading = values.heading(c.fire_assist_heading)
        if b.energy == 0.0:                          # disabled: nothing moves
            _disable(b)

    def _fire(self, b: Body) -> None:
        requested = b.fire_power
        b.fire_power = 0.0
        if b.gun_heat > 0.0 or b.energy <= 0.0:
            return
        power = min(b.energy, rules.clamp_power(requested))
        heading = b.gun_heading_rad
        assist = b.fire_assist_heading
        # fire assist: a basic Robot's shot from on_scanned_robot flies along the scanned bearing
        # if its radar turned with its gun over the last scan (RobotPeer.turnedRadarWithGun)
        # (only toward a robot that scan saw: the heading is the one bots.Robot computes from the
        # ScannedRobotEvent, so a forged heading, e.g. a lead-aimed one, is ignored)
        if assist is not None and not b.advanced and b.turned_radar_with_gun and assist in b.scanned_headings:
            heading = _abs_angle(libm.radians(assist))
        self._set_energy(b, b.energy - power, counts_as_activity=True)
        b.gun_heat += rules.gun_heat(power)
        self.bullets.append(Bullet(b, power, heading))

    # ------------------------------------------------------------------ bullets
    def _move_bullets(self) -> None:
        width, height = self.width, self.height
        bullets = self.bullets[:]
        _shuffle(self.rng, bullets)
        r = rules.BULLET_RADIUS
        for bl in bullets:
            if not bl.active:
                continue
            bl.last_x, bl.last_y = bl.x, bl.y
            bl.x += bl.dx
            bl.y += bl.dy
            if bl.x - r <= 0 or bl.y - r <= 0 or bl.x + r >= width or bl.y + r >= height:
                bl.active = False
                bl.owner.events.append(BulletMissedEvent(bl.sync_info(), time=self.time))
                continue
            victim = None
            for b in self.bodies:
                if b is not bl.owner and b.alive and geometry.box_intersects_segment(
                        b.box_x, b.box_y, bl.last_x, bl.last_y, bl.x, bl.y):
                    victim = b
                    break
            if victim is not None:
                self._bullet_hit(bl, victim)
                continue
            for other in bullets:
                if (other is not bl and other.active and other.owner is not bl.owner
                        and geometry.segments_intersect(other.last_x, other.last_y, other.x, other.y,
                                               bl.last_x, bl.last_y, bl.x, bl.y)):
                    bl.active = other.active = False
                    bl.x, bl.y, other.x, other.y = bl.last_x, bl.last_y, other.last_x, other.last_y
                    mine, theirs = bl.sync_info(), other.sync_info()
                    bl.owner.events.append(BulletHitBulletEvent(mine, theirs, time=self.time))
                    other.owner.events.append(BulletHitBulletEvent(theirs, mine, time=self.time))
                    break
        self.bullets = [bl for bl in self.bullets if bl.active]

    def _bullet_hit(self, bl: Bullet, victim: Body) -> None:
        owner = bl.owner
        damage = rules.bullet_damage(bl.power)
        dealt = min(damage, victim.energy)
        self._set_energy(victim, victim.energy - damage, counts_as_activity=True)
        owner.score.bullet_damage += dealt
        owner.damage_to[victim.name] = owner.damage_to.get(victim.name, 0.0) + dealt
        if victim.energy <= 0.0 and victim.alive:
            self._kill(victim)
            owner.score.bullet_kill_bonus += (
                rules.BULLET_KILL_BONUS_FRACTION * owner.damage_to.get(victim.name, 0.0))
        if owner.alive:
            self._set_energy(owner, owner.energy + rules.bullet_hit_bonus(bl.power), counts_as_activity=True)
        bl.active = False
        info = bl.sync_info(victim.name)
        victim.events.append(HitByBulletEvent(owner.name, bl.power,
                                              _deg(_rel_angle(bl.heading_rad + _PI - victim.heading_rad)),
                                              bl.heading, time=self.time))
        owner.events.append(BulletHitEvent(victim.name, victim.energy, info, time=self.time))

    # ------------------------------------------------------------------ robots
    def _move_robot(self, b: Body, zap: float) -> None:
        cooled = b.gun_heat - self.cooling_rate
        b.gun_heat = cooled if cooled > 0.0 else 0.0
        b.last_heading, b.last_gun_heading, b.last_radar_heading = b.heading, b.gun_heading, b.radar_heading
        b.last_heading_rad, b.last_gun_heading_rad, b.last_radar_heading_rad = b.heading_rad, b.gun_heading_rad, b.radar_heading_rad
        last_x, last_y = b.x, b.y
        if not b.in_collision:
            self._turn_body(b)
        self._turn_gun(b)
        self._turn_radar(b)
        self._move(b)
        self._check_walls(b)
        self._check_rams(b)
        b.heading, b.gun_heading, b.radar_heading = _deg_abs(b.heading_rad), _deg_abs(b.gun_heading_rad), _deg_abs(b.radar_heading_rad)
        b.body_turn, b.gun_turn, b.radar_turn = _deg(b.body_turn_rad), _deg(b.gun_turn_rad), _deg(b.radar_turn_rad)
        if not b.scan:
            b.scan = (b.last_heading_rad != b.heading_rad or b.last_gun_heading_rad != b.gun_heading_rad
                      or b.last_radar_heading_rad != b.radar_heading_rad or last_x != b.x or last_y != b.y)
        if b.alive and zap:
            self._zap(b, zap)

    def _turn_body(self, b: Body) -> None:
        remaining = b.body_turn_rad
        if remaining == 0.0:
            return                     # no turn: the heading is not re-normalized either
        rate = min(b.max_turn_rate_rad, rules.body_turn_rate(b.velocity))
        turn = _limited(remaining, rate)
        b.body_turn_rad = 0.0 if turn == remaining else remaining - turn
        b.heading_rad += turn
        b.gun_heading_rad += turn
        b.radar_heading_rad += turn
        if b.adjust_gun:
            b.gun_turn_rad -= turn
        if b.adjust_radar_body:
            b.radar_turn_rad -= turn
        b.heading_rad = _near_abs_angle(b.heading_rad) if b.body_turn_rad == 0.0 else _abs_angle(b.heading_rad)

    def _turn_gun(self, b: Body) -> None:
        remaining = b.gun_turn_rad
        if remaining != 0.0:
            turn = _limited(remaining, _GUN_TURN_RATE_RAD)
            b.gun_turn_rad = 0.0 if turn == remaining else remaining - turn
            b.gun_heading_rad += turn
            b.radar_heading_rad += turn
            if b.adjust_radar_gun:
                b.radar_turn_rad -= turn
        b.gun_heading_rad = _abs_angle(b.gun_heading_rad)

    def _turn_radar(self, b: Body) -> None:
        remaining = b.radar_turn_rad
        if remaining != 0.0:
            turn = _limited(remaining, _RADAR_TURN_RATE_RAD)
            b.radar_turn_rad = 0.0 if turn == remaining else remaining - turn
            b.radar_heading_rad += turn
        b.radar_heading_rad = _abs_angle(b.radar_heading_rad)

    def _move(self, b: Body) -> None:
        distance = b.distance
        v = rules.new_velocity(b.velocity, distance, b.max_velocity)
        b.velocity = v
        if b.overdriving and abs(v) < 1e-5:
            distance = 0.0
            b.overdriving = False
        if not distance * v < 0.0:   # Robocode: signum(distance * v) != -1 (NaN included)
            b.overdriving = _stopping_distance(v) > abs(distance)
        b.distance = distance - v
        if v != 0.0:
            h = b.heading_rad
            b.x += v * libm.sin(h)
            b.y += v * libm.cos(h)
            b.box_x, b.box_y = _box(b.x), _box(b.y)

    def _check_walls(self, b: Body) -> None:
        width, height = self.width, self.height
        half = rules.HALF_ROBOT
        fix_x = fix_y = 0.0
        bearing = 0.0
        hit = False
        if b.x > width - half:
            hit, fix_x, bearing = True, width - half - b.x, _rel_angle(_HALF_PI - b.heading_rad)
        if b.x < half:
            hit, fix_x, bearing = True, half - b.x, _rel_angle(3.0 * _HALF_PI - b.heading_rad)
        if b.y > height - half:
            hit, fix_y, bearing = True, height - half - b.y, _rel_angle(-b.heading_rad)
        if b.y < half:
            hit, fix_y, bearing = True, half - b.y, _rel_angle(_PI - b.heading_rad)
        if not hit:
            return
        b.events.append(HitWallEvent(_deg(bearing), time=self.time))
        if libm.fmod(b.heading_rad, _HALF_PI) != 0.0:
            # push back along the heading line, not just perpendicular to the wall
            tan_h = libm.tan(b.heading_rad)
            if fix_x == 0.0:
                fix_x = fix_y * tan_h
            elif fix_y == 0.0:
                fix_y = fix_x / tan_h
            elif abs(fix_x / tan_h) > abs(fix_y):
                fix_y = fix_x / tan_h
            elif abs(fix_y * tan_h) > abs(fix_x):
                fix_x = fix_y * tan_h
        b.x = min(max(b.x + fix_x, half), width - half)
        b.y = min(max(b.y + fix_y, half), height - half)
        b.box_x, b.box_y = _box(b.x), _box(b.y)
        if b.advanced:
            self._set_energy(b, b.energy - rules.wall_hit_damage(b.velocity), counts_as_activity=False)
        b.distance = 0.0
        b.velocity = 0.0

    def _check_rams(self, b: Body) -> None:
        b.in_collision = False
        for other in self.bodies:
            if other is b or not other.alive or not geometry.boxes_overlap(b.box_x, b.box_y, other.box_x, other.box_y):
                continue
            angle = libm.atan2(other.x - b.x, other.y - b.y)
            bearing = _rel_angle(angle - b.heading_rad)
            v = b.velocity
            if not ((v > 0.0 and -_HALF_PI < bearing < _HALF_PI)
                    or (v < 0.0 and (bearing < -_HALF_PI or bearing > _HALF_PI))):
                continue
            b.in_collision = True
            # moved back by its step, but (as in RobotPeer) the hit box stays where the ram happened
            # until the robot next moves: bullets, rams and radar use that box
            h = b.heading_rad
            b.x -= v * libm.sin(h)
            b.y -= v * libm.cos(h)
            b.velocity = 0.0
            b.distance = 0.0
            b.score.ram_damage += rules.ROBOT_HIT_BONUS
            b.damage_to[other.name] = b.damage_to.get(other.name, 0.0) + rules.ROBOT_HIT_DAMAGE
            self._set_energy(b, b.energy - rules.ROBOT_HIT_DAMAGE, counts_as_activity=True)
            self._set_energy(other, other.energy - rules.ROBOT_HIT_DAMAGE, counts_as_activity=True)
            if other.energy == 0.0 and other.alive:
                self._kill(other)
                b.score.ram_kill_bonus += rules.RAM_KILL_BONUS_FRACTION * b.damage_to.get(other.name, 0.0)
            b.events.append(HitRobotEvent(other.name, _deg(bearing), other.energy, True, time=self.time))
            other.events.append(HitRobotEvent(b.name, _deg(_rel_angle(_PI + angle - other.heading_rad)),
                                              b.energy, False, time=self.time))

    def _zap(self, b: Body, amount: float) -> None:
        if b.energy == 0.0:
            self._kill(b)
            return
        b.energy -= amount
        if b.energy < rules.INACTIVITY_ZAP:
            b.energy = 0.0
            _disable(b)

    # ------------------------------------------------------------------ energy and death
    def _set_energy(self, b: Body, energy: float, counts_as_activity: bool) -> None:
        if counts_as_activity and energy < b.energy:
            self.inactivity_energy += b.energy - energy
            while self.inactivity_energy >= rules.INACTIVITY_ENERGY_STEP:
                self.inactivity_energy -= rules.INACTIVITY_ENERGY_STEP
                self.inactive_turns = 0
        b.energy = energy
        if energy < rules.DISABLED_ENERGY:
            b.energy = 0.0
            _disable(b)

    def _kill(self, b: Body) -> None:
        self.inactive_turns = 0
        if b.alive:
            b.alive = False
            b.velocity = 0.0
            b.events.append(DeathEvent(time=self.time))

    def _handle_deaths(self) -> None:
        dead = [b for b in self.bodies if not b.alive and b.place == 0]
        if not dead:
            return
        alive = [b for b in self.bodies if b.alive]
        for d in dead:
            for other in alive:
                other.score.survival += rules.SURVIVAL_SCORE
            d.place = len(alive) + 1
            if d.place == 1:
                d.score.firsts += 1
            elif d.place == 2:
                d.score.seconds += 1
            elif d.place == 3:
                d.score.thirds += 1
            for other in alive:
                other.events.append(RobotDeathEvent(d.name, time=self.time))

    def _shutdown_turn(self, alive: list) -> None:
        if self.end_timer == 0:
            for b in alive:
                b.score.last_survivor_bonus += rules.LAST_SURVIVOR_BONUS_PER_ROBOT * (len(self.bodies) - 1)
                b.score.firsts += 1
                b.place = 1
                b.events.append(WinEvent(time=self.time))
            # Battle.shutdownTurn adds the round's scores to the battle's totals now (generateTotals),
            # at the last death, not when the round ends: hits that land later, from bullets of a
            # robot that already died, show in its current score but never in the results
            self.final_scores = {b.name: _replace(b.score) for b in self.bodies}
        # Battle.shutdownTurn halts robots once endTimer > 120; the commands a robot already sent
        # still run for one more tick, so the last one executes at death + 122, as in Robocode
        if self.end_timer == rules.WIN_HALT_TICKS + 2:
            for b in self.bodies:
                b.halted = True
        self.end_timer += 1
        if self.end_timer > rules.ROUND_END_TICKS:
            self.round_over = True

    # ------------------------------------------------------------------ radar
    def _scan(self, b: Body) -> None:
        b.scan = False
        b.turned_radar_with_gun = b.last_gun_heading_rad == b.last_radar_heading_rad and b.gun_heading_rad == b.radar_heading_rad
        start = _deg(b.last_radar_heading_rad)
        extent = _deg(_rel_angle(b.radar_heading_rad - b.last_radar_heading_rad))
        seen = b.scanned_headings = []               # the fire-assist headings this scan allows
        for other in self.bodies:
            if other is b or not other.alive:
                continue
            if not geometry.sector_intersects_box(b.x, b.y, rules.RADAR_SCAN_RADIUS, start, extent, other.box_x, other.box_y):
                continue
            dx, dy = other.x - b.x, other.y - b.y
            bearing = _deg(_rel_angle(libm.atan2(dx, dy) - b.heading_rad))
            b.events.append(ScannedRobotEvent(other.name, bearing, math.hypot(dx, dy),
                                              other.energy, _deg(other.heading_rad), other.velocity, time=self.time))
            if not b.advanced:
                seen.append(rules.normalize_absolute(b.heading + bearing))

    def drain(self, index: int) -> None:
        """Set a robot's energy to 0 (disabled), as Robocode does to a robot whose code failed."""
        b = self.bodies[index]
        if b.alive:
            b.energy = 0.0
            _disable(b)

    # ------------------------------------------------------------------ views
    def status(self, b: Body) -> RobotStatus:
        """What robot ``b`` knows about itself now."""
        cfg = self.config
        others = 0
        for o in self.bodies:
            if o.alive and o is not b:
                others += 1
        return RobotStatus(
            b.name, b.x, b.y, b.heading, b.gun_heading, b.radar_heading, b.velocity, b.energy,
            b.gun_heat, b.distance, b.body_turn, b.gun_turn, b.radar_turn,
            others, self.time, self.round_num,
            cfg.rounds, cfg.width, cfg.height, cfg.gun_cooling_rate, b.alive)

    def round_scores(self) -> dict[str, Score]:
        """Every robot's current score this round (Robocode's ``current*`` scores)."""
        return {b.name: b.score for b in self.bodies}

    def result_scores(self) -> dict[str, Score]:
        """What the round adds to the battle's results: the scores as they stood at the last death
        (Robocode's ``generateTotals``), or the current ones while the round still runs."""
        frozen = self.final_scores
        return {b.name: _replace((frozen or {}).get(b.name, b.score)) for b in self.bodies}


def _shuffle(rng: random.Random, items: list) -> None:
    """``rng.shuffle(items)``, step for step (CPython's Fisher-Yates over ``getrandbits``), without
    the pure-Python ``random`` module in between: the same draws give the same order."""
    getrandbits = rng.getrandbits
    for i in range(len(items) - 1, 0, -1):
        n = i + 1
        k = n.bit_length()
        j = getrandbits(k)
        while j >= n:
            j = getrandbits(k)
        items[i], items[j] = items[j], items[i]


def _disable(b: Body) -> None:
    """A disabled robot (energy 0) keeps nothing to do: every remaining amount is dropped."""
    b.distance = b.body_turn = b.gun_turn = b.radar_turn = 0.0
    b.body_turn_rad = b.gun_turn_rad = b.radar_turn_rad = 0.0


def _limited(remaining: float, rate: float) -> float:
    """This tick's share of a remaining turn: all of it, or ``rate`` toward it."""
    if remaining > 0.0:
        return remaining if remaining < rate else rate
    return remaining if remaining > -rate else -rate


def _stopping_distance(velocity: float) -> float:
    """Distance covered while braking from ``velocity`` to a stop."""
    speed = abs(velocity)
    distance = 0.0
    while speed > 0.0:
        speed = rules.new_velocity(speed, 0.0, rules.MAX_VELOCITY)
        distance += speed
    return distance
