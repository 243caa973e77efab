"""The native core is the Python engine, bit for bit.

Both engines play the same battles and every tick is compared: each robot's x, y, headings
(body, gun, radar), velocity, energy, gun heat and remaining amounts as the exact bits of their
doubles, every bullet, the events in their order, and the scores. Battles: the golden real-Robocode
traces' battles, every pairing of the 12 sample bots at 400x400, 800x600 and 1200x1200 (the whole
round at 800x600, its first 400 ticks at the other two), 10-bot melees, and 1,000 fuzzed battles of random commands (NaN, +-inf, -0.0, subnormals, huge values,
ints, bools, numpy scalars and junk among them).
"""
from __future__ import annotations

import dataclasses
import itertools
import random
import struct
from operator import attrgetter

import numpy as np
import pytest

from robozoo.arena import engines
from robozoo.arena.commands import Intent
from robozoo.arena.settings import BattleSettings
from robozoo.arena.status import RobotStatus
from robozoo.bots.battle import run_battle
from robozoo.bots.table import SAMPLE_BOTS
from tools import golden

NATIVE = engines.native_engine()
_BODY = ("x", "y", "heading_rad", "gun_heading_rad", "radar_heading_rad", "velocity", "energy", "gun_heat",
         "distance", "body_turn_rad", "gun_turn_rad", "radar_turn_rad", "max_velocity", "max_turn_rate_rad",
         "box_x", "box_y", "heading", "gun_heading", "radar_heading")


_BODY_BITS = struct.Struct(f"{len(_BODY)}d5?i")
_SCORE = ("survival", "last_survivor_bonus", "bullet_damage", "bullet_kill_bonus", "ram_damage", "ram_kill_bonus",
          "firsts", "seconds", "thirds")
_SCORE_BITS = struct.Struct("6d3q")
_BULLET = ("x", "y", "last_x", "last_y", "dx", "dy", "power", "heading", "active")
_BULLET_BITS = struct.Struct("8d?")
_STATUS = [f.name for f in dataclasses.fields(RobotStatus) if f.name != "name"]
_STATUS_BITS = struct.Struct(f"{len(_STATUS)}d")
_BODY_GET, _SCORE_GET = attrgetter(*_BODY, "alive", "scan", "in_collision", "overdriving", "halted", "place"), attrgetter(*_SCORE)
_BULLET_GET, _STATUS_GET = attrgetter(*_BULLET), attrgetter(*_STATUS)


def snapshot(arena) -> tuple:
    """One tick of the world: the exact bits of every double, the flags, bullets, events and scores."""
    bodies = tuple(_BODY_BITS.pack(*_BODY_GET(b)) + _SCORE_BITS.pack(*_SCORE_GET(b.score)) for b in arena.bodies)
    events = repr([(b.events, b.fire_assist_heading) for b in arena.bodies if b.events or b.fire_assist_heading is not None])
    bullets = b"".join(_BULLET_BITS.pack(*_BULLET_GET(bl)) for bl in arena.bullets)
    return (arena.time, arena.inactive_turns, arena.round_over, arena.end_timer), bodies, events, bullets


def _explain(a: tuple, b: tuple) -> str:
    """Where two snapshots differ, by name."""
    if a[0] != b[0]:
        return f"time/inactivity/round end {a[0]} vs {b[0]}"
    for i, (x, y) in enumerate(zip(a[1], b[1])):
        if x != y:
            names = [*_BODY, "alive", "scan", "in_collision", "overdriving", "halted", "place", *_SCORE]
            vx = _BODY_BITS.unpack(x[:_BODY_BITS.size]) + _SCORE_BITS.unpack(x[_BODY_BITS.size:])
            vy = _BODY_BITS.unpack(y[:_BODY_BITS.size]) + _SCORE_BITS.unpack(y[_BODY_BITS.size:])
            return f"robot {i}: " + ", ".join(f"{n} {p!r} vs {q!r}" for n, p, q in zip(names, vx, vy) if p != q)
    if a[2] != b[2]:
        return f"events {a[2]} vs {b[2]}"
    return f"bullets or statuses {a[3:]} vs {b[3:]}"


class Trace:
    """Every tick's snapshot, to compare two engines tick by tick."""

    def __init__(self):
        self.snaps: list[tuple] = []

    def __call__(self, arena, statuses: list | None = None) -> None:
        snap = snapshot(arena)
        if statuses is not None:
            snap += (b"".join(_STATUS_BITS.pack(*_STATUS_GET(s)) for s in statuses),)
        self.snaps.append(snap)


