"""The batched vector env: Gymnasium's make_vec, its API, and exactness against play_battle and the
single env, for every action type."""
import gymnasium
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import robozoo
from robozoo.arena import pettingzoo_env as pz
from robozoo.arena.battle import play_battle
from robozoo.arena.commands import Intent
from robozoo.arena.settings import BattleSettings
from robozoo.arena.validation import ActionError
from robozoo.bots.driver import BotDriver
from robozoo.bots.envs import ArenaEnv, DECIDE, _Learner
from robozoo.bots.learner import learner_class
from robozoo.bots.registry import resolve
from robozoo.bots.vector_env import ArenaVectorEnv

SMALL = dict(width=400, height=400)
MODES = [dict(action_type="raw", action_repeat=2), dict(action_type="normalized"),
         dict(action_type="discrete"), dict(action_type="discrete", actions="tactics")]


class _ReplayBox:
    """A controller that replays the commands a vector env's learner gave, tick by tick."""

    advanced = True

    def __init__(self, rounds: list[list[Intent]]):
        self.rounds = rounds
        self.crashed, self.error = False, None

    def start_round(self, status):
        self.ticks = iter(self.rounds.pop(0))
        return next(self.ticks, None)

    def step(self, status, events):
        return next(self.ticks, None)

    def died(self, status, events):
        pass

    def end_round(self, event):
        pass


class _ReplayLearner(_Learner):
    """The env's learner robot, deciding from a recorded list instead of the env's step."""

    def decide(self):
        return self.battle.plan.pop(0)
        yield


def _record_ticks(env: ArenaVectorEnv, lane: int):
    """Per round, the learner's intent of every tick and the world after it (x, y, energy of all)."""
    intents, worlds = [], []

    def on_tick(i, arena):
        if i != lane:
            return
        if arena.time == 1:
            intents.append([]), worlds.append([])
        cmd = env.lanes.lanes[i].round.intents[0]
        intents[-1].append(None if cmd is None else cmd.copy())
        worlds[-1].append(tuple((b.x, b.y, b.energy, b.gun_heat) for b in arena.bodies))

    env.lanes.on_tick = on_tick
    return intents, worlds


@pytest.mark.parametrize("mode", MODES, ids=lambda m: "-".join(map(str, m.values())))
def test_a_lane_plays_run_battles_battle_tick_for_tick(mode):
    """The learner's recorded actions, replayed in play_battle, give the same ticks and scores."""
    env = ArenaVectorEnv(num_envs=2, opponent="walls", num_rounds=2, core="loop", **SMALL, **mode)
    intents, worlds = _record_ticks(env, lane=1)
    env.reset(seed=0)
    env.action_space.seed(0)
    battle = env.results()[1]                 # env 1 plays battle seed 1; it ends after 2 rounds
    plan, reset_now = [], False
    for _ in range(5000):
        if len(battle.rounds) == 2:
            break
        a = env.action_space.sample()
        if not reset_now:                     # NEXT_STEP: the step after an end only resets
            plan.append(int(a[1]) if mode["action_type"] == "discrete" else None)
        _, _, term, trunc, _ = env.step(a)
        reset_now = bool(term[1] or trunc[1])
    assert len(battle.rounds) == 2
    cfg = BattleSettings(400, 400, rounds=2)
    replay_worlds = []

    def on_tick(arena):
        if arena.time == 1:
            replay_worlds.append([])
        replay_worlds[-1].append(tuple((b.x, b.y, b.energy, b.gun_heat) for b in arena.bodies))

    if mode["action_type"] == "discrete":
        learner = BotDriver(learner_class(env.actions, _ReplayLearner), "learner")
        learner.battle.plan = plan
    else:
        learner = _ReplayBox([list(r) for r in intents[:2]])
    # the discrete learner is the dqn bot's robot, a basic Robot; a Box learner an AdvancedRobot
    result = play_battle([learner, BotDriver(resolve("walls"), "walls")], ["learner", "walls"],
                         [learner.advanced, False], cfg, seed=1, on_tick=on_tick)
    assert [r.ticks for r in result.rounds] == [r.ticks for r in battle.rounds]
    assert [r.scores for r in result.rounds] == [r.scores for r in battle.rounds]
    assert replay_worlds == worlds[:2]
    assert sum(map(len, worlds[:2])) == sum(r.ticks for r in battle.rounds) > 100


