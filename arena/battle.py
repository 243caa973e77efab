"""Play a whole battle between controllers: rounds of ticks, with the per-tick guard.

The arena knows robots only as controllers (``robozoo.arena.controller.Controller``): status and events
in, one ``Intent`` per tick out. ``robozoo.bots.battle.run_battle`` builds them from bot names; the
PettingZoo env and future bridges are other controllers of the same loop.
"""
from __future__ import annotations

import _signal
import signal
import sys
import threading
import time
import warnings
from collections import Counter
from typing import Callable, Sequence

from robozoo.arena.commands import Intent
from robozoo.arena.engines import Arena, arena_class, engine_name
from robozoo.arena.events import RoundEndedEvent, SkippedTurnEvent
from robozoo.arena.results import BattleResult, RoundResult
from robozoo.arena import rules
from robozoo.arena.controller import Controller
from robozoo.arena.scoring import Score
from robozoo.arena.settings import HANG_TIMEOUT_S, BattleSettings


class BotTimeout(Exception):
    """A bot's code ran far past its per-tick budget (it is treated like a crash)."""


def robot_names(names: Sequence[str]) -> list[str]:
    """Robocode-style unique names: duplicates become 'corners (1)', 'corners (2)', ..."""
    counts = Counter(names)
    seen: Counter = Counter()
    out = []
    for n in names:
        if counts[n] > 1:
            seen[n] += 1
            out.append(f"{n} ({seen[n]})")
        else:
            out.append(n)
    return out


def play_battle(controllers: Sequence[Controller], names: Sequence[str], advanced: Sequence[bool],
                config: BattleSettings, seed: int = 0, turn_budget_ms: float | None = None,
                max_skipped_turns: int = rules.MAX_SKIPPED_TURNS, hang_timeout_s: float = HANG_TIMEOUT_S,
                on_tick: Callable[[Arena], None] | None = None, labels: Sequence[str] | None = None,
                start_positions=None, engine: str | None = None,
                bot_time_per_round_s: float | None = None) -> BattleResult:
    """Fight ``config.rounds`` rounds between ``controllers`` (robot ``names``, unique).

    ``turn_budget_ms`` is the time a controller may use per tick (None: unlimited). A slower tick
    is skipped (its commands are dropped and the robot gets a SkippedTurnEvent); after
    ``max_skipped_turns`` in a row, or one tick 100x over budget, the robot is disabled for the
    round, as is a robot whose code raises, or runs ``hang_timeout_s`` in one tick (this guard is
    on even without a budget). ``on_tick(arena)`` is called after every tick (for recording or
    rendering). ``start_positions`` (one ``(x, y, heading_deg)`` per robot, in start order) starts
    every round there instead of at the seeded random placement, as a ``.battle`` file's
    initialPositions: a ``None`` in one (the file's ``?``) is drawn once for the whole battle.
    ``engine`` picks the engine ("native" or "python"; None: ``robozoo.arena.engines.ENGINE``).
    ``bot_time_per_round_s``: each bot's thinking time for the battle is capped at this many seconds
    a round (None: no cap); a bot past it is disabled for the rest of the battle, whose rounds are
    still played and scored, so a stalling bot costs only itself and never holds the battle up.
    """
    if config.rounds < 1:
        raise ValueError("rounds must be at least 1")
    if len(controllers) < 2:
        raise ValueError("a battle needs at least two bots")
    arena_cls = arena_class(engine)
    arena = arena_cls(list(names), list(advanced), config, seed)
    result = BattleResult(names=list(names), bots=list(labels or names), seed=seed,
                          crashes=dict.fromkeys(names, 0), skipped_turns=dict.fromkeys(names, 0),
                          engine=engine_name(arena_cls))
    if start_positions is not None:
        start_positions = arena.draw_positions(start_positions)
    battle_time = None if bot_time_per_round_s is None else bot_time_per_round_s * config.rounds
    with _TickGuard(turn_budget_ms, max_skipped_turns, hang_timeout_s, battle_time) as guard, _bot_output():
        _play_rounds(arena, list(controllers), guard, result, config.rounds, on_tick, start_positions)
    for name, c in zip(names, controllers):
        text = _console_text(c)
        if text:
            result.console[name] = text
        errors = list(getattr(c, "errors", None) or ())
        if errors:
            result.errors[name] = errors
    return result


class _Router:
    """``sys.stdout``/``sys.stderr`` during a battle: text written while a bot's code runs goes to
    that bot's console (its controller's ``console``, e.g. ``robozoo.bots.console.BotConsole``), the
    rest to the real stream."""

    def __init__(self, stream):
        self.stream = stream

    def write(self, text: str) -> int:
        controller = _WATCHDOG.controller if _WATCHDOG.since is not None else None
        console = getattr(controller, "console", None)
        if console is not None and hasattr(console, "write"):
            return console.write(text)
        return self.stream.write(text)

    def flush(self) -> None:
        controller = _WATCHDOG.controller if _WATCHDOG.since is not None else None
        if getattr(controller, "console", None) is None:
            self.stream.flush()

    def __getattr__(self, name):
        return getattr(self.stream, name)