def assert_same(a: Trace, b: Trace, what: str) -> None:
    for i, (x, y) in enumerate(zip(a.snaps, b.snaps)):
        if x != y:
            raise AssertionError(f"{what}: tick {i} differs (python vs native): {_explain(x, y)}")
    assert len(a.snaps) == len(b.snaps), f"{what}: {len(a.snaps)} ticks (python) vs {len(b.snaps)} (native)"


class _Enough(Exception):
    """Raised by a capped trace to end its battle (``both(..., ticks=N)``)."""


class CappedTrace(Trace):
    def __init__(self, ticks: int):
        super().__init__()
        self.ticks = ticks

    def __call__(self, arena, statuses: list | None = None) -> None:
        super().__call__(arena, statuses)
        if len(self.snaps) >= self.ticks:
            raise _Enough


def both(bots, what: str, ticks: int | None = None, **kwargs) -> None:
    """The battle on both engines, compared tick by tick, then its results; ``ticks``: only its
    first ticks (the scores are in every tick's snapshot)."""
    traces, docs = [], []
    for engine in ("python", "native"):
        t = Trace() if ticks is None else CappedTrace(ticks)
        try:
            res = run_battle(bots, on_tick=t, engine=engine, **kwargs)
        except _Enough:
            res = None
        else:
            assert res.engine == engine
            doc = res.as_dict()
            doc.pop("engine")
            docs.append(repr(doc))
        traces.append(t)
    assert_same(*traces, what)
    assert len(docs) in (0, 2) and docs[:1] == docs[1:], f"{what}: the results differ"


def test_the_native_core_is_built_and_plays_by_default():
    assert NATIVE is not None, "the native core is not built: pip install -e . builds it (Cython, gcc)"
    assert engines.ENGINE == "native" and engines.Arena is NATIVE.Arena
    assert run_battle(["sittingduck", "fire"], rounds=1, seed=1).engine == "native"


def test_the_engine_can_be_chosen_and_a_bad_choice_is_one_line(tmp_path):
    import os
    import subprocess
    import sys
    code = "from robozoo.arena.engines import ENGINE; print(ENGINE)"
    for value, expected in (("python", "python"), ("native", "native"), ("", "native")):
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                             env={**os.environ, "ROBOZOO_ENGINE": value})
        assert out.stdout.strip() == expected and not out.stderr
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env={**os.environ, "ROBOZOO_ENGINE": "jvm"})
    assert out.stdout.strip() == "native"
    assert len(out.stderr.strip().splitlines()) == 1 and "ROBOZOO_ENGINE='jvm'" in out.stderr
    with pytest.raises(ValueError, match="unknown engine 'jvm'"):
        engines.arena_class("jvm")


def test_the_shuffle_is_randoms_own():
    for n in range(0, 12):
        for seed in range(20):
            a, b = random.Random(seed), random.Random(seed)
            x, y = list(range(n)), list(range(n))
            a.shuffle(x)
            engines.python_engine._shuffle(b, y)
            assert x == y and a.getstate() == b.getstate()


@pytest.mark.parametrize("path", golden.traces(), ids=lambda p: p.stem)
def test_golden_battles_are_identical(path):
    doc = golden.load(path)
    both(list(doc["bots"]), path.stem, rounds=doc["rounds"], seed=doc["seed"], width=doc["width"],
         height=doc["height"], start_positions=[tuple(p) for p in doc["positions"]])


PAIRS = list(itertools.combinations(SAMPLE_BOTS, 2))
SIZES = [(400, 400), (800, 600), (1200, 1200)]
CHUNK = 11      # the 66 pairings in 6 cases per size, so that pytest-xdist's workers share them
# each pairing's whole round at 800x600; its first ticks at the other sizes, where the walls, the
# first scans and the first hits differ (rams and deaths: the whole rounds, the melees, the goldens)
FULL_SIZE, FIRST_TICKS = (800, 600), 400


def test_there_are_66_sample_pairings():
    assert len(PAIRS) == 66 and len(PAIRS) % CHUNK == 0


@pytest.mark.parametrize("first", range(0, 66, CHUNK), ids=lambda i: f"pairs{i}-{i + CHUNK - 1}")
@pytest.mark.parametrize("size", SIZES, ids=lambda s: f"{s[0]}x{s[1]}")
def test_every_sample_pairing_is_identical(size, first):
    for i in range(first, first + CHUNK):
        pair = PAIRS[i]
        both(list(pair), f"{pair} at {size}", ticks=None if size == FULL_SIZE else FIRST_TICKS,
             rounds=1, seed=100 + i, width=size[0], height=size[1])


