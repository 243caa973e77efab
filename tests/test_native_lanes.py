"""The vector env's batch core (robozoo.arena.native_lanes, C) against its round-loop core (the
engine's rules and the bots' own Python code): the same battles, bit for bit.

The loop core is itself held to ``play_battle`` tick for tick (tests/test_vector_env.py), so a
batch env plays the battles ``run_battle`` plays with the same bots, settings and seed.
"""
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

from robozoo.arena.native_lanes import arena_state
from robozoo.bots.vector_env import ArenaVectorEnv

CASES = [
    dict(opponent="walls", action_type="normalized"),
    dict(opponent="walls", action_type="raw", action_repeat=3, reward="energy", num_rounds=3),
    dict(opponent="walls", action_type="normalized", width=400, height=400, gun_cooling_rate=0.5, max_cycles=150),
    dict(opponent="walls", action_type="normalized", width=1200, height=1200, inactivity_time=30, num_rounds=2,
         max_cycles=250),
    dict(opponent="walls", action_type="normalized", finish_rounds=False, autoreset_mode=AutoresetMode.SAME_STEP),
    dict(opponent="sittingduck", action_type="raw", inactivity_time=50, num_rounds=2, max_cycles=300),
    dict(opponent="spinbot", action_type="normalized", num_rounds=2),
    dict(opponent="spinbot", action_type="raw", action_repeat=2, width=400, height=400, reward="energy"),
    dict(opponent="myfirstrobot", action_type="normalized", width=400, height=400, num_rounds=2, max_cycles=200),
    dict(opponent="ramfire", action_type="normalized", width=400, height=400, num_rounds=2),
    dict(opponent="trackfire", action_type="raw", width=400, height=400, num_rounds=3),
    dict(opponent="fire", action_type="raw", width=400, height=400, gun_cooling_rate=0.8, num_rounds=2),
    dict(opponent="crazy", action_type="normalized", width=400, height=400, num_rounds=2, max_cycles=200),
    dict(opponent="target", action_type="raw", width=400, height=400, gun_cooling_rate=0.8, num_rounds=3, max_cycles=200),
    dict(opponent="tracker", action_type="normalized", width=400, height=400, num_rounds=2),
    dict(opponent="corners", action_type="normalized", num_rounds=4),
    dict(opponent="velocirobot", action_type="raw", width=400, height=400, num_rounds=2),
]


def _actions(env, rng, extreme: bool):
    """Random Box actions; ``extreme``: also the bounds, -0.0, subnormals, huge values and NaN."""
    a = env.action_space.sample().astype(np.float64)
    if extreme:
        odd = np.array([0.0, -0.0, 5e-324, -5e-324, 1e300, -1e300, np.inf, -np.inf, np.nan, 1.0, -1.0])
        pick = rng.random(a.shape) < 0.2
        a[pick] = rng.choice(odd, size=int(pick.sum()))
    return a


def _worlds(env):
    """Every env's world now (positions, headings, energies, gun heat, timers, bullets), to compare
    what no observation shows, such as the ticks a round plays after the learner's episode."""
    if env.lanes is None:
        return None                                    # worker processes: the worlds live there
    if env.core == "batch":
        return [env.lanes.state(i) for i in range(env.num_envs)]
    return [arena_state(lane.arena) for lane in env.lanes.lanes]


def _rounds(env):
    """Every env's battle so far, round by round (scores as frozen at the last death, ticks, survivors)."""
    if env.lanes is None:
        return None
    return [[(r.scores, r.ticks, r.survivors) for r in battle.rounds] for battle in env.results()]


def _play(env, steps, seed, extreme=False):
    rng = np.random.default_rng(seed)
    env.action_space.seed(seed)
    out = [env.reset(seed=seed)[0].copy()]
    for _ in range(steps):
        obs, rew, term, trunc, info = env.step(_actions(env, rng, extreme))
        ep = info.get("episode")
        final = info.get("final_obs")
        out.append((obs.copy(), rew.copy(), term.copy(), trunc.copy(),
                    None if ep is None else tuple(np.asarray(v).copy() for v in ep.values()),
                    None if final is None else [None if f is None else f.copy() for f in final], _worlds(env),
                    _rounds(env) if (term | trunc).any() else None))
    return out


