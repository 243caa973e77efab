"""tournament rumble: a persistent 1v1 rumble that plays only what it lacks, with battle identity
independent of order, case and aliases, and a new version's pairings played again."""
import json
import sqlite3

import pytest

from robozoo.tournament.cli import main


def rumble(capsys, db, *args):
    js = db.parent / "r.json"
    rc = main(["rumble", "--db", str(db), "--quiet", "--json", str(js), "--workers", "2", *map(str, args)])
    out = capsys.readouterr()
    assert rc == 0, out.err
    return json.loads(js.read_text())


def battles(db):
    con = sqlite3.connect(db)
    return {k: json.loads(r) for k, r in con.execute("SELECT key, result FROM rumble_battles")}


def test_adding_a_bot_plays_only_its_pairings(capsys, tmp_path):
    db = tmp_path / "r.sqlite"
    assert rumble(capsys, db, "--bots", "corners,walls", "--rounds", 1)["played"] == 1
    doc = rumble(capsys, db, "--bots", "spinbot")
    assert doc["played"] == 2 and {b["name"] for b in doc["bots"]} == {"corners", "walls", "spinbot"}
    again = rumble(capsys, db, "--bots", "sample.Walls,Corners")       # aliases, case, another order
    assert again["played"] == 0 and again["bots"] == doc["bots"]
    topped = rumble(capsys, db, "--battles-per-pairing", 2)
    assert topped["played"] == 3 and all(p["battles"] == 2 for p in topped["pairings"])
    assert [p["name"] for p in topped["participants"]] == ["corners", "walls", "spinbot"]
    assert main(["rumble", "--db", str(db), "--rounds", "3"]) == 2            # settings are the first call's
    assert "plays rounds=1" in capsys.readouterr().err


def test_a_battle_does_not_depend_on_order_or_names(capsys, tmp_path):
    a, b = tmp_path / "a" / "r.sqlite", tmp_path / "b" / "r.sqlite"
    rumble(capsys, a, "--bots", "corners,walls", "--rounds", 1, "--seed", 9)
    rumble(capsys, b, "--bots", "sample.Walls,CORNERS", "--rounds", 1, "--seed", 9)
    assert battles(a) == battles(b) and len(battles(a)) == 1


def test_a_new_version_plays_its_pairings_again(capsys, tmp_path):
    bot = tmp_path / "mine.py"
    src = "from robozoo.bots import Robot\n\nclass Mine(Robot):\n    def run(self):\n        while True:\n            yield from self.ahead({})\n"
    bot.write_text(src.format(50))
    db = tmp_path / "r.sqlite"
    assert rumble(capsys, db, "--bots", f"corners,walls,{bot}:Mine", "--rounds", 1)["played"] == 3
    assert rumble(capsys, db, "--bots", f"{bot}:Mine")["played"] == 0          # same code: nothing to play
    bot.write_text(src.format(-50))                                            # a new version
    doc = rumble(capsys, db, "--bots", f"{bot}:Mine")
    assert doc["played"] == 2 and doc["battles"] == 3 and len(battles(db)) == 5   # old ones kept, unranked


def test_killing_a_rumble_loses_nothing(capsys, tmp_path):
    import os
    import signal
    import subprocess
    import sys
    import time
    db = tmp_path / "k" / "r.sqlite"
    cmd = [sys.executable, "-m", "robozoo.tournament", "rumble", "--db", str(db), "--bots",
           "corners,walls,spinbot,crazy", "--rounds", "2", "--workers", "1", "--quiet"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    t0 = time.time()
    while time.time() - t0 < 120 and proc.poll() is None:
        try:
            if sqlite3.connect(db).execute("SELECT COUNT(*) FROM rumble_battles").fetchone()[0] >= 2:
                break
        except sqlite3.Error:
            pass
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    kept = battles(db)
    assert 1 <= len(kept) < 6
    doc = rumble(capsys, db)                                   # the rest, nothing again
    assert doc["played"] == 6 - len(kept) and doc["battles"] == 6
    whole = tmp_path / "w" / "r.sqlite"
    rumble(capsys, whole, "--bots", "corners,walls,spinbot,crazy", "--rounds", 2)
    assert battles(db) == battles(whole)
