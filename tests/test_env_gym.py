"""The single-agent Gymnasium env: registration, Gymnasium's and SB3's checkers, actions, frames."""
import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import robozoo  # noqa: F401  (registers robozoo/Arena-v0)
from robozoo.bots.envs import ArenaEnv, PAPER_ACTIONS, TACTICS_ACTIONS


@pytest.mark.parametrize("kwargs", [dict(action_type="discrete"), dict(action_type="discrete", actions="tactics"),
                                    dict(), dict(action_type="raw", action_repeat=3, reward="energy")])
def test_checkers_pass(kwargs, monkeypatch):
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")          # check_env also tries render_mode="human"
    from stable_baselines3.common.env_checker import check_env as sb3_check_env
    env = gymnasium.make("robozoo/Arena-v0", opponent="walls", max_cycles=200, **kwargs)
    check_env(env.unwrapped)
    check_env(gymnasium.make("robozoo/Arena-v0", opponent="walls", max_cycles=200, **kwargs))
    sb3_check_env(env.unwrapped, warn=True)


def test_make_with_no_import_beforehand():
    """gymnasium.make("robozoo:robozoo/Arena-v0") in a fresh interpreter: Gymnasium imports robozoo itself."""
    import subprocess
    import sys
    code = ("import sys, gymnasium; assert 'robozoo' not in sys.modules; "
            "env = gymnasium.make('robozoo:robozoo/Arena-v0', opponent='walls'); env.reset(seed=1); "
            "print(type(env.unwrapped).__module__)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "robozoo.bots.envs"


def test_make_with_robocode_names():
    env = gymnasium.make("robozoo/Arena-v0", opponent="sample.SittingDuck", action_type="discrete")
    assert env.unwrapped.penv.robot_names == ["learner", "sittingduck"]
    assert env.action_space.n == len(PAPER_ACTIONS) == 5
    assert ArenaEnv(action_type="discrete", actions="tactics").action_space.n == len(TACTICS_ACTIONS) == 8


def test_paper_actions_are_blocking_calls():
    env = ArenaEnv(opponent="sittingduck", action_type="discrete")
    obs, info = env.reset(seed=4)
    arena = env.penv.arena
    me = arena.by_name["learner"]
    h0, t0 = me.heading, arena.time
    obs, r, term, trunc, info = env.step(0)                       # turn right 10: one tick at rest
    assert (me.heading - h0) % 360 == pytest.approx(10) and arena.time == t0 + 1 and len(info["ticks"]) == 1
    x0, y0, t0 = me.x, me.y, arena.time
    obs, r, term, trunc, info = env.step(2)                       # ahead 5: until the move is done
    assert np.hypot(me.x - x0, me.y - y0) == pytest.approx(5) and arena.time - t0 == len(info["ticks"]) > 1
    t0 = arena.time
    env.step(4)
    assert arena.time == t0 + 1 and env.observation_space.contains(obs)
    rep = ArenaEnv(opponent="sittingduck", action_type="discrete", action_repeat=5)
    rep.reset(seed=4)
    h0 = rep.penv.arena.by_name["learner"].heading
    _, _, _, _, info = rep.step(1)                                # turn left 10, again until 5 ticks
    assert len(info["ticks"]) == 5
    assert (h0 - rep.penv.arena.by_name["learner"].heading) % 360 == pytest.approx(50)


def test_tactics_beat_sittingduck_and_episodes_follow_rounds():
    env = ArenaEnv(opponent="sittingduck", action_type="discrete", actions="tactics")
    won = []
    for ep in range(2):
        env.reset(seed=5 if ep == 0 else None)
        while True:
            _, _, term, trunc, info = env.step(env.action_space.sample())
            assert len(info["ticks"]) == 8 or term
            if term or trunc:
                break
        won.append(info["won"])
    assert won == [True, True]
    assert env.penv.arena.round_num == 1 and len(env.penv.result.rounds) == 2


def test_truncation_and_determinism():
    def run(seed):
        env = ArenaEnv(opponent="walls", action_type="discrete", max_cycles=60)
        env.action_space.seed(seed)
        obs, _ = env.reset(seed=seed)
        out = [obs]
        while True:
            obs, r, term, trunc, info = env.step(env.action_space.sample())
            out.append((obs, r))
            if term or trunc:
                return out, trunc, info
    a, trunc, info = run(3)
    b, _, _ = run(3)
    assert trunc and len(a) == 61 and "won" in info and not info["won"]
    assert all(np.array_equal(x[0], y[0]) and x[1] == y[1] for x, y in zip(a[1:], b[1:]))


def test_knowledge_frames_wrapper():
    from robozoo.agents.dqn.gym_frames import KnowledgeFrames
    env = KnowledgeFrames(ArenaEnv(opponent="sittingduck", action_type="discrete", max_cycles=80))
    obs, info = env.reset(seed=1)
    assert obs.shape == (4, 80, 80) and obs.dtype == np.uint8 and env.observation_space.contains(obs)
    assert (obs[0] == obs[3]).all()                                # a round starts with its first frame
    enemy_seen = False
    for _ in range(80):
        obs, r, term, trunc, info = env.step(0)                    # turn: the radar sweeps the duck
        enemy_seen |= bool(((obs[-1] > 100) & (obs[-1] < 200)).any())
        if term or trunc:
            break
    assert enemy_seen and "energy_reward" in info


def test_the_frames_wrapper_passes_check_env():
    from robozoo.agents.dqn.gym_frames import KnowledgeFrames
    env = KnowledgeFrames(gymnasium.make("robozoo/Arena-v0", opponent="walls", action_type="discrete", max_cycles=60))
    check_env(env)
    assert env.spec.additional_wrappers[-1].kwargs == {"stack": 4, "infer_bullets": True}
