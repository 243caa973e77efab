"""The rich views: a live progress line while battles run, the leaderboards at the end."""
from __future__ import annotations

import time

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, ProgressColumn, TextColumn, \
    TimeElapsedColumn, TimeRemainingColumn
from rich.table import Table
from rich.text import Text

from robozoo.tournament import tables


def wide_console(stderr: bool = False) -> Console:
    """A console that does not squeeze tables to 80 columns when the output is a file or a pipe."""
    c = Console(stderr=stderr)
    return c if c.is_terminal else Console(stderr=stderr, width=200)


class RoundsPerSecond(ProgressColumn):
    """Rounds played per second of wall time since the view started."""

    def __init__(self, view: "LiveView"):
        super().__init__()
        self.view = view

    def render(self, task) -> Text:
        elapsed = max(1e-9, time.perf_counter() - self.view.t0)
        return Text(f"{self.view.rounds_done / elapsed:6.1f} rounds/s", style="cyan")


class LiveView:
    """Progress of a tournament: battles done of total, rounds/s, ETA, and a line per problem."""

    def __init__(self, total: int, done: int, rounds_per_battle: int, console: Console | None = None,
                 enabled: bool = True):
        self.console = console or Console(stderr=True)
        self.rounds_per_battle = rounds_per_battle
        self.rounds_done = 0
        self.t0 = time.perf_counter()
        self.enabled = enabled
        self.progress = Progress(
            TextColumn("[bold]battles"), BarColumn(), MofNCompleteColumn(), RoundsPerSecond(self),
            TextColumn("elapsed"), TimeElapsedColumn(), TextColumn("ETA"), TimeRemainingColumn(),
            console=self.console, disable=not enabled, transient=False)
        self.task = self.progress.add_task("battles", total=total, completed=done)

    def __enter__(self) -> "LiveView":
        self.progress.start()
        return self

    def __exit__(self, *exc) -> None:
        self.progress.stop()

    def battle_done(self, rounds: int) -> None:
        self.rounds_done += rounds
        self.progress.advance(self.task)

    def note(self, line: str) -> None:
        """One line about a problem (a failed battle, a skipped plugin), above the progress bar."""
        self.console.print(line, style="yellow", markup=False, highlight=False, soft_wrap=True)


def robocode_table(lb: tables.Leaderboard, title: str | None = None) -> Table:
    t = Table(title=title or f"Robocode results ({lb.mode}, {lb.rounds} rounds a battle)")
    for i, h in enumerate(tables.ROBOCODE_HEADER):
        t.add_column(h, justify="left" if i < 2 else "right")
    for row in tables.robocode_rows(lb):
        t.add_row(*row)
    return t


def rumble_table(lb: tables.Leaderboard) -> Table:
    t = Table(title=tables.rumble_title(lb))
    for i, h in enumerate(tables.rumble_header(lb)):
        t.add_column(h, justify="left" if i < 2 else "right")
    for row in tables.rumble_rows(lb):
        t.add_row(*row)
    return t


def show(lb: tables.Leaderboard, console: Console | None = None) -> None:
    """Print both leaderboards (and any failed battles)."""
    console = console or wide_console()
    console.print(robocode_table(lb))
    console.print(rumble_table(lb))
    for f in lb.failed_battles:
        console.print(f"battle {f['index']} ({' vs '.join(f['bots'])}) was not scored: {f['error']}",
                      style="yellow", markup=False)
