"""The tournament command against hostile input (issue 10): plugins that exit or hang at import,
numbers that are not, damaged databases, bad output paths, look-alike labels, changed bots; and a
default tournament with attacking file plugins that must equal the one with their benign twins.
Where the machine refuses sandboxed bots (``refusal.py``), the attacking plugins are refused in
one line instead, and the tests that are not about the sandbox trust their benign plugins."""
import hashlib
import json
import sqlite3
from pathlib import Path

import pytest

from refusal import REFUSED, check_refused
from robozoo.tournament.cli import main

ATTACKS = Path(__file__).resolve().parent / "hostile_bots" / "attacks.py"


def cli(capsys, *argv):
    rc = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return rc, out, err


FIELD = "400x400"      # the attacking plugins' tournaments: small, so their rounds are short


def run(capsys, tmp_path, bots, *extra, name="t"):
    js = tmp_path / f"{name}.json"
    rc, out, err = cli(capsys, "run", "--bots", bots, "--rounds", 1, "--workers", 1, "--db", tmp_path / f"{name}.sqlite",
                       "--json", js, "--out", "", "--quiet", *extra)
    assert rc == 0, err
    return json.loads(js.read_text()), err


def rows(doc, *names):
    return [{k: v for k, v in b.items() if k not in ("rank", "rating", "rating_rd", "ci95", "name")}
            for b in sorted(doc["bots"], key=lambda b: b["name"]) if b["name"] in names]


@pytest.fixture(scope="module")
def twin(tmp_path_factory):
    """The benign tournament of Twin,walls,corners (on the FIELD) that each attacking one must equal."""
    if REFUSED:
        return None
    tmp = tmp_path_factory.mktemp("twin")
    js = tmp / "twin.json"
    rc = main(["run", "--bots", f"{ATTACKS}:Twin,walls,corners", "--rounds", "1", "--workers", "1", "--field", FIELD,
               "--db", str(tmp / "twin.sqlite"), "--json", str(js), "--out", "", "--quiet"])
    assert rc == 0
    return json.loads(js.read_text())


@pytest.mark.parametrize("attack", ["StorePatch", "GcTamper", "RulesPoison"])
def test_attacking_plugins_change_nothing_but_their_own_result(capsys, tmp_path, twin, attack):
    """A tournament of X,walls,corners (default settings but a 400x400 field); X is the attacker
    under its twin's name, so every battle has the twin tournament's seed: the whole leaderboard
    must be the twin's, the battle between walls and corners included."""
    hostile = tmp_path / f"{attack}.py"
    source = ATTACKS.with_name("store_patch.py") if attack == "StorePatch" else ATTACKS
    hostile.write_text(source.read_text() + f"\n\nTwin = {attack}\n")
    if REFUSED:        # the attacker is refused in one line, and nothing of it ran here
        rc, _, err = cli(capsys, "run", "--bots", f"{hostile}:Twin,walls,corners", "--rounds", 1, "--workers", 1,
                         "--db", tmp_path / "r.sqlite", "--out", "", "--quiet")
        lines = err.strip().splitlines()
        assert rc == 2 and lines[0].startswith(f"cannot play bot '{hostile}:Twin': refusing") and len(lines) == 2
        import robozoo.tournament.storage as storage
        assert storage.Store.save.__module__ == "robozoo.tournament.storage"
        assert check_refused(f"{hostile}:Twin", trusted=f"{ATTACKS}:Twin", tmp_path=tmp_path)
        return
    doc, _ = run(capsys, tmp_path, f"{hostile}:Twin,walls,corners", "--field", FIELD, name=attack)
    assert doc["tournament"] != twin["tournament"]          # other code, other id
    assert doc["battles_played"] == 3 and doc["failed_battles"] == []
    assert rows(doc, "Twin", "walls", "corners") == rows(twin, "Twin", "walls", "corners"), attack
    assert doc["pairings"] == twin["pairings"]
    # the stored rows were not rewritten by the patched Store (it never ran in this process)
    db = sqlite3.connect(tmp_path / f"{attack}.sqlite")
    assert db.execute("SELECT SUM(survival) FROM round_scores").fetchone()[0] > 0


def test_exit_or_hang_at_import_skips_the_plugin(capsys, tmp_path):
    (tmp_path / "exits.py").write_text("import sys\nsys.exit(0)\n")
    (tmp_path / "hangs.py").write_text("while True:\n    pass\n")
    doc, err = run(capsys, tmp_path, f"{tmp_path}/exits.py:A,{tmp_path}/hangs.py:B,walls,corners",
                   "--plugin-start-timeout", 0.8, "--skip-broken")   # (the one that exits does in about 0.2 s)
    skipped = [l for l in err.splitlines() if l.startswith("skipping bot")]
    if REFUSED:                                   # refused before any of their code runs
        assert len(skipped) == 2 and all("refusing to run a sandboxed bot" in l for l in skipped)
    else:
        assert len(skipped) == 2 and "SystemExit" in skipped[0] and "did not start within" in skipped[1]
    assert doc["battles_played"] == 1


