"""PNG plots of a training log, like the paper's Figs. 6-9.

    python -m agents.dqn.plots runs/dqn/battles.csv [--out-dir DIR]

For each stage: the score per battle (with a moving average), the share of each action over the
whole stage (Fig. 6) and per quarter of the stage (Figs. 7-8); for the standard stage also the
score per battle against each opponent (Fig. 9).
"""
from __future__ import annotations

import argparse
import csv
from pathlib import Path

import numpy as np


def read_log(path: str | Path) -> list[dict]:
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def _moving(values: np.ndarray, k: int) -> np.ndarray:
    k = max(1, min(k, len(values)))
    c = np.cumsum(np.insert(values, 0, 0.0))
    out = np.empty_like(values)
    for i in range(len(values)):
        lo = max(0, i - k + 1)
        out[i] = (c[i + 1] - c[lo]) / (i + 1 - lo)
    return out


def make_plots(csv_path: str | Path, out_dir: str | Path) -> list[Path]:
    """Draw every plot of the log; returns the files written."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = read_log(csv_path)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    if not rows:
        return []
    action_cols = [c for c in rows[0] if c.startswith("a_")]
    names = [c[2:] for c in action_cols]
    written: list[Path] = []
    stages = list(dict.fromkeys(r["stage"] for r in rows))
    for stage in stages:
        sr = [r for r in rows if r["stage"] == stage]
        score = np.array([float(r["score"]) for r in sr])
        opp = np.array([float(r["opponent_score"]) for r in sr])
        win = np.array([float(r["win"]) for r in sr])
        x = np.arange(1, len(sr) + 1)
        fig, ax = plt.subplots(figsize=(8, 4))
        ax.plot(x, score, ".", ms=3, alpha=0.5, label="dqn score")
        ax.plot(x, _moving(score, 20), "-", label="dqn score (20-battle mean)")
        ax.plot(x, _moving(opp, 20), "-", label="rival score (20-battle mean)")
        ax2 = ax.twinx()
        ax2.plot(x, _moving(win, 20), "k--", lw=1, label="win rate (20-battle mean)")
        ax2.set_ylim(0, 1.05)
        ax2.set_ylabel("win rate")
        ax.set_xlabel("training battle")
        ax.set_ylabel("Robocode score")
        ax.set_title(f"DQN training, stage {stage}: score per battle")
        h1, l1 = ax.get_legend_handles_labels()
        h2, l2 = ax2.get_legend_handles_labels()
        ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="upper left")
        fig.tight_layout()
        path = out_dir / f"{stage}_score.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)

        counts = np.array([[float(r[c]) for c in action_cols] for r in sr])
        fig, axes = plt.subplots(1, 2, figsize=(10, 4), gridspec_kw={"width_ratios": [1, 2]})
        overall = counts.sum(0) / max(counts.sum(), 1.0)
        axes[0].bar(names, 100 * overall, color="tab:blue")
        axes[0].set_title("share of actions, whole stage (Fig. 6)")
        axes[0].set_ylabel("% of decisions")
        axes[0].tick_params(axis="x", rotation=45, labelsize=7)
        quarters = np.array_split(counts, 4) if len(counts) >= 4 else [counts]
        w = 0.8 / len(quarters)
        for q, part in enumerate(quarters):
            share = part.sum(0) / max(part.sum(), 1.0)
            axes[1].bar(np.arange(len(names)) + q * w, 100 * share, w, label=f"quarter {q + 1}")
        axes[1].set_xticks(np.arange(len(names)) + 0.4 - w / 2)
        axes[1].set_xticklabels(names, rotation=45, fontsize=7)
        axes[1].set_title("share of actions per quarter of training (Figs. 7-8)")
        axes[1].legend(fontsize=7)
        fig.suptitle(f"stage {stage}")
        fig.tight_layout()
        path = out_dir / f"{stage}_actions.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)

    std = [r for r in rows if r["stage"] == "standard"]
    if std:
        opps = list(dict.fromkeys(r["opponent"] for r in std))
        cols = min(4, len(opps))
        nrows = (len(opps) + cols - 1) // cols
        fig, axes = plt.subplots(nrows, cols, figsize=(3.2 * cols, 2.6 * nrows), squeeze=False)
        for ax, o in zip(axes.flat, opps):
            orow = [r for r in std if r["opponent"] == o]
            s = np.array([float(r["score"]) for r in orow])
            os_ = np.array([float(r["opponent_score"]) for r in orow])
            ax.plot(s, lw=0.8, label="dqn")
            ax.plot(os_, lw=0.8, label=o)
            ax.set_title(o, fontsize=9)
            ax.tick_params(labelsize=7)
            ax.legend(fontsize=6)
        for ax in list(axes.flat)[len(opps):]:
            ax.axis("off")
        fig.suptitle("stage standard: score per battle against each bot (Fig. 9)")
        fig.tight_layout()
        path = out_dir / "standard_per_opponent.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    return written


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description="Plot a DQN training log (battles.csv).")
    p.add_argument("csv")
    p.add_argument("--out-dir", default=None)
    a = p.parse_args(argv)
    if not Path(a.csv).is_file():
        print(f"error: {a.csv} not found: give the battles.csv a training run wrote")
        return 2
    for path in make_plots(a.csv, a.out_dir or Path(a.csv).parent):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