class _bot_output:
    """Route prints and warnings of bot code to the bots' consoles for the battle (see ``_Router``)."""

    def __enter__(self):
        self.saved = sys.stdout, sys.stderr, warnings.showwarning
        sys.stdout, sys.stderr = _Router(sys.stdout), _Router(sys.stderr)
        warnings.showwarning = _show_warning          # shown, not recorded elsewhere: it is the bot's
        return self

    def __exit__(self, *exc) -> None:
        sys.stdout, sys.stderr, warnings.showwarning = self.saved


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    sys.stderr.write(warnings.formatwarning(message, category, filename, lineno, line))


def _console_text(controller) -> str:
    console = getattr(controller, "console", None)
    try:
        text = console.text() if console is not None and hasattr(console, "text") else ""
    except Exception:
        return ""
    return text if isinstance(text, str) else ""


def _play_rounds(arena: Arena, drivers: list[Controller], guard: "_TickGuard", result: BattleResult,
                 rounds: int, on_tick: Callable[[Arena], None] | None, start_positions=None) -> None:
    total_turns = 0
    for _ in range(rounds):
        rnd = RoundLoop(arena, drivers, guard, result)
        rnd.start(start_positions)
        while not arena.round_over:
            rnd.tick()
            if on_tick is not None:
                on_tick(arena)
        total_turns += arena.time
        rnd.finish(total_turns)


class RoundLoop:
    """One round of the battle loop, tick by tick: ``play_battle`` runs it to the end, the
    PettingZoo env steps it.

    ``drivers[i]`` is robot i's controller, or None for a robot played from outside (an env
    agent): its ``intents[i]`` is set by the caller before each ``tick`` and its events are
    the caller's to deliver.
    """

    def __init__(self, arena: Arena, drivers: Sequence[Controller | None], guard: "_TickGuard",
                 result: BattleResult):
        self.arena = arena
        self.drivers = list(drivers)
        self.guard = guard
        self.result = result
        self.intents = []                    # each robot's next commands (None: no new command)

    def start(self, start_positions=None) -> None:
        arena, guard = self.arena, self.guard
        arena.start_round(start_positions)
        bodies = arena.bodies
        guard.start_round(len(bodies))
        self.intents = [None if d is None else guard.call(i, d.start_round, arena.status(b))
                        for i, (d, b) in enumerate(zip(self.drivers, bodies))]
        self.dead = [False] * len(bodies)
        self.crashed = [False] * len(bodies)
        for i, d in enumerate(self.drivers):
            if d is not None and guard.out_of_time and guard.out_of_time[i]:   # out of time: disabled at once
                d.crashed, d.error = True, _out_of_time(guard)
                self.crashed[i] = True
                self.result.crashes[bodies[i].name] += 1
                arena.drain(i)

    def tick(self) -> list[list]:
        """One tick; the controllers get their status and events. Returns every robot's events."""
        arena, guard, intents, result = self.arena, self.guard, self.intents, self.result
        dead, crashed, drivers = self.dead, self.crashed, self.drivers
        events = arena.tick(intents)
        bodies = arena.bodies
        for i, b in enumerate(bodies):
            d = drivers[i]
            if d is None:
                continue
            if b.alive:
                evs = events[i]
                if guard.pending_skips[i]:
                    evs = evs + [SkippedTurnEvent(guard.pending_skips[i], time=arena.time)]
                    guard.pending_skips[i] = 0
                intents[i] = guard.call(i, d.step, arena.status(b), evs)
                if guard.disabled[i] and not d.crashed:
                    d.crashed = True
                    d.error = _out_of_time(guard) if guard.out_of_time[i] else "skipped too many turns"
                    if hasattr(d, "errors"):
                        d.errors.append(d.error)
                if d.crashed and not crashed[i]:
                    crashed[i] = True
                    result.crashes[b.name] += 1
                    arena.drain(i)
            elif not dead[i]:
                dead[i] = True
                intents[i] = None
                guard.protect(d, d.died, arena.status(b), events[i])
        return events

    def finish(self, total_turns: int) -> RoundResult:
        """The round is over: tell the controllers and record the round's scores."""
        arena, result, guard = self.arena, self.result, self.guard
        for d in self.drivers:
            if d is not None:
                guard.protect(d, d.end_round, RoundEndedEvent(round=arena.round_num, turns=arena.time,
                                                              total_turns=total_turns, time=arena.time))
        bodies = arena.bodies
        rnd = RoundResult(scores=arena.result_scores(), ticks=arena.time,   # as frozen at the last death
                          survivors=[b.name for b in bodies if b.alive])
        result.rounds.append(rnd)
        for i, n in enumerate(result.names):
            result.skipped_turns[n] += guard.skipped_total[i]
        return rnd


def _copy(score: Score) -> Score:
    return Score.from_dict(score.as_dict())


def _out_of_time(guard: "_TickGuard") -> str:
    return f"used more than its {guard.battle_time:g} s of thinking time in this battle"


