"""The tournament's pieces on hand-made results: schedule, storage, tables, ratings, stats, battle files."""
import json
import math
import sqlite3

import numpy as np
import pytest

from robozoo.arena.results import BattleResult, RoundResult
from robozoo.arena.scoring import Score
from robozoo.tournament import ratings, robocode_files, schedule, stats, tables
from robozoo.tournament.schedule import Settings
from robozoo.tournament.storage import Store


def ents(*names):
    return schedule.make_entrants(list(names))


# -- schedule -----------------------------------------------------------------------------------
def test_round_robin_schedule_pairs_every_two_bots_with_stable_distinct_seeds():
    t = schedule.schedule("round-robin", ents("a", "b", "c", "d"), Settings(rounds=3), seed=7, battles=2)
    assert len(t.battles) == 6 * 2
    assert {b.pairing for b in t.battles} == {("a", "b"), ("a", "c"), ("a", "d"), ("b", "c"), ("b", "d"), ("c", "d")}
    assert len({b.seed for b in t.battles}) == len(t.battles)
    again = schedule.schedule("round-robin", ents("a", "b", "c", "d"), Settings(rounds=3), seed=7, battles=2)
    assert again.battles == t.battles and again.id == t.id
    other = schedule.schedule("round-robin", ents("a", "b", "c", "d"), Settings(rounds=3), seed=8, battles=2)
    assert other.id != t.id and other.battles[0].seed != t.battles[0].seed
    # the second repetition swaps start order, the pairing key stays
    first = [b for b in t.battles if b.pairing == ("a", "b")]
    assert [b.labels for b in first] == [("a", "b"), ("b", "a")]
    # a pairing's seeds do not move when another bot joins
    bigger = schedule.schedule("round-robin", ents("a", "b", "c", "d", "e"), Settings(rounds=3), seed=7, battles=2)
    assert {b.seed for b in bigger.battles if b.pairing == ("a", "b")} == {b.seed for b in first}


def test_melee_and_series_schedules():
    m = schedule.schedule("melee", ents("a", "b", "c"), Settings(), battles=3)
    assert [b.labels for b in m.battles] == [("a", "b", "c")] * 3
    s = schedule.schedule("series", ents("a", "b"), Settings(), battles=4)
    assert len(s.battles) == 4 and all(set(b.labels) == {"a", "b"} for b in s.battles)


@pytest.mark.parametrize("mode,names,msg", [
    ("series", ("a", "b", "c"), "exactly two"),
    ("round-robin", ("a",), "at least two"),
    ("swiss", ("a", "b"), "round-robin, melee, series"),
])
def test_schedule_errors_are_one_line(mode, names, msg):
    with pytest.raises(schedule.ScheduleError) as e:
        schedule.schedule(mode, ents(*names), Settings())
    assert msg in str(e.value) and "\n" not in str(e.value)


def test_entrant_labels():
    e = schedule.make_entrants(["corners", "path/x.py:Foo", "other/y.py:Foo"])
    assert [x.label for x in e] == ["corners", "Foo", "other/y.py:Foo"]
    twins = schedule.make_entrants(["walls", "corners", "walls"])       # Robocode allows duplicates
    assert [e.label for e in twins] == ["walls (1)", "corners", "walls (2)"]
    assert [e.spec for e in twins] == ["walls", "corners", "walls"]


# -- hand-made results ------------------------------------------------------------------------
def score(total_survival=0.0, bullet=0.0, firsts=0, seconds=0, **kw):
    return Score(survival=total_survival, bullet_damage=bullet, firsts=firsts, seconds=seconds, **kw)


def battle(spec, rounds):
    """rounds: list of {name: (survival, bullet, first?)}"""
    rr = []
    for r in rounds:
        sc = {n: score(s, b, firsts=int(f), seconds=int(not f)) for n, (s, b, f) in r.items()}
        rr.append(RoundResult(scores=sc, ticks=100, survivors=[n for n, v in r.items() if v[2]]))
    names = list(spec.labels)
    return BattleResult(names=names, bots=names, seed=spec.seed, rounds=rr,
                        crashes={n: 0 for n in names}, skipped_turns={n: 0 for n in names})


@pytest.fixture
def rr_results():
    t = schedule.schedule("round-robin", ents("a", "b", "c"), Settings(rounds=2), seed=1, battles=2)
    # a beats everyone 3:1, b beats c 3:1 (scores chosen so percentages are exact)
    wins = {("a", "b"): "a", ("a", "c"): "a", ("b", "c"): "b"}
    out = []
    for spec in t.battles:
        w = wins[spec.pairing]
        l = [n for n in spec.pairing if n != w][0]
        out.append((spec, battle(spec, [{w: (50, 100, True), l: (0, 50, False)}] * 2)))
    return t, out


