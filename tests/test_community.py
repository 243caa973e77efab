"""The community stand-ins (qbot, net, bl4ck): they load, fight, replay, and their trainers learn."""
from __future__ import annotations

import hashlib
import json
import random

import numpy as np
import pytest

from robozoo.bots.battle import run_battle
from robozoo.bots.community import train as community_train
from robozoo.bots.community.bl4ck import GENES, load_genome
from robozoo.bots.community.bl4ck import train as bl4ck_train
from robozoo.bots.community.net import load_net
from robozoo.bots.community.net import train as net_train
from robozoo.bots.community.qbot import QTable, load_table
from robozoo.bots.community.qbot import train as qbot_train
from robozoo.bots.community.qbot.bot import PARAMS_FILE as QBOT_FILE
from robozoo.bots.registry import available, resolve

BOTS = ("qbot", "net", "bl4ck")


@pytest.mark.parametrize("name", BOTS)
def test_bot_loads_and_plays_a_short_battle(name):
    assert available()[name].kind == "community"
    resolve(name)
    result = run_battle([name, "walls"], rounds=2, seed=3)
    assert result.crashes[name] == 0
    assert len(result.rounds) == 2
    assert result.totals[name].total > 0


@pytest.mark.parametrize("name", BOTS)
def test_same_seed_same_battle(name):
    a = run_battle([name, "spinbot"], rounds=1, seed=11).as_dict()
    b = run_battle([name, "spinbot"], rounds=1, seed=11).as_dict()
    assert a == b


def test_qbot_learns_online_without_writing_its_file():
    before = hashlib.sha256(QBOT_FILE.read_bytes()).hexdigest()
    run_battle(["qbot", "tracker"], rounds=2, seed=5)
    assert hashlib.sha256(QBOT_FILE.read_bytes()).hexdigest() == before


def test_qbot_training_step_changes_the_table(tmp_path):
    out = tmp_path / "qbot.json"
    a = qbot_train.build_parser().parse_args(
        ["--battles", "1", "--rounds", "1", "--opponents", "sittingduck", "--out", str(out),
         "--curve-dir", str(tmp_path), "--no-progress"])
    table = qbot_train.train(a)
    assert any(v != 0.0 for row in table.q for v in row)
    saved = load_table(out)
    assert saved.q == [[round(v, 4) for v in row] for row in table.q]
    assert (tmp_path / "qbot-curve.csv").read_text().count("\n") == 2
    assert (tmp_path / "qbot-curve.png").stat().st_size > 0


def test_net_training_step_changes_the_weights(tmp_path):
    out = tmp_path / "net.npz"
    a = net_train.build_parser().parse_args(
        ["--battles", "1", "--rounds", "1", "--opponents", "sittingduck", "--learning-starts", "8",
         "--out", str(out), "--curve-dir", str(tmp_path), "--no-progress", "--seed", "4"])
    start = net_train.QNet.random(a.hidden, np.random.default_rng(a.seed))
    net = net_train.train(a)
    assert not np.allclose(start.w1, net.w1)
    assert np.allclose(load_net(out).w1, net.w1, atol=1e-6)
    assert (tmp_path / "net-curve.png").stat().st_size > 0


def test_bl4ck_generation_changes_the_genomes(tmp_path):
    a = bl4ck_train.build_parser().parse_args(["--population", "4", "--elite", "1"])
    rng = random.Random(0)
    pop = [[rng.random() for _ in GENES] for _ in range(4)]
    fit = [0.1, 0.9, 0.5, 0.3]
    new = bl4ck_train.next_generation(pop, fit, a, rng)
    assert new[0] == pop[1]                                # the elite survives unchanged
    assert all(g not in pop for g in new[1:])              # the rest are new children
    assert all(0.0 <= v <= 1.0 for g in new for v in g)


def test_bl4ck_training_writes_a_genome(tmp_path):
    out = tmp_path / "bl4ck.json"
    rc = community_train.main(["bl4ck", "--population", "2", "--generations", "1", "--rounds", "1",
                               "--opponents", "sittingduck", "--out", str(out),
                               "--curve-dir", str(tmp_path), "--no-progress"])
    assert rc == 0
    genome = load_genome(out)
    assert set(genome) == set(GENES)
    assert all(lo <= genome[k] <= hi for k, (lo, hi) in GENES.items())


def test_trainer_help_and_bad_input(capsys, tmp_path):
    with pytest.raises(SystemExit) as exc:
        community_train.main(["qbot", "--help"])
    assert exc.value.code == 0
    assert "--alpha" in capsys.readouterr().out
    assert community_train.main(["nosuchbot"]) == 2
    assert community_train.main(["net", "--opponents", "nosuchbot", "--out", str(tmp_path / "n.npz"),
                                 "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "unknown bot 'nosuchbot'" in err and "Traceback" not in err


def test_corrupt_parameter_files_say_how_to_fix(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    with pytest.raises(ValueError, match="tournament train qbot"):
        load_table(bad)
    bad.write_text(json.dumps({"genes": {"lead": 1}}))
    with pytest.raises(ValueError, match="tournament train bl4ck"):
        load_genome(bad)
    with pytest.raises(ValueError, match="tournament train net"):
        load_net(tmp_path / "missing.npz")
    with pytest.raises(ValueError):
        QTable([[0.0]])


def test_report_writes_markdown_csv_and_figure(tmp_path):
    from tools import community_report as report
    out = tmp_path / "community.md"
    rc = report.main(["--bots", "qbot,bl4ck", "--opponents", "walls", "--battles", "2", "--rounds", "1",
                      "--check-battles", "0", "--out", str(out), "--data-dir", str(tmp_path / "data"),
                      "--no-progress"])
    assert rc == 0
    text = out.read_text()
    assert "python -m tools.community_report --bots qbot,bl4ck" in text
    assert "| qbot | walls |" in text and "| qbot | bl4ck |" in text
    assert (tmp_path / "data" / "fig11.png").stat().st_size > 0
    assert (tmp_path / "data" / "fig11.csv").read_text().count("\n") == 3
    assert report.wilson95(0, 10)[0] == 0.0 and report.wilson95(10, 10)[1] == pytest.approx(1.0)
