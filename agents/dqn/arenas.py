"""Training arenas: real battles in worker processes, stepped together by one learner.

Each worker process plays battles forever, ``robozoo.bots.battle.run_battle([dqn, opponent], ...)``, the
same path tournaments use. Its ``dqn`` robot is the ordinary ``DQNRobot`` with a policy that
asks the learner: at every decision it sends the observation and the reward since the last
decision over a pipe and waits for the action (as the paper's robot asked its outside server).

``ArenaVecEnv`` is the learner's side, shaped like a Gymnasium vector env with autoreset::

    envs = ArenaVecEnv(4, opponents=["walls", "spinbot"], obs="vector", actions=TACTICS_ACTIONS)
    obs = envs.reset()                     # (n_envs, *obs_shape)
    obs, rewards, dones, infos = envs.step(actions)

    envs.step_async(actions)               # or: the arenas play the step while this process learns
    obs, rewards, dones, infos = envs.step_wait()

A round is an episode. When ``dones[i]`` is true, ``rewards[i]`` closes the round and ``obs[i]``
is already the first observation of the next one; ``infos[i]["battle"]``, when present, sums up
a battle that just ended (opponent, round wins, score share, action counts). The workers hold no
torch: acting is one batched forward pass in the learner for all arenas.
"""
from __future__ import annotations

import multiprocessing as mp
import os
import random
from typing import Sequence

import numpy as np

from robozoo.agents.dqn.bot import DQNRobot
from robozoo.agents.dqn.frames import FrameStack
from robozoo.agents.dqn.observation import VECTOR_FEATURES


class TrainingDQN(DQNRobot):
    """The ``dqn`` robot of a training arena; its policy is set in the worker process."""


class RemotePolicy:
    """The worker's policy: observations out over the pipe, actions back."""

    def __init__(self, conn, obs: str, actions: tuple[str, ...], opening_scan: bool = False) -> None:
        self.conn = conn
        self.obs = obs
        self.actions = actions
        self.opening_scan = opening_scan
        self.stack = FrameStack()
        self.terminal: tuple[float, bool] | None = None   # (reward, won) of a round not yet reported
        self.info: dict = {}
        self.counts = np.zeros(len(actions), dtype=np.int64)
        self.in_round = False
        self.opponents: list[str] = []       # the pool the next battle's opponent is drawn from

    def begin_round(self, seed: int) -> None:
        if self.in_round and self.terminal is None:   # a round that ended without a finish (a crash)
            self.terminal = (0.0, False)
        self.in_round = True
        self.stack.reset()

    def observe(self, frame: np.ndarray, reward: float) -> int:
        obs = frame if self.obs == "vector" else self.stack.push(frame)
        done = False
        if self.terminal is not None:           # autoreset: the last round's end rides on this message
            reward, won = self.terminal
            self.info["won"] = won
            self.terminal, done = None, True
        try:
            self.conn.send((obs, float(reward), done, self.info))
            msg = self.conn.recv()
        except (EOFError, OSError):              # the learner is gone (killed): so is this arena
            os._exit(0)
        self.info = {}
        if msg is None:                          # the learner is done with this arena
            os._exit(0)
        action, pool = msg
        if pool is not None:
            self.opponents = pool
        self.counts[action] += 1
        return action

    def finish(self, reward: float, done: bool, won: bool) -> None:
        self.terminal = (float(reward), bool(won))
        self.in_round = False


def _worker(conn, index: int, seed: int, obs: str, actions: tuple[str, ...], opponents: list[str],
            rounds: int, opening_scan: bool) -> None:
    from robozoo.bots.battle import run_battle

    policy = RemotePolicy(conn, obs, actions, opening_scan)
    policy.opponents = list(opponents)
    TrainingDQN.policy = policy
    rng = random.Random(seed * 7919 + index)
    n = 0
    while True:
        opponent = rng.choice(policy.opponents)
        policy.counts[:] = 0
        # no per-tick alarm: the robot waits on the learner, which may be busy saving or evaluating
        result = run_battle([TrainingDQN, opponent], rounds=rounds, seed=(seed * 1_000_003 + index) * 100_003 + n,
                            hang_timeout_s=0)
        me, opp = result.names
        policy.info["battle"] = {
            "opponent": opponent, "rounds": len(result.rounds), "round_wins": result.round_wins(me),
            "score": result.totals[me].total, "opponent_score": result.totals[opp].total,
            "score_share": result.score_share(me),
            "actions": policy.counts.tolist(), "crashed": result.crashes[me],
        }
        n += 1


class ArenaVecEnv:
    """``n_envs`` worker processes, each one arena; stepped in lockstep (see the module docstring)."""

    def __init__(self, n_envs: int, opponents: Sequence[str], obs: str, actions: tuple[str, ...],
                 rounds: int = 1, seed: int = 0, opening_scan: bool = False) -> None:
        self.n_envs = n_envs
        self.obs_kind = obs
        self.obs_shape = (VECTOR_FEATURES,) if obs == "vector" else (4, 80, 80)
        self.obs_dtype = np.float32 if obs == "vector" else np.uint8
        ctx = mp.get_context("spawn")
        self.conns, self.procs = [], []
        for i in range(n_envs):
            parent, child = ctx.Pipe()
            p = ctx.Process(target=_worker, args=(child, i, seed, obs, tuple(actions), list(opponents), rounds, opening_scan),
                            daemon=True)
            p.start()
            child.close()
            self.conns.append(parent)
            self.procs.append(p)
        self._pool: list[str] | None = None

    def set_opponents(self, opponents: Sequence[str]) -> None:
        """Battles that start after the next step draw their opponent from ``opponents``."""
        self._pool = list(opponents)

    def _recv(self):
        obs = np.empty((self.n_envs,) + self.obs_shape, dtype=self.obs_dtype)
        rewards = np.zeros(self.n_envs, dtype=np.float32)
        dones = np.zeros(self.n_envs, dtype=bool)
        infos = []
        for i, c in enumerate(self.conns):
            try:
                o, r, d, info = c.recv()
            except EOFError:
                raise RuntimeError(f"training arena {i} died; see its traceback above") from None
            obs[i], rewards[i], dones[i] = o, r, d
            infos.append(info)
        return obs, rewards, dones, infos

    def reset(self) -> np.ndarray:
        return self._recv()[0]

    def step_async(self, actions: np.ndarray) -> None:
        """Send every arena its action; the arenas play on while the caller does other work."""
        pool, self._pool = self._pool, None
        for c, a in zip(self.conns, actions):
            c.send((int(a), pool))

    def step_wait(self):
        """The arenas' answers to the last ``step_async``: (obs, rewards, dones, infos)."""
        return self._recv()

    def step(self, actions: np.ndarray):
        self.step_async(actions)
        return self.step_wait()

    def close(self) -> None:
        for c in self.conns:
            try:
                c.send(None)
            except (BrokenPipeError, OSError):
                pass
        for p in self.procs:
            p.join(timeout=5)
            if p.is_alive():
                p.kill()
