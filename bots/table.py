"""The one table of robozoo's built-in bots: name, class, kind, Robocode name and trainer.

Learned bots live in a higher layer (``agents/``), so they join through robozoo's own
``robozoo.bots`` entry points (``pyproject.toml``), exactly as a third-party plugin package would;
their trainers come through the ``robozoo.trainers`` group.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class BotRow:
    name: str
    target: str                 # "module:Class", imported only when the bot is resolved
    kind: str                   # standard | community
    robocode: str | None = None  # the real Robocode class name, e.g. "sample.Walls"
    trainer: str | None = None  # module with main(argv) that retrains the bot's parameters


def _sample(name: str, cls: str) -> BotRow:
    return BotRow(name, f"robozoo.bots.standard.{name}:{cls}", "standard", f"sample.{cls}")


def _community(name: str, cls: str) -> BotRow:
    return BotRow(name, f"robozoo.bots.community.{name}:{cls}", "community", None, f"robozoo.bots.community.{name}.train")


BOTS: tuple[BotRow, ...] = (
    _sample("sittingduck", "SittingDuck"),
    _sample("corners", "Corners"),
    _sample("walls", "Walls"),
    _sample("tracker", "Tracker"),
    _sample("spinbot", "SpinBot"),
    _sample("ramfire", "RamFire"),
    _sample("crazy", "Crazy"),
    _sample("fire", "Fire"),
    _sample("trackfire", "TrackFire"),
    _sample("velocirobot", "VelociRobot"),
    _sample("myfirstrobot", "MyFirstRobot"),
    _sample("target", "Target"),
    _community("qbot", "QBot"),
    _community("net", "Net"),
    _community("bl4ck", "Bl4ck"),
)
BY_NAME: dict[str, BotRow] = {row.name: row for row in BOTS}
SAMPLE_BOTS: tuple[str, ...] = tuple(r.name for r in BOTS if r.kind == "standard")
COMMUNITY_BOTS: tuple[str, ...] = tuple(r.name for r in BOTS if r.kind == "community")
ROBOCODE_NAMES: dict[str, str] = {r.robocode: r.name for r in BOTS if r.robocode}
