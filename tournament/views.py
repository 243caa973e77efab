"""The rich views: a live progress line while battles run, the leaderboards at the end."""
from __future__ import annotations

import time

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, ProgressColumn, TextColumn, \
    TimeElapsedColumn, TimeRemainingColumn
from rich.table import Table
from rich.text import Text

from robozoo.tournament import tables


def plain(text: object) -> str:
    """Text made by a bot or a user (a name, an error) as it may reach a terminal: control
    characters (ESC sequences included) become ``?``, so nothing can retitle, recolour or write to
    the clipboard of the operator's terminal."""
    return "".join(ch if ch.isprintable() else "?" for ch in str(text))


def plain_lines(text: object) -> str:
    """``plain`` for text of many lines (a bot's console): newlines and tabs stay."""
    return "\n".join(plain(line.replace("\t", "    ")) for line in str(text).split("\n"))


def console_text(name: str, entry: dict, labels: list[str] | None = None) -> str:
    """One battle's console of one bot, as ``tournament show --log`` and ``--verbose`` print it."""
    against = f" ({' vs '.join(labels)})" if labels else ""
    head = f"--- {plain(name)}, battle {entry['battle']}{against}"
    errors = "".join(f"\n  crashed: {plain(e)}" for e in entry.get("errors", []))
    log = plain_lines(entry.get("log", "")).rstrip("\n")
    return head + errors + (("\n" + log) if log else "")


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
        self.console.print(plain_lines(line), style="yellow", markup=False, highlight=False, soft_wrap=True)


# Short headers for a narrow terminal, with the legend printed under the table; the first three
# columns of each table are never dropped, the others go last-listed first when even the short
# headers do not fit (``--wide`` shows every column with its full header).
ROBOCODE_SHORT = {"Total Score": "Total", "Survival": "Surv", "Surv Bonus": "SurvB", "Bullet Dmg": "BDmg",
                  "Bullet Bonus": "BBon", "Ram Dmg*2": "Ram", "Ram Bonus": "RBon", "1sts": "1st",
                  "2nds": "2nd", "3rds": "3rd", "crashes": "Crash", "skipped_turns": "Skip"}
ROBOCODE_DROP = ("skipped_turns", "3rds", "2nds", "Ram Bonus", "Bullet Bonus", "Surv Bonus", "crashes",
                 "Ram Dmg*2", "1sts", "Survival", "Bullet Dmg")
RUMBLE_SHORT = {"Survival %": "Surv%", "Rating ± 2 RD": "Rating", "Pairings": "Pairs"}
RUMBLE_DROP = ("Pairings", "Vote", "ANPP", "Survival %", "PWIN", "Rating ± 2 RD")


def _width(header: list[str], rows: list[list[str]]) -> int:
    """The table's width when no cell is squeezed (rich's box: one bar and two spaces a column)."""
    cells = [max([len(h)] + [len(r[i]) for r in rows]) for i, h in enumerate(header)]
    return sum(c + 3 for c in cells) + 1


def fit(header: list[str], rows: list[list[str]], width: int | None, short: dict, drop: tuple,
        ci_cells: bool = False) -> tuple[list[str], list[list[str]], list[str]]:
    """The columns that fit in ``width`` (None: all, full headers): (header, rows, legend lines)."""
    if width is None or _width(header, rows) <= width:
        return header, rows, []
    keep = list(range(len(header)))
    if ci_cells:                   # "0.61 [0.55, 0.67]" -> "0.61±0.06": the interval as a half-width
        rows = [[_plus_minus(c) if i > 1 else c for i, c in enumerate(r)] for r in rows]
        header = [h.replace(" [95% CI]", "±") for h in header]
    base = [h.rstrip("±") for h in header]
    names = [short.get(b, b) + ("±" if h.endswith("±") else "") for b, h in zip(base, header)]
    hidden = []
    for name in drop:
        cols = [i for i in keep if base[i] == name]
        if _width([names[i] for i in keep], [[r[i] for i in keep] for r in rows]) <= width or not cols:
            continue
        keep.remove(cols[0])
        hidden.append(name)
    legend = [f"{names[i]} = {base[i]}" for i in keep if names[i].rstrip("±") != base[i]]
    lines = ["; ".join(legend)] if legend else []
    if ci_cells:
        lines.append("± = half-width of the 95% CI over battles")
    if hidden:
        lines.append(f"hidden to fit {width} columns: {', '.join(hidden)} (use --wide for every column)")
    return [names[i] for i in keep], [[r[i] for i in keep] for r in rows], lines


def _plus_minus(cell: str) -> str:
    if " [" not in cell:
        return cell
    value, _, rest = cell.partition(" [")
    lo, _, hi = rest.rstrip("]").partition(", ")
    try:
        return f"{value}±{(float(hi) - float(lo)) / 2:.2f}"
    except ValueError:
        return cell


def _table(title: str, header: list[str], rows: list[list[str]], legend: list[str]) -> Table:
    t = Table(title=title, caption="\n".join(legend) or None, caption_justify="left")
    for i, h in enumerate(header):
        # names fold rather than being cut; numbers are never squeezed
        t.add_column(h, justify="left" if i < 2 else "right", overflow="fold", no_wrap=i != 1,
                     min_width=max([len(h)] + [len(r[i]) for r in rows]) if i != 1 else None)
    for row in rows:
        t.add_row(*row)
    return t


def robocode_table(lb: tables.Leaderboard, title: str | None = None, width: int | None = None) -> Table:
    """Robocode's results table; at ``width`` columns, the columns that fit (None: every column)."""
    header, rows, legend = fit(list(tables.ROBOCODE_HEADER), tables.robocode_rows(lb), width,
                               ROBOCODE_SHORT, ROBOCODE_DROP)
    return _table(title or f"Robocode results ({lb.mode}, {lb.rounds} rounds a battle)", header, rows, legend)


def rumble_table(lb: tables.Leaderboard, width: int | None = None) -> Table:
    """The RoboRumble view; at ``width`` columns, the columns that fit (None: every column)."""
    header, rows, legend = fit(list(tables.rumble_header(lb)), tables.rumble_rows(lb), width,
                               RUMBLE_SHORT, RUMBLE_DROP, ci_cells=tables.has_intervals(lb))
    return _table(tables.rumble_title(lb), header, rows, legend)


def show(lb: tables.Leaderboard, console: Console | None = None, wide: bool = False) -> None:
    """Print both leaderboards (and any failed battles), fitted to the console's width unless ``wide``."""
    console = console or wide_console()
    width = None if wide else console.width
    for table in (robocode_table(lb, width=width), rumble_table(lb, width=width)):
        if wide:                         # as wide as the table needs, however narrow the terminal
            saved = console.width
            console.width = max(saved, _natural(table))
            console.print(table)
            console.width = saved
        else:
            console.print(table)
    for f in lb.failed_battles:
        console.print(f"battle {f['index']} ({' vs '.join(f['bots'])}) was not scored: {f['error']}",
                      style="yellow", markup=False)


def _natural(table: Table) -> int:
    header = [str(c.header) for c in table.columns]
    rows = [[str(c) for c in col._cells] for col in table.columns]
    return _width(header, [list(r) for r in zip(*rows)]) if rows and rows[0] else 80
