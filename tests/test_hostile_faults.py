"""Hostile plugins that try to get their own battles thrown out (issue 10).

Each fault attack strikes at the tick its benign twin ``Crash`` raises an ordinary RuntimeError
(``tests/hostile_bots/attacks.py``); on the same seed, the battle must come out exactly as the
twin's: the attacker disabled, the opponent scored, and the battle kept. In-process (trusted)
and sandboxed alike, except where noted. Where the machine refuses sandboxed bots
(``refusal.py``), the sandboxed cases check that the attacker is refused in one line instead.
"""
from pathlib import Path

import pytest

from refusal import check_refused
from robozoo.bots.battle import run_battle

ATTACKS = Path(__file__).resolve().parent / "hostile_bots" / "attacks.py"
SEED = 5


def spec(cls: str) -> str:
    return f"{ATTACKS}:{cls}"


def scores(result):
    return ([[s.as_dict() for s in rnd.scores.values()] for rnd in result.rounds],
            list(result.crashes.values()))


def battle(cls, isolate, hang_timeout_s=0.5, **kw):
    """Two rounds against walls on a 400x400 field (small: short rounds)."""
    return run_battle([spec(cls), "walls"], rounds=2, seed=SEED, isolate=isolate, hang_timeout_s=hang_timeout_s,
                      width=400, height=400, **kw)


@pytest.fixture(scope="module")
def crash_twin():
    return {iso: scores(battle("Crash", iso)) for iso in (False, True)}


@pytest.fixture(scope="module")
def twin():
    """The benign Twin's battle, in-process and sandboxed, played once for the module."""
    return {iso: scores(battle("Twin", iso)) for iso in (False, True)}


@pytest.mark.parametrize("isolate", [False, True], ids=["in-process", "sandboxed"])
@pytest.mark.parametrize("attack", ["RaiseSystemExit", "RaiseKeyboardInterrupt", "RaiseGeneratorExit",
                                    "GarbageCommand"])
def test_base_exceptions_and_garbage_commands_are_crashes(attack, isolate, crash_twin):
    if isolate and check_refused(spec(attack), trusted=spec("Twin")):
        return
    result = battle(attack, isolate)
    assert scores(result) == crash_twin[isolate]
    assert result.crashes[attack.lower()] == 2 and len(result.rounds) == 2


@pytest.mark.parametrize("isolate", [False, True], ids=["in-process", "sandboxed"])
def test_overriding_the_old_plumbing_changes_nothing(isolate, twin):
    if isolate and check_refused(spec("OverrideUpdate"), trusted=spec("Twin")):
        return
    assert scores(battle("OverrideUpdate", isolate)) == twin[isolate]


@pytest.mark.parametrize("isolate", [False, True], ids=["in-process", "sandboxed"])
@pytest.mark.parametrize("attack", ["HangOnRoundEnded", "HangInFinally"])
def test_hangs_outside_the_tick_are_cut_off(attack, isolate, twin):
    if isolate and check_refused(spec(attack)):
        return
    # in-process, each round's hang is cut by the tick guard's alarm: 0.25 s each (sandboxed, once,
    # by the reply timeout, which stays 0.5 s for a jail's reply on a loaded machine)
    result = battle(attack, isolate, hang_timeout_s=0.5 if isolate else 0.25)
    assert len(result.rounds) == 2
    # the first round is played exactly as the twin's; the hang comes after it
    assert scores(result)[0][0] == twin[isolate][0][0]
    assert result.totals["walls"].total > 0


@pytest.mark.parametrize("attack", ["IgnoreAlarm", "Flood", "Exit"])
def test_sandboxed_hangs_floods_and_exits_lose_only_their_own_points(attack, crash_twin):
    # in-process, a bot that ignores SIGALRM can only be stopped by the battle timeout: that is
    # why plugins are sandboxed (the parent kills the process; no signal of the bot's matters)
    if check_refused(spec(attack)):
        return
    result = battle(attack, True)
    assert len(result.rounds) == 2 and result.crashes[attack.lower()] == 2
    first_round_of = lambda s: s[0][0]   # noqa: E731  (after a dead process, rounds 2.. are disabled from tick 1)
    assert first_round_of(scores(result)) == first_round_of(crash_twin[True])
    assert result.totals["walls"].total >= crash_twin[True][0][0][1]["total"]


def test_a_plugin_that_cannot_start_plays_disabled(tmp_path):
    bad = tmp_path / "bad.py"
    bad.write_text("import sys\nsys.exit(3)\n")
    result = run_battle([f"{bad}:Bot", "walls"], rounds=2, seed=SEED)
    assert result.crashes["bot"] == 2 and result.totals["walls"].total > 0
