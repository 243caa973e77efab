"""The bot protocol (robozoo.bots.protocol): messages, the sandboxed runner, and programs that speak it."""
import json
import math
import sys
import textwrap
from pathlib import Path

import pytest

from robozoo.arena.commands import Intent
from robozoo.arena.events import BulletHitEvent, BulletInfo, RoundEndedEvent, ScannedRobotEvent
from robozoo.arena.status import RobotStatus
from robozoo.bots import protocol
from robozoo.bots.battle import run_battle
from robozoo.tournament.cli import main

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "protocol_bot.py"
ATTACKS = ROOT / "tests" / "hostile_bots" / "attacks.py"


def status(**kw):
    d = dict(name="me", x=1.5, y=2.0, heading=90.0, gun_heading=0.0, radar_heading=0.0, velocity=8.0,
             energy=100.0, gun_heat=0.0, distance_remaining=math.inf, turn_remaining=0.0,
             gun_turn_remaining=0.0, radar_turn_remaining=0.0, others=1, time=3, round_num=0,
             num_rounds=2, battlefield_width=800.0, battlefield_height=600.0, gun_cooling_rate=0.1)
    d.update(kw)
    return RobotStatus(**d)


def test_messages_round_trip_exactly():
    s = status(x=0.1 + 0.2)
    assert protocol.decode_status(protocol.loads(protocol.dumps({"type": "t", "s": protocol.encode_status(s)}))["s"]) == s
    for e in (ScannedRobotEvent("you", -12.5, 300.25, 99.0, 45.0, -8.0, time=3),
              BulletHitEvent("you", 96.0, BulletInfo("me", 1.0, 10.0, 5.0, 6.0, "you", False), time=4),
              RoundEndedEvent(round=1, turns=500, total_turns=900, time=500)):
        line = protocol.dumps(protocol.encode_event(e))
        assert protocol.decode_event(protocol.loads(line)) == e
    i = Intent(distance=-math.inf, gun_turn=30.0, fire_power=1.5, scan=True, fire_assist_heading=12.0)
    back = protocol.decode_intent(protocol.loads(protocol.dumps(protocol.encode_intent(i))), status())
    assert back == i


def test_missing_intent_fields_keep_the_current_amounts():
    s = status(distance_remaining=50.0, turn_remaining=-10.0)
    i = protocol.decode_intent({"type": "intent", "fire_power": 2, "distance": "inf", "junk": 1}, s,
                               Intent(max_velocity=3.0))
    assert (i.distance, i.body_turn, i.max_velocity, i.fire_power, i.scan) == (math.inf, -10.0, 3.0, 2, False)


@pytest.mark.parametrize("line", [b"not json", b"[1, 2]", b'{"no": "type"}', b"[" * 100000, b"x" * (protocol.MAX_LINE + 1)])
def test_bad_lines_are_protocol_errors(line):
    with pytest.raises(protocol.ProtocolError):
        protocol.loads(line)


def test_hello_must_speak_our_version():
    assert protocol.check_hello(protocol.hello("Bot", "2.0", True)) == ("Bot", "2.0", True)
    for bad in ({"type": "intent"}, {"type": "hello", "protocol": 99, "name": "x"}, {"type": "hello", "protocol": 1}):
        with pytest.raises(protocol.ProtocolError):
            protocol.check_hello(bad)


SMALL = dict(width=400, height=400)      # a small field: short rounds, the same wire


def test_a_sandboxed_plugin_plays_exactly_as_in_process():
    for bots in ([f"{ATTACKS}:Twin", "walls"], ["spinbot", f"{ATTACKS}:HugeAhead"]):
        inproc = run_battle(bots, rounds=2, seed=9, isolate=False, **SMALL)
        boxed = run_battle(bots, rounds=2, seed=9, **SMALL)
        assert boxed.as_dict() == inproc.as_dict()


def test_the_example_protocol_bot_plays():
    res = run_battle([f"exec:{EXAMPLE}", "sittingduck"], rounds=2, seed=1)
    assert res.crashes["protocol_bot"] == 0
    assert res.totals["protocol_bot"].bullet_damage > 0 and res.totals["protocol_bot"].firsts == 2


HELLO = 'print(json.dumps({"type": "hello", "protocol": 1, "name": "x"}), flush=True)'
BROKEN = {
    "bad_version": 'print(json.dumps({"type": "hello", "protocol": 99, "name": "x"}), flush=True)',
    "no_hello": 'print("hi there", flush=True); time.sleep(60)',
    "garbage": HELLO + '\nfor line in sys.stdin:\n    print("garbage", flush=True)',
    "flood": HELLO + '\nsys.stdout.write("y" * 3000000); sys.stdout.flush(); time.sleep(60)',
    "exits": HELLO + "\nsys.exit(0)",
    "hangs": HELLO + "\ntime.sleep(60)",
    "wrong_type": HELLO + '\nfor line in sys.stdin:\n    print(json.dumps({"type": "hello"}), flush=True)',
}


