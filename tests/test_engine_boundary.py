"""The engine's input boundary (issue 10): every Intent field, the fire-assist heading, huge and
non-finite amounts, strange types, env action shapes and dtypes. A bad value is clipped or
ignored (the same way everywhere) and never aborts a battle; geometry is NaN-safe."""
import math
import random
from pathlib import Path

import numpy as np
import pytest

from robozoo.arena import rules
from robozoo.arena.commands import Intent, action_values, flag, heading, number, sanitize
from robozoo.arena.engine import Arena
from robozoo.arena.settings import BattleSettings
from robozoo.arena.geometry import box_intersects_segment, segments_intersect, sector_intersects_box
from robozoo.bots.battle import run_battle

ATTACKS = Path(__file__).resolve().parent / "hostile_bots" / "attacks.py"


def test_geometry_is_nan_safe():
    nan, inf = math.nan, math.inf
    assert not box_intersects_segment(100, 100, nan, nan, nan, nan)     # once: always a hit
    assert not box_intersects_segment(100, 100, 0, 0, nan, 200)
    assert not box_intersects_segment(nan, 100, 0, 100, 200, 100)
    assert not box_intersects_segment(100, 100, -inf, 100, inf, 100)
    assert box_intersects_segment(100, 100, 0, 100, 200, 100)           # a real hit still hits
    assert not segments_intersect(0, 0, nan, nan, 0, 10, 10, 0)
    assert not sector_intersects_box(0, 0, 1200, nan, 45, 100, 100)


def test_huge_moves_do_not_overflow_the_velocity_rule():
    assert rules.max_stopping_speed(1e308) == rules.MAX_VELOCITY
    assert rules.max_stopping_speed(math.inf) == rules.MAX_VELOCITY
    assert rules.new_velocity(0.0, 1e308, 8.0) == 1.0
    assert rules.new_velocity(0.0, -1e308, 8.0) == -1.0


def test_one_rule_for_every_field():
    assert number(float("nan"), 7.0, 0, 10) == 7.0            # NaN: ignored
    assert number(math.inf, 7.0, 0, 10) == 7.0                # inf: ignored ...
    assert number(math.inf, 0.0, -1, 1, allow_inf=True) == math.inf   # ... except for distance
    assert number(1e308, 0.0, -5, 5) == 5 and number(-1e308, 0.0, -5, 5) == -5   # clipped
    assert number(10 ** 400, 0.0, -5, 5) == 5                 # an int beyond float range
    for junk in ("3", b"3", 3j, True, None, [1], object()):
        assert number(junk, 1.5, 0, 10) == 1.5                # wrong type: ignored, nothing called
    assert number(np.float32(2.5), 0.0, 0, 10) == 2.5 and number(np.int64(3), 0.0, 0, 10) == 3.0
    assert flag(True) and flag(np.bool_(True)) and flag(1)
    assert not any(flag(v) for v in ("yes", 2, 1.0, object(), [True]))
    assert heading(math.nan) is None and heading(math.inf) is None and heading("north") is None
    assert heading(10) == 10.0
    assert sanitize("not an intent") is None
    clean = sanitize(Intent(distance="far", body_turn=1e300, max_velocity=-20, fire_power=99, scan="yes"))
    assert (clean.distance, clean.body_turn, clean.max_velocity, clean.fire_power, clean.scan) == (
        0.0, 1e12, 8.0, 3.0, False)


class _Explodes:
    def __float__(self):
        raise RuntimeError("user code ran in the engine")

    def __bool__(self):
        raise RuntimeError("user code ran in the engine")


def _junk(rng: random.Random):
    """One value a bot might put in an Intent field: any float (NaN, inf, subnormal, huge), an int
    beyond float range, short text, a bool, None, a complex, an object whose __float__/__bool__
    raises, a list, a numpy float32."""
    kind = rng.randrange(10)
    if kind == 0:
        return rng.choice([math.nan, math.inf, -math.inf, -0.0, 0.0, 5e-324, -5e-324, 1.7976931348623157e308,
                           -1e308, 2.2250738585072014e-308, rng.uniform(-1e6, 1e6), rng.uniform(-10, 10)])
    if kind == 1:
        return rng.choice([math.nan, math.inf, -math.inf]) if rng.random() < 0.3 else rng.uniform(-500, 500)
    if kind == 2:
        return rng.randint(-10 ** 400, 10 ** 400) if rng.random() < 0.5 else rng.randint(-1000, 1000)
    if kind == 3:
        return "".join(rng.choice("0aZ.-é\x00") for _ in range(rng.randrange(4)))
    if kind == 4:
        return rng.random() < 0.5
    if kind == 5:
        return None
    if kind == 6:
        return complex(rng.uniform(-10, 10), rng.choice([0.0, 1.0, math.nan]))
    if kind == 7:
        return _Explodes()
    if kind == 8:
        return [rng.randint(-5, 5) for _ in range(rng.randrange(3))]
    return np.float32(rng.choice([rng.uniform(-1e3, 1e3), math.nan, math.inf, 3.4e38]))


