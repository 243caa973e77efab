"""Results of a battle as the arena reports them: per-round and per-battle scores."""
from __future__ import annotations

from dataclasses import dataclass, field

from arena.scoring import Score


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

    def ranking(self) -> list[str]:
        """Names by total score, best first (Robocode's battle ranking)."""
        t = self.totals
        return sorted(self.names, key=lambda n: -t[n].total)

    def as_dict(self) -> dict:
        return {
            "names": self.names, "bots": self.bots, "seed": self.seed,
            "crashes": self.crashes, "skipped_turns": self.skipped_turns,
            "rounds": [{"ticks": r.ticks, "survivors": r.survivors,
                        "scores": {n: s.as_dict() for n, s in r.scores.items()}}
                       for r in self.rounds],
        }

    @classmethod
    def from_dict(cls, d: dict) -> "BattleResult":
        return cls(names=list(d["names"]), bots=list(d["bots"]), seed=d["seed"],
                   crashes=dict(d.get("crashes", {})), skipped_turns=dict(d.get("skipped_turns", {})),
                   rounds=[RoundResult(scores={n: Score.from_dict(s) for n, s in r["scores"].items()},
                                       ticks=r["ticks"], survivors=list(r["survivors"]))
                           for r in d["rounds"]])
