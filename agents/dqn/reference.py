"""Reference policies as registered bots, to compare the trained ``dqn`` against in a tournament.

* ``dqn-random``: a uniform random choice among the shipped ``dqn``'s actions each decision;
* ``dqn-fixed-<action>``: always that action (the constant policy), one bot per action;
* ``dqn-paper-scripted``: a hand-written policy on the paper's 5 actions (a ceiling for ``dqn-paper``,
  the paper's agent, which is ``robozoo.agents.dqn.bot.DQNPaperRobot``).

They are the same ``DQNRobot`` as ``dqn`` (same macros, radar lock and aim), so a difference in
score is the network's choice of actions and nothing else.
"""
from __future__ import annotations

from robozoo.agents.dqn.bot import DQNRobot
from robozoo.bots.actions import TACTICS_ACTIONS


class FixedTactics:
    """Reference policy without a network: a uniform random action each decision, or always one.

    The random draws are seeded from each round's start, so a battle replays exactly."""

    obs = "vector"   # ignored; the cheapest observation

    def __init__(self, choice: str = "random", actions: tuple[str, ...] = TACTICS_ACTIONS) -> None:
        import numpy as np
        self.actions = actions
        self.choice = None if choice == "random" else actions.index(choice)
        self._np = np
        self.rng = np.random.default_rng(0)
        self.epsilon = 0.0

    def begin_round(self, seed: int) -> None:
        self.rng = self._np.random.default_rng(seed)

    def observe(self, frame, reward: float) -> int:
        return int(self.rng.integers(len(self.actions))) if self.choice is None else self.choice

    def finish(self, reward: float, done: bool, won: bool) -> None:
        pass


class DQNRandom(DQNRobot):
    """Uniform random over the tactics actions (``dqn-random``)."""

    policy = FixedTactics("random")


class DQNFixed_strafe_cw_fire1(DQNRobot):
    """Always ``strafe_cw_fire1`` (``dqn-fixed-strafe_cw_fire1``)."""

    policy = FixedTactics("strafe_cw_fire1")


class DQNFixed_strafe_ccw_fire1(DQNRobot):
    """Always ``strafe_ccw_fire1`` (``dqn-fixed-strafe_ccw_fire1``)."""

    policy = FixedTactics("strafe_ccw_fire1")


class DQNFixed_advance_fire1(DQNRobot):
    """Always ``advance_fire1`` (``dqn-fixed-advance_fire1``)."""

    policy = FixedTactics("advance_fire1")


class DQNFixed_retreat_fire1(DQNRobot):
    """Always ``retreat_fire1`` (``dqn-fixed-retreat_fire1``)."""

    policy = FixedTactics("retreat_fire1")


class DQNFixed_strafe_cw_fire3(DQNRobot):
    """Always ``strafe_cw_fire3`` (``dqn-fixed-strafe_cw_fire3``)."""

    policy = FixedTactics("strafe_cw_fire3")


class DQNFixed_strafe_ccw_fire3(DQNRobot):
    """Always ``strafe_ccw_fire3`` (``dqn-fixed-strafe_ccw_fire3``)."""

    policy = FixedTactics("strafe_ccw_fire3")


class DQNFixed_advance_fire3(DQNRobot):
    """Always ``advance_fire3`` (``dqn-fixed-advance_fire3``)."""

    policy = FixedTactics("advance_fire3")


class DQNFixed_retreat_fire3(DQNRobot):
    """Always ``retreat_fire3`` (``dqn-fixed-retreat_fire3``)."""

    policy = FixedTactics("retreat_fire3")


class PaperScripted:
    """The best hand-written policy we found on the paper's 5 actions (a ceiling for ``dqn-paper``).

    Turn 10 degrees at a time toward the rival's last scanned position; once the gun points
    within 5 degrees of it, fire when the gun is cool and otherwise step 5 px toward it (closer
    shots miss less); with no rival seen yet, turn (the radar turns with the body)."""

    obs = "vector"
    actions = ("turn_right_10", "turn_left_10", "ahead_5", "back_5", "fire_1")

    def begin_round(self, seed: int) -> None:
        pass

    def observe(self, features, reward: float) -> int:
        sin_b, cos_b, gun_heat = float(features[7]), float(features[8]), float(features[6])
        if sin_b == 0.0 and cos_b == 0.0:
            return 0
        import math
        bearing = math.degrees(math.atan2(sin_b, cos_b))
        if bearing > 5.0:
            return 0
        if bearing < -5.0:
            return 1
        return 4 if gun_heat == 0.0 else 2

    def finish(self, reward: float, done: bool, won: bool) -> None:
        pass


class DQNPaperScripted(DQNRobot):
    """``PaperScripted`` on the paper's actions (``dqn-paper-scripted``)."""

    policy = PaperScripted()
