"""The DQN's research tools (tools/dqn): compare, probe, first_scan and keep_learning on real battles."""
import numpy as np
import pytest

from robozoo.agents.dqn.bot import PAPER_CHECKPOINT
from tools.dqn import compare, first_scan, keep_learning, probe


def test_first_scan_replays_the_rounds_of_a_multi_round_battle(capsys):
    """--battle-rounds: the traced rounds are the very rounds the registered bot plays in that battle."""
    from robozoo.bots.battle import run_battle
    rows = first_scan.first_scans(str(PAPER_CHECKPOINT), rounds=1, battle_rounds=2, seed=190, epsilon=0.2,
                                  repeat=True)
    played = run_battle(["dqn-paper", "sittingduck"], rounds=2, seed=190, hang_timeout_s=0)
    assert [(r["seed"], r["round"]) for r in rows] == [(190, 1), (190, 2)]
    assert [r["ticks"] for r in rows] == [x.ticks for x in played.rounds]      # the same play, tick for tick
    assert [r["won"] for r in rows] == [x.survivors == ["dqn-paper"] for x in played.rounds]
    assert all(r["decisions"] > 0 and r["shots"] > 0 for r in rows)
    assert all(r["first_seen"] == 0 and r["blind_shots"] == 0 for r in rows)   # the opening sweep found it
    with pytest.raises(SystemExit) as exc:
        first_scan.main(["no-such.pt"])
    assert exc.value.code == 2 and "not found" in capsys.readouterr().err


def test_keep_learning_plays_the_training_path_frozen_or_learning(capsys):
    """tools.dqn.keep_learning: the same start positions, a frozen network makes no update, a learning one does."""
    frozen = keep_learning.play(str(PAPER_CHECKPOINT), battles=1, seed=6, n_envs=1)
    assert frozen["battles"] == 1 and frozen["updates"] == 0 and abs(sum(frozen["shares"].values()) - 1) < 0.01
    learning = keep_learning.play(str(PAPER_CHECKPOINT), battles=1, seed=6, n_envs=1, learn=True, learning_starts=64,
                                  replay_ratio=0.05)
    assert learning["updates"] > 0
    with pytest.raises(SystemExit) as exc:
        keep_learning.main(["no-such.pt", "--battles", "1"])
    assert exc.value.code == 2 and "not found" in capsys.readouterr().err


def test_compare_runs_paired_tests(tmp_path):
    out = tmp_path / "cmp"
    assert compare.main(["--agents", "dqn-fixed-strafe_cw_fire3,dqn-fixed-retreat_fire1", "--opponents",
                         "sittingduck,walls", "--seeds", "5,6", "--rounds", "1", "--workers", "1",
                         "--no-progress", "--out", str(out)]) == 0
    md = out.with_suffix(".md").read_text()
    assert "| dqn-fixed-retreat_fire1 |" in md and "Paired one-sided t-tests" in md
    import json
    res = json.loads(out.with_suffix(".json").read_text())
    test = res["paired_tests"]["dqn-fixed-strafe_cw_fire3 vs dqn-fixed-retreat_fire1"]
    assert test["pairs"] == 4 and test["agent"] == "dqn-fixed-strafe_cw_fire3"
    assert len(res["rows"]) == 8


def test_frames_probe_collects_labelled_stacks():
    data = probe.collect(20, seed=9)
    plain, aim, ego, fit, true, y = data[0]             # one stack per robozoo.agents.dqn.frames.FRAME_STYLES
    assert plain.shape == aim.shape == ego.shape == fit.shape == true.shape == (4, 80, 80) and y.shape == (5,)
    assert (aim > 0).sum() > (plain > 0).sum()          # the aim ray adds pixels
    assert ego[-1, 40, 40] == fit[-1, 40, 40] == true[-1, 40, 40] == 255   # the gun-up views have the agent at their centre
    assert np.allclose(y[0] ** 2 + y[1] ** 2, 1, atol=1e-5)


def test_compare_reuses_a_network_s_rows_only_while_its_checkpoint_is_unchanged(tmp_path):
    """A registered network (dqn-paper) is keyed by its checkpoint's hash, as dqn@PATH is; bots
    without a network have none, so their rows are always reusable."""
    import shutil
    copy = tmp_path / "paper.pt"
    shutil.copy(PAPER_CHECKPOINT, copy)
    assert compare.weights_hash("dqn-paper") == compare.weights_hash(f"dqn@{copy}~0.2") is not None
    assert compare.weights_hash("dqn-paper-scripted") is None and compare.weights_hash("sittingduck") is None
    copy.write_bytes(copy.read_bytes() + b"\0")
    assert compare.weights_hash(f"dqn@{copy}") != compare.weights_hash("dqn-paper")
