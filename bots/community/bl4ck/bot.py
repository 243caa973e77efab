"""Bl4ck stand-in: a fixed policy whose numbers were evolved by a genetic algorithm.

The genome (``GENES``) sets the movement (orbit distance, how hard to correct it, top speed,
how often to reverse, whether to reverse when the enemy fires) and the targeting (lead factor of
linear aiming, fire power near and far). ``params/bl4ck.json`` holds the evolved genome;
``tournament train bl4ck`` evolves a new one.
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from robozoo.bots.community.common import PARAMS_DIR, CommunityBot, load_json

PARAMS_FILE = PARAMS_DIR / "bl4ck.json"

# name -> (low, high): the range the GA searches.
GENES: dict[str, tuple[float, float]] = {
    "orbit_distance": (80.0, 600.0),   # px the orbit steers toward
    "approach_gain": (0.0, 1.0),       # degrees of turn-in per px of distance error
    "max_velocity": (3.0, 8.0),
    "flip_interval": (8.0, 150.0),     # mean ticks between random reversals
    "dodge_prob": (0.0, 1.0),          # chance to reverse when the enemy's energy drops like a shot
    "lead": (0.0, 1.2),                # 0 head-on ... 1 full linear lead
    "power_near": (0.1, 3.0),          # fire power at distance 0
    "power_far": (0.1, 3.0),           # fire power at distance 800 (linear in between)
}


@lru_cache(maxsize=8)
def _load(path: str) -> tuple[tuple[str, float], ...]:
    data = load_json(Path(path), "bl4ck")
    genes = data.get("genes") if isinstance(data, dict) else None
    if not isinstance(genes, dict) or set(genes) != set(GENES):
        raise ValueError(f"bl4ck parameters '{path}' do not hold the genes {', '.join(GENES)}; "
                         f"retrain with `tournament train bl4ck`")
    return tuple((k, float(genes[k])) for k in GENES)


def load_genome(path: Path | str = PARAMS_FILE) -> dict[str, float]:
    """The genome in a parameter file (cached per process)."""
    return dict(_load(str(path)))


class Bl4ck(CommunityBot):
    """Orbit, reverse now and then, aim with an evolved lead, fire by distance."""

    genome: dict[str, float] | None = None     # set by the trainer; None: the shipped file

    def begin_round(self) -> None:
        self.g = self.genome if self.genome is not None else load_genome()
        self.next_flip = self._flip_after()

    def _flip_after(self) -> int:
        return self.time + int(self.g["flip_interval"] * (0.5 + self.rng.random()))

    def act(self) -> None:
        g, en = self.g, self.enemy
        if self.time >= self.next_flip or (en.fired and self.rng.random() < g["dodge_prob"]):
            self.move_dir = -self.move_dir
            self.next_flip = self._flip_after()
            en.fired = False
        self.orbit(g["orbit_distance"], g["approach_gain"], g["max_velocity"])
        t = min(en.distance / 800.0, 1.0)
        power = g["power_near"] + (g["power_far"] - g["power_near"]) * t
        self.aim_and_fire(power, g["lead"])
