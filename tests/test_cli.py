"""The `tournament` command line: help for every flag, and one-line errors for bad input."""
import argparse
import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import pytest

from robozoo.tournament.cli import build_parser, main

README = Path(__file__).resolve().parents[1] / "README.md"


def run_flags() -> list[str]:
    """Every long option of `tournament run`, read from the real parser."""
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    return [a.option_strings[-1] for a in sub.choices["run"]._actions
            if a.option_strings and a.option_strings[-1].startswith("--") and a.option_strings[-1] != "--help"]


def one_line_error(capsys, argv, *needles):
    rc = main(argv)
    out, err = capsys.readouterr()
    assert rc == 2
    lines = [l for l in err.splitlines() if l.strip()]
    assert len(lines) == 1, err
    assert lines[0].startswith("tournament: error:")
    assert "Traceback" not in err
    for n in needles:
        assert n in lines[0], lines[0]
    return lines[0]


def test_run_help_explains_every_flag(capsys):
    flags = run_flags()
    assert len(flags) >= 20 and {"--bots", "--rounds", "--turn-budget-ms", "--plugin-start-timeout"} <= set(flags)
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    for action in sub.choices["run"]._actions:
        assert action.help and action.help.strip(), action.option_strings     # no flag without an explanation
    with pytest.raises(SystemExit) as e:
        main(["run", "--help"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    readme = README.read_text()
    for flag in flags:
        assert flag in out, flag
        assert f"`{flag}" in readme, f"{flag} is not in the README's table of `tournament run` flags"
    assert "round-robin" in out and "RoboRumble" in out


@pytest.mark.parametrize("sub", ["bots", "show", "ttest"])
def test_subcommand_help(capsys, sub):
    with pytest.raises(SystemExit):
        main([sub, "--help"])
    assert "usage: tournament " + sub in capsys.readouterr().out


def test_unknown_bot(capsys, tmp_path):
    one_line_error(capsys, ["run", "--bots", "corners,nosuchbot", "--db", str(tmp_path / "t.sqlite")],
                   "unknown bot 'nosuchbot'", "tournament bots")
    one_line_error(capsys, ["run", "--bots", "corners,wals", "--db", str(tmp_path / "t.sqlite")],
                   "did you mean walls?")


def test_unknown_flag_gets_a_did_you_mean(capsys):
    one_line_error(capsys, ["run", "--bots", "corners,walls", "--rounsd", "3"], "unrecognized arguments",
                   "did you mean --rounds?")


def test_a_broken_bot_stops_the_run_unless_skip_broken(capsys, tmp_path):
    broken = tmp_path / "broken.py"
    broken.write_text("import nonexistent_module_xyz\n")
    db = tmp_path / "t.sqlite"
    rc = main(["run", "--bots", f"corners,walls,{broken}:Bot", "--db", str(db), "--quiet", "--out", ""])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 2 and "Traceback" not in "".join(err)
    assert err[0].startswith(f"cannot play bot '{broken}:Bot'") and "failed to import" in err[0]
    assert err[1].startswith("tournament: error: 1 of the bots cannot play") and "--skip-broken" in err[1]
    assert not db.exists()                       # nothing was played or stored
    rc = main(["run", "--bots", f"corners,walls,{broken}:Bot", "--db", str(db), "--quiet", "--out", "",
               "--skip-broken", "--rounds", "1"])
    assert rc == 0 and capsys.readouterr().err.startswith(f"skipping bot '{broken}:Bot'")


def test_bad_mode(capsys):
    one_line_error(capsys, ["run", "--bots", "corners,walls", "--mode", "swiss"],
                   "unknown mode 'swiss'", "round-robin, melee, series")


@pytest.mark.parametrize("field", ["800by600", "800x", "100x100"])
def test_malformed_field(capsys, field):
    one_line_error(capsys, ["run", "--bots", "corners,walls", "--field", field], f"'{field}'", "800x600")


def test_series_needs_two_bots(capsys, tmp_path):
    one_line_error(capsys, ["run", "--bots", "corners,walls,spinbot", "--mode", "series",
                            "--db", str(tmp_path / "t.sqlite")], "exactly two")


def test_bad_number_and_backend(capsys):
    one_line_error(capsys, ["run", "--bots", "corners,walls", "--rounds", "many"], "--rounds")
    one_line_error(capsys, ["run", "--bots", "corners,walls", "--backend", "slurm"], "local, ray")
    one_line_error(capsys, ["ttest", "--bot", "spinbot", "--battles", "10"], "at least two")
    one_line_error(capsys, ["ttest", "--bot", "spinbot", "--battles", "10,x"], "--battles")


def test_no_bots_given(capsys):
    one_line_error(capsys, ["run"], "--bots")


def test_missing_battle_file(capsys, tmp_path):
    one_line_error(capsys, ["run", "--battle-file", str(tmp_path / "none.battle")], "cannot read battle file")


def test_show_without_database(capsys, tmp_path):
    one_line_error(capsys, ["show", "--db", str(tmp_path / "none.sqlite")], "no tournament database")


def test_show_bad_json(capsys, tmp_path):
    p = tmp_path / "x.json"
    p.write_text("{}")
    one_line_error(capsys, ["show", "--json", str(p)], "not a `tournament run --json` document")


def test_train_dispatch_errors(capsys):
    one_line_error(capsys, ["train", "corners"], "no trainer for 'corners'", "dqn")
    for bot, module in (("dqn", "robozoo.agents.dqn.train"), ("qbot", "robozoo.bots.community.qbot.train")):
        try:
            present = importlib.util.find_spec(module) is not None
        except ModuleNotFoundError:
            present = False
        if not present:
            one_line_error(capsys, ["train", bot], f"trainer for '{bot}'", "not in this install")


def test_bots_lists_kinds(capsys):
    assert main(["bots", "--json"]) == 0
    import json
    bots = {b["name"]: b for b in json.loads(capsys.readouterr().out)}
    assert bots["corners"]["kind"] == "standard"
    assert {"name", "kind", "origin"} <= bots["walls"].keys()


def test_module_entry_point_runs():
    p = subprocess.run([sys.executable, "-m", "robozoo.tournament", "--help"], capture_output=True, text=True, timeout=60)
    assert p.returncode == 0 and "run" in p.stdout and "ttest" in p.stdout


def test_show_list_gives_bots_date_mode_seed_and_battles(capsys, tmp_path):
    import time
    db = str(tmp_path / "t.sqlite")
    assert main(["run", "--bots", "corners,sittingduck", "--rounds", "1", "--seed", "7", "--db", db,
                 "--quiet", "--out", ""]) == 0
    capsys.readouterr()
    assert main(["show", "--db", db, "--list"]) == 0
    out = capsys.readouterr().out
    row = [l for l in out.splitlines() if "round-robin" in l][0]
    assert "corners, sittingduck" in row and "│ 7 " in row and "1/1" in row
    assert time.strftime("%Y-%m-%d", time.gmtime()) in row


def test_terminal_text_loses_its_control_characters():
    from robozoo.tournament.views import plain
    assert plain("evil\x1b]52;c;aGk=\x07name\x1b[8m") == "evil?]52;c;aGk=?name?[8m"


def test_duplicate_bots_play_with_robocode_labels(capsys, tmp_path):
    js = tmp_path / "d.json"
    assert main(["run", "--bots", "walls,walls,corners", "--rounds", "1", "--db", str(tmp_path / "t.sqlite"),
                 "--json", str(js), "--out", "", "--quiet"]) == 0
    doc = json.loads(js.read_text())
    assert sorted(b["name"] for b in doc["bots"]) == ["corners", "walls (1)", "walls (2)"]
    assert ["walls (1)", "walls (2)"] in [p["bots"] for p in doc["pairings"]]


def test_bots_and_a_battle_files_robots_must_agree(capsys, tmp_path):
    bf = tmp_path / "a.battle"
    bf.write_text("robocode.battle.selectedRobots=sample.Corners,sample.Walls\nrobocode.battle.numRounds=1\n")
    one_line_error(capsys, ["run", "--bots", "spinbot,walls", "--battle-file", str(bf)], "disagree",
                   "give one of them")


def test_show_takes_the_tournament_id_as_an_argument(capsys, tmp_path):
    db = str(tmp_path / "t.sqlite")
    assert main(["run", "--bots", "corners,sittingduck", "--rounds", "1", "--db", db, "--quiet", "--out", ""]) == 0
    capsys.readouterr()
    assert main(["show", "--db", db, "--list"]) == 0
    tid = [l for l in capsys.readouterr().out.splitlines() if "round-robin" in l][0].split("│")[1].strip()
    assert main(["show", tid, "--db", db, "--bot", "corners", "--log"]) == 0
    assert "no console output from corners" in capsys.readouterr().out
    one_line_error(capsys, ["show", tid, "--id", "ffff", "--db", db], "two tournament ids")


def test_ttest_names_a_bot_it_skips_in_one_line(capsys, tmp_path):
    broken = tmp_path / "broken.py"
    broken.write_text("import nonexistent_module_xyz\n")
    rc = main(["ttest", "--bot", "corners", "--opponents", f"{broken}:Bot", "--battles", "1,2", "--rounds", "1",
               "--db", str(tmp_path / "t.sqlite"), "--quiet"])
    err = capsys.readouterr().err
    assert "Traceback" not in err and f"skipping bot '{broken}:Bot'" in err and rc == 2
