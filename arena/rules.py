"""Robocode 1.9 rules: every constant and pure formula of the physics, in one place.

Reads like the physics of Robocode's rules (robowiki's Game Physics page). Angles are degrees, heading 0 is north (+y) and
grows clockwise; the origin is the bottom-left corner.
"""
from __future__ import annotations

from robozoo.arena import libm

ACCELERATION = 1.0          # px/tick^2
DECELERATION = 2.0          # px/tick^2
MAX_VELOCITY = 8.0          # px/tick
RADAR_SCAN_RADIUS = 1200.0  # px
MIN_BULLET_POWER = 0.1
MAX_BULLET_POWER = 3.0
MAX_TURN_RATE = 10.0        # deg/tick, body at rest
GUN_TURN_RATE = 20.0        # deg/tick
RADAR_TURN_RATE = 45.0      # deg/tick
MAX_TURN_RATE_RAD = libm.radians(MAX_TURN_RATE)   # the engine turns in radians, as Robocode does
ROBOT_HIT_DAMAGE = 0.6      # energy each robot loses in a ram
ROBOT_HIT_BONUS = 1.2       # ram score for the robot at fault

ROBOT_SIZE = 36.0
HALF_ROBOT = ROBOT_SIZE / 2
BULLET_RADIUS = 3.0
START_ENERGY = 100.0
START_GUN_HEAT = 3.0
INACTIVITY_ZAP = 0.1
INACTIVITY_ENERGY_STEP = 10.0   # energy spent/lost that counts as "activity"
DISABLED_ENERGY = 0.01          # below this a robot is disabled (energy set to 0)
WIN_HALT_TICKS = 120            # after the last death: robots halted
ROUND_END_TICKS = 150           # after the last death: the round ends
EVENT_MAX_AGE = 2               # events older than this many ticks are dropped
MAX_SKIPPED_TURNS = 30          # consecutive skipped turns that disable a robot

# Scoring (RobotStatistics)
SURVIVAL_SCORE = 50.0
LAST_SURVIVOR_BONUS_PER_ROBOT = 10.0
BULLET_KILL_BONUS_FRACTION = 0.20
RAM_KILL_BONUS_FRACTION = 0.30


def normalize(angle: float) -> float:
    """Wrap an angle to [-180, 180), exactly as Robocode's ``Utils.normalRelativeAngleDegrees``
    (so 180 becomes -180: Corners facing south turns left, not right, toward its corner 0)."""
    a = libm.fmod(angle, 360.0)
    if a >= 0.0:
        return a if a < 180.0 else a - 360.0
    return a if a >= -180.0 else a + 360.0


def normalize_absolute(angle: float) -> float:
    """Wrap an angle to [0, 360), exactly as Robocode's ``Utils.normalAbsoluteAngleDegrees``
    (which can give 360.0 for a tiny negative angle)."""
    a = libm.fmod(angle, 360.0)
    return a if a >= 0.0 else a + 360.0


def body_turn_rate(velocity: float) -> float:
    """Maximum body turn per tick at this speed, in radians: 10 - 0.75 |v| degrees, written as
    Robocode's ``RobotPeer.updateHeading`` computes it, (0.4 + 0.6 (1 - |v| / 8)) x 10 degrees,
    so that its doubles are Robocode's."""
    return (0.4 + 0.6 * (1.0 - abs(velocity) / MAX_VELOCITY)) * MAX_TURN_RATE_RAD


def wall_hit_damage(velocity: float) -> float:
    """Damage of a wall hit at this speed (AdvancedRobots only)."""
    return max(abs(velocity) / 2.0 - 1.0, 0.0)


def clamp_power(power: float) -> float:
    return min(max(power, MIN_BULLET_POWER), MAX_BULLET_POWER)


def bullet_damage(power: float) -> float:
    """4p, plus 2(p-1) above power 1."""
    damage = 4.0 * power
    if power > 1.0:
        damage += 2.0 * (power - 1.0)
    return damage


def bullet_hit_bonus(power: float) -> float:
    """Energy returned to the shooter when its bullet hits."""
    return 3.0 * power


def bullet_speed(power: float) -> float:
    """20 - 3p with p clamped to [0.1, 3]."""
    return 20.0 - 3.0 * clamp_power(power)


def gun_heat(power: float) -> float:
    """Gun heat produced by a shot: 1 + p/5."""
    return 1.0 + power / 5.0


def max_stopping_speed(distance: float) -> float:
    """Fastest speed from which a robot can still stop exactly after ``distance`` px."""
    root = libm.sqrt(4.0 * distance + 1.0)
    if root == libm.inf:        # RobotPeer.getMaxVelocity: an endless (or overflowing) move
        return MAX_VELOCITY
    t = max(1, libm.ceil((root - 1.0) / 2.0))
    s = t * (t - 1)
    return 2.0 * (t - 1) + (distance - s) / t


def new_velocity(velocity: float, distance: float, max_velocity: float) -> float:
    """Robocode's velocity rule: next tick's speed from the current speed and distance left."""
    if distance < 0.0:
        return -new_velocity(-velocity, -distance, max_velocity)
    if distance == libm.inf:
        goal = max_velocity
    else:
        goal = min(max_stopping_speed(distance), max_velocity)
    if velocity >= 0.0:
        return max(velocity - DECELERATION, min(goal, velocity + ACCELERATION))
    return max(velocity - ACCELERATION, min(goal, velocity + _max_decel(-velocity)))


def _max_decel(speed: float) -> float:
    """Braking allowance against the wanted direction (brakes by 2, then accelerates by 1)."""
    decel_time = speed / DECELERATION
    accel_time = 1.0 - decel_time
    return min(1.0, decel_time) * DECELERATION + max(0.0, accel_time) * ACCELERATION
