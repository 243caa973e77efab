"""The paper's Fig. 11 analysis for robozoo: learned bots against the standard robots.

    python -m tools.community_report                      # writes leaderboards/community.md
    python -m tools.community_report --battles 3 --rounds 10 --out /tmp/community.md

Three measurements, all real battles:
  1. Fig. 11: each learned bot (dqn, qbot, net, bl4ck) against Walls, Corners, Tracker, SpinBot
     and RamFire, --battles battles of --rounds rounds each (seeds seed*1000+j, the same for
     every learned bot): mean battle score and round win rate with 95% intervals.
  2. Round robin among the learned bots, same battles and statistics.
  3. Against every standard bot, --check-battles battles each: how many it beats (a battle is
     won by the higher total score).
The dqn bot is included when its checkpoint exists; otherwise the report says it was left out.
"""
from __future__ import annotations

import argparse
import atexit
import csv
import hashlib
import itertools
import math
import os
import shlex
import shutil
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

from robozoo.arena.settings import DEFAULT
from tools.paths import curated
from robozoo.bots.battle import run_battle
from robozoo.bots.community.training import STANDARD_BOTS, TrainError, parse_opponents, progress
from robozoo.tournament.stats import mean_ci95

FIG11_OPPONENTS = ("walls", "corners", "tracker", "spinbot", "ramfire")
LEARNED = ("dqn", "qbot", "net", "bl4ck")


@dataclass
class Pairing:
    """Battles of ``bot`` against ``opponent``, seen from ``bot``."""
    bot: str
    opponent: str
    scores: list[float] = field(default_factory=list)
    opponent_scores: list[float] = field(default_factory=list)
    round_wins: int = 0
    rounds: int = 0
    battle_wins: int = 0

    def add(self, result) -> None:
        me, other = result.names
        totals = result.totals
        self.scores.append(totals[me].total)
        self.opponent_scores.append(totals[other].total)
        self.round_wins += result.round_wins(me)
        self.rounds += len(result.rounds)
        self.battle_wins += result.won(me)

    @property
    def win_rate(self) -> float:
        return self.round_wins / self.rounds if self.rounds else 0.0


def wilson95(k: int, n: int) -> tuple[float, float]:
    """Wilson 95% interval of a proportion k/n."""
    if n == 0:
        return 0.0, 0.0
    z = 1.959964
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return max(0.0, c - h), min(1.0, c + h)


def dqn_checkpoint() -> Path | None:
    """The checkpoint the dqn bot would load, or None when there is none (or no dqn bot)."""
    from robozoo.agents.dqn.bot import checkpoint_path
    path = checkpoint_path()
    return path if path.is_file() else None


def pin_checkpoint(path: Path) -> str:
    """Copy the checkpoint aside and point the dqn bot at the copy, so that one version plays
    every battle even if training rewrites the file meanwhile; returns a line describing it."""
    data = path.read_bytes()
    stamp = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime(path.stat().st_mtime))
    pinned = Path(tempfile.mkdtemp(prefix="robozoo-report-")) / "dqn.pt"
    pinned.write_bytes(data)
    atexit.register(shutil.rmtree, pinned.parent, True)
    os.environ["ROBOZOO_DQN_CHECKPOINT"] = str(pinned)
    return (f"`dqn` played with the checkpoint `{path}` as it was at the start of the run "
            f"(sha256 {hashlib.sha256(data).hexdigest()[:12]}, modified {stamp}).")


def play(bot: str, opponent: str, a: argparse.Namespace, battles: int, bar, task) -> Pairing:
    pairing = Pairing(bot, opponent)
    for j in range(battles):
        pairing.add(run_battle([bot, opponent], rounds=a.rounds, seed=a.seed * 1000 + j))
        bar.update(task, advance=1, info=f"{bot} vs {opponent}")
    return pairing


def row(p: Pairing) -> str:
    lo, hi = mean_ci95(p.scores)
    mean = sum(p.scores) / len(p.scores)
    opp = sum(p.opponent_scores) / len(p.opponent_scores)
    wlo, whi = wilson95(p.round_wins, p.rounds)
    return (f"| {p.bot} | {p.opponent} | {mean:.0f} [{lo:.0f}, {hi:.0f}] | {opp:.0f} | "
            f"{100 * p.win_rate:.1f}% [{100 * wlo:.1f}, {100 * whi:.1f}] | {p.battle_wins}/{len(p.scores)} |")


HEADER = ("| bot | opponent | mean score [95% CI] | opponent's mean score | round win rate [95% CI] | battles won |\n"
          "| --- | --- | --- | --- | --- | --- |")


