"""Net stand-in: Q-values from a small neural network, as in the paper's literature review.

The network takes the inputs the review lists: own x and y, distance to the opponent, its
bearing (as sin and cos, relative to our body), the candidate action (one-hot) and a bias input;
one tanh hidden layer; one linear output, Q(state, action). The bot evaluates every action and
takes the best (epsilon-greedy while training). Weights ship in ``params/net.npz``;
``tournament train net`` learns them by Q-learning against the standard bots. In battles the
weights are fixed.
"""
from __future__ import annotations

import math
from functools import lru_cache
from pathlib import Path

import numpy as np

from robozoo.bots.community.common import PARAMS_DIR
from robozoo.bots.community.macro import ACTIONS, MacroBot

PARAMS_FILE = PARAMS_DIR / "net.npz"
N_STATE = 5                                     # x, y, distance, sin(bearing), cos(bearing)
N_INPUT = N_STATE + len(ACTIONS) + 1            # + one-hot action + bias


def features(x: float, y: float, distance: float, bearing: float, width: float,
             height: float) -> np.ndarray:
    """The state part of the input, scaled to about [-1, 1]."""
    b = math.radians(bearing)
    return np.array([2 * x / width - 1, 2 * y / height - 1, distance / 500.0 - 1,
                     math.sin(b), math.cos(b)])


class QNet:
    """inputs (state, one-hot action, bias) -> tanh hidden -> Q."""

    def __init__(self, w1: np.ndarray, w2: np.ndarray, b2: float):
        self.w1 = np.asarray(w1, dtype=np.float64)       # N_INPUT x hidden
        self.w2 = np.asarray(w2, dtype=np.float64)       # hidden
        self.b2 = float(b2)
        if self.w1.ndim != 2 or self.w1.shape[0] != N_INPUT or self.w2.shape != (self.w1.shape[1],):
            raise ValueError(f"net weights must be w1 ({N_INPUT} x H) and w2 (H,)")

    @classmethod
    def random(cls, hidden: int, rng: np.random.Generator) -> "QNet":
        return cls(rng.normal(0, 1 / math.sqrt(N_INPUT), (N_INPUT, hidden)),
                   rng.normal(0, 1 / math.sqrt(hidden), hidden), 0.0)

    def copy(self) -> "QNet":
        return QNet(self.w1.copy(), self.w2.copy(), self.b2)

    @staticmethod
    def inputs(state: np.ndarray) -> np.ndarray:
        """One input row per action for a single state (or per state-action for a batch)."""
        state = np.atleast_2d(state)
        n, k = state.shape[0], len(ACTIONS)
        x = np.zeros((n, k, N_INPUT))
        x[:, :, :N_STATE] = state[:, None, :]
        x[:, np.arange(k), N_STATE + np.arange(k)] = 1.0
        x[:, :, -1] = 1.0
        return x

    def q_values(self, state: np.ndarray) -> np.ndarray:
        """Q for every action: shape (actions,) for one state, (n, actions) for a batch."""
        h = np.tanh(self.inputs(state) @ self.w1)
        q = h @ self.w2 + self.b2
        return q[0] if np.ndim(state) == 1 else q

    def sgd_step(self, states: np.ndarray, actions: np.ndarray, targets: np.ndarray, lr: float) -> float:
        """One gradient step on the squared TD error of Q(s, a); returns the mean loss."""
        x = self.inputs(states)[np.arange(len(actions)), actions]      # n x N_INPUT
        h = np.tanh(x @ self.w1)
        err = h @ self.w2 + self.b2 - targets
        n = len(actions)
        g_w2 = h.T @ err / n
        g_b2 = err.mean()
        g_h = np.outer(err, self.w2) * (1 - h * h)
        g_w1 = x.T @ g_h / n
        self.w1 -= lr * g_w1
        self.w2 -= lr * g_w2
        self.b2 -= lr * g_b2
        return float(0.5 * np.mean(err * err))

    def save(self, path: Path | str, **meta) -> None:
        with open(path, "wb") as f:       # a file object keeps the name as given (no added .npz)
            np.savez(f, w1=self.w1.astype(np.float32), w2=self.w2.astype(np.float32),
                     b2=np.float32(self.b2), actions=np.array(ACTIONS),
                     **{k: np.asarray(v) for k, v in meta.items()})


@lru_cache(maxsize=8)
def _load(path: str) -> QNet:
    try:
        with np.load(path) as f:
            if list(f["actions"]) != list(ACTIONS):
                raise ValueError("its actions differ from this net's")
            return QNet(f["w1"], f["w2"], float(f["b2"]))
    except FileNotFoundError:
        raise ValueError(f"net parameters '{path}' are missing: run `tournament train net`") from None
    except Exception as exc:
        raise ValueError(f"net parameters '{path}' are unreadable ({type(exc).__name__}: {exc}); "
                         f"retrain with `tournament train net` or restore the file from git") from None


def load_net(path: Path | str = PARAMS_FILE) -> QNet:
    """The network in a parameter file (shared, read-only, cached per process)."""
    return _load(str(path))


class Net(MacroBot):
    """Greedy over the network's Q-values; the trainer sets ``learner`` and ``epsilon``."""

    model: QNet | None = None      # set by the trainer; None: the shipped weights
    learner = None                 # the trainer's replay/update hook, or None in battles
    epsilon = 0.0

    def begin_round(self) -> None:
        super().begin_round()
        self.net = self.model if self.model is not None else load_net()

    def observe(self) -> np.ndarray:
        en = self.enemy
        return features(self.x, self.y, en.distance, en.bearing, self.battlefield_width,
                        self.battlefield_height)

    def choose(self, state: np.ndarray) -> int:
        if self.epsilon and self.rng.random() < self.epsilon:
            return self.rng.randrange(len(ACTIONS))
        return int(np.argmax(self.net.q_values(state)))

    def learn(self, s, a, reward, s2, done) -> None:
        if self.learner is not None:
            self.learner(s, a, reward, s2, done)
