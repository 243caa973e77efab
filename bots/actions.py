"""The DQN's action vocabularies, shared by the ``dqn`` bot (``agents/dqn``) and the Gymnasium env
(``robozoo.bots.envs``): the paper's five one-command actions and the names and constants of the tactics
macros (8-tick strafe/advance/retreat with lead-aimed fire; ``robozoo.bots.tactics`` runs them).
"""
from __future__ import annotations

from robozoo.arena.pettingzoo_env import PAPER_ACTIONS

MOVES = ("strafe_cw", "strafe_ccw", "advance", "retreat")
POWERS = (1, 3)
TACTICS_ACTIONS = tuple(f"{m}_fire{p}" for p in POWERS for m in MOVES)
MACRO_TICKS = 8          # ticks per tactics decision
STRAFE_DISTANCE = 300.0  # strafing steers gently toward this distance from the rival
STRAFE_GAIN = 0.15
LEAD = 1.0               # full linear lead

_PAPER_CALLS = {"turn_right_10": ("turn_right", 10), "turn_left_10": ("turn_left", 10),
                "ahead_5": ("ahead", 5), "back_5": ("back", 5), "fire_1": ("fire", 1)}


def paper_action(robot, name: str):
    """The blocking call of one of the paper's actions (``yield from paper_action(robot, name)``),
    or None when ``name`` is not one of them."""
    call = _PAPER_CALLS.get(name)
    if call is None:
        return None
    method, amount = call
    return getattr(robot, method)(amount)


__all__ = ["PAPER_ACTIONS", "MOVES", "POWERS", "TACTICS_ACTIONS", "MACRO_TICKS", "STRAFE_DISTANCE",
           "STRAFE_GAIN", "LEAD", "paper_action"]
