"""Tiny real training runs of the CleanRL-style loop: arenas, replay, updates, files, resume."""
import csv

import pytest

from robozoo.agents.dqn import train
from robozoo.agents.dqn.config import PRESETS, Config, parse
from robozoo.bots.actions import TACTICS_ACTIONS

TINY = ["--n-envs", "2", "--learning-starts", "64", "--batch-size", "16", "--buffer-size", "4000",
        "--checkpoint-every", "2", "--no-progress"]


def test_tiny_run_writes_checkpoint_logs_and_plots_then_resumes(tmp_path):
    out = tmp_path / "run"
    assert train.main(["--curriculum", "sittingduck:3@1.0-0.5", "--out", str(out), *TINY]) == 0
    rows = list(csv.DictReader(open(out / "battles.csv")))
    assert len(rows) >= 3 and {r["opponent"] for r in rows} == {"sittingduck"}
    assert sum(int(rows[0][f"a_{a}"]) for a in TACTICS_ACTIONS) > 0
    diag = list(csv.DictReader(open(out / "diagnostics.csv")))
    assert diag and float(diag[-1]["decisions_per_s"]) > 0 and int(diag[-1]["episodes"]) >= 1
    for png in ("score.png", "actions.png", "actions_per_opponent.png", "q_vs_returns.png"):
        assert (out / png).stat().st_size > 1000
    first = _learner().load(out / "dqn.pt")
    assert first.counters.updates > 0 and first.extra["actions"] == list(TACTICS_ACTIONS)
    assert first.config.obs == "vector" and first.extra["progress"]["stage"] == 1

    # resume with one more stage: counters and the battle log continue
    assert train.main(["--curriculum", "sittingduck:3@1.0-0.5,walls:2@0.2", "--out", str(out), "--resume",
                       "--no-plots", *TINY]) == 0
    rows2 = list(csv.DictReader(open(out / "battles.csv")))
    assert len(rows2) > len(rows) and "walls" in {r["opponent"] for r in rows2[len(rows):]}
    assert _learner().load(out / "dqn.pt").counters.updates > first.counters.updates
    assert (out / "dqn-after-stage2.pt").exists()


def test_paper_preset_trains_the_cnn_on_frames(tmp_path):
    out = tmp_path / "paper"
    # one battle of the untrained CNN against SpinBot lasts ~600 decisions (against SittingDuck, which
    # never ends it, ~4000); one update per 50 of them is ~10 updates
    assert train.main(["--preset", "paper", "--curriculum", "spinbot:1@0.1", "--out", str(out),
                       "--no-plots", *TINY, "--replay-ratio", "0.02", "--n-envs", "1"]) == 0     # one battle: one arena
    learner = _learner().load(out / "dqn.pt")
    assert learner.config.obs == "frames" and learner.config.n_actions == 5 and learner.counters.updates > 0


def test_presets_and_flags():
    assert parse([]) == Config()
    paper = parse(["--preset", "paper"])
    assert (paper.obs, paper.actions, paper.gamma, paper.n_step, paper.double) == ("frames", "paper", 0.99, 1, False)
    assert parse(["--preset", "paper", "--gamma", "0.9"]).gamma == 0.9      # a flag beats the preset
    assert set(PRESETS["paper"]) <= set(Config.__dataclass_fields__)


def test_paper_fixed_preset_lists_a_reason_for_each_difference_from_the_paper():
    from robozoo.agents.dqn.config import PAPER_FIXED_REASONS
    fixed = parse(["--preset", "paper-fixed"])
    assert (fixed.actions, fixed.gamma, fixed.lr, fixed.obs) == ("paper", 0.99, 2.5e-4, "frames-ego-true")
    paper = parse(["--preset", "paper"])
    changed = {k for k in Config.__dataclass_fields__ if getattr(paper, k) != getattr(fixed, k)}
    assert changed == {setting for setting, *_ in PAPER_FIXED_REASONS}


@pytest.mark.parametrize("spec, fragment", [("walls", "bad --curriculum"), ("nobody:3", "unknown opponent"),
                                            ("walls:0", "at least 1 battle")])
def test_bad_curriculum_is_one_line(tmp_path, capsys, spec, fragment):
    assert train.main(["--curriculum", spec, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error:") and fragment in err and "\n" not in err


def test_curriculum_groups_and_epsilon_schedule():
    st = train.parse_curriculum("standard+qbot:100@1.0-0.1/0.5!4")[0]
    assert len(st.opponents) == 13 and st.opponents[-1] == "qbot" and st.until_wins == 4
    assert st.epsilon(0) == 1.0 and st.epsilon(25) == pytest.approx(0.55) and st.epsilon(80) == pytest.approx(0.1)


def test_bad_resume_checkpoint_is_one_line(tmp_path, capsys):
    (tmp_path / "dqn.pt").write_bytes(b"junk")
    assert train.main(["--out", str(tmp_path), "--resume", *TINY]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error:") and "corrupt" in err and "\n" not in err


def test_help_lists_every_hyperparameter(capsys):
    with pytest.raises(SystemExit):
        train.main(["--help"])
    out = capsys.readouterr().out
    for name in Config.__dataclass_fields__:
        assert "--" + name.replace("_", "-") in out


def test_same_seed_same_network_although_learning_overlaps_the_arenas(tmp_path):
    """The learner updates while the arena processes play the step (step_async / step_wait);
    nothing may depend on which side finishes first, so two runs give the same weights."""
    import torch
    runs = []
    for name in ("a", "b"):
        out = tmp_path / name
        assert train.main(["--curriculum", "sittingduck:8@0.5", "--out", str(out), "--no-plots", *TINY]) == 0
        runs.append(_learner().load(out / "dqn.pt"))
    assert runs[0].counters.updates == runs[1].counters.updates > 0
    for k, v in runs[0].q.state_dict().items():
        assert torch.equal(v, runs[1].q.state_dict()[k]), k


def test_compare_runs_plot_draws_each_run_and_rejects_a_missing_log(tmp_path, capsys):
    from robozoo.agents.dqn import plots
    paths = {}
    for label, wins in (("a", [0, 0, 1, 1]), ("b", [1, 1, 1, 1])):
        path = tmp_path / f"{label}.csv"
        path.write_text("battle,round_wins,rounds\n" + "".join(f"{i + 1},{w},1\n" for i, w in enumerate(wins)))
        paths[label] = path
    out = plots.compare_runs(paths, tmp_path / "cmp.png", window=2)
    assert out.stat().st_size > 1000
    with pytest.raises(SystemExit):
        plots.main(["--compare", f"a={tmp_path / 'nothing.csv'}", "--out", str(tmp_path / "x.png")])
    assert "no battles.csv" in capsys.readouterr().err


def _learner():
    """The learner class, imported by the tests that read a checkpoint, not at collection (see
    TORCH_TESTS in tests/conftest.py)."""
    from robozoo.agents.dqn.learner import Learner
    return Learner