@pytest.mark.parametrize("mode", MODES[:3] + [dict(action_type="normalized", opponents=["walls", "spinbot", "qbot"])],
                         ids=lambda m: "-".join(map(str, m.values())))
def test_a_lane_is_the_single_env(mode):
    """Env 0 of the vector env and ArenaEnv, same seed and actions: the same observations and rewards
    (1v1, and a melee with a community bot)."""
    reward = "energy" if mode["action_type"] == "raw" else "score"
    mode = {"opponent": "spinbot", **mode}
    venv = ArenaVectorEnv(num_envs=3, max_cycles=120, reward=reward, **SMALL, **mode)
    single = ArenaEnv(max_cycles=120, reward=reward, **SMALL, **mode)
    obs_v, _ = venv.reset(seed=5)
    obs_s, _ = single.reset(seed=5)
    np.testing.assert_array_equal(obs_v[0], obs_s)
    venv.action_space.seed(3)
    ended = 0
    for _ in range(300):
        a = venv.action_space.sample()
        obs_v, rew_v, term_v, trunc_v, info = venv.step(a)
        if ended:                   # NEXT_STEP: this step reset env 0; the single env resets too
            obs_s, _ = single.reset()
            ended = 0
            np.testing.assert_array_equal(obs_v[0], obs_s)
            continue
        obs_s, rew_s, term_s, trunc_s, info_s = single.step(a[0])
        np.testing.assert_array_equal(obs_v[0], obs_s)
        assert (rew_v[0], term_v[0], trunc_v[0]) == (rew_s, term_s, trunc_s)
        if term_s or trunc_s:
            assert info["_episode"][0] and info["episode"]["won"][0] == info_s["won"]
            ended = 1
            break                # one round a battle: a new battle would draw its seed from each env's own RNG


def test_make_vec_the_gymnasium_way():
    envs = gymnasium.make_vec("robozoo:robozoo/Arena-v0", num_envs=4, vectorization_mode="vector_entry_point",
                              opponent="walls", action_type="normalized")
    assert isinstance(envs.unwrapped, ArenaVectorEnv) and envs.num_envs == 4
    assert envs.single_action_space.shape == (6,) and envs.observation_space.shape == (4, 33)
    obs, infos = envs.reset(seed=0)
    assert obs.shape == (4, 33) and obs.dtype == np.float32 and envs.observation_space.contains(obs)
    assert robozoo.make_vec(2, opponent="walls").num_envs == 2


def test_autoreset_next_step_and_same_step():
    for mode in (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP):
        env = ArenaVectorEnv(num_envs=2, opponent="sittingduck", action_type="raw", max_cycles=5,
                             autoreset_mode=mode, **SMALL)
        env.reset(seed=0)
        act = np.zeros((2, 6), np.float32)
        for _ in range(4):
            _, _, term, trunc, info = env.step(act)
            assert not (term | trunc).any() and "episode" not in info
        obs, rew, term, trunc, info = env.step(act)
        assert trunc.all() and info["_episode"].all() and (info["episode"]["l"] == 5).all()
        if mode is AutoresetMode.SAME_STEP:
            assert info["final_obs"][0].shape == (33,) and obs[0, pz.OBS_FIELDS.index("time")] == 0.0
        obs, rew, term, trunc, info = env.step(act)
        assert not (term | trunc).any()
        t = obs[:, pz.OBS_FIELDS.index("time")]
        assert ((t == 0.0) if mode is AutoresetMode.NEXT_STEP else (t > 0.0)).all()


def test_batch_actions_are_checked_naming_the_env():
    env = ArenaVectorEnv(num_envs=3, opponent="walls", action_type="discrete", **SMALL)
    env.reset(seed=0)
    with pytest.raises(ActionError, match="env 1"):
        env.step(np.array([0, 7, 1]))
    with pytest.raises(ActionError, match=r"shape \(3,\)"):
        env.step(np.array([0.5, 1, 1]))
    assert env.action_masks().shape == (3, 5)
    box = ArenaVectorEnv(num_envs=2, opponent="walls", **SMALL)
    box.reset(seed=0)
    bad = np.zeros((2, 6))
    bad[1, 4] = np.nan
    with pytest.raises(ActionError, match="env 1.*NaN in fire_power"):
        box.step(bad)
    with pytest.raises(ActionError, match=r"shape \(2, 6\)"):
        box.step(np.zeros(6))
    quiet = ArenaVectorEnv(num_envs=2, opponent="walls", nan="noop", **SMALL)
    quiet.reset(seed=0)
    quiet.step(bad)
    quiet.close()
    with pytest.raises(RuntimeError, match="closed"):
        quiet.step(bad)


