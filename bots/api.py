"""The robot API Robocode users know, in Python style.

A robot's ``run`` is a generator that reads like a Robocode robot::

    class Spinner(Robot):
        def run(self):
            while True:
                yield from self.turn_right(90)
                yield from self.ahead(100)

        def on_scanned_robot(self, e):
            yield from self.fire(1)

Every blocking call (``ahead``, ``turn_gun_left``, ``fire``, ``scan``, ...) is a generator
that costs whole ticks, exactly as in Robocode; use it with ``yield from``. Event handlers may
be plain methods or generators. Handlers run *inside* the blocking call that was waiting, with
Robocode's priorities, so a ``stop()`` in ``on_scanned_robot`` halts an ``ahead()`` in
progress. No threads.

A new robot object is made for every round; state that must last the whole battle (Robocode's
``static`` fields) goes on ``self.battle``, a namespace kept for this robot across rounds.
"""
from __future__ import annotations

import math
import warnings
from sys import _getframe
from types import GeneratorType
from collections.abc import Callable, Iterator     # (not typing's: a sandboxed bot's start would import typing)

from robozoo.arena import rules
from robozoo.arena.commands import Intent
from robozoo.arena.events import (BulletHitBulletEvent, BulletHitEvent, BulletMissedEvent, DeathEvent, Event,
                          HitByBulletEvent, HitRobotEvent, HitWallEvent, RobotDeathEvent,
                          RoundEndedEvent, ScannedRobotEvent, SkippedTurnEvent, WinEvent)
from robozoo.arena.status import RobotStatus

Blocking = Iterator[None]


class Condition:
    """A custom event condition (Robocode's ``Condition``): fires ``on_custom_event`` when true."""

    priority = 80

    def __init__(self, test: Callable[[], bool] | None = None, name: str = "", priority: int = 80):
        self._test = test
        self.name = name
        self.priority = priority

    def test(self) -> bool:
        return bool(self._test()) if self._test else False


class CustomEvent(Event):
    __slots__ = ("condition",)

    def __init__(self, condition: Condition, time: int):
        self.condition = condition
        self.time = time

    @property
    def priority(self) -> int:  # type: ignore[override]
        return self.condition.priority


class EventInterrupted(Exception):
    """Unwinds an interruptible handler so that a newer event of its priority restarts it."""

    def __init__(self, priority: int):
        super().__init__(priority)
        self.priority = priority


HANDLERS: dict[type, str] = {
    ScannedRobotEvent: "on_scanned_robot", HitByBulletEvent: "on_hit_by_bullet",
    HitWallEvent: "on_hit_wall", HitRobotEvent: "on_hit_robot", BulletHitEvent: "on_bullet_hit",
    BulletHitBulletEvent: "on_bullet_hit_bullet", BulletMissedEvent: "on_bullet_missed",
    RobotDeathEvent: "on_robot_death", WinEvent: "on_win", SkippedTurnEvent: "on_skipped_turn",
    RoundEndedEvent: "on_round_ended", DeathEvent: "on_death", CustomEvent: "on_custom_event",
}
_NO_PRIORITY = -(10 ** 9)


class _Blocking:
    """What a blocking call returns: its generator, wrapped so that a call never driven warns.

    ``self.ahead(100)`` without ``yield from`` does nothing (the generator is dropped unstarted);
    that is a silent bug in a bot, so the first such call at each source line warns once, with
    the line. ``yield from``, ``next()`` and ``send()`` work as on the generator itself.
    """

    __slots__ = ("_gen", "_where", "_started")

    def __init__(self, gen: Blocking, where: tuple[str, int, str]):
        self._gen = gen
        self._where = where
        self._started = False

    def __iter__(self) -> Blocking:
        self._started = True
        return self._gen

    def __next__(self):
        self._started = True
        return next(self._gen)

    def send(self, value):
        self._started = True
        return self._gen.send(value)

    def throw(self, *exc):
        return self._gen.throw(*exc)

    def close(self) -> None:
        self._started = True
        self._gen.close()

    def __del__(self) -> None:
        if not self._started:
            _warn_undriven(*self._where)


_WARNED: set[tuple[str, int]] = set()


def _warn_undriven(filename: str, lineno: int, call: str) -> None:
    if (filename, lineno) in _WARNED:
        return
    _WARNED.add((filename, lineno))
    warnings.warn_explicit(f"self.{call}(...) was called without `yield from`, so it did nothing: "
                           f"write `yield from self.{call}(...)`", RuntimeWarning, filename, lineno)


def blocking(fn: Callable[..., Blocking]) -> Callable[..., Blocking]:
    """Mark a generator method as a blocking call (it warns if it is never driven)."""
    name = fn.__name__

    def call(self, *args, **kwargs):
        f = _getframe(1)
        return _Blocking(fn(self, *args, **kwargs), (f.f_code.co_filename, f.f_lineno, name))

    call.__name__, call.__qualname__, call.__doc__ = fn.__name__, fn.__qualname__, fn.__doc__
    call.__wrapped__ = fn   # type: ignore[attr-defined]
    return call


