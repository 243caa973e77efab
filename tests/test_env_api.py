"""PettingZoo's own API, seed, max_cycles, render and state tests, plus the env's own checks."""

import numpy as np
import pytest
from pettingzoo.test import (api_test, max_cycles_test, parallel_api_test, parallel_seed_test,
                             render_test, seed_test, state_test)

from robozoo import arena
from robozoo.arena import pettingzoo_env
from robozoo.arena.commands import Intent


@pytest.mark.parametrize("action_type", ["raw", "normalized", "commands"])
def test_parallel_api(action_type):
    parallel_api_test(arena.parallel_env(max_cycles=300, action_type=action_type), num_cycles=300)


def test_parallel_api_melee():
    parallel_api_test(arena.parallel_env(num_robots=10, max_cycles=200, action_repeat=2), num_cycles=200)


@pytest.mark.parametrize("action_type", ["raw", "commands"])
def test_aec_api(action_type):
    api_test(arena.env(max_cycles=300, action_type=action_type), num_cycles=300)


def test_module_conventions():
    assert pettingzoo_env.metadata["render_modes"] == ["human", "rgb_array"]
    for fn in (pettingzoo_env.raw_env, pettingzoo_env.env, pettingzoo_env.parallel_env, arena.raw_env):
        assert fn(max_cycles=3).metadata == pettingzoo_env.metadata
    max_cycles_test(pettingzoo_env)


def test_seed():
    seed_test(lambda: arena.env(max_cycles=200), num_cycles=200)
    parallel_seed_test(lambda: arena.parallel_env(max_cycles=200, action_type="normalized"), num_cycles=200)


def test_state():
    state_test(arena.env(max_cycles=50), arena.parallel_env(max_cycles=50), num_cycles=50)
    env = arena.parallel_env(num_robots=3)
    env.reset(seed=2)
    s = env.state()
    assert s.shape == env.state_space.shape == (36,) and env.state_space.contains(s)


def test_render(monkeypatch):
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")      # a real pygame window, invisible
    render_test(lambda render_mode=None: arena.env(max_cycles=100, render_mode=render_mode))


def _headless(monkeypatch):
    for var in ("SDL_VIDEODRIVER", "DISPLAY", "WAYLAND_DISPLAY"):
        monkeypatch.delenv(var, raising=False)


def test_human_render_without_a_display_draws_offscreen_with_one_warning(monkeypatch):
    _headless(monkeypatch)
    with pytest.warns(RuntimeWarning, match="draws offscreen") as caught:
        env = arena.parallel_env(render_mode="human")
        env.reset(seed=1)
        for _ in range(3):
            env.step({a: env.action_space(a).sample() for a in env.agents})
    assert len([w for w in caught if issubclass(w.category, RuntimeWarning)]) == 1
    assert env.render() is None and env._renderer.offscreen
    env.close()


def test_human_render_with_a_video_driver_opens_a_window_without_a_warning(monkeypatch):
    import pygame  # noqa: F401  (the [human] extra, which [dev] pulls in)
    _headless(monkeypatch)
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")      # a real pygame window, invisible
    import warnings
    env = arena.parallel_env(render_mode="human")
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        env.reset(seed=1)
    assert not env._renderer.offscreen and env._renderer._screen is not None
    env.close()


def test_the_standard_checks_pass_headless(monkeypatch):
    """Gymnasium's check_env and PettingZoo's render_test on a machine with no display, no variables set."""
    import warnings
    from gymnasium.utils.env_checker import check_env
    _headless(monkeypatch)
    import robozoo
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        render_test(lambda render_mode=None: robozoo.env(opponents=["walls"], max_cycles=60,
                                                         render_mode=render_mode))
        import gymnasium
        check_env(gymnasium.make("robozoo/Arena-v0", opponent="walls", max_cycles=60).unwrapped)


def test_render_shows_robots():
    env = arena.parallel_env(render_mode="rgb_array")
    env.reset(seed=3)
    img = env.render()
    assert img.shape == (600, 800, 3) and img.dtype == np.uint8
    for b in env.arena.bodies:
        px, py = int(b.x), int(600 - b.y)
        patch = img[py - 18:py + 18, px - 18:px + 18].reshape(-1, 3)
        body_color = (patch.max(axis=1) > 60).sum()
        assert body_color > 300                 # the robot's body is drawn over the background
    assert (img.reshape(-1, 3).max(axis=1) > 60).sum() < 0.05 * 800 * 600
    assert img is not env.render()              # a new picture every call
    small = arena.parallel_env(render_mode="rgb_array", render_scale=0.5)
    small.reset(seed=3)
    assert small.render().shape == (300, 400, 3)


