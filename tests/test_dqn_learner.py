"""A real DQN update changes the weights; checkpoints round-trip and bad files fail in one line.

torch and the learner come in through fixtures, not at collection (see TORCH_TESTS in
tests/conftest.py)."""
import numpy as np
import pytest

from robozoo.agents.dqn.replay_buffer import StreamReplayBuffer


@pytest.fixture
def torch():
    import torch
    torch.set_num_threads(1)
    return torch


@pytest.fixture
def learning(torch):
    from robozoo.agents.dqn import learner
    return learner


def _filled(n=64, n_step=1):
    """A replay buffer of one arena's 4x80x80 frame stacks, a round ending every 20 steps."""
    buf = StreamReplayBuffer(256, 1, (4, 80, 80), np.uint8, n_step=n_step, seed=0)
    rng = np.random.default_rng(0)
    for i in range(n):
        buf.add(rng.integers(0, 256, (1, 4, 80, 80), dtype=np.uint8), np.array([i % 5]),
                np.array([rng.normal()], np.float32), np.array([i % 20 == 19]))
    return buf


@pytest.mark.parametrize("settings", [{}, dict(double=True, dueling=True, n_step=3, loss="mse")],
                         ids=["plain", "double-dueling-3step-mse"])
def test_one_training_step_changes_the_weights(torch, learning, settings):
    cfg = learning.LearnerConfig(obs="frames", **settings)
    learner = learning.Learner(cfg, seed=0)
    buf = _filled(n_step=cfg.n_step)
    before = [p.detach().clone() for p in learner.q.parameters()]
    td = learner.update(buf.sample(8))
    assert td.shape == (8,) and np.isfinite(td).all()
    assert any(not torch.equal(a, b) for a, b in zip(before, learner.q.parameters()))
    assert learner.counters.updates == 1


def test_target_network_is_copied_every_target_update(torch, learning):
    learner = learning.Learner(learning.LearnerConfig(obs="frames", target_update=2), seed=0)
    buf = _filled()
    learner.update(buf.sample(4))
    assert not all(torch.equal(a, b) for a, b in zip(learner.q.parameters(), learner.target.parameters()))
    learner.update(buf.sample(4))
    assert all(torch.equal(a, b) for a, b in zip(learner.q.parameters(), learner.target.parameters()))


def test_save_load_round_trip(tmp_path, torch, learning):
    learner = learning.Learner(learning.LearnerConfig(obs="frames", dueling=True), seed=3)
    learner.update(_filled().sample(4))
    learner.counters.env_steps = 7
    path = tmp_path / "dqn.pt"
    learner.save(path, {"actions": ["a"] * 5})
    back = learning.Learner.load(path)
    x = torch.randint(0, 256, (2, 4, 80, 80), dtype=torch.uint8)
    assert torch.equal(learner.q(x), back.q(x))
    assert back.config.dueling and back.counters.env_steps == 7
    assert back.counters.updates == 1
    slim = tmp_path / "slim.pt"
    learner.save(slim, with_optimizer=False)
    assert slim.stat().st_size < path.stat().st_size
    assert torch.equal(learning.load_policy_net(slim)(x), learner.q(x))


def test_missing_and_corrupt_checkpoints_are_one_line_errors(tmp_path, torch, learning):
    with pytest.raises(learning.CheckpointError) as e:
        learning.read_checkpoint(tmp_path / "nope.pt")
    assert "not found" in str(e.value) and "\n" not in str(e.value)
    bad = tmp_path / "bad.pt"
    bad.write_bytes(b"this is not a checkpoint")
    with pytest.raises(learning.CheckpointError) as e:
        learning.read_checkpoint(bad)
    assert "corrupt" in str(e.value) and "\n" not in str(e.value)
    other = tmp_path / "other.pt"
    torch.save({"weights": 1}, other)
    with pytest.raises(learning.CheckpointError, match="not a robozoo DQN checkpoint"):
        learning.load_policy_net(other)


def test_checkpoints_with_retired_fields_still_load(learning):
    """The shipped checkpoints carry config["optimizer"] = "adam" and counters["battles"/"stage_done"]."""
    from robozoo.agents.dqn.bot import DEFAULT_CHECKPOINT
    state = learning.read_checkpoint(DEFAULT_CHECKPOINT)
    assert state["config"]["optimizer"] == "adam" and "battles" in state["counters"]
    back = learning.Learner.load(DEFAULT_CHECKPOINT)
    assert back.counters.updates == state["counters"]["updates"] and back.config.double == state["config"]["double"]


def test_the_learners_defaults_are_the_training_configs(learning):
    from dataclasses import fields

    from robozoo.agents.dqn.config import Config
    table = Config()
    LearnerConfig = learning.LearnerConfig
    for f in fields(LearnerConfig):
        if f.name != "n_actions":
            assert getattr(LearnerConfig(), f.name) == getattr(table, f.name), f.name
    assert LearnerConfig.from_config(Config(gamma=0.5, obs="frames"), n_actions=8) == LearnerConfig(
        n_actions=8, gamma=0.5, obs="frames")
