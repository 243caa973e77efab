"""The learner's robot: the one robot class that both the ``dqn`` bot and the Gymnasium and vector
envs' discrete learner are.

Each decision runs one action to its end: one of the paper's blocking calls (turn 10 deg right or
left, 5 px ahead or back, fire power 1), a gun turn of 10 deg, or a tactics macro
(``robozoo.bots.tactics``). Where the action comes from is the subclass's ``decide()``: the env
yields ``DECIDE`` and is sent the action (``robozoo.bots.envs``); the ``dqn`` bot asks its policy
(``robozoo.agents.dqn.bot``). It is a basic Robocode ``Robot``, as the paper's agent is: no wall
damage, and a bullet fired from ``on_scanned_robot`` with the gun on the radar gets fire assist.
So a policy trained in the env plays by the same rules in tournaments (``tests/test_dqn_bot.py``
replays the ``dqn`` bot's decisions in the env and gets its battle tick for tick).

==================  ==============================================================================
hook                what it does
==================  ==============================================================================
``prepare()``       before anything: a subclass may choose its ``actions`` here (the ``dqn`` bot's
                    come from its checkpoint)
``opening()``       a blocking call before the first decision (the ``dqn`` bot's radar sweep)
``decide()``        a blocking call that returns the next action's index, or None: no more
                    decisions this round (the robot then does nothing until the round ends)
``act(name)``       runs one action (a subclass adds its own names, e.g. ``face_enemy``)
==================  ==============================================================================
"""
from __future__ import annotations

from robozoo.bots import tactics
from robozoo.bots.actions import PAPER_ACTIONS, TACTICS_ACTIONS, paper_action
from robozoo.bots.api import Robot

GUN_TURNS = {"turn_gun_right_10": 10.0, "turn_gun_left_10": -10.0}


class LearnerRobot(Robot):
    """A robot whose every decision is one action of ``actions`` (see the module docstring)."""

    actions: tuple[str, ...] = PAPER_ACTIONS

    def run(self):
        self.prepare()
        if any(a in GUN_TURNS for a in self.actions):        # the gun turns on its own
            self.set_adjust_gun_for_robot_turn(True)
        if any(a in TACTICS_ACTIONS for a in self.actions):
            tactics.setup(self)
        yield from self.opening()
        while True:
            action = yield from self.decide()
            if action is None:
                break
            yield from self.act(self.actions[action])
        while True:
            yield from self.do_nothing()

    def prepare(self) -> None:
        """Before the round's first tick: choose ``actions`` (the class's by default)."""

    def opening(self):
        """A blocking call before the first decision; none by default."""
        return
        yield

    def decide(self):
        """The next action's index (a blocking call; None: no more decisions). Override it."""
        raise NotImplementedError("a LearnerRobot's decide() says where its actions come from")
        yield

    def act(self, name: str):
        """Run action ``name`` to its end (a blocking call)."""
        call = paper_action(self, name)
        if call is not None:
            yield from call
        elif name in GUN_TURNS:
            yield from self.turn_gun_right(GUN_TURNS[name])
        else:
            yield from tactics.do(self, name)   # the tactics set, or one clear error


def learner_class(actions: tuple[str, ...], base: type = LearnerRobot) -> type:
    """``base`` with the action set ``actions``."""
    return type("Learner", (base,), {"actions": tuple(actions)})
