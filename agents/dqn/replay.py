"""Experience replay: the last ``capacity`` steps, stored compactly as single uint8 frames.

Each stored step t holds the newest frame of the observation s_t, the action a_t, the reward
r_t that followed it, whether the episode ended there (``done``) and whether s_t was the first
observation of its episode (``first``). Frame stacks are rebuilt at sample time exactly as
``frames.FrameStack`` builds them online: at an episode start the first frame is repeated, so a
stack never mixes two rounds. ``n_step`` > 1 gives n-step returns (stopping at ``done``);
``PrioritizedReplay`` samples in proportion to |TD error|^alpha with a sum-tree (Schaul et al. 2016).

One buffer takes the steps of one stream of episodes in order (one arena at a time).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Batch:
    """A sampled minibatch (numpy arrays)."""

    obs: np.ndarray        # (B, stack, H, W) uint8
    actions: np.ndarray    # (B,) int64
    returns: np.ndarray    # (B,) float32, n-step discounted reward sum
    next_obs: np.ndarray   # (B, stack, H, W) uint8, state to bootstrap from
    not_done: np.ndarray   # (B,) float32, 0 where the episode ended within the n steps
    discounts: np.ndarray  # (B,) float32, gamma ** (steps to next_obs)
    indices: np.ndarray    # (B,) ring positions, for priority updates
    weights: np.ndarray    # (B,) float32 importance weights (ones for uniform replay)


class ReplayBuffer:
    """Uniform replay over the last ``capacity`` steps."""

    def __init__(self, capacity: int, frame_shape: tuple[int, int] = (80, 80), stack: int = 4,
                 n_step: int = 1, gamma: float = 0.99, seed: int = 0) -> None:
        if capacity < stack + n_step + 2:
            raise ValueError(f"replay capacity {capacity} is too small")
        self.capacity = capacity
        self.stack = stack
        self.n_step = n_step
        self.gamma = gamma
        self.frames = np.zeros((capacity, *frame_shape), dtype=np.uint8)
        self.actions = np.zeros(capacity, dtype=np.int64)
        self.rewards = np.zeros(capacity, dtype=np.float32)
        self.dones = np.zeros(capacity, dtype=bool)
        self.firsts = np.zeros(capacity, dtype=bool)
        self.total = 0          # steps ever added; step s lives at position s % capacity
        self.rng = np.random.default_rng(seed)

    def __len__(self) -> int:
        return min(self.total, self.capacity)

    def add(self, frame: np.ndarray, action: int, reward: float, done: bool, first: bool) -> int:
        """Store one step (see the module docstring); returns its ring position."""
        p = self.total % self.capacity
        self.frames[p] = frame
        self.actions[p] = action
        self.rewards[p] = reward
        self.dones[p] = done
        self.firsts[p] = first
        self.total += 1
        return p

    # -- stacks and returns -------------------------------------------------------------

    def _stack_steps(self, steps: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Absolute steps of each stack's frames, oldest first (B, stack), and validity (B,)."""
        cols = [steps]
        cur = steps
        for _ in range(self.stack - 1):
            cur = np.where(self.firsts[cur % self.capacity], cur, cur - 1)
            cols.append(cur)
        out = np.stack(cols[::-1], axis=1)
        oldest = self.total - len(self)
        return out, out[:, 0] >= oldest

    def _returns(self, steps: np.ndarray):
        """n-step return pieces for each step: (G, bootstrap step, not_done, discount, valid)."""
        n = steps.shape[0]
        g = np.zeros(n, dtype=np.float32)
        alive = np.ones(n, dtype=bool)      # no done seen yet
        valid = np.ones(n, dtype=bool)
        boot = steps.copy()
        disc = np.ones(n, dtype=np.float32)
        for k in range(self.n_step):
            s = steps + k
            pos = s % self.capacity
            g += np.where(alive, disc * self.rewards[pos], 0.0).astype(np.float32)
            disc = np.where(alive, disc * self.gamma, disc).astype(np.float32)
            ended = alive & self.dones[pos]
            nxt = s + 1
            # the next step must be stored and belong to the same episode
            cont = alive & ~ended
            bad = cont & ((nxt >= self.total) | self.firsts[nxt % self.capacity])
            valid &= ~bad
            boot = np.where(cont, nxt, boot)
            alive = cont
        return g, boot, alive.astype(np.float32), disc, valid

    def _gather(self, steps: np.ndarray):
        obs_steps, ok_obs = self._stack_steps(steps)
        g, boot, not_done, disc, ok_ret = self._returns(steps)
        nxt_steps, ok_next = self._stack_steps(boot)
        return obs_steps, g, nxt_steps, not_done, disc, ok_obs & ok_ret & ok_next

    def _draw(self, batch_size: int) -> np.ndarray:
        oldest = self.total - len(self)
        return self.rng.integers(oldest, self.total, size=batch_size)

    def sample(self, batch_size: int) -> Batch:
        """A uniformly drawn minibatch of valid steps."""
        if self.total < self.stack + self.n_step + 1:
            raise ValueError("not enough steps in the replay buffer to sample")
        steps = self._draw(batch_size)
        for _ in range(100):
            parts = self._gather(steps)
            bad = ~parts[-1]
            if not bad.any():
                break
            steps[bad] = self._draw(int(bad.sum()))
        else:
            raise RuntimeError("replay buffer holds no valid transitions")
        return self._batch(steps, parts, np.ones(batch_size, dtype=np.float32))

    def _batch(self, steps, parts, weights) -> Batch:
        obs_steps, g, nxt_steps, not_done, disc, _ = parts
        c = self.capacity
        return Batch(obs=self.frames[obs_steps % c], actions=self.actions[steps % c], returns=g,
                     next_obs=self.frames[nxt_steps % c], not_done=not_done, discounts=disc,
                     indices=steps % c, weights=weights)

    def update_priorities(self, indices: np.ndarray, td_errors: np.ndarray) -> None:
        """No-op for uniform replay."""


