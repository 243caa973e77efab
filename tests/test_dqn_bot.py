"""The dqn bot in real battles: the paper's actions, the reward, what its frames show, loading."""
import numpy as np
import pytest

from robozoo.agents.dqn.bot import PAPER_ACTIONS, DQNRobot
from robozoo.arena.rewards import energy_reward
from robozoo.agents.dqn.frames import ENEMY_SHADE, SELF_SHADE, to_pixel
from robozoo.bots.battle import run_battle


def test_reward_formula():
    # we lose 1 (a shot), the rival loses 4 (our hit): r = -1 + 4
    assert energy_reward(100.0, 99.0, 100.0, 96.0) == 3.0
    assert energy_reward(50.0, 47.0, 20.0, 20.0) == -3.0
    assert energy_reward(10.0, 0.0, 30.0, 30.0) == -10.0   # death


class Scripted:
    """Always the same action; records what the bot shows it."""

    actions = PAPER_ACTIONS

    def __init__(self, action):
        self.action = action
        self.frames, self.rewards, self.finished = [], [], []

    def begin_round(self, seed):
        pass

    def observe(self, frame, reward):
        self.frames.append(frame)
        self.rewards.append(reward)
        return self.action

    def finish(self, reward, done, won):
        self.rewards.append(reward)
        self.finished.append((done, won))


def _battle(policy, opponent="sittingduck", rounds=1, seed=3, on_tick=None):
    bot = type("dqn", (DQNRobot,), {"policy": policy})
    return run_battle([bot, opponent], rounds=rounds, seed=seed, on_tick=on_tick)


def test_turning_bot_sees_sitting_duck_where_it_is():
    policy = Scripted(PAPER_ACTIONS.index("turn_right_10"))
    where = {}

    def on_tick(arena):
        where.setdefault("duck", (arena.bodies[1].x, arena.bodies[1].y))
        where["me"] = (arena.bodies[0].x, arena.bodies[0].y)
        if len(policy.frames) == 40:
            where["me40"] = where["me"]

    _battle(policy, on_tick=on_tick)
    # each turn_right(10) at rest is one tick, so 36 decisions sweep the radar all round
    frame = policy.frames[40]
    c, r = to_pixel(*where["duck"])
    assert frame[int(r) - 2:int(r) + 3, int(c) - 2:int(c) + 3].max() == ENEMY_SHADE
    c, r = to_pixel(*where["me40"])
    assert frame[int(r) - 2:int(r) + 3, int(c) - 2:int(c) + 3].max() == SELF_SHADE


def test_firing_bot_rewards_sum_to_the_energy_changes():
    policy = Scripted(PAPER_ACTIONS.index("fire_1"))
    result = _battle(policy, seed=5)
    # it never turns, so it never scans: the rival is never seen and R stays 100 (or 0 at a kill)
    assert policy.finished and policy.finished[0][0]
    total = sum(policy.rewards)
    me_dead = result.rounds[0].survivors != ["dqn"]
    if me_dead:
        assert total == pytest.approx(-100.0)
    assert all(np.isfinite(policy.rewards))


def test_each_action_is_one_completed_command():
    for name in PAPER_ACTIONS:
        policy = Scripted(PAPER_ACTIONS.index(name))
        _battle(policy, opponent="corners", seed=2)
        assert len(policy.frames) > 10


def test_registry_dqn_with_corrupt_checkpoint_is_one_clear_line(tmp_path, monkeypatch):
    from robozoo.bots.registry import BotError, resolve
    bad = tmp_path / "dqn.pt"
    bad.write_bytes(b"\x00garbage")
    monkeypatch.setenv("ROBOZOO_DQN_CHECKPOINT", str(bad))
    with pytest.raises(BotError) as e:
        resolve("dqn")
    msg = str(e.value)
    assert "corrupt" in msg and "\n" not in msg
    monkeypatch.setenv("ROBOZOO_DQN_CHECKPOINT", str(tmp_path / "missing.pt"))
    with pytest.raises(BotError, match="not found"):
        resolve("dqn")


def test_aim_option_faces_and_hits_a_sitting_duck():
    from robozoo.agents.dqn.bot import AIM_ACTIONS

    class FaceFire(Scripted):
        actions = AIM_ACTIONS

        def observe(self, frame, reward):
            super().observe(frame, reward)
            return AIM_ACTIONS.index("face_enemy") if len(self.frames) % 2 else AIM_ACTIONS.index("fire_1")

    policy = FaceFire(0)
    result = _battle(policy, seed=1)
    assert result.rounds[0].survivors == ["dqn"] and policy.finished == [(True, True)]
    assert sum(policy.rewards) > 50      # the duck's 100 energy gone, minus what the shots cost