def drivable(value: object) -> bool:
    """A handler's or run()'s return value that is a program to drive (a generator or a blocking call)."""
    return isinstance(value, (GeneratorType, _Blocking))


class _Peer:
    """The engine's side of one robot object for one round: status, commands, event queue.

    It lives outside the user's class (the robot reaches it as ``self._peer``; the driver keeps
    its own reference), so a bot that defines ``_update``, ``_cmd`` or ``_queue`` of its own, or
    overwrites ``self._peer``, can only break itself, never the driver or the engine.
    """

    __slots__ = ("robot", "status", "cmd", "queue", "top_priority", "top_event", "interruptible",
                 "conditions", "stopped", "radar_body_set", "rescan_was", "last_saved")

    def __init__(self, robot: "Robot", status: RobotStatus, interruptible: set[int] | None = None,
                 saved_stop: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)):
        self.robot = robot
        self.status = status
        self.cmd = Intent()
        self.queue: list[Event] = []
        self.top_priority = _NO_PRIORITY
        self.top_event: Event | None = None
        # Robocode's EventManager lives for the whole battle and its reset() keeps these flags, so a
        # robot whose round ended while it was inside scan() called from on_scanned_robot starts the
        # next round with ScannedRobot still interruptible (issue 12; the driver passes one set per
        # battle and settles the flag of a robot that dies in scan())
        self.interruptible: set[int] = set() if interruptible is None else interruptible
        self.conditions: list[Condition] = []
        # Robocode starts every round "stopped" (StandardRobotProxy.initializeRound sets isStopped)
        # but keeps the proxy's saved movement: the first stop() saves nothing and the first
        # resume() restores what the last stop() of the previous round saved (zeros in round 0;
        # the driver passes it on, issue 12)
        self.last_saved = saved_stop
        self.stopped: tuple[float, float, float, float] | None = saved_stop
        self.radar_body_set = False
        self.rescan_was: bool | None = None   # inside scan() called from on_scanned_robot: the flag before it

    def update(self, status: RobotStatus, events: list[Event]) -> None:
        """After a tick: the new status, remaining amounts, and the tick's events."""
        self.status = status
        c = self.cmd
        if type(c) is not Intent:       # the bot replaced its command object: start clean
            c = self.cmd = Intent()
        c.distance = status.distance_remaining
        c.body_turn = status.turn_remaining
        c.gun_turn = status.gun_turn_remaining
        c.radar_turn = status.radar_turn_remaining
        c.fire_power = 0.0
        c.fire_assist_heading = None
        c.scan = False
        if events:
            self.queue.extend(events)

    def main(self) -> Blocking:
        body = self.robot.run()
        if drivable(body):
            yield from body
        while True:                 # run() returned: the robot idles, still handling events
            yield
            if self.queue or self.conditions:
                yield from self.process_events()

    def process_events(self) -> Blocking:
        """Robocode's EventManager.processEvents: dispatch by time, then priority."""
        now = self.status.time
        queue = self.queue
        if queue:
            # EventQueue.clear(now - 2) drops every event of time <= now - 2: only this and the last tick's live
            queue[:] = [e for e in queue if e.critical or e.time > now - rules.EVENT_MAX_AGE]
        for cond in self.conditions:
            if cond.test():
                queue.append(CustomEvent(cond, now))
        robot = self.robot
        while queue:
            queue.sort(key=_event_order)
            event = queue[0]
            priority = event.priority
            if priority < self.top_priority:
                return
            if priority == self.top_priority:
                if priority in self.interruptible:
                    self.interruptible.discard(priority)
                    raise EventInterrupted(priority)
                return
            del queue[0]
            outer_priority, outer_event = self.top_priority, self.top_event
            self.top_priority, self.top_event = priority, event
            try:
                handler = getattr(robot, HANDLERS.get(type(event), "on_event"), None)
                if handler is not None:
                    result = handler(event)
                    if drivable(result):
                        yield from result
                self.interruptible.discard(priority)
            except EventInterrupted as interrupted:
                if interrupted.priority != priority:
                    raise
                self.top_event = None
            finally:
                self.top_priority, self.top_event = outer_priority, outer_event


