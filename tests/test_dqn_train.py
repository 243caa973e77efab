"""A tiny-budget run of the training command (CleanRL style): checkpoint, CSV, plots, resume."""
import csv

from agents.dqn import train
from agents.dqn.learner import Learner

# the aim action set kills SittingDuck even while acting randomly, which keeps the rounds short
TINY = ["--actions", "aim", "--battles", "1", "--rounds", "1", "--learning-starts", "64", "--train-freq", "16",
        "--batch-size", "8", "--buffer-size", "5000", "--threads", "1", "--no-progress"]


def test_tiny_training_run_writes_checkpoint_csv_and_plots(tmp_path, capsys):
    ckpt = tmp_path / "dqn.pt"
    assert train.main(["--stage", "sittingduck", "--checkpoint", str(ckpt), *TINY]) == 0
    rows = list(csv.DictReader(open(tmp_path / "battles.csv")))
    assert len(rows) == 1 and rows[0]["stage"] == "sittingduck" and rows[0]["opponent"] == "sittingduck"
    assert int(rows[0]["updates"]) > 0 and float(rows[0]["env_steps_per_s"]) > 0
    assert sum(int(rows[0][f"a_{a}"]) for a in ("turn_right_10", "fire_1", "face_enemy")) > 0
    assert (tmp_path / "sittingduck_score.png").stat().st_size > 1000
    assert (tmp_path / "sittingduck_actions.png").stat().st_size > 1000
    learner = Learner.load(ckpt)
    assert learner.counters.battles == {"sittingduck": 1} and learner.counters.updates > 0

    # resume: the finished stage is skipped, the next one continues from the saved weights
    assert train.main(["--stage", "corners", "--checkpoint", str(ckpt), "--resume", "--no-plots", *TINY]) == 0
    rows = list(csv.DictReader(open(tmp_path / "battles.csv")))
    assert [r["stage"] for r in rows] == ["sittingduck", "corners"]
    assert rows[1]["epsilon"] == "1.0"
    assert Learner.load(ckpt).counters.updates > learner.counters.updates


def test_bad_resume_checkpoint_is_one_line(tmp_path, capsys):
    bad = tmp_path / "dqn.pt"
    bad.write_bytes(b"junk")
    assert train.main(["--checkpoint", str(bad), "--resume", *TINY]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error:") and "corrupt" in err and "\n" not in err


def test_help_lists_every_open_choice(capsys):
    try:
        train.main(["--help"])
    except SystemExit:
        pass
    out = capsys.readouterr().out
    for flag in ("--lr", "--buffer-size", "--target-update", "--frame-skip", "--loss", "--optimizer",
                 "--double", "--dueling", "--prioritized", "--n-step", "--resume", "--checkpoint"):
        assert flag in out