def test_shipped_checkpoint_is_the_default_dqn_bot(monkeypatch):
    from robozoo.agents.dqn.bot import DEFAULT_CHECKPOINT
    from robozoo.bots.registry import resolve
    monkeypatch.delenv("ROBOZOO_DQN_CHECKPOINT", raising=False)
    assert DEFAULT_CHECKPOINT.is_file() and DEFAULT_CHECKPOINT.stat().st_size < 8_000_000
    assert resolve("dqn").__name__ == "DQNRobot"
    result = run_battle(["dqn", "sittingduck"], rounds=1, seed=1)
    assert result.crashes["dqn"] == 0 and result.rounds[0].ticks > 0


def test_shipped_network_beats_its_own_constant_and_random_choices(monkeypatch):
    """What the learning carries: the same robot and macros, chosen by the shipped network, by a
    constant (the best one against most sample bots) and at random, against Bl4ck, which aims well."""
    monkeypatch.delenv("ROBOZOO_DQN_CHECKPOINT", raising=False)
    shares = {}
    for agent in ("dqn", "dqn-fixed-strafe_cw_fire3", "dqn-random"):
        result = run_battle([agent, "bl4ck"], rounds=4, seed=201)
        shares[agent] = result.score_share(agent)
    assert shares["dqn"] > 0.6, shares                                   # measured: 0.741
    assert shares["dqn"] > shares["dqn-fixed-strafe_cw_fire3"] + 0.3, shares   # 0.051
    assert shares["dqn"] > shares["dqn-random"] + 0.15, shares               # 0.360


def test_shipped_paper_agent_beats_sittingduck_where_a_random_chooser_cannot():
    """dqn-paper (the paper's 5 actions, CNN and reward; --preset paper-fixed) against SittingDuck,
    beside the same robot choosing the same actions uniformly at random."""
    from robozoo.agents.dqn.bot import PAPER_ACTIONS, DQNRobot
    from robozoo.agents.dqn.learner import read_checkpoint
    from robozoo.agents.dqn.bot import PAPER_CHECKPOINT
    from robozoo.agents.dqn.reference import FixedTactics
    extra = read_checkpoint(PAPER_CHECKPOINT)["extra"]
    assert extra["actions"] == list(PAPER_ACTIONS) and extra["config"]["obs"] == "frames-ego-true"
    assert extra["config"]["opening_scan"] and extra["progress"]["battles"] <= 500
    assert extra["eval_epsilon"] == 0.2 and extra["eval_repeat"]
    # measured on battle seeds 201-203 (35 rounds each): 105 of 105 rounds won; this seed: 3 of 3
    paper = run_battle(["dqn-paper", "sittingduck"], rounds=3, seed=190)     # rounds of 611, 1049 and 953 ticks
    rand = run_battle([type("PaperRandom", (DQNRobot,), {"policy": FixedTactics("random", PAPER_ACTIONS)}),
                       "sittingduck"], rounds=3, seed=190)
    assert paper.round_wins(paper.names[0]) == 3, [r.survivors for r in paper.rounds]
    assert rand.round_wins(rand.names[0]) == 0
    assert paper.score_share(paper.names[0]) > rand.score_share(rand.names[0]) + 0.5


def test_exploratory_runs_hold_one_action_for_several_decisions():
    """GreedyPolicy(repeat=True): temporally-extended epsilon-greedy; the same draws without it are single actions."""
    from robozoo.agents.dqn.bot import MAX_REPEAT, GreedyPolicy
    from robozoo.agents.dqn.network import make_network
    frame = np.zeros((80, 80), np.uint8)

    def runs(repeat: bool) -> list[int]:
        policy = GreedyPolicy(make_network("frames-ego-true", 5), PAPER_ACTIONS, epsilon=1.0, seed=3,
                              obs="frames-ego-true", repeat=repeat)
        policy.begin_round(0)
        acts = [policy.observe(frame, 0.0) for _ in range(2000)]
        lengths, n = [], 1
        for a, b in zip(acts, acts[1:]):
            n = n + 1 if a == b else (lengths.append(n) or 1)
        return lengths
    single, held = runs(False), runs(True)
    assert np.mean(single) < 1.4                          # 5 actions: a repeat by chance 1 time in 5
    assert np.mean(held) > 2.0 and max(held) >= 10        # Zeta(2) lengths: mostly 1-2, some long turns
    assert max(held) <= 3 * MAX_REPEAT                    # each run is capped (two runs may draw the same action)


