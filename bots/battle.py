"""Run a whole battle of bots by name: the one path tournaments and trainers use.

``run_battle(["corners", "walls"], rounds=35, seed=1)`` returns a ``BattleResult`` with every
round's score components. The same bots and seed always give the same battle. Names are resolved
by the registry. Built-in bots are played in-process by a ``BotDriver``; plugins (files, entry
points of other packages, ``exec:`` protocol programs) each run in a sandboxed process behind
the bot protocol (``robozoo.bots.sandbox.SandboxController``) unless ``isolate=False`` or they are named
in ``trusted``. Both are ``robozoo.arena.controller.Controller``s.
"""
from __future__ import annotations

from pathlib import Path
from typing import Callable, Sequence

from robozoo.arena.battle import robot_names
from robozoo.arena.engines import Arena, compiled
from robozoo.arena.results import BattleResult
from robozoo.arena.rules import MAX_SKIPPED_TURNS
from robozoo.arena.settings import DEFAULT, HANG_TIMEOUT_S, BattleSettings
from robozoo.bots.driver import BotDriver
from robozoo.bots import wheels
from robozoo.bots.registry import bot_name, is_file_spec, is_plugin, native_twin, resolve


def _native_battle(bots, names: list[str], config: BattleSettings, seed: int, engine: str | None) -> BattleResult | None:
    """The battle of two sample bots played in the batch core, or None where it cannot be."""
    from robozoo.arena.engines import ENGINE
    if (engine or ENGINE) != "native" or any(is_plugin(b) for b in bots):
        return None
    kinds = [native_twin(b) for b in bots]
    if None in kinds:
        return None
    from robozoo.arena.native_lanes import NativeLanes
    lanes = NativeLanes(1, names, kinds[1], config, first=kinds[0])
    lanes.play_battles([seed])
    return lanes.battle_result(0, bots=[b if isinstance(b, str) else b.__name__ for b in bots])


def sandboxed(spec: str | type, isolate: bool = True, trusted: Sequence[str] = ()) -> bool:
    """Whether ``spec`` runs in a sandbox: a plugin, isolation on, and not trusted. Trust goes by
    identity only: ``trusted`` holds exact registry names (a plugin package's entry point) or exact
    file specs (``path/file.py:Class``, compared by resolved path and class), never a class or robot
    name, so a submitted file cannot borrow a trusted bot's name. A ``wheel:`` bot is never
    installed here: ``isolate=False`` leaves it sandboxed, and only its exact spec in ``trusted``
    (the same file, the same ``:NAME``) plays it in-process."""
    if not is_plugin(spec):
        return False
    if isinstance(spec, str) and spec.startswith("exec:"):
        return True        # a protocol program can only run behind the protocol
    if wheels.is_wheel_spec(spec):
        return not any(wheels.same(spec, t) for t in trusted)
    if not isolate:
        return False
    return not any(_same_bot(spec, t) for t in trusted)


def _same_bot(spec: str | type, trusted: str) -> bool:
    if not isinstance(spec, str):
        return False
    spec, trusted = spec.strip(), trusted.strip()
    if wheels.is_wheel_spec(spec) or wheels.is_wheel_spec(trusted):
        return wheels.same(spec, trusted)
    if is_file_spec(spec) or is_file_spec(trusted):
        if not (is_file_spec(spec) and is_file_spec(trusted)):
            return False
        (f1, c1), (f2, c2) = (s.rsplit(":", 1) for s in (spec, trusted))
        return c1 == c2 and Path(f1).expanduser().resolve() == Path(f2).expanduser().resolve()
    return spec.lower() == trusted.lower()


def reply_timeout(turn_budget_ms: float | None, hang_timeout_s: float) -> float:
    """How long a sandboxed bot may take to answer one tick: the tick guard's hard limit."""
    if turn_budget_ms is None:
        return hang_timeout_s
    return min(hang_timeout_s, max(0.5, 100 * turn_budget_ms / 1000.0))


def run_battle(bots: Sequence[str | type], rounds: int = DEFAULT.rounds, seed: int = 0,
               width: int = DEFAULT.width, height: int = DEFAULT.height,
               gun_cooling_rate: float = DEFAULT.gun_cooling_rate, inactivity_time: int = DEFAULT.inactivity_time,
               turn_budget_ms: float | None = None, max_skipped_turns: int = MAX_SKIPPED_TURNS,
               hang_timeout_s: float = HANG_TIMEOUT_S, on_tick: Callable[[Arena], None] | None = None,
               start_positions: list[tuple[float, float, float]] | None = None,
               isolate: bool = True, trusted: Sequence[str] = (), limits=None,
               engine: str | None = None, bot_time_per_round_s: float | None = None,
               native_bots: bool = True) -> BattleResult:
    """Fight ``rounds`` rounds between ``bots`` (registry names, plugin specs or classes).

    Two of the 12 sample bots (their shipped classes, by name or class) play in the vector env's batch
    core, C with both bots native (``robozoo.arena.native_lanes``), where nothing asks for the Python
    round loop: no ``on_tick``, no ``start_positions``, no ``turn_budget_ms``, the native engine. The
    result is the loop's to the bit (``tests/test_native_lanes.py`` plays every pairing both ways);
    ``native_bots=False`` plays the bots' Python code instead.

    The battle settings' defaults and limits are ``robozoo.arena.settings``'s (``**settings.run_kwargs()``
    passes a ``BattleSettings``). The guard and its arguments are ``robozoo.arena.battle.play_battle``'s. ``isolate``/``trusted``:
    see ``sandboxed``; ``limits`` (a ``robozoo.bots.sandbox.Limits``) caps the sandboxed bots. A plugin
    that cannot start in its sandbox plays disabled (every round counts as a crash). ``engine``:
    "native" or "python" (None: the one ``ROBOZOO_ENGINE`` picks, ``robozoo.arena.engines``).
    ``bot_time_per_round_s`` caps each bot's thinking time (``play_battle``; tournaments set it).
    """
    if rounds < 1:
        raise ValueError("rounds must be at least 1")
    if len(bots) < 2:
        raise ValueError("a battle needs at least two bots")
    names = robot_names([bot_name(b) for b in bots])
    config = BattleSettings(width, height, rounds, gun_cooling_rate, inactivity_time)
    if native_bots and on_tick is None and start_positions is None and turn_budget_ms is None and len(bots) == 2:
        result = _native_battle(bots, names, config, seed, engine)
        if result is not None:
            return result
    controllers = []
    boxes = []
    try:
        for b, n in zip(bots, names):
            if sandboxed(b, isolate, trusted):
                from robozoo.bots import sandbox
                c = sandbox.controller_for(b, n, reply_timeout(turn_budget_ms, hang_timeout_s),
                                           limits or sandbox.DEFAULT_LIMITS)
                boxes.append(c)
                controllers.append(c)
            else:
                controllers.append(BotDriver(resolve(b), n))
        # the battle loop as the engine plays it: compiled with the native core, or the Python rules
        return compiled("battle", engine).play_battle(controllers, names, [c.advanced for c in controllers], config,
                           seed, turn_budget_ms, max_skipped_turns, hang_timeout_s, on_tick,
                           labels=[b if isinstance(b, str) else b.__name__ for b in bots],
                           start_positions=start_positions, engine=engine,
                           bot_time_per_round_s=bot_time_per_round_s)
    finally:
        for c in boxes:
            c.close()
