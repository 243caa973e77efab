"""Run a whole battle of bots by name: the one path tournaments and trainers use.

``run_battle(["corners", "walls"], rounds=35, seed=1)`` returns a ``BattleResult`` with every
round's score components. The same bots and seed always give the same battle. Names are resolved
by the registry and each bot is played by a ``BotDriver`` (an ``arena.controller.Controller``).
"""
from __future__ import annotations

from typing import Callable, Sequence

from arena.battle import play_battle, robot_names
from arena.engine import Arena, ArenaConfig
from arena.results import BattleResult
from arena.rules import MAX_SKIPPED_TURNS
from bots.driver import BotDriver
from bots.registry import bot_name, resolve


def run_battle(bots: Sequence[str | type], rounds: int = 35, seed: int = 0, width: int = 800,
               height: int = 600, gun_cooling_rate: float = 0.1, inactivity_time: int = 450,
               turn_budget_ms: float | None = None, max_skipped_turns: int = MAX_SKIPPED_TURNS,
               hang_timeout_s: float = 10.0, on_tick: Callable[[Arena], None] | None = None,
               start_positions: list[tuple[float, float, float]] | None = None) -> BattleResult:
    """Fight ``rounds`` rounds between ``bots`` (registry names, plugin specs or classes).

    The guard and its arguments are ``arena.battle.play_battle``'s.
    """
    if rounds < 1:
        raise ValueError("rounds must be at least 1")
    if len(bots) < 2:
        raise ValueError("a battle needs at least two bots")
    classes = [resolve(b) for b in bots]
    names = robot_names([bot_name(b) for b in bots])
    config = ArenaConfig(width, height, gun_cooling_rate, inactivity_time, rounds)
    drivers = [BotDriver(c, n) for c, n in zip(classes, names)]
    return play_battle(drivers, names, [bool(getattr(c, "advanced", False)) for c in classes], config,
                       seed, turn_budget_ms, max_skipped_turns, hang_timeout_s, on_tick,
                       labels=[b if isinstance(b, str) else b.__name__ for b in bots],
                       start_positions=start_positions)
