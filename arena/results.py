"""Results of a battle as the arena reports them: per-round and per-battle scores, and the one
set of result arithmetic (score share, round wins, battle wins) everything else uses."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

from robozoo.arena.scoring import Score


def share(own: float, other: float) -> float:
    """A 1v1 score share, own / (own + other); 0.5 when neither scored (RoboRumble's APS / 100)."""
    total = own + other
    return own / total if total > 0 else 0.5


def shares(totals: Mapping[str, float]) -> dict[str, float]:
    """Every robot's share of the battle's total score (an equal split when nobody scored)."""
    total = sum(totals.values())
    if total <= 0:
        return {n: 1.0 / len(totals) for n in totals} if totals else {}
    return {n: v / total for n, v in totals.items()}


@dataclass
class RoundResult:
    scores: dict[str, Score]          # robot name -> that round's components
    ticks: int                        # ticks the round lasted
    survivors: list[str]              # robots alive at the end


@dataclass
class BattleResult:
    names: list[str]                  # robot names in the battle, e.g. ["corners", "walls"]
    bots: list[str]                   # the bot (registry name or spec) behind each robot
    seed: int
    rounds: list[RoundResult] = field(default_factory=list)
    crashes: dict[str, int] = field(default_factory=dict)        # rounds a bot's code raised
    skipped_turns: dict[str, int] = field(default_factory=dict)  # ticks lost to the time budget
    engine: str = "python"            # the engine that played: "native" or "python" (robozoo.arena.engines)
    console: dict[str, str] = field(default_factory=dict)        # robot -> its console (bounded text)
    errors: dict[str, list[str]] = field(default_factory=dict)   # robot -> one line per crash

    @property
    def totals(self) -> dict[str, Score]:
        out = {n: Score() for n in self.names}
        for r in self.rounds:
            for n, s in r.scores.items():
                out[n] += s
        return out

    @property
    def ticks(self) -> int:
        return sum(r.ticks for r in self.rounds)

    def total_scores(self) -> dict[str, float]:
        return {n: s.total for n, s in self.totals.items()}

    def score_share(self, name: str) -> float:
        """``name``'s share of the battle's total score (in 1v1: ``share(own, other)``)."""
        return shares(self.total_scores())[name]

    def round_wins(self, name: str) -> int:
        """Rounds ``name`` won: it was the only robot left."""
        return sum(1 for r in self.rounds if r.survivors == [name])

    def won(self, name: str) -> bool:
        """``name`` won the battle: its total score is higher than every other robot's."""
        t = self.total_scores()
        return all(t[name] > v for n, v in t.items() if n != name)

    def ranking(self) -> list[str]:
        """Names by total score, best first (Robocode's battle ranking)."""
        t = self.totals
        return sorted(self.names, key=lambda n: -t[n].total)

    def as_dict(self) -> dict:
        return {
            "names": self.names, "bots": self.bots, "seed": self.seed,
            "crashes": self.crashes, "skipped_turns": self.skipped_turns, "engine": self.engine,
            **({"console": self.console} if self.console else {}),
            **({"errors": self.errors} if self.errors else {}),
            "rounds": [{"ticks": r.ticks, "survivors": r.survivors,
                        "scores": {n: s.as_dict() for n, s in r.scores.items()}}
                       for r in self.rounds],
        }

    @classmethod
    def from_dict(cls, d: dict) -> "BattleResult":
        return cls(names=list(d["names"]), bots=list(d["bots"]), seed=d["seed"],
                   crashes=dict(d.get("crashes", {})), skipped_turns=dict(d.get("skipped_turns", {})),
                   engine=d.get("engine", "python"), console=dict(d.get("console", {})),
                   errors={n: list(v) for n, v in d.get("errors", {}).items()}, rounds=[RoundResult(scores={n: Score.from_dict(s) for n, s in r["scores"].items()},
                                       ticks=r["ticks"], survivors=list(r["survivors"]))
                           for r in d["rounds"]])
