"""tournament rumble: a persistent 1v1 or melee rumble that plays only what it lacks, with battle
identity independent of order, case and aliases, and a new version's pairings played again."""
import json
import sqlite3
from collections import Counter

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
    # qbot plays its Python code (a battle of two sample bots plays natively, in milliseconds, and the
    # whole rumble would be over before the kill)
    cmd = [sys.executable, "-m", "robozoo.tournament", "rumble", "--db", str(db), "--bots",
           "corners,walls,spinbot,qbot", "--rounds", "10", "--workers", "1", "--quiet"]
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
    rumble(capsys, whole, "--bots", "corners,walls,spinbot,qbot", "--rounds", 10)
    assert battles(db) == battles(whole)


def test_a_melee_rumble_plays_battles_of_all_its_bots_and_a_newcomer_only_its_own(capsys, tmp_path):
    db = tmp_path / "m.sqlite"
    doc = rumble(capsys, db, "--preset", "melee", "--bots", "corners,walls,spinbot", "--rounds", 1)
    assert doc["played"] == 1 and doc["mode"] == "melee" and doc["field"] == "1000x1000"
    assert {p["battles"] for p in doc["pairings"]} == {1} and len(doc["pairings"]) == 3   # every pair of the battle
    doc = rumble(capsys, db, "--bots", "tracker")
    (new,) = [b for k, b in battles(db).items() if "tracker" in k]
    assert doc["played"] == 1 and sorted(new["names"]) == ["corners", "spinbot", "tracker", "walls"]
    assert len(doc["pairings"]) == 6 and rumble(capsys, db, "--preset", "melee")["played"] == 0
    assert main(["rumble", "--db", str(db), "--preset", "1v1"]) == 2              # the first call's preset holds
    assert "plays mode='melee'" in capsys.readouterr().err


def test_a_melee_rumble_caps_its_battles_at_ten_bots_and_gives_every_bot_its_battles(tmp_path):
    from robozoo.tournament import rumble as rm
    with rm.Rumble(tmp_path / "m.sqlite") as r:
        r.settings({"mode": "melee"}, {"mode": "1v1", "rounds": 1, "seed": 0})
        r.join([rm.Participant(f"bot{i:02d}", "walls", f"fp{i}") for i in range(23)])
        plan = r.wanted(seed=5, per_pairing=2)
        again = r.wanted(seed=5, per_pairing=2)
    assert [s.group for s in plan] == [s.group for s in again]                   # the same plan every call
    assert all(len(s.bots) == rm.MELEE_BOTS for s in plan)
    per_bot = Counter(n for s in plan for n in s.labels)
    assert len(per_bot) == 23 and min(per_bot.values()) >= 2
    assert len(plan) <= -(-23 * 2 // rm.MELEE_BOTS) + 2                           # the fewest-battles bots fill each one
