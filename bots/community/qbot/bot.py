"""QBot stand-in: tabular Q-learning, learning online within every battle.

State (288 cells): distance band x enemy bearing sector (relative to our body) x own energy
band x enemy energy band x near-wall flag. Actions: the seven macro actions of
``robozoo.bots.community.macro``. Each battle starts from the shipped table (``params/qbot.json``),
copies it into ``self.battle`` and keeps learning on that copy for the rest of the battle; no
file is written. ``tournament train qbot`` trains and saves a new table.
"""
from __future__ import annotations

import json
import random
from functools import lru_cache
from pathlib import Path

from robozoo.bots.community.common import PARAMS_DIR, load_json
from robozoo.bots.community.macro import ACTIONS, MacroBot

PARAMS_FILE = PARAMS_DIR / "qbot.json"
DISTANCE_BANDS = (150.0, 300.0, 500.0)        # 4 bands
ENERGY_BANDS = (25.0, 60.0)                   # 3 bands
N_STATES = 4 * 4 * 3 * 3 * 2


def _band(value: float, edges: tuple[float, ...]) -> int:
    for i, edge in enumerate(edges):
        if value < edge:
            return i
    return len(edges)


def state_index(distance: float, bearing: float, energy: float, enemy_energy: float,
                near_wall: bool) -> int:
    """The table row of a situation (``bearing`` relative to our body, degrees)."""
    sector = int(((bearing + 45.0) % 360.0) // 90.0)          # 0 ahead, 1 right, 2 behind, 3 left
    s = _band(distance, DISTANCE_BANDS)
    s = s * 4 + sector
    s = s * 3 + _band(energy, ENERGY_BANDS)
    s = s * 3 + _band(enemy_energy, ENERGY_BANDS)
    return s * 2 + int(near_wall)


class QTable:
    """Q-values and visit counts, ``N_STATES`` x ``len(ACTIONS)``."""

    def __init__(self, q: list[list[float]] | None = None, visits: list[list[int]] | None = None):
        n = len(ACTIONS)
        self.q = [list(map(float, row)) for row in q] if q else [[0.0] * n for _ in range(N_STATES)]
        self.visits = [list(map(int, row)) for row in visits] if visits else [[0] * n for _ in range(N_STATES)]
        if len(self.q) != N_STATES or any(len(r) != n for r in self.q):
            raise ValueError(f"a qbot table needs {N_STATES} rows of {n} values")

    def copy(self) -> "QTable":
        return QTable(self.q, self.visits)

    def best(self, s: int, rng: random.Random) -> int:
        row = self.q[s]
        top = max(row)
        ties = [a for a, v in enumerate(row) if v == top]
        return ties[0] if len(ties) == 1 else rng.choice(ties)

    def update(self, s: int, a: int, reward: float, s2: int | None, alpha: float, gamma: float) -> None:
        target = reward if s2 is None else reward + gamma * max(self.q[s2])
        self.q[s][a] += alpha * (target - self.q[s][a])
        self.visits[s][a] += 1

    def to_json(self, **meta) -> str:
        return json.dumps({"actions": list(ACTIONS), "n_states": N_STATES, **meta,
                           "q": [[round(v, 4) for v in row] for row in self.q],
                           "visits": self.visits}, separators=(",", ":"))


@lru_cache(maxsize=8)
def _load(path: str) -> QTable:
    data = load_json(Path(path), "qbot")
    try:
        if list(data["actions"]) != list(ACTIONS):
            raise ValueError("its actions differ from this qbot's")
        return QTable(data["q"], data.get("visits"))
    except (KeyError, TypeError, ValueError) as exc:
        raise ValueError(f"qbot parameters '{path}' are malformed ({exc}); retrain with "
                         f"`tournament train qbot`") from None


def load_table(path: Path | str = PARAMS_FILE) -> QTable:
    """A fresh copy of the table in a parameter file."""
    return _load(str(path)).copy()


class QBot(MacroBot):
    """Epsilon-greedy over a Q-table that keeps learning during the battle."""

    table: QTable | None = None    # the trainer's shared table; None: a per-battle copy of the shipped one
    epsilon = 0.02
    alpha = 0.1
    gamma = 0.9

    def begin_round(self) -> None:
        super().begin_round()
        if self.table is not None:
            self.q = self.table
        else:
            if getattr(self.battle, "qtable", None) is None:
                self.battle.qtable = load_table()
            self.q = self.battle.qtable

    def observe(self) -> int:
        en = self.enemy
        return state_index(en.distance, en.bearing, self.energy, en.energy, self.near_wall())

    def choose(self, s: int) -> int:
        if self.rng.random() < self.epsilon:
            return self.rng.randrange(len(ACTIONS))
        return self.q.best(s, self.rng)

    def learn(self, s: int, a: int, reward: float, s2: int | None, done: bool) -> None:
        self.q.update(s, a, reward, None if done else s2, self.alpha, self.gamma)
