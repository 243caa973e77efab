"""Drives one plugin bot through a battle: status and events in, one ``Intent`` per tick out.

Everything the bot's code does runs inside a guard: any exception, ``BaseException`` included
(``SystemExit``, ``KeyboardInterrupt``, ``GeneratorExit``, the tick guard's timeout), disables
the bot for the round, as a crash does in Robocode, and never reaches the engine. The driver
talks to the bot through its own ``_Peer`` object, not through methods the bot could override.
"""
from __future__ import annotations

from types import SimpleNamespace

from robozoo.arena.commands import Intent
from robozoo.arena.events import DeathEvent, Event, RoundEndedEvent, ScannedRobotEvent
from robozoo.arena.status import RobotStatus
from robozoo.bots.api import Robot, _Peer, drivable
from robozoo.bots.console import BotConsole, crash_report, where

_IDLE = Intent()


def describe(exc: BaseException) -> str:
    """One line for a bot's fault: ``Type: message`` (the message cut short)."""
    try:
        text = str(exc)
    except BaseException:  # a hostile __str__
        text = "?"
    line = text.strip().splitlines()[0] if text.strip() else ""
    name = getattr(type(exc), "__name__", "Exception")
    return f"{name}: {line[:200]}".rstrip(": ")


class BotDriver:
    """Runs a bot's generator program one tick at a time.

    A fresh bot object is built each round; ``battle`` (the bot's ``self.battle``) lives for the
    whole battle.
    """

    def __init__(self, bot_cls: type[Robot], name: str):
        self.bot_cls = bot_cls
        self.name = name
        self.advanced = bool(getattr(bot_cls, "advanced", False))
        self.battle = SimpleNamespace()
        self.interruptible: set[int] = set()    # the peer's interruptible flags outlive a round, as in Robocode
        self.saved_stop = (0.0, 0.0, 0.0, 0.0)  # ... and so does the movement its last stop() saved
        self.bot: Robot | None = None
        self.peer: _Peer | None = None
        self.crashed = False
        self.error: str | None = None
        self.console = BotConsole()     # the battle's prints, warnings and tracebacks (robozoo.bots.console)
        self.errors: list[str] = []     # one line per crash: "ValueError: bad (at mybot.py:42)"
        self._program = None

    def start_round(self, status: RobotStatus) -> Intent:
        """Build this round's bot and run its code up to its first tick."""
        if self.peer is not None:
            self.saved_stop = self.peer.last_saved
        self._close()
        self.crashed = False
        self.error = None
        self.bot = self.peer = None
        try:
            bot = self.bot_cls()
            peer = _Peer(bot, status, self.interruptible, self.saved_stop)
            object.__setattr__(bot, "_peer", peer)
            object.__setattr__(bot, "battle", self.battle)
            self.bot, self.peer = bot, peer
            self._program = peer.main()
        except BaseException as exc:  # a broken constructor disables the robot, like a crash
            return self._crash(exc)
        return self._advance()

    def step(self, status: RobotStatus, events: list[Event]) -> Intent:
        """Deliver one tick's status and events; return the next tick's commands."""
        if self.crashed or self.peer is None:
            return _IDLE
        try:
            self.peer.update(status, events)
        except BaseException as exc:
            return self._crash(exc)
        return self._advance()

    def died(self, status: RobotStatus, events: list[Event]) -> None:
        """The robot died this tick: deliver ``on_death`` and end its program."""
        if self.crashed or self.peer is None:
            self._close()
            return
        if self.peer.rescan_was is False:
            # Robocode: the scan() a robot dies in still returns and restores the flag (the next
            # blocking call throws); only a round that ends inside scan() leaves it set (issue 12)
            self.peer.interruptible.discard(ScannedRobotEvent.priority)
        try:
            self.peer.update(status, [])
        except BaseException as exc:
            self._crash(exc)
            return
        for e in events:
            if isinstance(e, DeathEvent):
                self._call("on_death", e)
        self._close()

    def end_round(self, event: RoundEndedEvent) -> None:
        if self.peer is not None and not self.crashed:
            self._call("on_round_ended", event)
        self._close()

    def _advance(self) -> Intent:
        try:
            next(self._program)
        except BaseException as exc:
            return self._crash(exc)
        cmd = self.peer.cmd
        return cmd if type(cmd) is Intent else _IDLE

    def _call(self, handler: str, event: Event) -> None:
        try:
            fn = getattr(self.bot, handler, None)
            if fn is None:
                return
            result = fn(event)
            if drivable(result):   # blocking calls after death/round end: no ticks left
                close = getattr(result, "close", None)
                if close is not None:
                    close()
        except BaseException as exc:
            self._crash(exc)

    def _crash(self, exc: BaseException) -> Intent:
        self.crashed = True
        self.error = describe(exc)
        try:
            self.console.write(crash_report(exc))
            at = where(exc)
            self.errors.append(f"{self.error} (at {at})" if at else self.error)
        except BaseException:  # a hostile exception's __str__ or traceback: the crash still counts
            self.errors.append(self.error)
        self._close()
        return _IDLE

    def _close(self) -> None:
        program, self._program = self._program, None
        if program is not None:
            try:
                program.close()    # runs the bot's finally blocks: guarded like any bot code
            except BaseException:
                pass