class SumTree:
    """Binary sum-tree over ``capacity`` leaves, vectorized over batches."""

    def __init__(self, capacity: int) -> None:
        size = 1
        while size < capacity:
            size *= 2
        self.leaves = size
        self.tree = np.zeros(2 * size, dtype=np.float64)

    @property
    def total(self) -> float:
        return float(self.tree[1])

    def set(self, idx: np.ndarray, values: np.ndarray) -> None:
        node = np.asarray(idx, dtype=np.int64) + self.leaves
        self.tree[node] = values
        node = np.unique(node // 2)
        while node[0] >= 1:
            self.tree[node] = self.tree[2 * node] + self.tree[2 * node + 1]
            if node[0] == 1:
                break
            node = np.unique(node // 2)

    def find(self, mass: np.ndarray) -> np.ndarray:
        """Leaf index whose cumulative range holds each value of ``mass``."""
        node = np.ones(mass.shape[0], dtype=np.int64)
        mass = mass.astype(np.float64).copy()
        while node[0] < self.leaves:
            left = 2 * node
            go_right = mass > self.tree[left]
            mass = np.where(go_right, mass - self.tree[left], mass)
            node = np.where(go_right, left + 1, left)
        return node - self.leaves


class PrioritizedReplay(ReplayBuffer):
    """Proportional prioritized replay; new steps get the largest priority seen so far."""

    def __init__(self, capacity: int, frame_shape: tuple[int, int] = (80, 80), stack: int = 4,
                 n_step: int = 1, gamma: float = 0.99, seed: int = 0, alpha: float = 0.6,
                 beta: float = 0.4, eps: float = 1e-3) -> None:
        super().__init__(capacity, frame_shape, stack, n_step, gamma, seed)
        self.tree = SumTree(capacity)
        self.alpha = alpha
        self.beta = beta
        self.eps = eps
        self.max_priority = 1.0

    def add(self, frame, action, reward, done, first) -> int:
        p = super().add(frame, action, reward, done, first)
        self.tree.set(np.array([p]), np.array([self.max_priority ** self.alpha]))
        return p

    def _draw_positions(self, batch_size: int) -> np.ndarray:
        total = self.tree.total
        mass = (self.rng.random(batch_size) + np.arange(batch_size)) * (total / batch_size)
        pos = self.tree.find(np.minimum(mass, total * (1 - 1e-12)))
        return np.minimum(pos, len(self) - 1)

    def _to_steps(self, pos: np.ndarray) -> np.ndarray:
        # position -> absolute step of the newest step stored there
        newest = self.total - 1
        return newest - ((newest - pos) % self.capacity)

    def sample(self, batch_size: int) -> Batch:
        if self.total < self.stack + self.n_step + 1:
            raise ValueError("not enough steps in the replay buffer to sample")
        pos = self._draw_positions(batch_size)
        for _ in range(100):
            steps = self._to_steps(pos)
            parts = self._gather(steps)
            bad = ~parts[-1]
            if not bad.any():
                break
            pos[bad] = self.rng.integers(0, len(self), size=int(bad.sum()))
        else:
            raise RuntimeError("replay buffer holds no valid transitions")
        probs = self.tree.tree[pos + self.tree.leaves] / self.tree.total
        weights = (len(self) * np.maximum(probs, 1e-12)) ** (-self.beta)
        weights = (weights / weights.max()).astype(np.float32)
        return self._batch(steps, parts, weights)

    def update_priorities(self, indices: np.ndarray, td_errors: np.ndarray) -> None:
        pr = np.abs(np.asarray(td_errors, dtype=np.float64)) + self.eps
        self.max_priority = max(self.max_priority, float(pr.max()))
        self.tree.set(indices, pr ** self.alpha)


class StreamReplay:
    """Uniform replay for ``n_envs`` arenas stepped together, with n-step returns.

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
                     alive.astype(np.float32), (self.gamma ** steps).astype(np.float32),
                     rows * self.n_envs + envs, np.ones(batch_size, dtype=np.float32))

    def update_priorities(self, indices: np.ndarray, td: np.ndarray) -> None:
        """Uniform replay: nothing to update."""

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
