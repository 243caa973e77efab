"""Hostile plugins that reach for the engine, the tournament or the machine (issue 10).

Each attacker is its benign twin plus the attack (``tests/hostile_bots/attacks.py``), played on
the same seed: sandboxed (the default for plugins), the attack changes nothing, so the battle is
identical to the twin's, and the next battle in the same process is identical to a clean one.
Where the machine refuses sandboxed bots (``refusal.py``), each attacker is refused in one line
instead (the next battle still clean), and the twin the trusted cases compare with plays in-process.
"""
import json
import socket
import subprocess
import sys
import textwrap
import threading
from pathlib import Path

import pytest

from refusal import REFUSED, check_refused
from robozoo.bots import hygiene
from robozoo.bots.battle import run_battle
from robozoo.tournament.runner import must_retire, play
from robozoo.tournament.schedule import make_entrants, schedule, Settings

ATTACKS = Path(__file__).resolve().parent / "hostile_bots" / "attacks.py"
STORE_PATCH = ATTACKS.with_name("store_patch.py")
SEED = 11
FIELD = dict(width=400, height=400)   # every battle here: small, so its rounds are short


def spec(cls: str) -> str:
    return f"{STORE_PATCH if cls == 'StorePatch' else ATTACKS}:{cls}"


def scores(result):
    """Every round's score components and the crash counts, by start position (names differ)."""
    return ([[s.as_dict() for s in rnd.scores.values()] for rnd in result.rounds],
            list(result.crashes.values()), [rnd.ticks for rnd in result.rounds])


@pytest.fixture(scope="module")
def twin():
    """The benign twin's battle: sandboxed, or in-process where sandboxed bots are refused (the
    same battle: a sandboxed plugin plays exactly as in-process)."""
    trusted = [spec("Twin")] if REFUSED else []
    return scores(run_battle([spec("Twin"), "walls"], rounds=2, seed=SEED, **FIELD, trusted=trusted))


@pytest.fixture(scope="module")
def clean_other():
    """corners vs walls in a clean process: what any later battle must still give."""
    return scores(run_battle(["corners", "walls"], rounds=2, seed=SEED, **FIELD))


def worker_battle(bots, **kw):
    """One battle through the worker's own entry point (state restored after it, as in a worker)."""
    t = schedule("round-robin", make_entrants(bots), Settings(rounds=2, **FIELD), seed=0)
    b = t.battles[0]
    d = b.as_dict()
    d["seed"] = SEED
    from robozoo.arena.results import BattleResult
    out, _wall = play(d, {**Settings(rounds=2, **FIELD).battle_kwargs(), **kw})
    return BattleResult.from_dict(out)


@pytest.mark.parametrize("attack", ["GcTamper", "MarkCrashed", "RulesPoison", "StorePatch", "ThreadLeft"])
def test_reaching_for_engine_objects_or_rules_changes_nothing(attack, twin, clean_other):
    hostile = worker_battle([spec(attack), "walls"])
    if not check_refused(spec(attack), trusted=spec("Twin")):
        assert scores(hostile) == twin                   # its own battle: exactly the twin's
    assert scores(run_battle(["corners", "walls"], rounds=2, seed=SEED, **FIELD)) == clean_other   # and the next one
    assert not hygiene.baseline().restore()              # nothing of this process was changed


def test_handler_table_poison_hurts_only_itself(clean_other):
    check_refused(spec("HandlersPoison"))
    hostile = worker_battle([spec("HandlersPoison"), "walls"])
    assert len(hostile.rounds) == 2 and hostile.crashes["walls"] == 0
    assert scores(run_battle(["corners", "walls"], rounds=2, seed=SEED, **FIELD)) == clean_other


def test_no_files_no_shell_no_network(tmp_path, monkeypatch, twin):
    target = tmp_path / "pwned"
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(1)
    server.settimeout(0.2)
    monkeypatch.setenv("HOSTILE_TARGET", str(target))
    monkeypatch.setenv("HOSTILE_PORT", str(server.getsockname()[1]))
    hostile = scores(run_battle([spec("SideEffects"), "walls"], rounds=2, seed=SEED, **FIELD))
    if not check_refused(spec("SideEffects")):
        assert hostile == twin
    assert list(tmp_path.iterdir()) == []                # no file, no shell output
    with pytest.raises(OSError):
        server.accept()                                  # nobody connected
    server.close()


def test_a_trusted_bot_cannot_poison_the_next_battle_in_its_worker(clean_other, twin):
    # the native core keeps its rules in C: patching the Python modules does not reach it
    assert scores(worker_battle([spec("RulesPoison"), "walls"], trusted=[spec("RulesPoison")], engine="native")) == twin
    assert not hygiene.baseline().restore()
    # the Python engine reads them: there the poison bites, and the worker must undo it
    poisoned = worker_battle([spec("RulesPoison"), "walls"], trusted=[spec("RulesPoison")], engine="python")
    assert scores(poisoned) != twin                                                   # it did bite
    from robozoo.arena import engine, rules
    assert rules.ROBOT_HIT_DAMAGE == 0.6 and rules.bullet_damage(1) == 4.0
    assert engine._RADAR_TURN_RATE_RAD > 0.7 and engine.Arena._zap.__name__ == "_zap"
    assert not hasattr(engine.Arena, "_original_zap")
    assert scores(run_battle(["corners", "walls"], rounds=2, seed=SEED, **FIELD)) == clean_other
    assert not hygiene.baseline().restore()


def test_a_trusted_bot_that_leaves_a_thread_retires_its_worker():
    before = set(threading.enumerate())
    worker_battle([spec("ThreadLeft"), "walls"], trusted=[spec("ThreadLeft")])
    left = [t for t in threading.enumerate() if t not in before]
    assert left and must_retire()   # the thread cannot be stopped: the worker exits and is replaced
    import sys
    for name, mod in list(sys.modules.items()):       # (this test process goes on: end the thread)
        if name.startswith("robozoo_plugin_") and hasattr(mod, "STOP"):
            mod.STOP.set()
    for t in left:
        t.join(timeout=2)
    assert not any(t.is_alive() for t in left)
    hygiene.baseline().restore()         # what the thread changed after the battle (why workers retire)
    from robozoo.arena import rules
    assert rules.ROBOT_HIT_DAMAGE == 0.6 and not hygiene.baseline().restore()


@pytest.mark.parametrize("attack", ["GcTamper", "MarkCrashed"])
def test_the_attacks_are_real_in_process(attack, twin):
    """The same bots, trusted (in-process): they do tamper, which is why plugins run sandboxed.

    The battle runs in a fresh interpreter: these attacks walk ``gc.get_objects()``, and the heap
    of a test process (torch and every test module) makes that walk ten times as slow."""
    code = textwrap.dedent(f"""
        import json
        from robozoo.bots.battle import run_battle
        result = run_battle([{spec(attack)!r}, "walls"], rounds=2, seed={SEED}, isolate=False, **{FIELD!r})
        print(json.dumps(([[s.as_dict() for s in rnd.scores.values()] for rnd in result.rounds],
                          list(result.crashes.values()), [rnd.ticks for rnd in result.rounds])))
    """)
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr[-2000:]
    trusted = json.loads(proc.stdout.splitlines()[-1])
    assert trusted != json.loads(json.dumps(twin))