def test_export_writes_a_slim_copy_with_the_chosen_play_settings(tmp_path, capsys):
    from robozoo.agents.dqn import export
    from robozoo.agents.dqn.bot import default_policy
    from robozoo.agents.dqn.bot import PAPER_CHECKPOINT
    dst = tmp_path / "paper.pt"
    assert export.main([str(PAPER_CHECKPOINT), str(dst), "--eval-epsilon", "0.3", "--no-eval-repeat"]) == 0
    policy = default_policy(dst)
    assert (policy.epsilon, policy.repeat, policy.opening_scan, policy.obs) == (0.3, False, True, default_policy(PAPER_CHECKPOINT).obs)
    base = default_policy(PAPER_CHECKPOINT)
    assert all(np.array_equal(a, b) for a, b in zip(policy.net.state_dict().values(), base.net.state_dict().values()))
    with pytest.raises(SystemExit) as exc:
        export.main([str(PAPER_CHECKPOINT), str(dst), "--eval-epsilon", "2"])
    assert exc.value.code == 2 and "not a probability" in capsys.readouterr().err


class _Recording:
    """A policy of the ``dqn`` bot, its decisions written down."""

    def __init__(self, inner):
        self.inner, self.decisions = inner, []
        self.actions, self.obs = inner.actions, inner.obs
        self.opening_scan = getattr(inner, "opening_scan", False)

    def begin_round(self, seed):
        self.inner.begin_round(seed)

    def observe(self, frame, reward):
        self.decisions.append(self.inner.observe(frame, reward))
        return self.decisions[-1]

    def finish(self, reward, done, won):
        self.inner.finish(reward, done, won)


class _Cycle:
    """The paper's actions in a fixed cycle: 30 steps ahead (into the walls, which damage only an
    AdvancedRobot), a shot (fire assist, a basic Robot's, when it has just scanned), a 30 deg turn."""

    actions, obs = PAPER_ACTIONS, "frames"
    plan = [PAPER_ACTIONS.index("ahead_5")] * 30 + [PAPER_ACTIONS.index("fire_1")] + [PAPER_ACTIONS.index("turn_right_10")] * 3

    def begin_round(self, seed):
        self.k = 0

    def observe(self, frame, reward):
        self.k += 1
        return self.plan[(self.k - 1) % len(self.plan)]

    def finish(self, reward, done, won):
        pass


@pytest.mark.parametrize("which", ["shipped-dqn", "paper-cycle"])
def test_the_envs_learner_is_the_dqn_bots_robot(which):
    """One learner robot: the ``dqn`` bot (the shipped network with the tactics actions, or the
    paper's actions in a cycle that drives into walls and fires) plays Walls in a tournament
    battle, and its decisions, replayed in the Gymnasium env with the same seed, play the same
    battle: the learner's status at every tick it decided, the round's ticks and every score. The
    env's discrete learner is the same class, a basic Robot (no wall damage, fire assist)."""
    from robozoo.agents.dqn.bot import default_policy
    from robozoo.bots.envs import ArenaEnv, _Learner
    from robozoo.bots.learner import LearnerRobot
    assert issubclass(DQNRobot, LearnerRobot) and issubclass(_Learner, LearnerRobot) and not LearnerRobot.advanced
    policy = _Recording(default_policy() if which == "shipped-dqn" else _Cycle())
    statuses = []

    def on_tick(arena):
        b = arena.bodies[0]
        statuses.append((b.x, b.y, b.heading, b.gun_heading, b.energy))

    bot = type("RecordedDQN", (DQNRobot,), {"policy": policy})
    field = dict(width=400, height=400)
    result = run_battle([bot, "walls"], rounds=1, seed=7, on_tick=on_tick, **field)
    assert len(policy.decisions) > 20 and len(set(policy.decisions)) > 1

    env = ArenaEnv(opponent="walls", action_type="discrete", actions=policy.actions, name=result.names[0], **field)
    env.reset(seed=7)
    replayed, term, trunc = [], False, False
    for a in policy.decisions:
        _, _, term, trunc, info = env.step(a)
        replayed += [(s.x, s.y, s.heading, s.gun_heading, s.energy) for s, _ in info["ticks"]]
        if term:
            break
    # the bot decides no more once it has won; the env asks on until the round ends (about 150
    # ticks later), where the scores stand as they were at the last death
    assert replayed == statuses[:len(replayed)] and len(replayed) > 150
    while not (term or trunc):
        _, _, term, trunc, info = env.step(0)
    rnd = result.rounds[0]
    assert term and info["won"] == (rnd.survivors == [result.names[0]])
    assert env.penv.arena.time == rnd.ticks
    assert {k: v.as_dict() for k, v in env.penv.arena.result_scores().items()} == \
        {k: v.as_dict() for k, v in rnd.scores.items()}
