"""Drives one plugin bot through a battle: status and events in, one ``Intent`` per tick out."""
from __future__ import annotations

from types import GeneratorType, SimpleNamespace

from arena.commands import Intent
from arena.events import DeathEvent, Event, RoundEndedEvent
from arena.status import RobotStatus
from bots.api import Robot

_IDLE = Intent()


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
        self.bot: Robot | None = None
        self.crashed = False
        self.error: str | None = None
        self._program = None

    def start_round(self, status: RobotStatus) -> Intent:
        """Build this round's bot and run its code up to its first tick."""
        self.crashed = False
        self.error = None
        try:
            self.bot = self.bot_cls()
            self.bot._attach(status, self.battle)
            self._program = self.bot._main()
        except Exception as exc:  # a broken constructor disables the robot, like a crash
            return self._crash(exc)
        return self._advance()

    def step(self, status: RobotStatus, events: list[Event]) -> Intent:
        """Deliver one tick's status and events; return the next tick's commands."""
        if self.crashed:
            return _IDLE
        self.bot._update(status, events)
        return self._advance()

    def died(self, status: RobotStatus, events: list[Event]) -> None:
        """The robot died this tick: deliver ``on_death`` and end its program."""
        if self.crashed or self.bot is None:
            return
        self.bot._update(status, [])
        for e in events:
            if isinstance(e, DeathEvent):
                self._call("on_death", e)
        self._close()

    def end_round(self, event: RoundEndedEvent) -> None:
        if self.bot is not None and not self.crashed:
            self._call("on_round_ended", event)
        self._close()

    def _advance(self) -> Intent:
        try:
            next(self._program)
        except Exception as exc:
            return self._crash(exc)
        return self.bot._cmd

    def _call(self, handler: str, event: Event) -> None:
        fn = getattr(self.bot, handler, None)
        if fn is None:
            return
        try:
            result = fn(event)
            if isinstance(result, GeneratorType):   # blocking calls after death/round end: no ticks left
                result.close()
        except Exception as exc:
            self._crash(exc)

    def _crash(self, exc: BaseException) -> Intent:
        self.crashed = True
        self.error = f"{type(exc).__name__}: {exc}"
        self._close()
        return _IDLE

    def _close(self) -> None:
        if self._program is not None:
            try:
                self._program.close()
            except Exception:
                pass
            self._program = None
