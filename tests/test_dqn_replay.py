"""Replay rebuilds the exact online stacks, never across episodes; n-step and prioritized replay."""
import numpy as np
import pytest

from robozoo.agents.dqn.frames import stack_frames
from robozoo.agents.dqn.replay import PrioritizedReplay, ReplayBuffer, SumTree


def _fill(buf, episodes):
    """episodes: list of lengths; frame value = global step id (mod 256); reward = 1."""
    online = {}
    step = 0
    for length in episodes:
        frames = [np.full((80, 80), (step + i) % 256, np.uint8) for i in range(length)]
        for i, (f, s) in enumerate(zip(frames, stack_frames(frames))):
            online[step] = s
            buf.add(f, action=step % 5, reward=1.0, done=(i == length - 1), first=(i == 0))
            step += 1
    return online


def test_stacks_match_online_frame_stack_and_respect_episode_ends():
    buf = ReplayBuffer(200, stack=4, n_step=1, gamma=0.5, seed=1)
    online = _fill(buf, [3, 7, 5])
    b = buf.sample(256)
    for obs, nxt, idx, nd in zip(b.obs, b.next_obs, b.indices, b.not_done):
        assert np.array_equal(obs, online[int(idx)])
        if nd:
            assert np.array_equal(nxt, online[int(idx) + 1])
    ends = {2, 9, 14}
    assert all((int(i) in ends) == (nd == 0.0) for i, nd in zip(b.indices, b.not_done))


def test_ring_overwrite_never_yields_stale_stacks():
    buf = ReplayBuffer(20, seed=2)
    online = _fill(buf, [9, 13, 11, 6])     # 39 steps through a 20-slot ring
    b = buf.sample(300)
    for obs, idx in zip(b.obs, b.indices):
        step = max(s for s in online if s % 20 == int(idx))   # a slot holds its newest step
        assert np.array_equal(obs, online[step])


def test_n_step_returns_stop_at_episode_end():
    buf = ReplayBuffer(100, n_step=3, gamma=0.5, seed=3)
    _fill(buf, [5, 5])
    b = buf.sample(400)
    for idx, g, nd, disc in zip(b.indices, b.returns, b.not_done, b.discounts):
        left = 4 - int(idx) % 5              # steps after this one in its episode
        k = min(3, left + 1)
        assert g == pytest.approx(sum(0.5 ** j for j in range(k)))
        assert disc == pytest.approx(0.5 ** k)
        assert nd == (1.0 if left >= 3 else 0.0)


def test_sum_tree_samples_in_proportion():
    tree = SumTree(5)
    tree.set(np.arange(5), np.array([1.0, 0.0, 3.0, 0.0, 6.0]))
    assert tree.total == pytest.approx(10.0)
    assert tree.find(np.array([0.5, 1.5, 3.9, 4.1, 9.9])).tolist() == [0, 2, 2, 4, 4]


def test_prioritized_replay_weights_and_updates():
    buf = PrioritizedReplay(64, seed=4)
    _fill(buf, [10, 10])
    b = buf.sample(16)
    assert b.weights.max() == pytest.approx(1.0)
    buf.update_priorities(b.indices, np.full(16, 5.0))
    hot = int(b.indices[0])
    buf.update_priorities(np.arange(20), np.full(20, 1e-6))
    buf.update_priorities(np.array([hot]), np.array([100.0]))
    assert np.mean(buf.sample(64).indices == hot) > 0.5