def test_robocode_table_sums_components_and_ranks(rr_results):
    t, res = rr_results
    lb = tables.build(t.mode, 2, t.seed, t.labels, res, bootstrap=50)
    by = {r.name: r for r in lb.rows}
    # a: 4 battles x 2 rounds x 150
    assert by["a"].score.total == pytest.approx(4 * 2 * 150)
    assert by["a"].score.firsts == 8 and by["c"].score.seconds == 8
    assert [r.name for r in lb.rows] == ["a", "b", "c"] and [r.rank for r in lb.rows] == [1, 2, 3]
    rows = tables.robocode_rows(lb)
    assert rows[0][:3] == ["1st", "a", f"1200 ({round(100 * 1200 / (1200 + 800 + 400))}%)"]
    assert tables.ROBOCODE_HEADER[:12] == ["Rank", "Robot", "Total Score", "Survival", "Surv Bonus", "Bullet Dmg",
                                           "Bullet Bonus", "Ram Dmg*2", "Ram Bonus", "1sts", "2nds", "3rds"]


def test_roborumble_metrics_by_hand(rr_results):
    t, res = rr_results
    lb = tables.build(t.mode, 2, t.seed, t.labels, res, bootstrap=50)
    by = {r.name: r.metrics for r in lb.rows}
    assert by["a"]["aps"] == pytest.approx(75.0)      # 150 / (150 + 50) in both pairings
    assert by["b"]["aps"] == pytest.approx(50.0)      # 25 vs a, 75 vs c
    assert by["c"]["aps"] == pytest.approx(25.0)
    assert by["a"]["pwin"] == 100 and by["b"]["pwin"] == 50 and by["c"]["pwin"] == 0
    assert by["a"]["survival_pct"] == 100 and by["b"]["survival_pct"] == 50
    # against c: a and b both 75 -> both NPP 50; against b: a 75, c 25 -> 100 / 0; against a: b = c = 25
    assert by["a"]["anpp"] == pytest.approx(75.0)
    assert by["c"]["anpp"] == pytest.approx(25.0)
    # votes: c's vote split a/b, b votes a, a's vote split b/c
    assert by["a"]["vote"] == pytest.approx(100 * 1.5 / 3)
    assert sum(m["vote"] for m in by.values()) == pytest.approx(100)
    # identical battles -> zero-width intervals around the point values
    r = {r.name: r for r in lb.rows}["a"]
    assert r.ci95["aps"] == pytest.approx((75.0, 75.0))


def test_json_document_schema(rr_results):
    t, res = rr_results
    doc = tables.to_json(tables.build(t.mode, 2, t.seed, t.labels, res, bootstrap=20))
    assert {"mode", "rounds", "seed", "bots", "pairings"} <= doc.keys()
    for b in doc["bots"]:
        assert {"name", "total_score", "survival", "survival_bonus", "bullet_damage", "bullet_bonus",
                "ram_damage", "ram_bonus", "firsts", "seconds", "thirds", "aps", "pwin", "survival_pct",
                "rating", "crashes", "skipped_turns"} <= b.keys()
    for p in doc["pairings"]:
        assert len(p["bots"]) == 2 and {"battles", "rounds"} <= p.keys()
        for k in ("total_score", "firsts", "bullet_damage", "ram_damage", "share"):
            assert set(p[k]) == set(p["bots"])
        assert sum(p["share"].values()) == pytest.approx(100)
    json.dumps(doc)   # serialisable
    back = tables.from_json(doc)
    assert tables.robocode_rows(back) == tables.robocode_rows(tables.build(t.mode, 2, t.seed, t.labels, res, bootstrap=20))


def test_melee_pairings_and_openskill():
    t = schedule.schedule("melee", ents("a", "b", "c"), Settings(rounds=1), battles=3)
    res = [(s, battle(s, [{"a": (100, 50, True), "b": (50, 20, False), "c": (0, 10, False)}])) for s in t.battles]
    lb = tables.build("melee", 1, 0, t.labels, res, bootstrap=10)
    assert lb.rating_system == ratings.OPENSKILL
    assert len(lb.pairings) == 3 and all(p.battles == 3 for p in lb.pairings)
    order = [r.name for r in sorted(lb.rows, key=lambda r: -r.rating)]
    assert order == ["a", "b", "c"]


def test_glicko2_rates_the_stronger_bot_higher(rr_results):
    t, res = rr_results
    system, rated = ratings.rate("round-robin", t.labels, res)
    assert system == ratings.GLICKO2
    assert rated["a"][0] > rated["b"][0] > rated["c"][0]
    assert all(rd < 350 for _r, rd in rated.values())
    # completion order does not matter
    assert ratings.rate("round-robin", t.labels, list(reversed(res)))[1] == rated


# -- storage ----------------------------------------------------------------------------------
def test_store_roundtrip_and_resume_bookkeeping(tmp_path, rr_results):
    t, res = rr_results
    db = tmp_path / "t.sqlite"
    with Store(db) as s:
        s.register(t.id, t.mode, t.config(), list(t.battles), "cmd")
        for spec, r in res[:3]:
            s.save(t.id, spec, r)
        s.save_failed(t.id, res[3][0], 3, "worker died")
        assert s.done(t.id) == {0, 1, 2}      # the failed one is tried again on a rerun
        done, failed = s.results(t.id)
        assert [d[1].as_dict() for d in done] == [r.as_dict() for _s, r in res[:3]]
        assert failed[0][1] == "worker died"
    con = sqlite3.connect(db)
    n = con.execute("SELECT COUNT(*) FROM round_scores WHERE tournament = ?", (t.id,)).fetchone()[0]
    assert n == 3 * 2 * 2                         # battles x rounds x robots, one row each
    cols = [r[1] for r in con.execute("PRAGMA table_info(round_scores)")]
    assert {"survival", "last_survivor_bonus", "bullet_damage", "bullet_kill_bonus", "ram_damage",
            "ram_kill_bonus", "firsts", "seconds", "thirds"} <= set(cols)


