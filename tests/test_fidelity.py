"""Fidelity tooling (tools/fidelity.py) and robozoo behaviour the real Robocode engine established.

The expectations in the ``test_real_*`` cases come from real Robocode 1.9.3.9 battles cached in
``tests/data/fidelity-real.json`` (35 rounds, -DRANDOMSEED 1 and 2); the robozoo battles here
are short, so the margins are wide.
"""
from __future__ import annotations

import json

import pytest

from robozoo.tournament.robocode import battle as real_battle
from robozoo.tournament.robocode.engine import EngineError
from tools import fidelity as fd

RECORD = """<?xml version="1.0" encoding="UTF-8"?>
<record>
	<recordInfo robotCount="2" roundsCount="2" ver="1">
		<rounds>
			<turns value="3"/>
			<turns value="2"/>
		</rounds>
	</recordInfo>
	<turns>
		<turn round="0" turn="0" ver="1"><robots>
			<robot id="0" state="ACTIVE" energy="100.0" x="10.0" y="20.0" bodyHeading="3.141592653589793" gunHeading="0.0" radarHeading="0.0" gunHeat="3.0" velocity="0.0" name="sample.Corners"/>
			<robot id="1" state="ACTIVE" energy="100.0" x="50.0" y="60.0" bodyHeading="1.5707963267948966" gunHeading="0.0" radarHeading="0.0" gunHeat="3.0" velocity="0.0" name="sample.Walls"/>
		</robots><bullets/></turn>
		<turn round="0" turn="1" ver="1"><robots>
			<robot id="0" state="HIT_WALL" energy="97.0" x="10.0" y="21.0" bodyHeading="3.141592653589793" gunHeading="0.0" radarHeading="0.0" gunHeat="2.9" velocity="1.0" name="sample.Corners"/>
			<robot id="1" state="DEAD" energy="0.0" x="50.0" y="60.0" bodyHeading="1.5707963267948966" gunHeading="0.0" radarHeading="0.0" gunHeat="2.9" velocity="0.0" name="sample.Walls"/>
		</robots><bullets><bullet id="0-1" state="MOVING" power="3.0" x="12.0" y="30.0"/></bullets></turn>
		<turn round="1" turn="0" ver="1"><robots/><bullets/></turn>
	</turns>
</record>
"""


def test_record_xml_header_and_trace(tmp_path):
    p = tmp_path / "r.xml"
    p.write_text(RECORD)
    assert real_battle.read_ticks_per_round(p) == [3, 2]
    ticks = fd.parse_record_xml(p, 0, 10)
    assert [t["turn"] for t in ticks] == [0, 1]
    c0 = ticks[0]["robots"]["corners"]
    assert c0["heading"] == pytest.approx(180.0) and c0["x"] == 10.0 and c0["energy"] == 100.0
    assert ticks[1]["robots"]["walls"]["state"] == "DEAD"
    assert ticks[1]["bullets"] == [{"id": "0-1", "owner": "corners", "state": "MOVING", "power": 3.0,
                                    "x": 12.0, "y": 30.0}]
    assert len(fd.parse_record_xml(p, 0, 1)) == 1


def test_first_divergence():
    snap = {"x": 1.0, "y": 2.0, "heading": 359.999, "gun_heading": 0.0, "radar_heading": 0.0,
            "velocity": 0.0, "energy": 100.0, "gun_heat": 3.0, "state": "ACTIVE"}
    real = {"ticks": [{"turn": 1, "robots": {"a": dict(snap)}}, {"turn": 2, "robots": {"a": dict(snap)}}]}
    zoo = {"ticks": [{"turn": 1, "robots": {"a": dict(snap, heading=0.0, state="ACTIVE")}},
                     {"turn": 2, "robots": {"a": dict(snap, energy=99.0)}}]}
    d = fd.first_divergence(real, zoo)  # 359.999 vs 0.0 is within tolerance (wraps)
    assert (d["turn"], d["field"], d["real"], d["robozoo"]) == (2, "energy", 100.0, 99.0)
    zoo["ticks"][0]["robots"]["a"]["state"] = "HIT_WALL"
    assert fd.first_divergence(real, zoo)["field"] == "state"


def test_positions_parse_and_bad_input():
    assert fd.parse_positions("(100,100,0),(700.5,500,180)") == [(100, 100, 0), (700.5, 500, 180)]
    with pytest.raises(EngineError):
        fd.parse_positions("(1,2),(3,4,5)")


