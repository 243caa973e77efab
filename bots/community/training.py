"""Pieces the three community trainers share: opponents, battle scoring, progress, learning curves."""
from __future__ import annotations

import argparse
import csv
from pathlib import Path
from typing import Iterable, Sequence

from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

from robozoo.arena.results import BattleResult
from robozoo.bots.registry import BotError, resolve
from robozoo.arena.settings import runs_dir
from robozoo.bots.table import SAMPLE_BOTS

STANDARD_BOTS = SAMPLE_BOTS
CURVE_DIR = runs_dir("community")              # outputs go under runs/, never into the curated reports


class TrainError(Exception):
    """Bad training input; the message is one line naming the problem and the fix."""


def add_common_flags(p: argparse.ArgumentParser, bot: str, out_default: Path) -> None:
    """Flags every community trainer has."""
    g = p.add_argument_group("common")
    g.add_argument("--opponents", default=",".join(STANDARD_BOTS),
                   help="comma-separated opponents, trained against in turn")
    g.add_argument("--seed", type=int, default=1, help="seed of the battles and of the learner")
    g.add_argument("--out", type=Path, default=out_default, help="parameter file to write")
    g.add_argument("--curve-dir", type=Path, default=CURVE_DIR,
                   help=f"where {bot}-curve.csv and {bot}-curve.png go")
    g.add_argument("--resume", action="store_true", help="start from the parameters in --out")
    g.add_argument("--no-progress", action="store_true", help="no progress bar (for logs and tests)")


def parse_opponents(text: str) -> list[str]:
    """Opponent names, each checked against the registry."""
    names = [n.strip().lower() for n in text.split(",") if n.strip()]
    if not names:
        raise TrainError("--opponents is empty: give bot names, e.g. --opponents walls,corners")
    for n in names:
        try:
            resolve(n)
        except BotError as exc:
            raise TrainError(str(exc)) from None
    return names


def check_positive(**values: float) -> None:
    for name, v in values.items():
        if v <= 0:
            raise TrainError(f"--{name.replace('_', '-')} must be positive (got {v})")


def score_share(result: BattleResult, me: str) -> tuple[float, float, int]:
    """(my share of the battle's total score, my score, rounds I won) for robot ``me``."""
    return result.score_share(me), result.totals[me].total, result.round_wins(me)


def progress(disabled: bool) -> Progress:
    return Progress(TextColumn("[bold]{task.description}"), BarColumn(), MofNCompleteColumn(),
                    TextColumn("{task.fields[info]}"), TimeElapsedColumn(), TimeRemainingColumn(),
                    disable=disabled)


class Curve:
    """A learning curve: rows appended to a CSV, drawn to a PNG at the end."""

    def __init__(self, curve_dir: Path, bot: str, fields: Sequence[str]):
        curve_dir.mkdir(parents=True, exist_ok=True)
        self.csv_path = curve_dir / f"{bot}-curve.csv"
        self.png_path = curve_dir / f"{bot}-curve.png"
        self.bot = bot
        self.fields = list(fields)
        self.rows: list[dict] = []
        with self.csv_path.open("w", newline="") as f:
            csv.DictWriter(f, self.fields).writeheader()

    def add(self, **row) -> None:
        row = {k: (round(v, 5) if isinstance(v, float) else v) for k, v in row.items()}
        self.rows.append(row)
        with self.csv_path.open("a", newline="") as f:
            csv.DictWriter(f, self.fields).writerow(row)

    def plot(self, x: str, ys: Iterable[str], title: str, smooth: int = 1, ylabel: str = "") -> Path:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(7, 4))
        xs = [r[x] for r in self.rows]
        for y in ys:
            vals = [float(r[y]) for r in self.rows]
            if smooth > 1:
                vals = [sum(vals[max(0, i - smooth + 1):i + 1]) / len(vals[max(0, i - smooth + 1):i + 1])
                        for i in range(len(vals))]
            ax.plot(xs, vals, label=y if smooth <= 1 else f"{y} (mean of {smooth})")
        ax.set_xlabel(x)
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.grid(alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(self.png_path, dpi=100)
        plt.close(fig)
        return self.png_path


def run_trainer(bot: str, build_parser, train, argv: list[str] | None) -> int:
    """The shared ``main`` of the trainers: parse, train, report one line; exit code 2 on bad input."""
    import sys
    a = build_parser().parse_args(sys.argv[1:] if argv is None else argv)
    try:
        train(a)
    except (TrainError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {a.out} and {a.curve_dir / f'{bot}-curve.csv'}, {a.curve_dir / f'{bot}-curve.png'}")
    return 0
