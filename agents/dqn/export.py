"""Write a slim (weights-only, a few MB) copy of a training checkpoint, e.g. the shipped one.

    python -m robozoo.agents.dqn.export runs/dqn/dqn.pt agents/dqn/checkpoints/dqn.pt
    python -m robozoo.agents.dqn.export runs/paper-true-s1/dqn.pt agents/dqn/checkpoints/dqn-paper.pt --eval-epsilon 0.2 --eval-repeat

``--eval-epsilon`` and ``--eval-repeat`` set how the bot plays the copy (chosen on validation
seeds after training); the training's own settings stay in the copy's config.
"""
from __future__ import annotations

import argparse
import sys


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description="Export a slim DQN checkpoint for the dqn bot.")
    p.add_argument("src", help="a training checkpoint (dqn.pt)")
    p.add_argument("dst", help="where to write the slim copy")
    p.add_argument("--eval-epsilon", type=float, default=None,
                   help="the epsilon the bot plays the copy with (default: the training's --eval-epsilon)")
    p.add_argument("--eval-repeat", action=argparse.BooleanOptionalAction, default=None,
                   help="hold each exploratory action for a run of decisions (default: the training's --eval-repeat)")
    a = p.parse_args(argv)
    if a.eval_epsilon is not None and not 0.0 <= a.eval_epsilon <= 1.0:
        p.exit(2, f"error: --eval-epsilon {a.eval_epsilon} is not a probability: give a number from 0 to 1\n")
    from robozoo.agents.dqn.learner import CheckpointError, Learner
    try:
        learner = Learner.load(a.src)
    except CheckpointError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    extra = dict(getattr(learner, "extra", {}))
    if a.eval_epsilon is not None:
        extra["eval_epsilon"] = a.eval_epsilon
    if a.eval_repeat is not None:
        extra["eval_repeat"] = a.eval_repeat
    learner.save(a.dst, extra, with_optimizer=False)
    print(f"wrote {a.dst}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
