"""The replay buffer (experience replay) of the DQN: the last transitions of lockstep arenas, with n-step returns.

One row per lockstep step of all arenas (``StreamReplayBuffer``); sampling is uniform, and a
minibatch is a ``Batch``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Batch:
    """A sampled minibatch (numpy arrays)."""

    obs: np.ndarray        # (B, *obs_shape) the observation s_t
    actions: np.ndarray    # (B,) int64
    returns: np.ndarray    # (B,) float32, n-step discounted reward sum
    next_obs: np.ndarray   # (B, *obs_shape), state to bootstrap from
    not_done: np.ndarray   # (B,) float32, 0 where the episode ended within the n steps
    discounts: np.ndarray  # (B,) float32, gamma ** (steps to next_obs)


class StreamReplayBuffer:
    """A uniform replay buffer for ``n_envs`` arenas stepped together, with n-step returns.

    Row t holds, for every arena, the observation s_t, the action a_t, the reward r_t and
    whether the round ended there. The next observation of a transition is simply row t+1 of the
    same arena (an ended round masks it), so each observation is stored once. ``capacity`` counts
    transitions over all arenas.
    """

    def __init__(self, capacity: int, n_envs: int, obs_shape: tuple[int, ...], obs_dtype=np.float32,
                 n_step: int = 1, gamma: float = 0.99, seed: int = 0) -> None:
        self.rows = max(capacity // n_envs, n_step + 2)
        self.n_envs, self.n_step, self.gamma = n_envs, n_step, gamma
        self.obs = np.zeros((self.rows, n_envs) + tuple(obs_shape), dtype=obs_dtype)
        self.actions = np.zeros((self.rows, n_envs), dtype=np.int64)
        self.rewards = np.zeros((self.rows, n_envs), dtype=np.float32)
        self.dones = np.zeros((self.rows, n_envs), dtype=bool)
        self.pos = 0          # next row to write
        self.size = 0         # rows written (up to self.rows)
        self.rng = np.random.default_rng(seed)

    def __len__(self) -> int:
        return max(self.size - self.n_step, 0) * self.n_envs

    def add(self, obs: np.ndarray, actions: np.ndarray, rewards: np.ndarray, dones: np.ndarray) -> None:
        """One lockstep step of all arenas: s_t, a_t and the r_t, done_t that followed."""
        r = self.pos
        self.obs[r], self.actions[r], self.rewards[r], self.dones[r] = obs, actions, rewards, dones
        self.pos = (r + 1) % self.rows
        self.size = min(self.size + 1, self.rows)

    def sample(self, batch_size: int) -> Batch:
        n = self.n_step
        oldest = (self.pos - self.size) % self.rows
        offset = self.rng.integers(0, self.size - n, batch_size)   # rows whose n successors are stored
        rows = (oldest + offset) % self.rows
        envs = self.rng.integers(0, self.n_envs, batch_size)
        ret = np.zeros(batch_size, dtype=np.float32)
        alive = np.ones(batch_size, dtype=bool)
        steps = np.zeros(batch_size, dtype=np.int64)
        for k in range(n):
            rk = (rows + k) % self.rows
            ret += alive * (self.gamma ** k) * self.rewards[rk, envs]
            steps += alive
            alive &= ~self.dones[rk, envs]
        nxt = (rows + steps) % self.rows
        return Batch(self.obs[rows, envs], self.actions[rows, envs], ret, self.obs[nxt, envs],
                     alive.astype(np.float32), (self.gamma ** steps).astype(np.float32))

    def episodes(self):
        """(env, rows) of every complete round held, oldest first (for Monte-Carlo checks)."""
        order = [(self.pos - self.size + i) % self.rows for i in range(self.size)]
        for e in range(self.n_envs):
            start = None
            for i, r in enumerate(order):
                if start is None:
                    start = i
                if self.dones[r, e]:
                    if start > 0 or self.size < self.rows:   # the first may be a truncated tail
                        yield e, order[start:i + 1]
                    start = None

    def save(self, path) -> None:
        """Write the buffer atomically (``.npz``), so a resumed run keeps its experience."""
        import os
        tmp = f"{path}.tmp.npz"
        np.savez(tmp, obs=self.obs, actions=self.actions, rewards=self.rewards, dones=self.dones,
                 pos=self.pos, size=self.size, rng=np.frombuffer(repr(self.rng.bit_generator.state).encode(), np.uint8))
        os.replace(tmp, path)

    def load(self, path) -> bool:
        """Restore a buffer written by ``save`` with the same shape; False when it does not fit."""
        import ast
        with np.load(path) as z:
            if z["obs"].shape != self.obs.shape or z["obs"].dtype != self.obs.dtype:
                return False
            self.obs[:], self.actions[:], self.rewards[:], self.dones[:] = z["obs"], z["actions"], z["rewards"], z["dones"]
            self.pos, self.size = int(z["pos"]), int(z["size"])
            self.rng.bit_generator.state = ast.literal_eval(bytes(z["rng"]).decode())
        return True