def plot_fig11(pairings: list[Pairing], bots: list[str], opponents: list[str], path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 4))
    width = 0.8 / len(bots)
    by = {(p.bot, p.opponent): p for p in pairings}
    for i, b in enumerate(bots):
        means, errs = [], []
        for o in opponents:
            p = by[(b, o)]
            m = sum(p.scores) / len(p.scores)
            lo, hi = mean_ci95(p.scores)
            means.append(m)
            errs.append(hi - m)
        xs = [k + (i - (len(bots) - 1) / 2) * width for k in range(len(opponents))]
        ax.bar(xs, means, width, yerr=errs, capsize=2, label=b)
    ax.set_xticks(range(len(opponents)), opponents)
    ax.set_ylabel("mean battle score")
    ax.set_title("Learned bots against standard robots (cf. the paper's Fig. 11)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def write_csv(pairings: list[Pairing], path: Path) -> None:
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["bot", "opponent", "battles", "mean_score", "ci_low", "ci_high", "opponent_mean_score",
                    "round_wins", "rounds", "battle_wins"])
        for p in pairings:
            lo, hi = mean_ci95(p.scores)
            w.writerow([p.bot, p.opponent, len(p.scores), round(sum(p.scores) / len(p.scores), 2),
                        round(lo, 2), round(hi, 2), round(sum(p.opponent_scores) / len(p.opponent_scores), 2),
                        p.round_wins, p.rounds, p.battle_wins])


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m tools.community_report", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--bots", default=",".join(LEARNED), help="learned bots to compare")
    p.add_argument("--opponents", default=",".join(FIG11_OPPONENTS), help="the Fig. 11 standard robots")
    p.add_argument("--battles", type=int, default=10, help="battles per pairing (Fig. 11 and round robin)")
    p.add_argument("--rounds", type=int, default=DEFAULT.rounds, help="rounds per battle")
    p.add_argument("--check-battles", type=int, default=1,
                   help="battles against each standard bot for the 'beats' table (0: skip)")
    p.add_argument("--seed", type=int, default=1, help="battle seeds are seed*1000+j")
    # a curated report: the checkout's leaderboards/, wherever the command runs (given paths: cwd-relative)
    p.add_argument("--out", type=Path, default=curated("community.md"), help="the report")
    p.add_argument("--data-dir", type=Path, default=curated("community"), help="CSVs and the figure")
    p.add_argument("--no-progress", action="store_true")
    return p


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    a = build_parser().parse_args(argv)
    try:
        bots = parse_opponents(a.bots)
        opponents = parse_opponents(a.opponents)
    except TrainError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if a.battles < 1 or a.rounds < 1:
        print("error: --battles and --rounds must be at least 1", file=sys.stderr)
        return 2
    notes = []
    if "dqn" in bots:
        ckpt = dqn_checkpoint()
        if ckpt is None:
            bots.remove("dqn")
            notes.append("`dqn` was left out: its checkpoint `agents/dqn/checkpoints/dqn.pt` did not exist "
                         "when this report was made; rerun the command once it does.")
        else:
            notes.append(pin_checkpoint(ckpt))
    pairs = list(itertools.combinations(bots, 2))
    check = [o for o in STANDARD_BOTS] if a.check_battles > 0 else []
    total = a.battles * (len(bots) * len(opponents) + len(pairs)) + a.check_battles * len(bots) * len(check)
    with progress(a.no_progress) as bar:
        task = bar.add_task("report", total=total, info="")
        fig11 = [play(b, o, a, a.battles, bar, task) for b in bots for o in opponents]
        robin = [play(b1, b2, a, a.battles, bar, task) for b1, b2 in pairs]
        beats = {b: [play(b, o, a, a.check_battles, bar, task) for o in check] for b in bots}
    a.data_dir.mkdir(parents=True, exist_ok=True)
    write_csv(fig11, a.data_dir / "fig11.csv")
    write_csv(robin, a.data_dir / "round-robin.csv")
    write_csv([p for ps in beats.values() for p in ps], a.data_dir / "standard.csv")
    plot_fig11(fig11, bots, opponents, a.data_dir / "fig11.png")

    cmd = "python -m tools.community_report" + ("" if not argv else " " + " ".join(map(shlex.quote, argv)))
    lines = ["# Community stand-ins against the standard robots (the paper's Fig. 11)", "",
             f"Made by `{cmd}`.", "",
             f"Each pairing: {a.battles} battles of {a.rounds} rounds (800x600, battle seeds "
             f"{a.seed * 1000}..{a.seed * 1000 + a.battles - 1}, the same for every bot). Mean score is the "
             f"bot's total Robocode score per battle with a Student-t 95% interval over the battles; "
             f"round win rate is the share of rounds the bot survived alone, with a Wilson 95% interval; a battle "
             f"is won by the higher total score.", ""]
    lines += [f"Note: {n}" for n in notes] + ([""] if notes else [])
    lines += [f"## Against {', '.join(opponents)}", "",
              f"![Fig. 11]({a.data_dir.name}/fig11.png)", "", HEADER] + [row(p) for p in fig11]
    lines += ["", "## Round robin among the learned bots", "", HEADER] + [row(p) for p in robin]
    if check:
        lines += ["", f"## Against every standard bot ({a.check_battles} battle(s) of {a.rounds} rounds each)", "",
                  "| bot | standard bots beaten | lost to |", "| --- | --- | --- |"]
        for b, ps in beats.items():
            won = sum(p.battle_wins == len(p.scores) for p in ps)
            lost = [p.opponent for p in ps if p.battle_wins < len(p.scores)]
            lines.append(f"| {b} | {won}/{len(ps)} | {', '.join(lost) or '-'} |")
    lines += ["", f"Raw numbers: `{a.data_dir}/fig11.csv`, `{a.data_dir}/round-robin.csv`, "
                  f"`{a.data_dir}/standard.csv`. Learning curves (`tournament train qbot|net|bl4ck` writes them "
                  f"under `runs/community/`; these are the shipped bots' runs):", "",
              " ".join(f"![{b}]({Path(a.data_dir).name}/{b}-curve.png)" for b in ("qbot", "net", "bl4ck")), ""]
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text("\n".join(lines))
    print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
