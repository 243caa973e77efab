"""The ``dqn`` bot: the paper's agent as an ordinary robozoo robot.

Every decision is one blocking Robocode command that completes before the next decision
(section 3.3): turn right 10 deg, turn left 10 deg, ahead 5 px, back 5 px, fire power 1.
The gun and radar are fixed to the body (no adjust flags), so the agent aims and scans by turning.

What the agent knows, and so what its frames show, is only what a Robocode robot can know
(``robozoo.agents.dqn.knowledge``): its own position and heading, each rival's position and heading at
its last scan, and enemy bullets *inferred* from the rivals' energy drops (Robocode robots cannot
see bullets; the paper's agent sent "the locations of enemy bullets" without saying how).

Reward (eq. 3): r_t = (A_t - A_{t-1}) + (R_{t-1} - R_t), A = own energy, R = the sum of the
rivals' last known energies (a dead rival counts 0; before a rival is first seen its energy is
the start energy 100). With one rival this is exactly the paper's formula.

A policy object decides: ``policy.observe(frame, reward)`` returns the next action and
``policy.finish(reward, done)`` closes a round. The default policy loads the shipped checkpoint
``agents/dqn/checkpoints/dqn.pt`` (or ``$ROBOZOO_DQN_CHECKPOINT``) and acts (nearly) greedily;
training (``robozoo.agents.dqn.train``) plugs in a learning policy instead.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import Protocol

import numpy as np

from robozoo.arena import rules
from robozoo.arena.rewards import energy_reward
from robozoo.bots.actions import PAPER_ACTIONS, TACTICS_ACTIONS
from robozoo.bots.learner import GUN_TURNS, LearnerRobot
from robozoo.agents.dqn.frames import FRAME_STYLES, FrameStack, render
from robozoo.agents.dqn.knowledge import Knowledge
from robozoo.agents.dqn.observation import vector_observation

CHECKPOINTS = Path(__file__).resolve().parent / "checkpoints"
DEFAULT_CHECKPOINT = CHECKPOINTS / "dqn.pt"          # --preset best, seed 2 (leaderboards/dqn/results.md)
AIM_CHECKPOINT = CHECKPOINTS / "dqn-aim.pt"          # the paper's 5 actions + face_enemy, after stage 1
PAPER_CHECKPOINT = CHECKPOINTS / "dqn-paper.pt"      # the paper's agent, --preset paper-fixed
# the extended set adds gun turns; with it the gun and radar turn independently of the body
GUN_ACTIONS = PAPER_ACTIONS + tuple(GUN_TURNS)      # (robozoo.bots.learner runs them)
# the aim set adds one macro action: turn the body (and so gun and radar) to face the last
# scanned rival; the turn re-scans it on the way, so "face_enemy" then "fire_1" is head-on aim
AIM_ACTIONS = PAPER_ACTIONS + ("face_enemy",)
MAX_REPEAT = 36        # decisions an exploratory run can last at most: a full turn in 10-degree steps
ACTION_SETS = {"paper": PAPER_ACTIONS, "gun": GUN_ACTIONS, "aim": AIM_ACTIONS,
               "tactics": TACTICS_ACTIONS}   # macro tactics, see robozoo.bots.tactics


class Policy(Protocol):
    """What the bot asks each decision (``obs``: "frames" or "vector", what ``observe`` gets)."""

    actions: tuple[str, ...]
    obs: str

    def begin_round(self, seed: int) -> None: ...

    def observe(self, frame: np.ndarray, reward: float) -> int: ...

    def finish(self, reward: float, done: bool, won: bool) -> None: ...


class GreedyPolicy:
    """Acts with a trained network; epsilon keeps a greedy policy from freezing in a loop."""

    def __init__(self, net, actions: tuple[str, ...] = PAPER_ACTIONS, epsilon: float = 0.0,
                 seed: int | None = None, obs: str = "frames", opening_scan: bool = False,
                 repeat: bool = False) -> None:
        import torch   # only the bot's policy needs torch; the registry imports this module lazily
        self._torch = torch
        self.net = net
        self.actions = actions
        self.obs = obs
        self.epsilon = epsilon
        self.repeat = repeat                   # temporally-extended epsilon-greedy (see _explore)
        self._run: tuple[int, int] = (0, 0)    # (decisions left, action) of an exploratory run
        self.opening_scan = opening_scan       # as the network was trained (its checkpoint's config)
        self.stack = FrameStack()
        self.seed = seed
        self.rng = np.random.default_rng(seed)
        self.counts = np.zeros(len(actions), dtype=np.int64)   # decisions per action, for reports

    def begin_round(self, seed: int) -> None:
        self.stack.reset()
        self._run = (0, 0)
        if self.seed is None:   # reproducible battles: the epsilon draws follow the start position
            self.rng = np.random.default_rng(seed)

    def _explore(self) -> int | None:
        """This decision's exploratory action, or None to act greedily. With ``repeat`` an
        exploratory action is held for n decisions, n ~ Zeta(2) up to ``MAX_REPEAT``
        (temporally-extended epsilon-greedy, Dabney et al. 2021): a run of one turn can carry a
        frozen network out of a left-right loop, where single random actions only shift it."""
        left, action = self._run
        if left > 0:
            self._run = (left - 1, action)
            return action
        if self.epsilon > 0 and self.rng.random() < self.epsilon:
            action = int(self.rng.integers(len(self.actions)))
            if self.repeat:
                self._run = (min(int(self.rng.zipf(2.0)), MAX_REPEAT) - 1, action)
            return action
        return None

    def observe(self, frame: np.ndarray, reward: float) -> int:
        s = frame if self.obs == "vector" else self.stack.push(frame)
        a = self._explore()
        if a is None:
            with self._torch.no_grad():
                a = int(self.net(self._torch.from_numpy(s[None])).argmax(1).item())
        self.counts[a] += 1
        return a

    def finish(self, reward: float, done: bool, won: bool) -> None:
        self.stack.reset()


_POLICY_CACHE: dict[str, tuple] = {}


def checkpoint_path(path: str | Path | None = None) -> Path:
    """The checkpoint a ``dqn`` robot loads: ``path``, else ``$ROBOZOO_DQN_CHECKPOINT``, else the shipped dqn.pt."""
    return Path(path or os.environ.get("ROBOZOO_DQN_CHECKPOINT") or DEFAULT_CHECKPOINT)


def default_policy(path: str | Path | None = None) -> GreedyPolicy:
    """A greedy policy on the shipped (or given) checkpoint; raises CheckpointError (one line)."""
    from robozoo.agents.dqn.learner import load_policy_net, read_checkpoint
    import torch
    path = checkpoint_path(path)
    key = str(path.resolve())
    if key not in _POLICY_CACHE:
        torch.set_num_threads(1)
        state = read_checkpoint(path)
        net = load_policy_net(path, state)
        extra = state.get("extra", {})
        # checkpoints of the earlier loop predate "eval_epsilon" and were evaluated at 0.02
        _POLICY_CACHE[key] = (net, tuple(extra.get("actions", PAPER_ACTIONS)),
                              state["config"].get("obs", "frames"), float(extra.get("eval_epsilon", 0.02)),
                              bool(extra.get("config", {}).get("opening_scan", False)),
                              bool(extra.get("eval_repeat", False)))
    net, actions, obs, epsilon, opening_scan, repeat = _POLICY_CACHE[key]
    return GreedyPolicy(net, actions, epsilon=epsilon, obs=obs, opening_scan=opening_scan, repeat=repeat)


class Checked:
    """``DQNRobot.checked``: the robot class itself, once the checkpoint it plays loads. The entry
    points (pyproject.toml) name ``DQNRobot.checked`` and its subclasses', so that a missing or
    corrupt file is one clear ``BotError`` line when the bot is resolved, not a crash in a round."""

    def __get__(self, robot, cls: type) -> type:
        if cls.policy is None:
            from robozoo.agents.dqn.learner import CheckpointError
            from robozoo.bots.registry import BotError
            try:
                default_policy(cls.checkpoint)
            except CheckpointError as exc:
                raise BotError(str(exc)) from None
        return cls


class DQNRobot(LearnerRobot):
    """The paper's DQN agent (see the module docstring), registered as ``dqn``: the learner's robot
    (``robozoo.bots.learner``, the one the Gymnasium env's discrete learner is too), deciding with
    its policy."""

    checked = Checked()
    policy: Policy | None = None          # set on a subclass to plug in a learning policy
    checkpoint: Path | None = None        # None: $ROBOZOO_DQN_CHECKPOINT or the shipped dqn.pt
    infer_bullets: bool = True

    def __init__(self) -> None:
        self.knowledge = Knowledge(type(self).infer_bullets)
        self.finished = False
        self._last_energy = rules.START_ENERGY
        self._last_rivals: float | None = None
        self._policy = type(self).policy

    # ---------------------------------------------------------------- the decisions (LearnerRobot's hooks)
    def prepare(self) -> None:
        if self._policy is None:
            if getattr(self.battle, "dqn_policy", None) is None:
                self.battle.dqn_policy = default_policy(type(self).checkpoint)
            self._policy = self.battle.dqn_policy
        self.actions = self._policy.actions

    def opening(self):
        policy = self._policy
        policy.begin_round(hash((round(self.x, 6), round(self.y, 6), round(self.heading, 6),
                                 self.round_num)) & 0x7FFFFFFF)
        if getattr(policy, "opening_scan", False):   # one radar sweep: the rival is known from the start
            yield from self.turn_radar_right(360)
        self._last_rivals = self._rival_energy()

    def decide(self):
        if self.finished:
            return None
        return self._policy.observe(self.observation(getattr(self._policy, "obs", "frames")), self._reward())
        yield   # (a blocking call's shape; a decision takes no tick)

    def act(self, name: str):
        if name == "face_enemy":
            bearing = self.knowledge.bearing_to_nearest(self.status)
            if bearing is None:
                bearing = 45.0                      # nobody seen yet: a search turn
            elif abs(bearing) < 1e-6:
                bearing = 1e-3                      # still one tick, like every action
            yield from self.turn_right(bearing)
        else:
            yield from super().act(name)

    # ---------------------------------------------------------------- knowledge and reward
    def _rival_energy(self) -> float:
        return self.knowledge.rival_energy(self.others)

    def _reward(self) -> float:
        a, r = self.energy, self._rival_energy()
        prev_r = self._last_rivals if self._last_rivals is not None else r
        reward = energy_reward(self._last_energy, a, prev_r, r)
        self._last_energy, self._last_rivals = a, r
        return reward

    def scene(self):
        """What the agent knows now, as a drawable scene."""
        return self.knowledge.scene(self.status)

    def frame(self, aim_ray: bool = False) -> np.ndarray:
        return render(self.scene(), aim_ray)

    def observation(self, kind: str = "frames") -> np.ndarray:
        """This decision's input: an 80x80 frame (the policy stacks 4; ``frames-aim`` draws the
        gun's aim ray, ``frames-ego`` the gun-up view around the agent, ``frames-ego-fit`` the same with
        the whole field fitted in; ``robozoo.agents.dqn.frames.FRAME_STYLES``) or the knowledge vector
        (``vector``)."""
        if kind == "vector":
            tact = getattr(self, "_tactician", None)
            return vector_observation(self.status, self.knowledge, tact.move_dir if tact else 0)
        return FRAME_STYLES[kind](self.scene())

    # ---------------------------------------------------------------- events
    def _know(self, e) -> None:
        self.knowledge.handle(self.status, e)

    on_scanned_robot = on_bullet_hit = on_hit_robot = on_hit_by_bullet = on_robot_death = _know

    def _finish(self, done: bool, won: bool) -> None:
        if self.finished or self._policy is None:
            return
        self.finished = True
        self._policy.finish(self._reward(), done, won)

    def on_win(self, e) -> None:
        self._know(e)
        self._finish(done=True, won=True)

    def on_death(self, e) -> None:
        self._finish(done=True, won=False)

    def on_round_ended(self, e) -> None:
        self._finish(done=self.energy <= 0 or self.others == 0, won=self.energy > 0 and self.others == 0)


class DQNAimRobot(DQNRobot):
    """The ``aim`` agent (the paper's 5 actions + face_enemy), registered as ``dqn-aim``."""

    checkpoint = AIM_CHECKPOINT


class DQNPaperRobot(DQNRobot):
    """The paper's agent with its shipped checkpoint (``dqn-paper``, ``--preset paper-fixed``)."""

    checkpoint = PAPER_CHECKPOINT