def _rollout(seed: int, steps: int):
    env = arena.parallel_env(num_robots=3)
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    trace = [obs]
    for _ in range(steps):
        if not env.agents:
            break
        actions = {a: env.action_space(a).low + rng.random(6) * (env.action_space(a).high - env.action_space(a).low)
                   for a in env.agents}
        obs, rew, term, trunc, _ = env.step(actions)
        trace.append((obs, rew, term, trunc))
    return trace, env.scores()


def _same(a, b):
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, (tuple, list)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, np.ndarray):
        return np.array_equal(a, b)
    return a == b


def test_same_seed_same_battle():
    t1, s1 = _rollout(7, 600)
    t2, s2 = _rollout(7, 600)
    assert len(t1) > 300
    assert _same(t1, t2) and s1 == s2
    t3, _ = _rollout(8, 600)
    assert not _same(t1, t3)


def test_malformed_actions_are_clipped_or_rejected():
    env = arena.parallel_env(nan="noop")
    env.reset(seed=1)
    a, b = env.agents
    obs, *_ = env.step({a: [1e9, -1e9, np.nan, np.inf, 99, -5], b: Intent(distance=np.nan, fire_power=np.nan)})
    for o in obs.values():
        assert np.all(np.isfinite(o)) and env.observation_space(a).contains(o)
    body = env.arena.bodies[0]
    assert abs(body.velocity) <= 1 and 0 <= body.heading < 360
    with pytest.raises(ValueError, match="expected 6"):
        env.step({a: [1, 2, 3], b: None})
    with pytest.raises(ValueError, match="not numeric"):
        env.step({a: "fire!", b: None})
    for _ in range(50):                       # the battle goes on after a rejected action
        env.step({a: [np.nan] * 6, b: [5, 5, 5, 5, 3, 8]})
    assert all(np.isfinite(v) for v in (body.x, body.y, body.energy, body.heading))
    d = arena.parallel_env(action_type="commands")
    d.reset(seed=1)
    with pytest.raises(ValueError, match="integer 0..4"):
        d.step({"robot_0": 7, "robot_1": 0})


@pytest.mark.parametrize("bad", [-1, -5, 5, 2.7, "3", True, np.array([3]), np.float64(1.0), None.__class__])
def test_an_invalid_discrete_action_raises_naming_agent_action_and_space(bad):
    from robozoo.arena.validation import ActionError
    d = arena.parallel_env(action_type="commands")
    d.reset(seed=1)
    with pytest.raises(ActionError, match=r"agent 'robot_0': action .* for Discrete\(5\)"):
        d.step({"robot_0": bad, "robot_1": 0})
    d.step({"robot_0": np.int64(4), "robot_1": np.array(0)})     # numpy integers and 0-d arrays are integers
    from robozoo.bots.envs import ArenaEnv
    g = ArenaEnv(opponent="sittingduck", action_type="discrete", max_cycles=20)
    g.reset(seed=1)
    with pytest.raises(ActionError, match=r"agent 'learner': action .* for Discrete\(5\)"):
        g.step(bad)


def test_nan_raises_unless_asked_for_and_every_agent_needs_one_action():
    from robozoo.arena.validation import ActionError
    env = arena.parallel_env()
    env.reset(seed=1)
    a, b = env.agents
    with pytest.raises(ActionError, match=r"agent 'robot_0': .*NaN in fire_power .*nan='noop'"):
        env.step({a: [0, 0, 0, 0, np.nan, 8], b: None})
    with pytest.raises(ActionError, match="no action for 'robot_1'"):
        env.step({a: [0] * 6})
    with pytest.raises(ActionError, match="'robot_9', which is no agent"):
        env.step({a: [0] * 6, b: None, "robot_9": [0] * 6})
    env.step({a: [0] * 6, b: None})                          # None: no new command
    with pytest.raises(ValueError, match="nan='sometimes' is not one of"):
        arena.parallel_env(nan="sometimes")
    with pytest.raises(ValueError, match="render_scale must be above 0"):
        arena.parallel_env(render_mode="rgb_array", render_scale=0)
    from robozoo.bots.envs import ArenaEnv
    with pytest.raises(ValueError, match="max_cycles must be at least 1"):
        ArenaEnv(opponent="walls", max_cycles=0)