def test_store_reports_a_bad_file_in_one_line(tmp_path):
    bad = tmp_path / "bad.sqlite"
    bad.write_text("this is not a database" * 100)
    from robozoo.tournament.storage import StorageError
    with pytest.raises(StorageError) as e:
        Store(bad)
    assert "\n" not in str(e.value)


# -- statistics -------------------------------------------------------------------------------
def test_welch_ttest_matches_scipy():
    from scipy import stats as sps
    a = [50.0, 52.0, 47.6, 49.9]
    b = [70.0, 90.0, 94.2, 96.4]
    w = stats.welch_ttest(a, b)
    ref = sps.ttest_ind(a, b, equal_var=False)
    assert w.t_stat == pytest.approx(ref.statistic)
    assert w.p_two_tail == pytest.approx(ref.pvalue)
    assert w.p_one_tail == pytest.approx(sps.ttest_ind(a, b, equal_var=False, alternative="less").pvalue)
    # Welch-Satterthwaite by hand
    va, vb, na, nb = np.var(a, ddof=1), np.var(b, ddof=1), len(a), len(b)
    df = (va / na + vb / nb) ** 2 / ((va / na) ** 2 / (na - 1) + (vb / nb) ** 2 / (nb - 1))
    assert w.df == pytest.approx(df)
    assert w.t_stat == pytest.approx((np.mean(a) - np.mean(b)) / math.sqrt(va / na + vb / nb))
    assert w.t_critical_one_tail == pytest.approx(sps.t.ppf(0.95, df))
    assert w.t_critical_two_tail == pytest.approx(sps.t.ppf(0.975, df))


def test_welch_needs_two_values():
    with pytest.raises(ValueError, match="at least two"):
        stats.welch_ttest([1.0], [2.0, 3.0])


# -- Robocode files ---------------------------------------------------------------------------
BATTLE = """#Battle Properties
robocode.battleField.width=1000
robocode.battleField.height=700
robocode.battle.numRounds=4
robocode.battle.gunCoolingRate=0.2
robocode.battle.rules.inactivityTime=300
robocode.battle.hideEnemyNames=false
robocode.battle.selectedRobots=sample.Corners,sample.Walls*,sample.SpinBot 1.0
"""


def test_battle_file_parsing(tmp_path):
    p = tmp_path / "x.battle"
    p.write_text(BATTLE)
    bf = robocode_files.load(p, ["corners", "walls", "spinbot", "sittingduck"])
    assert bf.robots == ["corners", "walls", "spinbot"]
    assert (bf.width, bf.height, bf.rounds, bf.gun_cooling_rate, bf.inactivity_time) == (1000, 700, 4, 0.2, 300)
    assert bf.ignored == ["robocode.battle.hideEnemyNames"]


def test_battle_file_errors_name_the_problem(tmp_path):
    p = tmp_path / "x.battle"
    p.write_text(BATTLE.replace("sample.Walls*", "sample.Nosuch"))
    with pytest.raises(robocode_files.BattleFileError, match="'sample.Nosuch'.*known bots: corners"):
        robocode_files.load(p, ["corners", "walls", "spinbot"])
    p.write_text(BATTLE.replace("numRounds=4", "numRounds=four"))
    with pytest.raises(robocode_files.BattleFileError, match="numRounds"):
        robocode_files.load(p, ["corners", "walls", "spinbot"])


def test_results_file_format():
    rows = [tables.BotRow(name="sample.Walls", score=Score(survival=150, last_survivor_bonus=30, bullet_damage=300.4,
                                                           bullet_kill_bonus=50, firsts=3)),
            tables.BotRow(name="sample.Corners", score=Score(bullet_damage=80.5, seconds=3))]
    text = tables.results_file(rows, 3)
    lines = text.splitlines()
    assert lines[0] == "Results for 3 rounds"
    assert lines[1].split("\t")[:3] == ["Robot Name", "    Total Score    ", "Survival"]
    assert lines[2] == "1st: sample.Walls\t530 (87%)\t150\t30\t300\t50\t0\t0\t3\t0\t0\t"
    assert lines[3].startswith("2nd: sample.Corners\t81 (13%)\t0\t")
    assert tables.results_file(rows[:1], 1).startswith("Results for 1 round\n")


def test_shipped_example_battle_file_parses():
    from pathlib import Path
    p = Path(__file__).resolve().parents[1] / "examples" / "corners-vs-walls.battle"
    bf = robocode_files.load(p, ["corners", "walls"])
    assert bf.robots == ["corners", "walls"] and bf.rounds == 10
