"""Robocode's file formats (robozoo.tournament.robocode_files): .battle and -results, read and written."""
import pytest

from robozoo.arena.scoring import Score
from robozoo.arena.settings import DEFAULT
from robozoo.bots.battle import run_battle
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
    ("robocode.battle.initialPositions=(50,50,0),(90,90,0),(130,130,0)", "3 positions for 2 robots"),
    ("robocode.battle.initialPositions=(50,x,0)", "bad initial positions"),
    ("robocode.battle.initialPositions=(10,50,0)", "x 10 puts the robot outside the 800x600 field: keep x within 18..782"),
    ("nonsense=1", "unknown key"),
])
def test_battle_file_errors(line, match):
    with pytest.raises(rf.RobocodeFileError, match=match):
        rf.read_battle(f"robocode.battle.selectedRobots=sample.Corners,sample.Walls\n{line}\n", KNOWN)


# Robocode's own intro.battle (/usr/share/games/robocode/battles): a fixed spot and a random one
INTRO = ("robocode.battleField.width=800\nrobocode.battleField.height=600\nrobocode.battle.numRounds=1\n"
         "robocode.battle.selectedRobots=sample.Tracker,sample.SittingDuck\n"
         "robocode.battle.initialPositions=(50,50,0),(?,?,?)\n")


def test_robocodes_intro_battle_reads_its_question_marks():
    bf = rf.read_battle(INTRO, KNOWN)
    assert bf.robots == ["tracker", "sittingduck"]
    assert bf.positions == [(50.0, 50.0, 0.0), (None, None, None)]
    assert "robocode.battle.initialPositions=(50,50,0),(?,?,?)" in rf.write_battle(bf)
    assert rf.read_battle(INTRO.replace("(?,?,?)", "(300,?)"), KNOWN).positions[1] == (300.0, None, None)


def _first_spots(positions, seed: int, rounds: int = 3) -> list[tuple[tuple[float, float], ...]]:
    """Each round's spots of the two robots after its first tick (a robot moves at most 1 px in it)."""
    spots = []
    run_battle(["tracker", "sittingduck"], rounds=rounds, seed=seed, start_positions=positions,
               on_tick=lambda a: spots.append(tuple((b.x, b.y) for b in a.bodies)) if a.time == 1 else None)
    return spots


def test_a_question_mark_is_drawn_once_a_battle_and_a_number_is_kept():
    positions = rf.read_battle(INTRO, KNOWN).positions
    spots = _first_spots(positions, seed=1)
    for (tx, ty), _ in spots:
        assert abs(tx - 50) <= 1 and abs(ty - 50) <= 1          # Tracker starts every round at (50, 50)
    assert len({duck for _, duck in spots}) == 1                 # the duck's ?: one spot for the battle
    assert _first_spots(positions, seed=2)[0][1] != spots[0][1]  # drawn from the battle's seed


def test_a_spot_that_overlaps_a_robot_placed_before_it_is_random_as_in_robocode():
    spots = _first_spots([(100.0, 100.0, 0.0), (110.0, 110.0, 0.0)], seed=3)
    ducks = [duck for _, duck in spots]
    assert len(set(ducks)) == len(ducks) and (110.0, 110.0) not in ducks   # a fresh random spot each round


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


def test_real_engine_melee_results_keep_robocodes_copies_and_places():
    real = ("Results for 10 rounds\nRobot Name\t    Total Score    \tSurvival\tSurv Bonus\tBullet Dmg\tBullet Bonus\t"
            "Ram Dmg * 2\tRam Bonus\t 1sts \t 2nds \t 3rds \t\n"
            "1st: sample.Walls (1)\t2100 (41%)\t900\t140\t800\t160\t100\t0\t5\t2\t1\t\n"
            "2nd: sample.Walls (2)\t1900 (37%)\t850\t140\t700\t110\t100\t0\t4\t3\t2\t\n"
            "3rd: sample.RamFire\t1100 (22%)\t300\t70\t300\t30\t380\t20\t1\t2\t3\t\n")
    rows = rf.parse_results(real)
    assert [(r["rank"], r["name"]) for r in rows] == [(1, "sample.Walls (1)"), (2, "sample.Walls (2)"),
                                                      (3, "sample.RamFire")]
    assert rows[2]["ram_kill_bonus"] == 20 and rows[2]["thirds"] == 3
    with pytest.raises(rf.RobocodeFileError, match="malformed"):
        rf.parse_results("1st: sample.Walls\tlots\t1\t2\t3\t4\t5\t6\t7\t8\t9\n")