@pytest.mark.parametrize("kind", sorted(BROKEN))
def test_a_program_that_breaks_the_protocol_loses_only_its_own_points(kind, tmp_path):
    prog = tmp_path / f"{kind}.py"
    prog.write_text("import json, sys, time\n" + BROKEN[kind] + "\n")
    res = run_battle([f"exec:{prog}", "sittingduck", "walls"], rounds=2, seed=3, hang_timeout_s=0.3)  # ("hangs": cut at 0.3 s)
    assert len(res.rounds) == 2 and res.crashes[kind] == 2
    assert res.crashes["walls"] == 0 and res.totals["walls"].firsts == 2


def test_the_example_protocol_bot_plays_a_tournament(capsys, tmp_path):
    js = tmp_path / "t.json"
    rc = main(["run", "--bots", f"exec:{EXAMPLE},sittingduck", "--rounds", "1", "--workers", "1",
               "--db", str(tmp_path / "t.sqlite"), "--json", str(js), "--out", "", "--quiet"])
    assert rc == 0, capsys.readouterr().err
    doc = json.loads(js.read_text())
    by = {b["name"]: b for b in doc["bots"]}
    assert set(by) == {"ProtocolBot", "sittingduck"} and doc["battles_played"] == 1   # its hello name
    assert by["ProtocolBot"]["crashes"] == 0 and by["ProtocolBot"]["firsts"] >= 1


# -- the compact wire of robozoo's own runner ----------------------------------------------------------
def test_the_compact_wire_carries_what_the_json_lines_carry():
    import io

    from robozoo.arena.commands import sanitize
    status = RobotStatus(name="me", x=1.5, y=2.25, heading=-0.0, gun_heading=359.9, radar_heading=1e-300,
                         velocity=-8.0, energy=100.0, gun_heat=3.0, distance_remaining=math.inf,
                         turn_remaining=5e-324, gun_turn_remaining=-1.0, radar_turn_remaining=45.0, others=3,
                         time=17, round_num=2, num_rounds=35, battlefield_width=800.0, battlefield_height=600.0,
                         gun_cooling_rate=0.1, alive=True)
    bullet = BulletInfo(owner="me", power=3.0, heading=12.5, x=4.0, y=5.0, victim="you", active=False)
    events = [ScannedRobotEvent(time=17, name="you", bearing=-12.5, distance=99.0, energy=50.0, heading=3.0,
                                velocity=8.0), BulletHitEvent(time=17, name="you", energy=20.0, bullet=bullet)]
    kind, back, got = protocol.read_compact_message(io.BytesIO(protocol.compact_message(protocol.KIND_TICK, status,
                                                                                          events)))
    assert kind == protocol.KIND_TICK and back == status and got == events
    assert [type(e) for e in got] == [type(e) for e in events]
    _, _, (end,) = protocol.read_compact_message(io.BytesIO(protocol.compact_message(
        protocol.KIND_ROUND_END, event=RoundEndedEvent(time=900, round=1, total_turns=900))))
    assert end == RoundEndedEvent(time=900, round=1, total_turns=900)

    import numpy as np
    odd = [dict(distance="inf"), dict(distance="-inf", body_turn="5"), dict(gun_turn=True, radar_turn=10 ** 400),
           dict(fire_power=np.float64(2.5), max_velocity=-3, scan=1, adjust_gun_for_body=2),
           dict(max_turn_rate=math.nan, adjust_radar_for_gun=np.bool_(True), fire_assist_heading=33.0),
           dict(fire_assist_heading="north", adjust_radar_for_body="yes")]
    for fields in odd:                      # as the engine's boundary reads them after either wire
        sent = Intent()
        for k, v in fields.items():
            setattr(sent, k, v)
        try:
            via_json = protocol.decode_intent(json.loads(protocol.dumps(protocol.encode_intent(sent))), None)
        except TypeError:                   # numpy's bool: JSON cannot carry it, the compact wire can
            via_json = None
        wire = protocol.compact_intent(sent)
        via_compact, crashed, _ = protocol.read_compact_intent(wire)
        assert not crashed and len(wire) == protocol.INTENT_STRUCT.size
        if via_json is not None:
            assert sanitize(via_compact) == sanitize(via_json), fields
    crash = protocol.compact_intent(Intent(), "ValueError at bot.py:7" + "x" * 1000)
    _, crashed, n = protocol.read_compact_intent(crash[:protocol.INTENT_STRUCT.size])
    assert crashed and n == protocol.MAX_CRASH_TEXT == len(crash) - protocol.INTENT_STRUCT.size


def test_a_plugin_plays_the_same_battle_on_either_wire(monkeypatch):
    from robozoo.bots import sandbox
    bots = [f"{ATTACKS}:Twin", "spinbot"]
    compact = run_battle(bots, rounds=2, seed=4, **SMALL)
    plain = sandbox.plugin_command
    monkeypatch.setattr(sandbox, "plugin_command", lambda spec, check=False: (
        lambda cmd, files: (cmd + ["--json-wire"], files))(*plain(spec, check)))
    assert run_battle(bots, rounds=2, seed=4, **SMALL).as_dict() == compact.as_dict()
