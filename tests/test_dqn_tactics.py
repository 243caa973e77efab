"""The ``tactics`` action set: every macro runs in a real battle, and random tactics beat Corners."""
import pytest

from robozoo.agents.dqn.bot import DQNRobot
from robozoo.bots.actions import MACRO_TICKS, TACTICS_ACTIONS
from robozoo.bots.battle import run_battle


class Fixed:
    """Always one tactic; records the tick of each decision."""

    actions = TACTICS_ACTIONS

    def __init__(self, name):
        self.action = TACTICS_ACTIONS.index(name)
        self.times = []

    def begin_round(self, seed):
        pass

    def observe(self, frame, reward):
        assert frame.shape == (80, 80)
        self.times.append(len(self.times))
        return self.action

    def finish(self, reward, done, won):
        pass


def _battle(policy, opponent, seed=2, rounds=1, on_tick=None):
    bot = type("dqn", (DQNRobot,), {"policy": policy})
    return run_battle([bot, opponent], rounds=rounds, seed=seed, on_tick=on_tick)


@pytest.mark.parametrize("name", TACTICS_ACTIONS)
def test_each_tactic_runs_its_macro_in_a_real_battle(name):
    policy = Fixed(name)
    seen = {"ticks": 0, "moved": 0.0, "start": None}

    def on_tick(arena):
        me = arena.bodies[0]
        seen["ticks"] += 1
        if seen["start"] is None:
            seen["start"] = (me.x, me.y)
        seen["moved"] = max(seen["moved"], abs(me.x - seen["start"][0]) + abs(me.y - seen["start"][1]))

    res = _battle(policy, "sittingduck", on_tick=on_tick)
    # each decision is a blocking macro of MACRO_TICKS ticks
    assert len(policy.times) <= seen["ticks"] // MACRO_TICKS + 2
    # every tactic moves the body, and its gun finds the duck and kills it
    assert seen["moved"] > 50.0
    assert res.rounds[0].survivors == ["dqn"]


def test_random_tactics_beat_corners():
    import numpy as np

    class Random(Fixed):
        def __init__(self):
            super().__init__("advance_fire1")
            self.rng = np.random.default_rng(0)

        def observe(self, frame, reward):
            return int(self.rng.integers(len(TACTICS_ACTIONS)))

    res = _battle(Random(), "corners", seed=1, rounds=3)
    assert sum(r.survivors == ["dqn"] for r in res.rounds) >= 2