def test_observation_bounds_are_honest():
    env = arena.parallel_env(num_robots=4, action_type="normalized", action_repeat=3)
    space = env.observation_space("robot_0")
    assert space.low.min() >= -1 and space.high.max() <= 2 and len(pettingzoo_env.OBS_FIELDS) == space.shape[0]
    obs, _ = env.reset(seed=4)
    seen = []
    rng = np.random.default_rng(0)
    while env.agents:
        obs, *_ = env.step({a: rng.uniform(-1, 1, 6) for a in env.agents})
        for o in obs.values():
            assert space.contains(o)
            seen.append(o)
    seen = np.array(seen)
    f = pettingzoo_env.OBS_FIELDS.index
    assert seen[:, f("rival_seen")].max() == 1            # robots find each other
    assert np.allclose(seen[:, f("heading_sin")] ** 2 + seen[:, f("heading_cos")] ** 2, 1, atol=1e-5)
    assert seen[:, f("bullet_hit")].max() == 1


def test_normalized_and_discrete_actions():
    env = arena.parallel_env(action_type="normalized")
    env.reset(seed=5)
    b = env.arena.bodies[0]
    h0 = b.heading
    env.step({"robot_0": [1, 1, 0, 0, -1, 1], "robot_1": [0] * 6})
    assert b.velocity == 1 and (b.heading - h0) % 360 == pytest.approx(10)
    assert env.action_space("robot_0").low.min() == -1 and env.action_space("robot_0").high.max() == 1
    d = arena.parallel_env(action_type="commands", action_repeat=4)
    d.reset(seed=5)
    b = d.arena.bodies[0]
    h0, t0 = b.heading, d.arena.time
    d.step({"robot_0": 0, "robot_1": 4})                    # turn right 10, fire 1
    assert d.arena.time == t0 + 4                           # action_repeat ticks per step
    assert (b.heading - h0) % 360 == pytest.approx(40)      # re-issued on every tick
    assert d.action_space("robot_0").n == len(pettingzoo_env.PAPER_ACTIONS) == 5


def test_reward_modes():
    calls = []

    def mine(env, agent, events):
        calls.append(agent)
        return -1.0

    for reward in ("score", "energy", mine):
        env = arena.parallel_env(reward=reward, action_type="commands")
        env.reset(seed=3)
        total = {a: 0.0 for a in env.agents}
        while env.agents:
            _, rew, *_ = env.step({"robot_0": 4, "robot_1": 0} if "robot_1" in env.agents else {"robot_0": 4})
            for a, r in rew.items():
                total[a] += r
        if reward == "score":
            assert total["robot_0"] == pytest.approx(env.result.rounds[-1].scores["robot_0"].total)
        elif reward == "energy":
            assert total["robot_0"] != 0 and min(total.values()) < 0    # costs and damage are negative
        else:
            assert total["robot_0"] == -len([c for c in calls if c == "robot_0"])


def test_supersuit_recipe_runs_across_round_ends():
    import supersuit as ss
    from robozoo.arena.wrappers import black_death, sb3_vec_env
    env = black_death(arena.parallel_env(num_robots=3, action_type="normalized", max_cycles=150))
    env = ss.frame_stack_v2(env, 3)
    env = ss.frame_skip_v0(env, (1, 3))                      # needs env.unwrapped.np_random
    venv = ss.pettingzoo_env_to_vec_env_v1(env)
    venv = sb3_vec_env(ss.concat_vec_envs_v1(venv, 2, num_cpus=0, base_class="gymnasium"))
    venv.seed(0)
    obs = venv.reset()
    assert np.array_equal(obs, (venv.seed(0), venv.reset())[1])     # seeded copies: seed + i
    assert obs.shape == (6, 33 * 3)
    dones = 0
    for _ in range(200):        # a copy's episode lasts 150 cycles, 50 to 150 steps (frame skip 1 to 3)
        obs, rew, done, infos = venv.step(np.stack([venv.action_space.sample() for _ in range(6)]))
        dones += int(done.sum())
    assert dones >= 6                                        # several episodes ended and restarted
    venv.close()


def test_black_death_keeps_dead_agents_until_the_end():
    from robozoo.arena.wrappers import black_death
    env = black_death(arena.parallel_env(num_robots=4, action_type="commands"))
    env.reset(seed=1)
    agents = list(env.agents)
    seen_dead = False
    while env.agents:
        assert env.agents == agents
        dead_before = [a for a in agents if a not in env.unwrapped.agents]
        obs, rew, term, trunc, _ = env.step({a: 4 for a in env.agents})
        if env.agents and dead_before:
            seen_dead = True
            for a in dead_before:
                assert not obs[a].any() and rew[a] == 0 and not term[a] and not trunc[a]
    assert seen_dead and all(term.values())


