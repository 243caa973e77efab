"""Bots as opponents in the env: the same loop as tournaments, so the same scores as run_battle."""
import pytest

import robozoo
from robozoo import arena
from robozoo.bots.battle import run_battle
from robozoo.bots.driver import BotDriver
from robozoo.bots.envs import parallel_env
from robozoo.bots.registry import resolve


def _drive(env, agent: str, bot: str, rounds: int, seed: int):
    """Play ``agent`` with a bot's own driver, through the env's actions (arena.Intent)."""
    drv = BotDriver(resolve(bot), agent)
    obs, infos = env.reset(seed=seed)
    for r in range(rounds):
        if r:
            obs, infos = env.reset()
        intent = drv.start_round(infos[agent]["status"])
        while env.agents:
            obs, rew, term, trunc, infos = env.step({agent: intent})
            info = infos[agent]
            if not info["status"].alive:
                drv.died(info["status"], info["events"])
            elif not term[agent]:
                intent = drv.step(info["status"], info["events"])
    env.reset()                                  # closes the last round
    return env.result


@pytest.mark.parametrize("pair,seed", [(("corners", "walls"), 3), (("spinbot", "tracker"), 11)])
def test_env_with_opponents_scores_as_run_battle(pair, seed):
    rounds = 4
    me, them = pair
    want = run_battle([me, them], rounds=rounds, seed=seed)
    env = parallel_env(opponents=[them], names=[me], advanced=resolve(me).advanced, num_rounds=rounds)
    assert env.possible_agents == [me] and env.robot_names == [me, them]
    got = _drive(env, me, me, rounds, seed)
    assert [r.scores for r in got.rounds[:rounds]] == [r.scores for r in want.rounds]
    assert [r.ticks for r in got.rounds[:rounds]] == [r.ticks for r in want.rounds]


def test_opponents_by_name_alias_file_and_controller(tmp_path):
    plugin = tmp_path / "x.py"
    plugin.write_text("from robozoo.bots import Robot\n\nclass Bot(Robot):\n    def run(self):\n"
                      "        while True:\n            yield from self.turn_right(30)\n")
    env = robozoo.parallel_env(opponents=["sample.Walls", f"{plugin}:Bot", "walls",
                                          lambda: BotDriver(resolve("sittingduck"), "duck")],
                               opponent_names=None, max_cycles=50)
    assert env.possible_agents == ["robot_0"]
    assert env.robot_names == ["robot_0", "walls (1)", "bot", "walls (2)", "opponent_3"]
    env.reset(seed=1)
    while env.agents:
        env.step({"robot_0": env.action_space("robot_0").sample()})
    assert env.arena.time == 50
    with pytest.raises(Exception, match="unknown bot"):
        robozoo.parallel_env(opponents=["no-such-bot"])
    with pytest.raises(ValueError, match="the arena does not resolve: use robozoo.parallel_env"):
        arena.parallel_env(opponents=["walls"])          # the arena takes controllers; names are the bots layer's


def test_learner_death_plays_the_round_out():
    env = parallel_env(opponents=["walls"], action_type="commands")
    env.reset(seed=2)
    steps = 0
    while env.agents:
        _, _, term, _, infos = env.step({"robot_0": 4})          # fire until it runs dry
        steps += 1
    assert not env.arena.bodies[0].alive and env.arena.round_over
    assert env.result.rounds[-1].survivors == ["walls"]
    env.reset()                                                  # the next round of the battle
    assert env.arena.round_num == 1 and env.agents == ["robot_0"]