def test_rich_infos_and_flat_stats():
    env = ArenaVectorEnv(num_envs=2, opponent="walls", infos="rich", **SMALL)
    obs, info = env.reset(seed=0)
    assert info["status"][0].x == pytest.approx(obs[0, 0] * 400)
    _, _, _, _, info = env.step(np.zeros((2, 6), np.float32))
    assert isinstance(info["events"][1], list)
    plain = ArenaVectorEnv(num_envs=2, opponent="walls", **SMALL)
    plain.reset(seed=0)
    assert plain.step(np.zeros((2, 6), np.float32))[4] == {}


def test_bad_arguments_are_one_line_errors():
    for kwargs, text in [(dict(num_envs=0), "num_envs"), (dict(infos="all"), "infos"),
                         (dict(autoreset_mode="Later"), "autoreset_mode"), (dict(reward=len), "reward"),
                         (dict(render_mode="human"), "does not draw")]:
        with pytest.raises(ValueError, match=text):
            ArenaVectorEnv(opponent="walls", **kwargs)
    assert DECIDE is not None


def _outputs(env, steps=250, seed=3):
    env.action_space.seed(seed)
    out = [env.reset(seed=seed)[0].copy()]
    for _ in range(steps):
        obs, rew, term, trunc, info = env.step(env.action_space.sample())
        out.append((obs.copy(), rew.copy(), term, trunc, info.get("_episode"),
                    None if "episode" not in info else info["episode"]["r"].copy()))
    return out


def _same(a, b):
    for x, y in zip(a, b):
        if isinstance(x, tuple):
            for u, v in zip(x, y):
                np.testing.assert_array_equal(u, v)
        else:
            np.testing.assert_array_equal(x, y)


def test_native_core_and_python_rules_step_the_same_batch():
    """The compiled vector core (robozoo.arena._native.vector, with the native engine) against the
    Python one: every observation, reward and end bit for bit."""
    from robozoo.arena import engines
    if engines.native_engine() is None:
        pytest.fail("the native core is not built: reinstall with `pip install -e .`")
    kw = dict(num_envs=4, opponent="walls", max_cycles=60, core="loop", **SMALL)
    native, python = ArenaVectorEnv(engine="native", **kw), ArenaVectorEnv(engine="python", **kw)
    assert type(native.lanes).__module__ == "robozoo.arena._native.vector"
    assert type(python.lanes).__module__ == "robozoo.arena.vector"
    _same(_outputs(native), _outputs(python))


@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP])
def test_worker_processes_step_the_same_battles(mode):
    """num_workers=2 splits the envs between two processes: the outputs are those of one process."""
    kw = dict(num_envs=5, opponent="walls", max_cycles=40, autoreset_mode=mode, **SMALL)
    one, two = ArenaVectorEnv(**kw), ArenaVectorEnv(num_workers=2, **kw)
    try:
        a, b = _outputs(one, 120), _outputs(two, 120)
        _same(a, b)
        assert any(x[4] is not None for x in b[1:])          # episodes ended (and restarted) on the way
    finally:
        two.close()
    with pytest.raises(RuntimeError, match="closed"):
        two.step(np.zeros((5, 6)))


@pytest.mark.parametrize("make", [lambda: robozoo.parallel_env(opponents=["walls"]), lambda: ArenaEnv(opponent="walls"),
                                  lambda: ArenaVectorEnv(num_envs=2, opponent="walls")], ids=["parallel", "gym", "vector"])
def test_no_mid_battle_copy_but_a_one_line_reason(make):
    import copy
    import pickle
    fresh = make()
    assert type(pickle.loads(pickle.dumps(fresh))) is type(fresh)       # before a battle: SuperSuit clones so
    env = copy.deepcopy(fresh)
    env.reset(seed=1)
    for attempt in (copy.copy, copy.deepcopy, pickle.dumps):
        with pytest.raises(TypeError, match="cannot be copied or pickled: each bot's program"):
            attempt(env)