class Robot:
    """A basic Robocode robot: blocking calls, no wall damage, fire assist from ``on_scanned_robot``."""

    advanced = False
    _peer: _Peer

    # ---------------------------------------------------------------- engine plumbing
    # All of it is on ``self._peer`` (see ``_Peer``); these read-only views stay for bots that read them.
    @property
    def _status(self) -> RobotStatus:
        return self._peer.status

    @property
    def _cmd(self) -> Intent:
        return self._peer.cmd

    # ---------------------------------------------------------------- the robot's program
    def run(self) -> Blocking | None:
        """The robot's main loop; override it. The default does nothing."""
        return None

    # ---------------------------------------------------------------- blocking calls
    @blocking
    def execute(self) -> Blocking:
        """Send this tick's commands and wait one tick (then handle events)."""
        yield from self._tick()

    def _tick(self) -> Blocking:
        # The blocking calls use this, not ``execute``: in Robocode they tick the peer directly,
        # so a subclass's ``execute`` override (RateControlRobot) only runs when the robot calls it.
        yield
        peer = self._peer
        if peer.queue or peer.conditions:    # nothing to dispatch: process_events would do nothing
            yield from peer.process_events()

    @blocking
    def ahead(self, distance: float) -> Blocking:
        """Move ``distance`` px forward (negative: back); returns when the move is done."""
        self._peer.cmd.distance = float(distance)
        yield from self._tick()
        while self._peer.cmd.distance != 0.0:
            yield from self._tick()

    @blocking
    def back(self, distance: float) -> Blocking:
        yield from self.ahead(-distance)

    @blocking
    def turn_right(self, degrees: float) -> Blocking:
        """Turn the body clockwise; returns when the turn is done."""
        self._peer.cmd.body_turn = float(degrees)
        yield from self._tick()
        while self._peer.cmd.body_turn != 0.0:
            yield from self._tick()

    @blocking
    def turn_left(self, degrees: float) -> Blocking:
        yield from self.turn_right(-degrees)

    @blocking
    def turn_gun_right(self, degrees: float) -> Blocking:
        self._peer.cmd.gun_turn = float(degrees)
        yield from self._tick()
        while self._peer.cmd.gun_turn != 0.0:
            yield from self._tick()

    @blocking
    def turn_gun_left(self, degrees: float) -> Blocking:
        yield from self.turn_gun_right(-degrees)

    @blocking
    def turn_radar_right(self, degrees: float) -> Blocking:
        self._peer.cmd.radar_turn = float(degrees)
        yield from self._tick()
        while self._peer.cmd.radar_turn != 0.0:
            yield from self._tick()

    @blocking
    def turn_radar_left(self, degrees: float) -> Blocking:
        yield from self.turn_radar_right(-degrees)

    @blocking
    def fire(self, power: float) -> Blocking:
        """Fire (if the gun is cool) and wait one tick."""
        self.set_fire(power)
        yield from self._tick()

    @blocking
    def scan(self) -> Blocking:
        """Scan this tick even without movement. Inside ``on_scanned_robot`` a new sighting
        restarts the handler from the top."""
        self._peer.cmd.scan = True
        priority = ScannedRobotEvent.priority
        if self._peer.top_priority != priority:       # not inside on_scanned_robot: just a scan
            yield from self._tick()
            return
        was = priority in self._peer.interruptible    # BasicRobotProxy.rescan: interruptible for this tick
        self._peer.interruptible.add(priority)
        self._peer.rescan_was = was     # what the driver restores if the robot dies in this tick
        try:
            yield from self._tick()
        finally:
            self._peer.rescan_was = None
        if not was:
            self._peer.interruptible.discard(priority)

    @blocking
    def stop(self, overwrite: bool = False) -> Blocking:
        """Save and clear all movement and turning, then wait one tick (see ``resume``)."""
        self.set_stop(overwrite)
        yield from self._tick()

    @blocking
    def resume(self) -> Blocking:
        """Restore the movement saved by ``stop`` and wait one tick."""
        self.set_resume()
        yield from self._tick()

    @blocking
    def do_nothing(self) -> Blocking:
        yield from self._tick()

    # ---------------------------------------------------------------- non-blocking settings
    def set_fire(self, power: float) -> None:
        power = float(power)
        if not math.isfinite(power) or self._peer.status.gun_heat > 0.0 or self._peer.status.energy <= 0.0:
            return
        c = self._peer.cmd
        c.fire_power = power
        event, status = self._peer.top_event, self._peer.status
        if (not self.advanced and isinstance(event, ScannedRobotEvent) and event.time == status.time
                and status.gun_heading == status.radar_heading):
            c.fire_assist_heading = rules.normalize_absolute(status.heading + event.bearing)

    def set_stop(self, overwrite: bool = False) -> None:
        c = self._peer.cmd
        if self._peer.stopped is None or overwrite:
            self._peer.stopped = self._peer.last_saved = (c.distance, c.body_turn, c.gun_turn, c.radar_turn)
        c.distance = c.body_turn = c.gun_turn = c.radar_turn = 0.0

    def set_resume(self) -> None:
        if self._peer.stopped is not None:
            c = self._peer.cmd
            c.distance, c.body_turn, c.gun_turn, c.radar_turn = self._peer.stopped
            self._peer.stopped = None

    def set_adjust_gun_for_robot_turn(self, adjust: bool) -> None:
        self._peer.cmd.adjust_gun_for_body = bool(adjust)

    def set_adjust_radar_for_robot_turn(self, adjust: bool) -> None:
        self._peer.cmd.adjust_radar_for_body = bool(adjust)
        self._peer.radar_body_set = True

    def set_adjust_radar_for_gun_turn(self, adjust: bool) -> None:
        self._peer.cmd.adjust_radar_for_gun = bool(adjust)
        if not self._peer.radar_body_set:
            self._peer.cmd.adjust_radar_for_body = bool(adjust)

    # ---------------------------------------------------------------- status
    @property
    def status(self) -> RobotStatus:
        """This tick's ``RobotStatus`` (Robocode's ``StatusEvent.getStatus()``): every getter below
        in one read-only snapshot, as the engine reported it at the start of the tick (so its
        ``distance_remaining`` and the other remaining amounts do not yet reflect commands set
        this tick; the properties of the same names do)."""
        return self._peer.status

    @property
    def name(self) -> str:
        return self._peer.status.name

    @property
    def x(self) -> float:
        return self._peer.status.x

    @property
    def y(self) -> float:
        return self._peer.status.y

    @property
    def heading(self) -> float:
        return self._peer.status.heading

    @property
    def gun_heading(self) -> float:
        return self._peer.status.gun_heading

    @property
    def radar_heading(self) -> float:
        return self._peer.status.radar_heading

    @property
    def velocity(self) -> float:
        return self._peer.status.velocity

    @property
    def energy(self) -> float:
        return self._peer.status.energy

    @property
    def gun_heat(self) -> float:
        return self._peer.status.gun_heat

    @property
    def others(self) -> int:
        return self._peer.status.others

    @property
    def time(self) -> int:
        return self._peer.status.time

    @property
    def round_num(self) -> int:
        return self._peer.status.round_num

    @property
    def num_rounds(self) -> int:
        return self._peer.status.num_rounds

    @property
    def battlefield_width(self) -> float:
        return self._peer.status.battlefield_width

    @property
    def battlefield_height(self) -> float:
        return self._peer.status.battlefield_height

    @property
    def gun_cooling_rate(self) -> float:
        return self._peer.status.gun_cooling_rate

    @property
    def distance_remaining(self) -> float:
        return self._peer.cmd.distance

    @property
    def turn_remaining(self) -> float:
        return self._peer.cmd.body_turn

    @property
    def gun_turn_remaining(self) -> float:
        return self._peer.cmd.gun_turn

    @property
    def radar_turn_remaining(self) -> float:
        return self._peer.cmd.radar_turn


