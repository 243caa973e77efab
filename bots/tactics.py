"""The ``tactics`` action set: each action is a short blocking macro of Robocode commands.

It is played by the ``dqn`` bot (``robozoo.agents.dqn.bot``) and by the Gymnasium env's learner
(``robozoo.bots.envs``), so it lives here, below both.

Beyond the paper. The paper's 5 actions (10 deg turns, 5 px steps, fire 1) cannot dodge or lead a
moving robot, so even a perfect policy on them loses to Walls, Tracker, SpinBot and RamFire (see
``leaderboards/dqn/diagnosis.md``). Here the network and its input stay the same (4 stacked
80x80 frames of the agent's knowledge), but each decision picks one of ``TACTICS_ACTIONS``, which
runs for ``MACRO_TICKS`` ticks and completes before the next decision:

each action is a movement and a bullet power, ``<move>_fire<p>``:

* moves: ``strafe_cw`` / ``strafe_ccw`` drive perpendicular to the rival (orbit it) at full speed,
  steering toward ``STRAFE_DISTANCE`` and away from walls; ``advance`` / ``retreat`` close in
  (slightly off the straight line) / back away, sliding along walls;
* powers 1 and 3: while it moves, the macro fires one bullet of that power as soon as the gun is
  cool and on the linear-lead point (the rival's last scanned heading and velocity, bullet speed
  20 - 3p).

Every action shoots, so no choice leaves the gun idle: the network decides how to move (dodge,
close in, back off) and how hard to shoot (power 3 hits harder, power 1 flies faster, costs less
and cools sooner). An earlier 7-action version with separate ``fire_1/2/3`` actions learned, on a
short budget, to retreat without firing and lost to Corners (see ``leaderboards/dqn/tactics.md``).

On every tick of every action the radar holds the rival (narrow lock, a full sweep when it is
lost) and the gun, free of the body, tracks the lead point, so scans stay fresh and even a random
choice among the tactics moves and shoots sensibly. The movement and aim are the community bots'
helpers (``robozoo.bots.community.common.CommunityBot``), reused here on a small adapter
(``Tactician``) because the robots that play the tactics are plain robots.
"""
from __future__ import annotations

from robozoo.arena import rules
from robozoo.bots.actions import LEAD, MACRO_TICKS, STRAFE_DISTANCE, STRAFE_GAIN, TACTICS_ACTIONS
from robozoo.bots.api import AdvancedRobot
from robozoo.bots.community.common import CommunityBot, Enemy


class Tactician:
    """Movement, aim and radar lock for one robot and one round (the community helpers' host).

    Attributes it lacks (status, ``_cmd``, ``set_fire``) come from the robot it drives; the
    ``set_*`` calls of an AdvancedRobot write the robot's own command of the tick."""

    # the community bots' helpers, reused as methods of this adapter
    aim_point = CommunityBot.aim_point
    aim_gun = CommunityBot.aim_gun
    aim_and_fire = CommunityBot.aim_and_fire
    _safe = CommunityBot._safe
    smooth = CommunityBot.smooth
    drive = CommunityBot.drive
    orbit = CommunityBot.orbit
    advance = CommunityBot.advance
    retreat = CommunityBot.retreat
    track = CommunityBot.on_scanned_robot
    set_ahead = AdvancedRobot.set_ahead
    set_back = AdvancedRobot.set_back
    set_turn_right = AdvancedRobot.set_turn_right
    set_turn_gun_right = AdvancedRobot.set_turn_gun_right
    set_turn_radar_right = AdvancedRobot.set_turn_radar_right
    set_max_velocity = AdvancedRobot.set_max_velocity

    def __init__(self, robot) -> None:
        self.robot = robot
        self.enemy = Enemy()
        self.move_dir = 1
        self.movement = "strafe_cw"
        self._dealt_since_scan = 0.0

    def __getattr__(self, name: str):
        return getattr(self.robot, name)

    def lock_radar(self) -> bool:
        """Keep the radar on the rival; True when its last scan is fresh enough to act on."""
        en = self.enemy
        if en.time < 0 or self.time - en.time > 2:
            self.set_turn_radar_right(360.0)
            return False
        turn = rules.normalize(en.abs_bearing - self.radar_heading)
        self.set_turn_radar_right(turn * 2.0 if turn else 1.0)   # overshoot keeps the lock
        return True

    def move(self) -> None:
        if self.movement == "advance":
            self.advance()
        elif self.movement == "retreat":
            self.retreat()
        else:
            self.orbit(STRAFE_DISTANCE, STRAFE_GAIN)


def setup(robot) -> None:
    """Per-round setup: gun and radar free of the body, and the Tactician fed by the scans."""
    robot.set_adjust_gun_for_robot_turn(True)
    robot.set_adjust_radar_for_gun_turn(True)
    tact = Tactician(robot)
    robot._tactician = tact
    know = getattr(robot, "on_scanned_robot", None)   # e.g. the dqn bot's knowledge (what its frames show)

    def on_scanned_robot(e) -> None:
        if know is not None:
            know(e)
        tact.track(e)

    def on_hit_wall(e) -> None:
        tact.move_dir = -tact.move_dir

    # instance attributes: the event dispatch looks handlers up on the robot by name
    robot.on_scanned_robot = on_scanned_robot
    robot.on_hit_wall = on_hit_wall


def do(robot, name: str):
    """Run tactic ``name`` for ``MACRO_TICKS`` ticks (a blocking call)."""
    tact: Tactician | None = getattr(robot, "_tactician", None)
    if tact is None:
        setup(robot)
        tact = robot._tactician
    if name not in TACTICS_ACTIONS:
        raise ValueError(f"unknown DQN action {name!r}")
    move, _, fire = name.rpartition("_fire")
    power = float(fire)
    tact.movement = move
    if move == "strafe_cw":
        tact.move_dir = 1
    elif move == "strafe_ccw":
        tact.move_dir = -1
    for _ in range(MACRO_TICKS):
        if tact.lock_radar():
            tact.move()
            if not power:
                tact.aim_gun(1.0, LEAD)
            elif tact.aim_and_fire(power, LEAD):
                power = 0.0
        yield from robot.execute()
        if getattr(robot, "finished", False):
            return