class _Watchdog:
    """The process's one SIGALRM watchdog. Only one bot call runs at a time in a process, so one
    clock serves every guard: the PettingZoo env's, a battle's, and all the arenas of a vector env,
    which enters it once per step for all of them (``depth`` counts the guards entered)."""

    def __init__(self) -> None:
        self.depth = 0
        self.since: float | None = None    # when the bot call now running began (None: no bot code runs)
        self.controller = None             # whose code that is (its prints go to its console)
        self.hard = 0.0                    # that call's hard limit
        self._old_handler = None

    # _signal's own functions, not signal's wrappers (which turn every number into an enum): the
    # PettingZoo env arms and disarms once a step, and the wrappers were an eighth of its step
    def arm(self, interval: float) -> None:
        if self.depth == 0:
            self._old_handler = _signal.signal(_SIGALRM, self._on_alarm)
            _signal.setitimer(_ITIMER_REAL, interval, interval)
        self.depth += 1

    def disarm(self) -> None:
        self.depth -= 1
        if self.depth == 0:
            _signal.setitimer(_ITIMER_REAL, 0)
            _signal.signal(_SIGALRM, self._old_handler)
            self.since = None

    def _on_alarm(self, signum, frame) -> None:
        since = self.since
        if since is not None and time.monotonic() - since >= self.hard:
            self.since = time.monotonic()
            raise BotTimeout("the bot's code did not return within its tick budget")


_SIGALRM = int(getattr(signal, "SIGALRM", 0))            # (no SIGALRM, no setitimer: the watchdog is off)
_ITIMER_REAL = getattr(signal, "ITIMER_REAL", 0)
_WATCHDOG = _Watchdog()


class _TickGuard:
    """Times each bot's tick against its budget and interrupts a bot that hangs.

    A watchdog, not a timer per call: while a guard is entered, SIGALRM comes every quarter of
    the hard limit (``_Watchdog``), and a bot call that has run for the hard limit (``hang_timeout_s``,
    or 100x the budget) gets ``BotTimeout`` raised inside its own frame, so the exception lands on the right
    bot (again each quarter, so a bot that hangs in its cleanup is cut off too). A bot call costs two
    clock reads, and a tick no timer syscall (it took two). Without a budget only the generous hard limit
    applies, so results never depend on timing.
    """

    def __init__(self, budget_ms: float | None, max_skipped: int, hang_timeout_s: float,
                 battle_time_s: float | None = None):
        self.budget = None if budget_ms is None else budget_ms / 1000.0
        # each bot's thinking time for the whole battle: past it, the bot is disabled for the rest of
        # the battle (its rounds are still played and scored), so no bot can stall a battle for long
        self.battle_time = battle_time_s
        self.spent: list[float] = []
        self.out_of_time: list[bool] = []
        self.max_skipped = max_skipped
        self.hard = hang_timeout_s if self.budget is None else min(hang_timeout_s, max(0.5, 100 * self.budget))
        self.use_alarm = (self.hard > 0 and hasattr(signal, "setitimer")
                          and threading.current_thread() is threading.main_thread())

    def __enter__(self) -> "_TickGuard":
        if self.use_alarm:
            _WATCHDOG.arm(self.hard / 4)
        return self

    def __exit__(self, *exc) -> None:
        if self.use_alarm:
            _WATCHDOG.disarm()

    def start_round(self, n: int) -> None:
        self.consecutive = [0] * n
        self.pending_skips = [0] * n
        self.skipped_total = [0] * n
        self.disabled = [False] * n
        if len(self.spent) != n:           # the battle's first round: the clocks start
            self.spent = [0.0] * n
            self.out_of_time = [False] * n

    def protect(self, controller, fn, *args):
        """Call into a controller: whatever it raises (BaseException too) disables it, never the battle."""
        watchdog = _WATCHDOG
        watchdog.hard = self.hard
        watchdog.controller = controller
        watchdog.since = time.monotonic()
        try:
            return fn(*args)
        except BaseException as exc:
            try:
                controller.crashed = True
                controller.error = controller.error or f"{type(exc).__name__}: {exc}"[:200]
                errors = getattr(controller, "errors", None)
                if isinstance(errors, list):        # its console's record of crashes (robozoo.bots.console)
                    errors.append(f"{type(exc).__name__}: {exc}"[:200])
            except BaseException:
                pass
            return None
        finally:
            watchdog.since = None

    def call(self, i: int, fn, *args):
        if self.budget is None and self.battle_time is None:
            return self.protect(getattr(fn, "__self__", None), fn, *args)
        if self.disabled[i] or self.out_of_time[i]:
            return None
        start = time.perf_counter()
        intent = self.protect(getattr(fn, "__self__", None), fn, *args)
        elapsed = time.perf_counter() - start
        if self.battle_time is not None:
            self.spent[i] += elapsed
            if self.spent[i] > self.battle_time:     # disabled for the rest of the battle
                self.out_of_time[i] = self.disabled[i] = True
                return None
        if self.budget is None:
            return intent
        if elapsed <= self.budget:
            self.consecutive[i] = 0
            return intent
        self.skipped_total[i] += 1
        self.consecutive[i] += 1
        self.pending_skips[i] += 1
        if self.consecutive[i] >= self.max_skipped or elapsed >= self.hard:
            self.disabled[i] = True
        return None


