"""Summarize a training log: battles to 100% against SittingDuck, win rates per stage and opponent.

    python -m agents.dqn.summary runs/dqn/battles.csv [--window 10]
"""
from __future__ import annotations

import argparse
from pathlib import Path

from agents.dqn.plots import read_log


def battles_to_streak(rows: list[dict], window: int) -> int | None:
    """Training battles until ``window`` wins in a row were completed (None if never)."""
    streak = 0
    for n, r in enumerate(rows, 1):
        streak = streak + 1 if int(r["win"]) else 0
        if streak >= window:
            return n
    return None


def summary(rows: list[dict], window: int = 10) -> str:
    lines = ["| stage | opponent | battles | won | win rate | mean score share | "
             "env steps/s | updates/s | env share |", "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    keys = list(dict.fromkeys((r["stage"], r["opponent"]) for r in rows))
    for st, opp in keys:
        rr = [r for r in rows if r["stage"] == st and r["opponent"] == opp]
        won = sum(int(r["win"]) for r in rr)
        share = sum(float(r["score_share"]) for r in rr) / len(rr)
        secs = sum(float(r["seconds"]) for r in rr)
        steps = sum(int(r["decisions"]) for r in rr)
        upd = sum(int(r["updates"]) for r in rr)
        env = sum(float(r["env_share"]) * float(r["seconds"]) for r in rr) / max(secs, 1e-9)
        lines.append(f"| {st} | {opp} | {len(rr)} | {won} | {100 * won / len(rr):.0f}% | {share:.3f} | "
                     f"{steps / secs:.0f} | {upd / secs:.1f} | {100 * env:.1f}% |")
    duck = [r for r in rows if r["stage"] == "sittingduck"]
    if duck:
        n = battles_to_streak(duck, window)
        lines.append("")
        lines.append(f"Battles against SittingDuck until {window} wins in a row (100%): "
                     f"{n if n is not None else f'not reached in {len(duck)}'}")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description="Summarize a DQN training log.")
    p.add_argument("csv")
    p.add_argument("--window", type=int, default=10)
    a = p.parse_args(argv)
    if not Path(a.csv).is_file():
        print(f"error: {a.csv} not found: give the battles.csv a training run wrote")
        return 2
    print(summary(read_log(a.csv), a.window), end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
