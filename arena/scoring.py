"""Robocode's score components (``RobotStatistics``), per round and summed per battle."""
from __future__ import annotations

from dataclasses import dataclass, fields

SCORE_FIELDS = ("survival", "last_survivor_bonus", "bullet_damage", "bullet_kill_bonus",
                "ram_damage", "ram_kill_bonus")
PLACE_FIELDS = ("firsts", "seconds", "thirds")


@dataclass(slots=True)
class Score:
    """Score components of one robot over one round or a whole battle.

    ``ram_damage`` is already doubled (1.2 per ram), as in Robocode's "Ram Dmg * 2" column.
    """

    survival: float = 0.0
    last_survivor_bonus: float = 0.0
    bullet_damage: float = 0.0
    bullet_kill_bonus: float = 0.0
    ram_damage: float = 0.0
    ram_kill_bonus: float = 0.0
    firsts: int = 0
    seconds: int = 0
    thirds: int = 0

    @property
    def total(self) -> float:
        return (self.survival + self.last_survivor_bonus + self.bullet_damage
                + self.bullet_kill_bonus + self.ram_damage + self.ram_kill_bonus)

    def __iadd__(self, other: "Score") -> "Score":
        for f in fields(self):
            setattr(self, f.name, getattr(self, f.name) + getattr(other, f.name))
        return self

    def as_dict(self) -> dict:
        d = {f.name: getattr(self, f.name) for f in fields(self)}
        d["total"] = self.total
        return d

    @classmethod
    def from_dict(cls, d: dict) -> "Score":
        return cls(**{f.name: d[f.name] for f in fields(cls) if f.name in d})
