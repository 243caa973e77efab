"""The RL examples run on small budgets, and one of them is shown to learn."""
import importlib.util
import sys
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def _example(name: str):
    import stable_baselines3  # noqa: F401  (the [rl] extra, which [dev] pulls in)
    spec = importlib.util.spec_from_file_location(f"example_{name}", EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def test_ppo_supersuit_learns_to_beat_sittingduck(tmp_path):
    """PPO through SuperSuit: untrained it destroys SittingDuck in no held-out round; after a short
    run (the example's third command, about 8 s on one core) it wins most of them, and its
    learning curve is drawn."""
    out = _example("sb3_ppo_supersuit").main(
        ["--opponent", "sittingduck", "--timesteps", "10240", "--envs", "8", "--n-steps", "128", "--field", "400",
         "--max-cycles", "200", "--stack", "1", "--repeat", "4", "--gamma", "0.95", "--lr", "1e-3",
         "--log-std-init", "-0.5", "--seed", "1", "--eval-rounds", "10", "--plot", str(tmp_path / "ppo.png")])
    assert out["untrained"]["won"] <= 1
    assert out["trained"]["won"] >= out["untrained"]["won"] + 5
    assert len(out["curve"]) >= 4                       # a learning curve, one row per PPO update
    assert (tmp_path / "ppo.png").stat().st_size > 0


def test_sb3_dqn_gym_runs(tmp_path):
    out = _example("sb3_dqn_gym").main(["--timesteps", "1200", "--max-cycles", "60", "--eval-rounds", "1",
                                         "--plot", str(tmp_path / "dqn.png")])
    assert len(out["curve"]) == 5 and (tmp_path / "dqn.png").stat().st_size > 0


def test_cleanrl_dqn_frames_runs():
    out = _example("cleanrl_dqn_frames").main(["--total-timesteps", "300", "--learning-starts", "100",
                                                "--max-cycles", "60", "--log-every", "2"])
    assert out["episodes"] >= 2 and out["curve"]
