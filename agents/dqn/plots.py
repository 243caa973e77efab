"""PNG plots of a training run, in the style of the paper's Figs. 6-9.

    python -m robozoo.agents.dqn.plots runs/dqn            # reads battles.csv and diagnostics.csv there

* ``score.png``: score share per battle against each opponent, moving average (Figs. 6 and 9);
* ``actions.png``: the share of each action per quarter of training (Figs. 7-8);
* ``actions_per_opponent.png``: action shares against each opponent over the last quarter;
* ``q_vs_returns.png``: mean Q(s, a) against the Monte-Carlo return of the same steps.

    python -m robozoo.agents.dqn.plots --compare aim=runs/a/battles.csv ego=runs/b/battles.csv --out PNG

draws the round-win rate per training battle of several runs on one set of axes.
"""
from __future__ import annotations

import argparse
import csv
from pathlib import Path

import numpy as np


def read_log(path: str | Path) -> list[dict]:
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def moving_average(values: np.ndarray, k: int) -> np.ndarray:
    """Trailing mean over up to ``k`` values."""
    k = max(1, min(k, len(values)))
    c = np.cumsum(np.insert(np.asarray(values, dtype=float), 0, 0.0))
    lo = np.maximum(np.arange(len(values)) - k + 1, 0)
    return (c[1:] - c[lo]) / (np.arange(len(values)) + 1 - lo)


def make_plots(run_dir: str | Path, out_dir: str | Path | None = None) -> list[Path]:
    """Draw every plot of a run; returns the files written."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    run_dir = Path(run_dir)
    out_dir = Path(out_dir or run_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    rows = read_log(run_dir / "battles.csv")
    if not rows:
        return []
    written = []
    actions = [k[2:] for k in rows[0] if k.startswith("a_")]
    opponents = sorted({r["opponent"] for r in rows})

    fig, ax = plt.subplots(figsize=(10, 5))
    for opp in opponents:
        sel = [r for r in rows if r["opponent"] == opp]
        x = [int(r["battle"]) for r in sel]
        ax.plot(x, moving_average(np.array([float(r["score_share"]) for r in sel]), 20), label=opp, lw=1.2)
    allx = [int(r["battle"]) for r in rows]
    ax.plot(allx, moving_average(np.array([float(r["score_share"]) for r in rows]), 200), c="k", lw=2.5,
            label="all opponents (200 battles)")
    ax.set(xlabel="training battle", ylabel="score share (moving average of 20 battles)", ylim=(0, 1.02),
           title="Score share against each opponent while training")
    ax.legend(ncol=3, fontsize=7)
    written.append(out_dir / "score.png")
    fig.savefig(written[-1], dpi=110, bbox_inches="tight")
    plt.close(fig)

    counts = np.array([[float(r[f"a_{a}"]) for a in actions] for r in rows])
    quarters = np.array_split(np.arange(len(rows)), 4)
    fig, ax = plt.subplots(figsize=(10, 4))
    width = 0.8 / 4
    for qi, idx in enumerate(quarters):
        share = counts[idx].sum(0) / max(counts[idx].sum(), 1)
        ax.bar(np.arange(len(actions)) + qi * width, share, width, label=f"quarter {qi + 1}")
    ax.set_xticks(np.arange(len(actions)) + 1.5 * width, actions, rotation=30, ha="right", fontsize=8)
    ax.set(ylabel="share of decisions", title="Action shares per quarter of training")
    ax.legend(fontsize=8)
    written.append(out_dir / "actions.png")
    fig.savefig(written[-1], dpi=110, bbox_inches="tight")
    plt.close(fig)

    last = rows[3 * len(rows) // 4:]
    fig, ax = plt.subplots(figsize=(10, 5))
    bottom = np.zeros(len(opponents))
    per = np.array([[sum(float(r[f"a_{a}"]) for r in last if r["opponent"] == o) for a in actions] for o in opponents])
    per = per / np.maximum(per.sum(1, keepdims=True), 1)
    for ai, a in enumerate(actions):
        ax.bar(opponents, per[:, ai], bottom=bottom, label=a)
        bottom += per[:, ai]
    ax.set(ylabel="share of decisions", title="Action shares against each opponent (last quarter of training)")
    ax.tick_params(axis="x", rotation=45)
    ax.legend(fontsize=7, ncol=4, loc="lower center", bbox_to_anchor=(0.5, -0.45))
    written.append(out_dir / "actions_per_opponent.png")
    fig.savefig(written[-1], dpi=110, bbox_inches="tight")
    plt.close(fig)

    diag_path = run_dir / "diagnostics.csv"
    diag = read_log(diag_path) if diag_path.exists() else []
    if diag:
        fig, ax = plt.subplots(figsize=(8, 4))
        x = [int(d["battle"]) for d in diag]
        ax.plot(x, [float(d["q_mean"]) for d in diag], label="mean Q(s, a)")
        ax.plot(x, [float(d["mc_mean"]) for d in diag], label="mean Monte-Carlo return")
        ax.set(xlabel="training battle", ylabel="value (scaled reward units)",
               title="Q-values against the returns they predict (newest 64 rounds in replay)")
        ax.legend()
        written.append(out_dir / "q_vs_returns.png")
        fig.savefig(written[-1], dpi=110, bbox_inches="tight")
        plt.close(fig)
    return written


def compare_runs(runs: dict[str, str | Path], out: str | Path, window: int = 25,
                 title: str = "Rounds won per training battle") -> Path:
    """One curve per run: the share of rounds won, a trailing mean over ``window`` battles."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 4))
    for label, path in runs.items():
        rows = read_log(path)
        x = [int(r["battle"]) for r in rows]
        won = np.array([int(r["round_wins"]) / max(int(r["rounds"]), 1) for r in rows])
        ax.plot(x, moving_average(won, window), label=f"{label} ({len(rows)} battles)")
    ax.set(xlabel="training battle", ylabel=f"rounds won (mean of the last {window} battles)", ylim=(0, 1.02),
           title=title)
    ax.legend(fontsize=8)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m robozoo.agents.dqn.plots", description=__doc__.split("\n\n")[0])
    p.add_argument("run_dir", nargs="?", help="a training run's --out folder (battles.csv, diagnostics.csv)")
    p.add_argument("--out-dir", default=None, help="where to write the PNGs (default: the run folder)")
    p.add_argument("--compare", nargs="+", metavar="LABEL=BATTLES_CSV",
                   help="draw the round-win rate of these runs together instead (writes --out)")
    p.add_argument("--out", default="runs/compare-runs.png", help="the PNG of --compare")
    p.add_argument("--window", type=int, default=25, help="battles in the moving average of --compare")
    a = p.parse_args(argv)
    if a.compare:
        try:
            runs = dict(item.split("=", 1) for item in a.compare)
        except ValueError:
            p.error("--compare takes LABEL=PATH pairs, e.g. ego=runs/paper-ego/battles.csv")
        missing = [path for path in runs.values() if not Path(path).is_file()]
        if missing:
            p.error(f"no battles.csv at {missing[0]}: give the battles.csv of a training run")
        print(f"wrote {compare_runs(runs, a.out, a.window)}")
        return 0
    if not a.run_dir:
        p.error("give a run folder, or --compare LABEL=PATH ...")
    for path in make_plots(a.run_dir, a.out_dir):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