def _assert_same(a, b):
    assert len(a) == len(b)
    for t, (x, y) in enumerate(zip(a, b)):
        if not isinstance(x, tuple):
            np.testing.assert_array_equal(x, y, err_msg=f"reset observation")
            continue
        for name, u, v in zip(("obs", "reward", "terminated", "truncated", "episode", "final_obs", "worlds", "rounds"),
                              x, y):
            if name in ("worlds", "rounds"):
                if u is not None and v is not None:
                    assert u == v, f"step {t}: the {name} differ"
                continue
            if u is None or v is None:
                assert u is None and v is None, (t, name)
            elif isinstance(u, (tuple, list)):
                for p, q in zip(u, v):
                    np.testing.assert_array_equal(p, q, err_msg=f"step {t}: {name}")
            else:
                np.testing.assert_array_equal(u, v, err_msg=f"step {t}: {name}")


@pytest.mark.parametrize("case", CASES, ids=lambda c: "-".join(f"{k}={v}" for k, v in c.items() if k != "opponent")
                         + "-" + c["opponent"])
def test_the_batch_core_plays_the_loop_cores_battles(case):
    """Every observation, reward, end, episode statistic and round score, to the bit."""
    kw = dict(num_envs=4, nan="noop", **case)
    batch, loop = ArenaVectorEnv(core="batch", **kw), ArenaVectorEnv(core="loop", **kw)
    assert batch.core == "batch" and loop.core == "loop"
    steps = 400
    a, b = _play(batch, steps, seed=7, extreme=True), _play(loop, steps, seed=7, extreme=True)
    _assert_same(a, b)
    assert any(x[4] is not None for x in a[1:]), "no episode ended: the case tests no round end"
    for mine, theirs in zip(batch.results(), loop.results()):
        assert mine.seed == theirs.seed
        assert [(r.scores, r.ticks, r.survivors) for r in mine.rounds] == \
               [(r.scores, r.ticks, r.survivors) for r in theirs.rounds]


@pytest.mark.parametrize("opponent", ["walls", "target", "corners"])
def test_many_battles_fuzzed(opponent):
    """Many short battles with hostile numbers among the commands (bounds, -0.0, subnormals, huge
    values, NaN), 1v1 on a small field so that rams, wall hits and kills are common."""
    kw = dict(num_envs=32, opponent=opponent, action_type="raw", nan="noop", width=400, height=400,
              gun_cooling_rate=0.8, max_cycles=60, num_rounds=2)
    batch, loop = ArenaVectorEnv(core="batch", **kw), ArenaVectorEnv(core="loop", **kw)
    a, b = _play(batch, 180, seed=11, extreme=True), _play(loop, 180, seed=11, extreme=True)
    _assert_same(a, b)
    episodes = sum(int(x[3].sum() + x[2].sum()) for x in a[1:])
    assert episodes >= 60, episodes


def test_worker_processes_of_the_batch_core_step_the_same_battles():
    kw = dict(num_envs=5, opponent="walls", max_cycles=40, autoreset_mode=AutoresetMode.SAME_STEP,
              width=400, height=400)
    one, two = ArenaVectorEnv(core="loop", **kw), ArenaVectorEnv(num_workers=2, **kw)
    try:
        assert two.core == "batch"
        _assert_same(_play(one, 120, seed=5), _play(two, 120, seed=5))
    finally:
        two.close()


def test_every_sample_bot_is_native():
    from robozoo.arena.native_lanes import BOTS
    from robozoo.bots.table import SAMPLE_BOTS
    assert sorted(BOTS) == sorted(SAMPLE_BOTS)
    assert {c["opponent"] for c in CASES} == set(BOTS)          # each one in the differential test


def test_auto_picks_the_batch_core_only_where_it_plays_the_same_bot():
    assert ArenaVectorEnv(opponent="walls").core == "batch"
    assert ArenaVectorEnv(opponent="sample.Walls").core == "batch"          # Robocode's class name
    assert ArenaVectorEnv(opponent="spinbot").core == "batch"
    assert ArenaVectorEnv(opponent="crazy").core == "batch"
    assert ArenaVectorEnv(opponent="corners").core == "batch"
    assert ArenaVectorEnv(opponent="velocirobot").core == "batch"
    assert ArenaVectorEnv(opponent="qbot").core == "loop"                    # a community bot
    assert ArenaVectorEnv(opponent="walls", action_type="discrete").core == "loop"
    assert ArenaVectorEnv(opponents=["walls", "walls"]).core == "loop"
    assert ArenaVectorEnv(opponent="walls", infos="rich").core == "loop"
    assert ArenaVectorEnv(opponent="walls", engine="python").core == "loop"
    with pytest.raises(ValueError, match=r"^core='batch' does not take its opponents .* use core='loop'"):
        ArenaVectorEnv(opponent="qbot", core="batch")
    with pytest.raises(ValueError, match=r"^core='fast' is not one of"):
        ArenaVectorEnv(opponent="walls", core="fast")


