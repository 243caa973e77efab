"""What the arena needs from whatever plays a robot: the controller protocol.

The engine defines it and knows robots only through it. ``robozoo.bots.driver.BotDriver`` (the in-process
bot API) implements it; so can a subprocess sandbox, a JSON-lines program, a bridge to another
engine, or a learning agent.
"""
from __future__ import annotations

from typing import Protocol, Sequence

from robozoo.arena.commands import Intent
from robozoo.arena.events import Event, RoundEndedEvent
from robozoo.arena.status import RobotStatus


class Controller(Protocol):
    """Turns one robot's status and events into its next intent, tick by tick."""

    crashed: bool           # set once the robot is disabled for the round (it raised, hung, ...)
    error: str | None       # why, in one line

    def start_round(self, status: RobotStatus) -> Intent | None:
        """A new round: return the first tick's commands."""

    def step(self, status: RobotStatus, events: Sequence[Event]) -> Intent | None:
        """One tick's status and events in; the next tick's commands out (None: no command)."""

    def died(self, status: RobotStatus, events: Sequence[Event]) -> None:
        """The robot died this tick (its DeathEvent is among ``events``)."""

    def end_round(self, event: RoundEndedEvent) -> None:
        """The round is over."""