def test_space_dicts_and_close_ends_the_env():
    env = arena.parallel_env(num_robots=3)
    assert env.observation_spaces == {a: env.observation_space(a) for a in env.possible_agents}
    assert set(env.action_spaces) == set(env.possible_agents)
    env.reset(seed=1)
    env.step({a: [0] * 6 for a in env.agents})
    env.close()
    with pytest.raises(RuntimeError, match="this env is closed"):
        env.step({a: [0] * 6 for a in env.agents})
    with pytest.raises(RuntimeError, match="this env is closed"):
        env.reset(seed=2)
    from robozoo.bots.envs import ArenaEnv
    g = ArenaEnv(opponent="sittingduck")
    g.reset(seed=1)
    g.close()
    with pytest.raises(RuntimeError, match="this env is closed"):
        g.step(g.action_space.sample())


def test_action_type_names_mean_one_thing_in_every_env():
    """'discrete' is the paper's blocking calls (Gym and vector envs); the PettingZoo env's one-tick
    form is 'commands', and 'discrete' there is refused with that pointer; every env defaults to normalized."""
    import inspect
    from robozoo.bots.envs import ArenaEnv
    from robozoo.bots.vector_env import ArenaVectorEnv
    with pytest.raises(ValueError, match="action_type='commands'"):
        arena.parallel_env(action_type="discrete")
    with pytest.raises(ValueError, match="not one of raw, normalized, discrete"):
        ArenaEnv(action_type="commands")
    defaults = {cls: inspect.signature(cls).parameters["action_type"].default
                for cls in (pettingzoo_env.RobocodeParallelEnv, ArenaEnv, ArenaVectorEnv)}
    assert set(defaults.values()) == {"normalized"}


def test_discrete_modes_give_action_masks():
    from robozoo.bots.envs import ArenaEnv
    penv = arena.parallel_env(action_type="commands")
    _, infos = penv.reset(seed=0)
    assert all(i["action_mask"].tolist() == [1] * 5 for i in infos.values())
    _, _, _, _, infos = penv.step({a: 0 for a in penv.agents})
    assert all(i["action_mask"].dtype == np.int8 for i in infos.values())
    env = ArenaEnv(opponent="walls", action_type="discrete", actions="tactics", max_cycles=3)
    _, info = env.reset(seed=0)
    assert info["action_mask"].tolist() == [1] * 8
    assert "action_mask" in env.step(0)[4]
    assert "action_mask" not in ArenaEnv(opponent="walls").reset(seed=0)[1]


def test_one_rows_box_command_is_box_commands_to_the_bit():
    """The single env converts its one action row in Python floats (``box_command``); it must give
    the doubles ``box_commands`` (numpy, the vector env's) gives, NaN, inf, -0.0 and bounds included."""
    import math
    import random
    import struct

    from robozoo.arena.pettingzoo_env import box_command, box_commands
    odd = [math.nan, math.inf, -math.inf, 0.0, -0.0, 1.0, -1.0, 5e-324, -5e-324, 1e308, -1e308, 1000.0,
           -1000.0, 360.0, 3.0, 8.0, 1.0000001, -1.0000001]
    rng = random.Random(0)
    rows = [[rng.choice(odd) if rng.random() < 0.4 else rng.uniform(-2000, 2000) if rng.random() < 0.5
             else rng.uniform(-1.5, 1.5) for _ in range(6)] for _ in range(5000)]
    for action_type in ("raw", "normalized"):
        batch = box_commands(np.array(rows), action_type).tolist()
        for row, expected in zip(rows, batch):
            got = box_command(row, action_type)
            assert struct.pack("6d", *got) == struct.pack("6d", *expected), (action_type, row, got, expected)


def test_the_env_bench_runs_every_row(capsys):
    """``python -m tools.env_bench``'s rows each play (a row that crashed hid the ones after it)."""
    from tools import env_bench
    assert env_bench.main(["--seconds", "0.05", "--no-pettingzoo"]) == 0
    out = capsys.readouterr().out
    assert out.count("steps/s") == 6 and out.count("frames/s") == 2, out


def test_the_env_bench_draws_the_vector_envs_curve(tmp_path):
    from tools import env_bench
    rows = [("CartPole-v1, one env", 1e5), ("robozoo Gym env, one env", 2e4),
            ("robozoo vector env, batch core, 1 arenas, 1 thread", 2e5),
            ("robozoo vector env, batch core, 64 arenas, 1 thread", 5e5),
            ("robozoo vector env, batch core, 64 arenas, 2 threads", 8e5),
            ("robozoo vector env, loop core, 64 arenas, 1 process", 5e4),
            ("robozoo vector env, loop core, 1024 arenas, 2 processes", 8e4)]
    lines = env_bench.plot_curve(rows, str(tmp_path / "curve.png"))
    assert lines == {"batch core, 1 thread": [(1, 2e5), (64, 5e5)], "batch core, 2 threads": [(64, 8e5)],
                     "loop core, 1 process": [(64, 5e4)], "loop core, 2 processes": [(1024, 8e4)]}
    assert (tmp_path / "curve.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