_FIELDS = ("distance", "body_turn", "gun_turn", "radar_turn", "fire_power", "max_velocity", "max_turn_rate",
           "adjust_gun_for_body", "adjust_radar_for_body", "adjust_radar_for_gun", "scan", "fire_assist_heading")


def _intent(rng: random.Random):
    r = rng.random()
    if r < 0.1:
        return None
    if r < 0.15:
        return "garbage"
    return Intent(**{name: _junk(rng) for name in _FIELDS})


def test_fuzz_the_engine_boundary():
    """60 battles of up to 25 ticks of junk intents for both robots, each drawn from its own seed
    (``case``, shown with the locals when an assertion fails)."""
    for case in range(60):
        rng = random.Random(case)
        ticks = [(_intent(rng), _intent(rng)) for _ in range(rng.randint(1, 25))]
        arena = Arena(["a", "b"], [False, True], BattleSettings(), seed=3)
        arena.start_round()
        for pair in ticks:
            if arena.round_over:
                break
            arena.tick(list(pair))
            for b in arena.bodies:
                assert 0 <= b.x <= 800 and 0 <= b.y <= 600
                assert math.isfinite(b.energy) and math.isfinite(b.velocity) and abs(b.velocity) <= 8
                assert 0 <= b.heading < 360 and 0 <= b.gun_heading < 360 and 0 <= b.radar_heading < 360
                assert math.isfinite(b.body_turn) and math.isfinite(b.gun_heat)
            for bl in arena.bullets:
                assert math.isfinite(bl.x) and math.isfinite(bl.y)


def scores(result):
    return [[s.as_dict() for s in rnd.scores.values()] for rnd in result.rounds], list(result.crashes.values())


@pytest.mark.parametrize("isolate", [False, True], ids=["in-process", "sandboxed"])
@pytest.mark.parametrize("attack", ["NaNAssist", "BadAssist"])
def test_forged_fire_assist_headings_are_ignored(attack, isolate):
    twin = run_battle([f"{ATTACKS}:Shooter", "sittingduck"], rounds=1, seed=2, isolate=isolate)
    hostile = run_battle([f"{ATTACKS}:{attack}", "sittingduck"], rounds=1, seed=2, isolate=isolate)
    assert scores(hostile) == scores(twin)


def test_ahead_1e308_is_an_endless_move():
    huge = run_battle([f"{ATTACKS}:HugeAhead", "walls"], rounds=1, seed=4, isolate=False)
    twin = run_battle([f"{ATTACKS}:HugeAheadTwin", "walls"], rounds=1, seed=4, isolate=False)
    assert huge.crashes["hugeahead"] == 0 and scores(huge) == scores(twin)


def test_env_actions_of_the_wrong_shape_or_dtype_are_refused():
    assert action_values([1, 2, 3, 4, 5, 6], 6) == [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    for bad, why in ((np.zeros((2, 3)), "shape"), (np.zeros(6, dtype=complex), "complex"),
                     (["1", 2, 3, 4, 5, 6], "not numeric"), ([[1, 2], [3]], "not numeric"),
                     (np.ones(6, dtype=bool), "bool")):
        with pytest.raises(ValueError, match=why):
            action_values(bad, 6)
    from robozoo import arena
    env = arena.parallel_env(num_robots=2)
    env.reset(seed=0)
    a, b = env.agents
    for bad in (np.zeros((2, 3)), np.zeros(6, dtype=complex)):
        with pytest.raises(ValueError, match=a):
            env.step({a: bad, b: None})
    env.step({a: [0, 0, 0, 0, 0, 8], b: Intent(fire_assist_heading=math.nan, fire_power=3)})
