"""The replay buffer of lockstep arenas, the worker arenas' autoreset, the vector observation, the references."""
import numpy as np
import pytest

from robozoo.agents.dqn.replay_buffer import StreamReplayBuffer


def test_replay_buffer_n_step_returns_stop_at_round_end():
    rb = StreamReplayBuffer(capacity=40, n_envs=2, obs_shape=(1,), n_step=3, gamma=0.5, seed=0)
    # env 0: rewards 1, 2, 4, 8 ... with a round end after step 2; env 1: all rewards 1, never done
    for t in range(10):
        rb.add(np.array([[t], [100 + t]], np.float32), np.array([t % 3, 1]),
               np.array([2.0 ** t, 1.0], np.float32), np.array([t == 2, False]))
    b = rb.sample(400)
    for i in range(400):
        t, env = int(b.obs[i, 0]) % 100, int(b.obs[i, 0] >= 100)
        if env == 1:
            assert b.returns[i] == pytest.approx(1 + 0.5 + 0.25) and b.not_done[i] == 1
            assert b.next_obs[i, 0] == b.obs[i, 0] + 3 and b.discounts[i] == pytest.approx(0.125)
        elif t <= 2:     # the round ends at step 2: no bootstrap, the return stops there
            assert b.not_done[i] == 0
            assert b.returns[i] == pytest.approx(sum(0.5 ** (k - t) * 2.0 ** k for k in range(t, 3)))
        else:
            assert b.not_done[i] == 1 and b.next_obs[i, 0] == t + 3
    assert [len(rows) for e, rows in rb.episodes()] == [3]      # env 0's one complete round


def test_replay_buffer_save_and_load_round_trip(tmp_path):
    rb = StreamReplayBuffer(capacity=20, n_envs=2, obs_shape=(3,), seed=1)
    for t in range(15):
        rb.add(np.full((2, 3), t, np.float32), np.array([1, 2]), np.ones(2, np.float32), np.zeros(2, bool))
    rb.save(tmp_path / "r.npz")
    other = StreamReplayBuffer(capacity=20, n_envs=2, obs_shape=(3,), seed=9)
    assert other.load(tmp_path / "r.npz")
    assert other.pos == rb.pos and other.size == rb.size
    assert np.array_equal(other.sample(8).obs, rb.sample(8).obs)    # the sampler's state came back too
    assert not StreamReplayBuffer(capacity=20, n_envs=1, obs_shape=(3,)).load(tmp_path / "r.npz")


def test_arenas_autoreset_report_round_ends_and_battles():
    from robozoo.agents.dqn.arenas import ArenaVecEnv
    from robozoo.bots.actions import TACTICS_ACTIONS
    envs = ArenaVecEnv(2, ["sittingduck"], "vector", TACTICS_ACTIONS, rounds=2, seed=3)
    try:
        obs = envs.reset()
        assert obs.shape == (2, 19) and np.all(np.abs(obs) <= 1)
        dones, battles, steps = 0, [], 0
        while len(battles) < 2:
            obs, rewards, d, infos = envs.step(np.array([4, 5]))   # strafe and fire power 3
            dones += int(d.sum())
            battles += [i["battle"] for i in infos if "battle" in i]
            steps += 1
            assert np.all(np.isfinite(rewards)) and np.all(np.abs(obs) <= 1)
        assert dones >= 2 * len(battles)          # every round ends with a done (2 rounds a battle)
        for b in battles:
            assert b["opponent"] == "sittingduck" and b["rounds"] == 2 and b["round_wins"] == 2
            assert sum(b["actions"]) > 0 and b["score_share"] > 0.9
    finally:
        envs.close()


def test_reference_bots_are_registered_and_replay_exactly():
    from robozoo.bots.battle import run_battle
    from robozoo.bots.registry import available
    names = available()
    assert {"dqn-random", "dqn-paper", "dqn-fixed-strafe_cw_fire3", "dqn-fixed-retreat_fire1"} <= set(names)
    a = run_battle(["dqn-random", "spinbot"], rounds=2, seed=4)
    b = run_battle(["dqn-random", "spinbot"], rounds=2, seed=4)
    assert [r.scores["dqn-random"].total for r in a.rounds] == [r.scores["dqn-random"].total for r in b.rounds]
    fixed = run_battle(["dqn-fixed-strafe_cw_fire3", "sittingduck"], rounds=1, seed=4)
    assert fixed.rounds[0].survivors == ["dqn-fixed-strafe_cw_fire3"]


def test_arenas_exit_when_the_learner_is_killed():
    import os
    import signal
    import subprocess
    import sys
    import time
    code = ("from robozoo.agents.dqn.arenas import ArenaVecEnv; from robozoo.bots.actions import TACTICS_ACTIONS; "
            "import os, numpy as np; e = ArenaVecEnv(2, ['walls'], 'vector', TACTICS_ACTIONS); e.reset(); "
            "print(' '.join(str(p.pid) for p in e.procs), flush=True); e.step(np.zeros(2)); os.kill(os.getpid(), 9)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    pids = [int(p) for p in out.stdout.split()]
    assert len(pids) == 2
    deadline = time.time() + 20
    while time.time() < deadline and any(_alive(p) for p in pids):
        time.sleep(0.2)
    assert not any(_alive(p) for p in pids), "orphaned arenas keep running"


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().split()[2] != "Z"
    except FileNotFoundError:
        return False