def test_cli_bad_bot_is_one_line(capsys):
    assert fd.main(["--robozoo-only", "--pairs", "corners:nosuchbot"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: unknown bot(s) nosuchbot") and "\n" not in err


def _entry(a, b, ta, tb, seed, fa=35, fb=0):
    return {"robots": [a, b], "rounds": 35, "seed": seed, "ticks_per_round": [500, 600],
            "scores": {a: {"total": ta, "firsts": fa, "bullet_damage": ta / 2, "ram_damage": 0},
                       b: {"total": tb, "firsts": fb, "bullet_damage": tb / 2, "ram_damage": 1}}}


def test_report_shares_noise_and_flags():
    cache = {"engine": "test", "battles": {
        fd.cache_key(("walls", "tracker"), 35, 1): _entry("walls", "tracker", 800, 200, 1),
        fd.cache_key(("walls", "tracker"), 35, 2): _entry("walls", "tracker", 700, 300, 2),
        fd.cache_key(("corners", "walls"), 35, 1): _entry("corners", "walls", 250, 750, 1)}}
    rz = {fd.cache_key(("walls", "tracker"), 35, 1): _entry("walls", "tracker", 500, 500, 1),
          fd.cache_key(("walls", "tracker"), 35, 2): _entry("walls", "tracker", 500, 500, 2),
          fd.cache_key(("corners", "walls"), 35, 1): {"error": "BotError: nope"}}
    md = fd.render_report("python -m tools.fidelity --x", [("walls", "tracker"), ("corners", "walls")],
                          None, 35, [1, 2], cache, rz, 0.10)
    assert "Produced by: `python -m tools.fidelity --x`" in md
    row = next(line for line in md.splitlines() if line.startswith("| walls vs tracker | 0.800"))
    assert "| 0.100 |" in row and "-0.250" in row and "**OFF**" in row   # noise 0.8-0.7, diff 0.5-0.75
    assert "mean |share diff| over compared pairs: **0.250**" in md
    assert "corners vs walls: BotError: nope" in md


def test_committed_real_cache_covers_the_required_battles():
    """The committed cache has every pair of the 11 bots (2 seeds) and the melee."""
    assert fd.DEFAULT_CACHE.is_file(), f"{fd.DEFAULT_CACHE} is missing (python -m tools.fidelity writes it)"
    battles = json.loads(fd.DEFAULT_CACHE.read_text())["battles"]
    need = [fd.cache_key(p, 35, s) for p in __import__("itertools").combinations(fd.PAIR_BOTS, 2) for s in (1, 2)]
    need += [fd.cache_key(tuple(fd.MELEE_BOTS), 35, s) for s in (1, 2)]
    missing = [k for k in need if k not in battles]
    assert not missing, f"{len(missing)} real battles missing, e.g. {missing[:3]}"
    for k in need:
        e = battles[k]
        assert set(e["scores"]) == set(e["robots"]) and len(e["ticks_per_round"]) == 35
        assert sum(e["scores"][n]["firsts"] for n in e["robots"]) >= 35


# ------------------------------------------------------------------------------------------------
# robozoo against what the real engine established (short battles, wide margins)
# ------------------------------------------------------------------------------------------------

def _battle(a: str, b: str, rounds: int, seed: int = 1) -> dict:
    return fd.run_robozoo_battle((a, b), rounds, seed)     # a bot missing from the registry fails (BotError)


@pytest.mark.parametrize("winner", ["tracker", "walls", "ramfire"])
def test_real_sittingduck_scores_nothing(winner):
    # real: SittingDuck scored 0 and won no round against Tracker, Walls, RamFire (35 rounds, 2 seeds)
    e = _battle("sittingduck", winner, 3)
    assert e["scores"]["sittingduck"]["total"] == 0
    assert e["scores"][winner]["firsts"] == 3


def test_real_ramfire_scores_by_ramming_and_point_blank_shots():
    # real RamFire vs SittingDuck: total 7098/7068, ram damage 1273/1274 (18 %), bullet damage 2865 (40 %);
    # its point-blank shots outscore the rams themselves
    e = _battle("sittingduck", "ramfire", 4)
    s = e["scores"]["ramfire"]
    assert 0.10 <= s["ram_damage"] / s["total"] <= 0.30
    assert s["bullet_damage"] > s["ram_damage"]


def test_real_round_length_tracker_vs_sittingduck():
    # real: 339 / 337 ticks per round on average (kill in ~190 ticks + the ~150-tick round end)
    e = _battle("sittingduck", "tracker", 4)
    assert 290 <= sum(e["ticks_per_round"]) / 4 <= 390


def test_real_tracker_wins_every_round_against_corners():
    # real: Tracker 35 of 35 rounds on both seeds, Corners' share 0.325 / 0.325 (it scores by bullets only)
    e = _battle("corners", "tracker", 5)
    assert e["scores"]["tracker"]["firsts"] >= 4
    assert 0.22 <= fd.share(e, "corners", "tracker") <= 0.42


def test_real_walls_beats_tracker_by_a_wide_margin():
    # real: Walls' share 0.957 / 0.922, 34 of 35 rounds on both seeds
    e = _battle("walls", "tracker", 5)
    assert fd.share(e, "walls", "tracker") >= 0.75
    assert e["scores"]["walls"]["firsts"] >= 4


def test_real_walls_beats_corners():
    # real: Walls 34 / 35 of 35 rounds, Corners' share 0.230 / 0.212
    e = _battle("corners", "walls", 5)
    assert fd.share(e, "corners", "walls") <= 0.32
    assert e["scores"]["walls"]["firsts"] >= 4