def test_threads_of_the_batch_core_play_the_same_battles():
    """num_threads=2 splits the envs between two threads inside the one native call: the same outputs."""
    kw = dict(num_envs=9, opponent="walls", max_cycles=50, width=400, height=400)
    one, two = ArenaVectorEnv(**kw), ArenaVectorEnv(num_threads=2, **kw)
    _assert_same(_play(one, 150, seed=2), _play(two, 150, seed=2))
    with pytest.raises(ValueError, match=r"^num_threads=2 needs the batch core .* use num_workers"):
        ArenaVectorEnv(opponent="qbot", num_threads=2)


def test_a_battle_seed_is_pythons_random_seed():
    """The core seeds each battle's random.Random itself (64-bit ints) or takes Python's state (others)."""
    seeds = [0, 1, 2 ** 31 - 1, 2 ** 32 + 5, 2 ** 63 + 1, 2 ** 64 - 1, 2 ** 64, 2 ** 70 + 9]
    kw = dict(num_envs=len(seeds), opponent="walls", max_cycles=30, width=400, height=400)
    batch, loop = ArenaVectorEnv(core="batch", **kw), ArenaVectorEnv(core="loop", **kw)
    for env in (batch, loop):
        env.action_space.seed(1)
    a = [batch.reset(seed=seeds)[0].copy()] + [batch.step(batch.action_space.sample())[0].copy() for _ in range(40)]
    b = [loop.reset(seed=seeds)[0].copy()] + [loop.step(loop.action_space.sample())[0].copy() for _ in range(40)]
    np.testing.assert_array_equal(np.array(a), np.array(b))


@pytest.mark.parametrize("field", [(400, 400), (800, 600), (1200, 1200)])
def test_every_pairing_of_native_bots_is_the_loops_battle(field):
    """run_battle of two sample bots plays in the batch core: every pairing (a bot against itself too)
    gives the round loop's BattleResult, with the bots' Python code, to the bit (all 78 at 400x400, a
    third of them, different ones, at each other size)."""
    import itertools

    from robozoo.arena.native_lanes import BOTS
    from robozoo.arena.settings import BattleSettings
    from robozoo.bots.battle import _native_battle, run_battle
    kw = dict(rounds=1, seed=3, width=field[0], height=field[1])
    assert _native_battle(["walls", "corners"], ["walls", "corners"], BattleSettings(*field, rounds=1), 3, None) is not None
    pairings = list(itertools.combinations_with_replacement(sorted(BOTS), 2))
    for a, b in pairings if field == (400, 400) else pairings[field[0] % 3::3]:   # all 78; a third at the others
        native, loop = run_battle([a, b], **kw), run_battle([a, b], native_bots=False, **kw)
        assert native.as_dict() == loop.as_dict(), (a, b)
    tracer = []
    assert run_battle(["walls", "corners"], on_tick=lambda arena: tracer.append(arena.time), **kw).rounds
    assert tracer, "on_tick asks for the round loop"


def test_the_batch_core_against_the_python_engine_itself():
    """The chain above goes batch core -> loop core on the compiled engine -> the Python engine
    (tests/test_native.py); here the batch core meets the Python rules directly, same seeds, to the bit."""
    from robozoo.bots.battle import run_battle
    kw = dict(num_envs=4, opponent="walls", action_type="raw", nan="noop", width=400, height=400, max_cycles=100)
    batch, python = ArenaVectorEnv(core="batch", **kw), ArenaVectorEnv(engine="python", **kw)
    assert python.core == "loop" and python.engine == "python"
    _assert_same(_play(batch, 200, seed=4, extreme=True), _play(python, 200, seed=4, extreme=True))
    for pair in (["corners", "walls"], ["tracker", "target"]):
        native, reference = (run_battle(pair, rounds=2, seed=8, engine=e).as_dict() for e in (None, "python"))
        assert (native.pop("engine"), reference.pop("engine")) == ("native", "python")
        assert native == reference