@pytest.mark.parametrize("seed", [1, 2])
def test_ten_bot_melees_are_identical(seed):
    bots = list(random.Random(seed).sample(SAMPLE_BOTS, 10))
    both(bots, f"melee {bots}", rounds=1, seed=seed, width=1000, height=1000)


# -- fuzzing: random commands straight into the engine -----------------------------------------
_ODD = [float("nan"), float("inf"), float("-inf"), -0.0, 0.0, 5e-324, -5e-324, 2.2250738585072014e-308,
        1e308, -1e308, 1e12, -1e12, 1e300, 10 ** 400, -(10 ** 400), 7, -3, True, False, None, "3", b"1",
        1 + 2j, np.float32(2.5), np.int64(-9), np.float16(0.1), np.bool_(True), [1.0], object()]


def _value(rng: random.Random, scale: float):
    r = rng.random()
    if r < 0.25:
        return rng.choice(_ODD)
    if r < 0.35:
        return 0.0
    return rng.uniform(-scale, scale)


def _intent(rng: random.Random) -> Intent | None:
    r = rng.random()
    if r < 0.05:
        return None
    if r < 0.07:
        return rng.choice(["ahead", 3, object()])      # not an Intent: no new command
    flag = lambda: rng.choice([True, False, False, 1, 0, 2, np.bool_(True), "yes", None, float("nan")])
    return Intent(distance=_value(rng, 300.0), body_turn=_value(rng, 400.0), gun_turn=_value(rng, 400.0),
                  radar_turn=_value(rng, 800.0), fire_power=_value(rng, 4.0), max_velocity=_value(rng, 10.0),
                  max_turn_rate=_value(rng, 12.0), adjust_gun_for_body=flag(), adjust_radar_for_body=flag(),
                  adjust_radar_for_gun=flag(), scan=flag(),
                  fire_assist_heading=rng.choice([None, None, _value(rng, 720.0)]))


def _fuzz_battle(engine: str, seed: int) -> Trace:
    rng = random.Random(seed)
    n = rng.choice([2, 2, 2, 3, 4])
    w, h = rng.choice([400, 500, 800]), rng.choice([400, 600, 1000])
    cfg = BattleSettings(w, h, 2, rng.choice([0.1, 0.5, 1.0]), rng.choice([450, 30, 0]))
    arena = engines.arena_class(engine)([f"r{i}" for i in range(n)], [rng.random() < 0.5 for _ in range(n)], cfg, seed)
    trace = Trace()
    for _ in range(rng.choice([1, 2])):
        if rng.random() < 0.5:      # crowded starts: rams, overlaps, walls
            positions = [(rng.uniform(0, w), rng.uniform(0, h), rng.choice([0.0, 90.0, -0.0, rng.uniform(-720, 720)]))
                         for _ in range(n)]
            arena.start_round(positions)
        else:
            arena.start_round()
        held = [_intent(rng) for _ in range(n)]
        for _ in range(rng.randint(8, 40)):
            if arena.round_over:
                break
            for i in range(n):
                if rng.random() < 0.3:
                    held[i] = _intent(rng)
            if rng.random() < 0.01:
                arena.drain(rng.randrange(n))
            arena.tick(held)
            trace(arena, [arena.status(b) for b in arena.bodies])
    return trace


FUZZ_BATTLES, FUZZ_CHUNK = 1000, 100


@pytest.mark.parametrize("first", range(0, FUZZ_BATTLES, FUZZ_CHUNK), ids=lambda i: f"seeds{i}-{i + FUZZ_CHUNK - 1}")
def test_a_thousand_fuzzed_battles_are_identical(first):
    for seed in range(first, first + FUZZ_CHUNK):
        assert_same(_fuzz_battle("python", seed), _fuzz_battle("native", seed), f"fuzz seed {seed}")


@pytest.mark.parametrize("engine", ["python", "native"])
def test_the_bench_times_the_tick_of_the_loop_the_battle_plays(engine):
    """tools.bench's "engine tick alone": the tick it times is the one run_battle's loop calls."""
    from tools import bench
    assert 0 < bench.tick_alone(engine, ["sittingduck", "fire"], 1, 1) < 0.01
