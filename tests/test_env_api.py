"""PettingZoo's own API tests, plus a long same-seed determinism check."""
import numpy as np
import pytest
from pettingzoo.test import api_test, parallel_api_test, render_test

import arena
from arena.commands import Intent


def test_parallel_api():
    parallel_api_test(arena.parallel_env(max_ticks=300), num_cycles=300)


def test_parallel_api_melee():
    parallel_api_test(arena.parallel_env(num_robots=10, max_ticks=200), num_cycles=200)


def test_aec_api():
    api_test(arena.env(max_ticks=300), num_cycles=300)


def test_render():
    render_test(lambda render_mode=None: arena.env(max_ticks=100, render_mode=render_mode))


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
    env = arena.parallel_env()
    env.reset(seed=1)
    a, b = env.agents
    obs, *_ = env.step({a: [1e9, -1e9, np.nan, np.inf, 99, -5], b: Intent(distance=np.nan, fire_power=np.nan)})
    for o in obs.values():
        assert np.all(np.isfinite(o[:8]))
    body = env.arena.bodies[0]
    assert abs(body.velocity) <= 1 and 0 <= body.heading < 360
    with pytest.raises(ValueError, match="expected 6"):
        env.step({a: [1, 2, 3], b: None})
    with pytest.raises(ValueError, match="not numeric"):
        env.step({a: "fire!", b: None})
    for _ in range(50):                       # the battle goes on after a rejected action
        env.step({a: [np.nan] * 6, b: [5, 5, 5, 5, 3, 8]})
    assert all(np.isfinite(v) for v in (body.x, body.y, body.energy, body.heading))
