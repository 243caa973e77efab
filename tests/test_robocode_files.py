"""Robocode's file formats (robozoo.tournament.robocode_files): .battle and -results, read and written."""
import pytest

from robozoo.arena.scoring import Score
from robozoo.arena.settings import DEFAULT
from robozoo.tournament import robocode_files as rf

KNOWN = ["corners", "walls", "spinbot", "sittingduck", "tracker"]


def test_battle_file_round_trip():
    bf = rf.BattleFile(path="x.battle", robots=["corners", "walls", "spinbot"], width=1000, height=700,
                       rounds=4, gun_cooling_rate=0.2, inactivity_time=300,
                       positions=[(100.0, 120.5, 0.0), (700.0, 500.0, 180.0), (82.099999, 300.0, 45.0)])
    text = rf.write_battle(bf)
    assert "robocode.battle.selectedRobots=sample.Corners,sample.Walls,sample.SpinBot" in text
    assert "robocode.battle.initialPositions=(100,120.5,0),(700,500,180),(82.099999,300,45)" in text
    back = rf.read_battle(text, KNOWN, "x.battle")
    assert back == bf
    assert rf.read_battle(rf.write_battle(back), KNOWN, "x.battle") == bf


def test_battle_file_defaults_are_robocodes():
    bf = rf.read_battle("robocode.battle.selectedRobots=sample.Corners,sample.Walls\n", KNOWN)
    assert (bf.width, bf.height, bf.gun_cooling_rate, bf.inactivity_time) == (
        DEFAULT.width, DEFAULT.height, DEFAULT.gun_cooling_rate, DEFAULT.inactivity_time)
    assert bf.rounds == 10 and bf.positions is None      # Robocode's numRounds default


@pytest.mark.parametrize("line,match", [
    ("robocode.battleField.width=300", "outside Robocode's limits"),
    ("robocode.battleField.height=5001", "outside Robocode's limits"),
    ("robocode.battle.initialPositions=(1,2,3)", "1 positions for 2 robots"),
    ("robocode.battle.initialPositions=(1,2),(3,4)", "bad initial positions"),
    ("nonsense=1", "unknown key"),
])
def test_battle_file_errors(line, match):
    with pytest.raises(rf.RobocodeFileError, match=match):
        rf.read_battle(f"robocode.battle.selectedRobots=sample.Corners,sample.Walls\n{line}\n", KNOWN)


def test_results_file_round_trip():
    rows = [("sample.Walls", Score(survival=1750, last_survivor_bonus=350, bullet_damage=4092.4,
                                   bullet_kill_bonus=819.6, ram_damage=15.6, firsts=35)),
            ("sample.Corners", Score(bullet_damage=1970.5, ram_damage=2.4, seconds=35)),
            ("sample.Tracker", Score(survival=50, bullet_damage=10.49, thirds=1))]
    text = rf.results_text(rows, 35)
    assert text.startswith("Results for 35 rounds\nRobot Name\t")
    parsed = rf.parse_results(text)
    assert [r["name"] for r in parsed] == ["sample.Walls", "sample.Corners", "sample.Tracker"]
    assert [r["rank"] for r in parsed] == [1, 2, 3]
    for (name, s), r in zip(rows, parsed):
        assert r["total"] == rf.rounded(s.total)
        for key in rf.SCORE_KEYS:
            assert r[key] == (getattr(s, key) if key in ("firsts", "seconds", "thirds") else rf.rounded(getattr(s, key)))
    assert sum(r["pct"] for r in parsed) in (99, 100, 101)
    # one block per battle, as `tournament run --results` writes them
    blocks = rf.parse_results_blocks(text + rf.results_text(rows[:2], 1))
    assert [(n, len(rs)) for n, rs in blocks] == [(35, 3), (1, 2)]


def test_real_engine_results_file_parses():
    real = ("Results for 1 round\nRobot Name\t    Total Score    \tSurvival\tSurv Bonus\tBullet Dmg\tBullet Bonus\t"
            "Ram Dmg * 2\tRam Bonus\t 1sts \t 2nds \t 3rds \t\n"
            "1st: sample.Tracker\t180 (100%)\t50\t10\t100\t20\t0\t0\t1\t0\t0\t\n"
            "2nd: sample.SittingDuck\t0 (0%)\t0\t0\t0\t0\t0\t0\t0\t1\t0\t\n")
    rows = rf.parse_results(real)
    assert rows[0] == {"rank": 1, "name": "sample.Tracker", "total": 180, "pct": 100, "survival": 50,
                       "last_survivor_bonus": 10, "bullet_damage": 100, "bullet_kill_bonus": 20, "ram_damage": 0,
                       "ram_kill_bonus": 0, "firsts": 1, "seconds": 0, "thirds": 0}
    with pytest.raises(rf.RobocodeFileError):
        rf.parse_results("Results for 1 rounds\nRobot Name\n")
