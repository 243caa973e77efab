"""The learning policy: what the ``dqn`` bot asks each decision while it trains.

Each decision it stores the previous transition in replay, picks an epsilon-greedy action, and
every ``train_freq`` decisions (after ``learning_starts``) does one minibatch update. It also
times itself, so the training command can report how much of a step is the environment.
"""
from __future__ import annotations

import time
import traceback
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from agents.dqn.frames import FrameStack
from agents.dqn.learner import Learner
from agents.dqn.replay import ReplayBuffer


@dataclass
class StepStats:
    """Counts and timings since the last ``reset``."""

    decisions: int = 0
    updates: int = 0
    update_s: float = 0.0        # time inside sampling + gradient steps
    act_s: float = 0.0           # time inside action selection (forward pass)
    losses: list[float] = field(default_factory=list)
    actions: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))

    def reset(self, n_actions: int) -> None:
        self.decisions = self.updates = 0
        self.update_s = self.act_s = 0.0
        self.losses = []
        self.actions = np.zeros(n_actions, dtype=np.int64)


class LearningPolicy:
    """Epsilon-greedy acting, replay storage and DQN updates, driven by the bot's decisions."""

    def __init__(self, learner: Learner, replay: ReplayBuffer, actions: tuple[str, ...],
                 epsilon: Callable[[], float], batch_size: int = 32, train_freq: int = 4,
                 learning_starts: int = 2000, frame_skip: int = 1, warmup_epsilon: float | None = 1.0) -> None:
        self.learner = learner
        self.replay = replay
        self.actions = actions
        self.epsilon = epsilon
        self.batch_size = batch_size
        self.train_freq = train_freq
        self.learning_starts = learning_starts
        self.frame_skip = max(1, frame_skip)
        self.warmup_epsilon = warmup_epsilon
        self.stack = FrameStack()
        self.stats = StepStats()
        self.stats.reset(len(actions))
        self.error: str | None = None
        self.round_reward = 0.0
        self._pending: tuple[np.ndarray, int, bool] | None = None
        self._repeat = 0
        self._acc = 0.0
        self._first = True

    # -- the bot's side -------------------------------------------------------------------

    def begin_round(self, seed: int) -> None:
        self.stack.reset()
        self._pending = None
        self._repeat = 0
        self._acc = 0.0
        self._first = True
        self.round_reward = 0.0

    def observe(self, frame: np.ndarray, reward: float) -> int:
        try:
            return self._observe(frame, reward)
        except Exception:   # the arena would silently disable a crashing bot: keep the error
            self.error = traceback.format_exc()
            raise

    def _observe(self, frame: np.ndarray, reward: float) -> int:
        self.round_reward += reward
        if self._repeat > 0:            # frame skip: repeat the last action, summing rewards
            self._repeat -= 1
            self._acc += reward
            return self._pending[1]
        reward += self._acc
        self._acc = 0.0
        if self._pending is not None:
            f, a, first = self._pending
            self.replay.add(f, a, reward, False, first)
        s = self.stack.push(frame)
        t0 = time.perf_counter()
        eps = self.epsilon()
        if self.warmup_epsilon is not None and len(self.replay) < self.learning_starts:
            eps = self.warmup_epsilon      # Mnih et al.'s replay start: fill replay before learning
        action = int(self.learner.act(s[None], eps)[0])
        self.stats.act_s += time.perf_counter() - t0
        self._pending = (frame, action, self._first)
        self._first = False
        self._repeat = self.frame_skip - 1
        self.stats.decisions += 1
        self.stats.actions[action] += 1
        self.learner.counters.env_steps += 1
        if (self.learner.counters.env_steps % self.train_freq == 0
                and len(self.replay) >= self.learning_starts):
            self.train_step()
        return action

    def finish(self, reward: float, done: bool, won: bool) -> None:
        self.round_reward += reward
        if self._pending is not None:
            f, a, first = self._pending
            self.replay.add(f, a, reward + self._acc, done, first)
        self._pending = None
        self._acc = 0.0

    # -- learning -------------------------------------------------------------------------

    def train_step(self) -> float:
        """Sample a minibatch and do one update; returns its loss."""
        t0 = time.perf_counter()
        batch = self.replay.sample(self.batch_size)
        td = self.learner.update(batch)
        self.replay.update_priorities(batch.indices, td)
        self.stats.update_s += time.perf_counter() - t0
        self.stats.updates += 1
        self.stats.losses.append(self.learner.last_loss)
        return self.learner.last_loss
