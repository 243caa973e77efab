"""Write a slim (weights-only, a few MB) copy of a training checkpoint, e.g. the shipped one.

    python -m agents.dqn.export runs/dqn/dqn.pt agents/dqn/checkpoints/dqn.pt
"""
from __future__ import annotations

import argparse
import sys


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description="Export a slim DQN checkpoint for the dqn bot.")
    p.add_argument("src")
    p.add_argument("dst")
    a = p.parse_args(argv)
    from agents.dqn.learner import CheckpointError, Learner
    try:
        learner = Learner.load(a.src)
    except CheckpointError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    learner.save(a.dst, getattr(learner, "extra", {}), with_optimizer=False)
    print(f"wrote {a.dst}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
