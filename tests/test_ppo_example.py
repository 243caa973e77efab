"""The CleanRL-style PPO example on the vector env runs end to end on a tiny budget, and the presets."""
import importlib.util
import json
import sys
from pathlib import Path

import gymnasium
import numpy as np

import robozoo

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "ppo_vector.py"


def _example():
    spec = importlib.util.spec_from_file_location("ppo_vector", EXAMPLE)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod               # dataclasses look their module up there
    spec.loader.exec_module(mod)
    return mod


def test_ppo_trains_evaluates_and_writes_its_curve(tmp_path):
    ppo = _example()
    args = ppo.Args(env_id="robozoo/Duck-v0", total_timesteps=1024, num_envs=8, num_steps=64, max_cycles=40,
                    eval_episodes=8, screen_episodes=2, num_minibatches=2, update_epochs=1, out=str(tmp_path))
    result = ppo.main(args)
    saved = json.loads((tmp_path / "result.json").read_text())
    assert saved["ppo"]["episodes"] == saved["random"]["episodes"] == 8
    assert len(saved["best_constant"]["action"]) == 6 and 0.0 <= saved["ppo"]["win_rate"] <= 1.0
    assert (tmp_path / "agent.pt").exists() and result["train_seconds"] > 0
    rows = (tmp_path / "curve.csv").read_text().splitlines()
    assert rows[0] == "step,seconds,win_rate,mean_return,episodes" and len(rows) >= 2


def test_held_out_seeds_are_beyond_every_training_seed():
    """Training battles draw seeds from [0, 2**31); the evaluation starts at 2**31."""
    ppo = _example()
    env = robozoo.make_vec(2, opponent="walls", max_cycles=3)
    env.reset(seed=0)
    for _ in range(8):
        env.step(np.zeros((2, 6), np.float32))
    assert all(r.seed < ppo.HELD_OUT for r in env.results())


def test_presets_are_the_arena_with_their_defaults():
    for env_id, kwargs in robozoo.PRESETS.items():
        venv = gymnasium.make_vec(env_id, num_envs=2, vectorization_mode="vector_entry_point").unwrapped
        assert venv.lanes.config.width == kwargs["width"] and venv.lanes.max_cycles == kwargs["max_cycles"]
        single = gymnasium.make(env_id).unwrapped
        assert single.penv.robot_names == venv.robot_names
    assert gymnasium.make("robozoo/Walls-v0", width=500).unwrapped.penv.config.width == 500