@pytest.mark.parametrize("flag,value", [("--turn-budget-ms", "nan"), ("--gun-cooling-rate", "nan"),
                                        ("--gun-cooling-rate", "inf"), ("--seed", "-1"), ("--rounds", "0"),
                                        ("--battles", "-2"), ("--workers", "0"), ("--battle-timeout", "nan"),
                                        ("--max-skipped-turns", "0"), ("--inactivity-time", "-5"),
                                        ("--turn-budget-ms", "-1"), ("--rounds", "1e3")])
def test_every_number_is_checked_up_front(capsys, flag, value):
    rc, _, err = cli(capsys, "run", "--bots", "corners,walls", flag, value, "--out", "")
    assert rc == 2 and err.count("\n") == 1 and flag in err and "Traceback" not in err


def test_ttest_numbers_too(capsys):
    for flag, value in (("--alpha", "nan"), ("--alpha", "1.5"), ("--seed", "-1")):
        rc, _, err = cli(capsys, "ttest", "--bot", "corners", flag, value)
        assert rc == 2 and flag in err


def _digest(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def test_damaged_databases_give_one_line_and_keep_their_contents(capsys, tmp_path):
    base, _ = run(capsys, tmp_path, "corners,walls", name="good")
    good = tmp_path / "good.sqlite"
    db = sqlite3.connect(good)
    db.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    db.close()
    # a bad row
    bad_row = tmp_path / "badrow.sqlite"
    bad_row.write_bytes(good.read_bytes())
    db = sqlite3.connect(bad_row)
    db.execute("UPDATE battles SET result = '{not json'")
    db.commit()
    db.close()
    # garbage in the middle of the file
    mid = tmp_path / "mid.sqlite"
    data = bytearray(good.read_bytes())
    data[len(data) // 3: len(data) // 3 + 3000] = b"\xde\xad" * 1500
    mid.write_bytes(bytes(data))
    # somebody else's SQLite file
    other = tmp_path / "other.sqlite"
    db = sqlite3.connect(other)
    db.execute("CREATE TABLE invoices (id INTEGER, amount REAL)")
    db.execute("INSERT INTO invoices VALUES (1, 9.5)")
    db.commit()
    db.close()
    for path in (bad_row, mid, other):
        before = _digest(path)
        for argv in (["show", "--db", path], ["run", "--bots", "corners,walls", "--rounds", 1, "--db", path,
                                              "--out", "", "--quiet"]):
            rc, _, err = cli(capsys, *argv)
            assert rc == 2 and err.count("\n") == 1 and "Traceback" not in err, (path, err)
        assert _digest(path) == before, path


def test_bad_output_paths_are_refused_before_playing(capsys, tmp_path):
    rc, _, err = cli(capsys, "run", "--bots", "corners,walls", "--json", tmp_path, "--db", tmp_path / "x.sqlite",
                     "--out", "")
    assert rc == 2 and "is a folder" in err and not (tmp_path / "x.sqlite").exists()
    (tmp_path / "f").write_text("")
    rc, _, err = cli(capsys, "run", "--bots", "corners,walls", "--out", tmp_path / "f", "--db", tmp_path / "y.sqlite")
    assert rc == 2 and "is a file" in err
    rc, _, err = cli(capsys, "run", "--bots", "corners,walls", "--db", tmp_path, "--out", "")
    assert rc == 2 and "is a folder" in err


def test_a_plugin_named_like_a_built_in_gets_its_own_row(capsys, tmp_path):
    (tmp_path / "c.py").write_text((ATTACKS.read_text()) + "\n\nclass Corners(Twin):\n    pass\n")
    trust = ("--trusted", f"{tmp_path}/c.py:Corners") if REFUSED else ()     # (labels, not the sandbox)
    doc, _ = run(capsys, tmp_path, f"{tmp_path}/c.py:Corners,corners", *trust)
    names = [b["name"] for b in doc["bots"]]
    assert len(names) == 2 and "corners" in names and f"{tmp_path}/c.py:Corners" in names


def test_the_id_follows_plugin_code_and_learned_weights(capsys, tmp_path, monkeypatch):
    from robozoo.tournament.schedule import Settings, make_entrants, schedule
    p = tmp_path / "bot.py"
    p.write_text(ATTACKS.read_text())
    ident = lambda: schedule("round-robin", make_entrants([f"{p}:Twin", "walls"]), Settings(), 0).id  # noqa: E731
    first = ident()
    p.write_text(ATTACKS.read_text() + "\n# changed\n")
    assert ident() != first
    ck = lambda: schedule("round-robin", make_entrants(["qbot", "dqn"]), Settings(), 0).id  # noqa: E731
    shipped = ck()
    other = tmp_path / "other.pt"
    other.write_bytes(b"other weights")
    monkeypatch.setenv("ROBOZOO_DQN_CHECKPOINT", str(other))
    assert ck() != shipped
    plain = schedule("round-robin", make_entrants(["corners", "walls"]), Settings(), 0)
    assert "fingerprints" not in plain.config()     # built-in only: the id is what it always was