class AdvancedRobot(Robot):
    """Robocode's AdvancedRobot: non-blocking ``set_*`` calls sent by ``execute``; takes wall damage."""

    advanced = True

    def set_ahead(self, distance: float) -> None:
        self._peer.cmd.distance = float(distance)

    def set_back(self, distance: float) -> None:
        self._peer.cmd.distance = -float(distance)

    def set_turn_right(self, degrees: float) -> None:
        self._peer.cmd.body_turn = float(degrees)

    def set_turn_left(self, degrees: float) -> None:
        self._peer.cmd.body_turn = -float(degrees)

    def set_turn_gun_right(self, degrees: float) -> None:
        self._peer.cmd.gun_turn = float(degrees)

    def set_turn_gun_left(self, degrees: float) -> None:
        self._peer.cmd.gun_turn = -float(degrees)

    def set_turn_radar_right(self, degrees: float) -> None:
        self._peer.cmd.radar_turn = float(degrees)

    def set_turn_radar_left(self, degrees: float) -> None:
        self._peer.cmd.radar_turn = -float(degrees)

    def set_max_velocity(self, velocity: float) -> None:
        self._peer.cmd.max_velocity = min(abs(float(velocity)), rules.MAX_VELOCITY)

    def set_max_turn_rate(self, degrees: float) -> None:
        self._peer.cmd.max_turn_rate = min(abs(float(degrees)), rules.MAX_TURN_RATE)

    def set_scan(self) -> None:
        self._peer.cmd.scan = True

    def add_custom_event(self, condition: Condition) -> None:
        self._peer.conditions.append(condition)

    def remove_custom_event(self, condition: Condition) -> None:
        self._peer.conditions.remove(condition)

    @blocking
    def wait_for(self, condition: Condition | Callable[[], bool]) -> Blocking:
        """Tick (at least once) until the condition holds."""
        test = condition.test if isinstance(condition, Condition) else condition
        yield from self._tick()
        while not test():
            yield from self._tick()


def _event_order(e: Event) -> tuple[int, int]:
    return (e.time, -e.priority)
