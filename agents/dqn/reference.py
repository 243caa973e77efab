"""Reference policies as registered bots, to compare the trained ``dqn`` against in a tournament.

* ``dqn-random``: a uniform random choice among the shipped ``dqn``'s actions each decision;
* ``dqn-fixed-<action>``: always that action (the constant policy), one bot per action;
* ``dqn-paper``: the paper-exact agent (5 actions, CNN on frames) with its shipped checkpoint.

They are the same ``DQNRobot`` as ``dqn`` (same macros, radar lock and aim), so a difference in
score is the network's choice of actions and nothing else.
"""
from __future__ import annotations

from agents.dqn.bot import CHECKPOINTS, DQNRobot
from agents.dqn.tactics import TACTICS_ACTIONS, FixedTactics

PAPER_CHECKPOINT = CHECKPOINTS / "dqn-paper.pt"


class DQNRandom(DQNRobot):
    """Uniform random over the tactics actions (``dqn-random``)."""

    policy = FixedTactics("random")


def _fixed(action: str) -> type:
    cls = type(f"DQNFixed_{action}", (DQNRobot,), {"policy": FixedTactics(action),
                                                   "__doc__": f"Always ``{action}`` (``dqn-fixed-{action}``)."})
    cls.__module__ = __name__
    return cls


FIXED: dict[str, type] = {a: _fixed(a) for a in TACTICS_ACTIONS}
globals().update({cls.__name__: cls for cls in FIXED.values()})


class DQNPaperRobot(DQNRobot):
    """The paper-exact agent with its shipped checkpoint (``dqn-paper``)."""

    checkpoint = PAPER_CHECKPOINT
