"""The ``tournament`` command: run, bots, show, ttest, train.

Bad input never ends in a traceback: it gets one line naming the problem and the valid choices,
and a non-zero exit status.
"""
from __future__ import annotations

import argparse
import importlib
import importlib.util
import json
import math
import os
import shlex
import sys
import time
from pathlib import Path

from robozoo.arena import settings as _settings
from robozoo.arena.rules import MAX_SKIPPED_TURNS

# generated outputs go to runs/ (or $ROBOZOO_RUNS), never into the source tree's leaderboards/
DEFAULT_DB = str(_settings.runs_dir("tournaments.sqlite"))
DEFAULT_OUT = str(_settings.runs_dir("tables"))


class UsageError(Exception):
    """Bad input; the message is the one line the user sees."""


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors (no usage dump)."""

    def error(self, message: str):
        hint = ""
        if message.startswith("unrecognized arguments: "):
            import difflib
            flags = sorted({o for parser in self._all_parsers() for act in parser._actions for o in act.option_strings})
            for word in message.split(": ", 1)[1].split():
                close = difflib.get_close_matches(word.split("=", 1)[0], flags, n=1, cutoff=0.7)
                if word.startswith("-") and close:
                    hint = f"; did you mean {close[0]}?"
                    break
        raise UsageError(f"{message}{hint} (see `{self.prog} --help`)")

    def _all_parsers(self):
        yield self
        for act in self._actions:
            if isinstance(act, argparse._SubParsersAction):
                for sub in act.choices.values():
                    yield from sub._all_parsers()


def parse_field(text: str) -> tuple[int, int]:
    """``800x600`` -> (800, 600) within the engine's limits (``robozoo.arena.settings``: 400..5000 a side)."""
    try:
        return _settings.parse_field(text)
    except ValueError as exc:
        raise UsageError(str(exc)) from None


def _number(kind, low=None, high=None, low_open=False, what=""):
    """An argparse type: a finite number (NaN and +-inf are refused) within [low, high]."""
    def parse(text: str):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"'{text}' is not a {'whole ' if kind is int else ''}number") from None
        if kind is float and not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"'{text}' is not a finite number")
        if low is not None and (value < low or (low_open and value == low)):
            raise argparse.ArgumentTypeError(f"{text} is out of range: {what or ('more than' if low_open else 'at least') + f' {low:g}'}")
        if high is not None and value > high:
            raise argparse.ArgumentTypeError(f"{text} is out of range: {what or f'at most {high:g}'}")
        return value
    parse.__name__ = "whole number" if kind is int else "number"
    return parse


POSITIVE_INT = _number(int, 1)
COUNT = _number(int, 0)
SEED = _number(int, 0, 2 ** 63 - 1, what="0 .. 2**63-1")
POSITIVE = _number(float, 0.0, low_open=True)


def _int_list(text: str, flag: str) -> list[int]:
    try:
        vals = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise UsageError(f"{flag} takes comma-separated whole numbers, e.g. 10,100,500 (got '{text}')") from None
    if not vals or min(vals) < 1:
        raise UsageError(f"{flag} takes positive whole numbers, e.g. 10,100,500 (got '{text}')")
    return vals


def _bot_list(text: str) -> list[str]:
    return [b.strip() for b in text.split(",") if b.strip()]


def build_parser() -> Parser:
    p = Parser(prog="tournament", description="Robocode-style tournaments of robozoo bots: "
               "Robocode results tables, RoboRumble rankings, ratings and the paper's t-test.")
    sub = p.add_subparsers(dest="command", metavar="{run,bots,show,replay,watch,ttest,robocode,train}", parser_class=Parser)

    r = sub.add_parser("run", help="play a tournament and show its leaderboard",
                       description="Play a tournament (resuming one stopped midway) and show its leaderboard.")
    r.add_argument("--bots", metavar="A,B,C", help="comma-separated bots: registry names (see `tournament bots`), "
                   "entry-point plugins, path/to/file.py:ClassName, exec:path/to/program (a bot-protocol "
                   "program), or wheel:path/to/package.whl (the robozoo.bots entry point of a wheel that is "
                   "not installed here: robozoo installs it into a folder of the bot's own, under runs/wheels/, "
                   "used only inside the bot's sandbox; wheel:PKG.whl:NAME picks one of several bots; "
                   "wheel:path/to/source-folder builds the wheel in a sandbox first)")
    r.add_argument("--mode", default=None, help="round-robin (every pair of bots, 1v1; the default), "
                   "melee (all bots in every battle) or series (exactly two bots)")
    r.add_argument("--rounds", type=POSITIVE_INT, default=None, metavar="N", help=f"rounds per battle (default {_settings.DEFAULT.rounds}, RoboRumble's format)")
    r.add_argument("--battles", type=POSITIVE_INT, default=1, metavar="K",
                   help="battles per pairing (melee/series: battles in all); more battles narrow the "
                   "confidence intervals (default 1)")
    r.add_argument("--seed", type=SEED, default=0, metavar="S", help="tournament seed, 0 or more; every battle seed derives from it (default 0)")
    r.add_argument("--workers", type=POSITIVE_INT, default=None, metavar="W",
                   help=f"parallel battles (default: one per core, here {os.cpu_count()})")
    r.add_argument("--backend", default="local", help="local (a process pool, the default) or ray "
                   "(Ray tasks; needs pip install 'robozoo[ray]')")
    r.add_argument("--db", default=DEFAULT_DB, metavar="PATH", help=f"SQLite file that stores every battle as it finishes; "
                   f"rerunning the same command resumes from it (default {DEFAULT_DB})")
    r.add_argument("--json", metavar="PATH", help="also write the leaderboard as one JSON document (schema in the README)")
    r.add_argument("--out", metavar="DIR", default=DEFAULT_OUT,
                   help=f"write the tables as Markdown and CSV into DIR (default {DEFAULT_OUT}/; '' to skip)")
    r.add_argument("--name", help="file stem of the tables in --out (default MODE-TOURNAMENTID)")
    r.add_argument("--field", default=None, metavar="WxH", help=f"battlefield WIDTHxHEIGHT ({_settings.MIN_FIELD}..{_settings.MAX_FIELD} a side; default {_settings.DEFAULT.field})")
    r.add_argument("--gun-cooling-rate", type=_number(float, 0.0, 10.0, low_open=True, what="more than 0, at most 10"),
                   default=None, metavar="RATE", help=f"gun heat lost per tick (default {_settings.DEFAULT.gun_cooling_rate})")
    r.add_argument("--inactivity-time", type=COUNT, default=None, metavar="TICKS",
                   help=f"ticks without damage before robots are zapped (default {_settings.DEFAULT.inactivity_time})")
    r.add_argument("--turn-budget-ms", type=POSITIVE, default=None, metavar="MS",
                   help="time a bot may think per tick, in ms: a slower tick is skipped; --max-skipped-turns "
                   "in a row, or one tick 100x over budget (at least 0.5 s, which also stops a bot that "
                   "hangs), disable the bot for the round (default: no budget)")
    r.add_argument("--max-skipped-turns", type=POSITIVE_INT, default=MAX_SKIPPED_TURNS, metavar="N",
                   help=f"skipped ticks in a row that disable a bot for the round (default {MAX_SKIPPED_TURNS}, as Robocode)")
    r.add_argument("--battle-timeout", type=POSITIVE, default=900.0, metavar="S",
                   help="seconds a battle may take before its worker is killed and the battle is recorded "
                   "as failed (default 900; for bots that hang, --turn-budget-ms handles it inside the battle)")
    r.add_argument("--battle-file", metavar="FILE", help="a Robocode .battle file: its robots (sample.Corners -> "
                   "corners), field size, rounds, gun cooling rate and inactivity time")
    r.add_argument("--results", metavar="FILE", help="also write Robocode's own results-file format "
                   "(one block per battle, in schedule order)")
    r.add_argument("--quiet", action="store_true", help="no live progress view")
    r.add_argument("--bot-time-per-round", type=POSITIVE, default=_settings.BOT_TIME_PER_ROUND_S, metavar="S",
                   help=f"seconds of thinking time a bot has per round, summed over its battle (default "
                   f"{_settings.BOT_TIME_PER_ROUND_S:g}); past it the bot is disabled for the rest of the battle, "
                   "which is still played and scored, so a stalling bot cannot hold a battle up or get it "
                   "thrown out")
    r.add_argument("--verbose", action="store_true", help="print each bot's console (prints, warnings, "
                   "tracebacks) as its battles end")
    r.add_argument("--skip-broken", action="store_true", help="play without the bots that cannot be imported, "
                   "built or started (each named in one line); without it they stop the run with exit code 2")
    r.add_argument("--wide", action="store_true", help="every column of the tables with its full header "
                   "(by default the tables fit the terminal: short headers with a legend, fewer columns)")
    r.add_argument("--record", action="store_true", help="keep every battle's replay in the database "
                   "(`tournament replay` draws them); battles stored without one are played again")
    r.add_argument("--trusted", metavar="A,B", default="", help="plugins to run in-process, unsandboxed, "
                   "each named exactly as in --bots (an entry point's registry name, path/to/file.py:ClassName, "
                   "wheel:path/to/package.whl[:NAME]; never a class or robot name): faster, but their code can "
                   "do anything this process can. Plugins run sandboxed by default")
    r.add_argument("--plugin-start-timeout", type=POSITIVE, default=20.0, metavar="S",
                   help="seconds a sandboxed plugin may take to import and say hello (default 20); "
                   "one that exits or hangs at import is skipped")
    r.add_argument("--no-isolate", action="store_true", help="run every plugin in-process (as --trusted "
                   "with all of them; exec: protocol programs always run behind the protocol, and wheel: bots "
                   "in their sandbox unless --trusted names their exact wheel: spec)")

    b = sub.add_parser("bots", help="list every registered bot", description="List every bot the registry knows.")
    b.add_argument("--json", action="store_true", help="print JSON instead of a table")

    s = sub.add_parser("show", help="show a stored leaderboard again",
                       description="Show the leaderboard of a stored tournament (from --db or a --json document).")
    s.add_argument("--db", default=None, help=f"tournament database (default {DEFAULT_DB})")
    s.add_argument("--json", metavar="PATH", help="a JSON document written by `tournament run --json`")
    s.add_argument("tournament", nargs="?", metavar="ID", help="tournament id (or prefix); the same as --id")
    s.add_argument("--id", help="tournament id (or prefix) in the database (default: the latest)")
    s.add_argument("--list", action="store_true", help="list the tournaments stored in the database")
    s.add_argument("--wide", action="store_true", help="every column of the tables with its full header")
    s.add_argument("--bot", metavar="NAME", help="with --log: whose console to show")
    s.add_argument("--log", action="store_true", help="print a bot's console (its prints, warnings and "
                   "tracebacks, battle by battle; --bot NAME, or every bot that has one)")

    t = sub.add_parser("ttest", help="the paper's t-test evaluation (Tables 1 and 2)",
                       description="For each opponent and each battle count N: N battles of the opponent "
                       "against itself (its win %) and N battles of the bot against it (the bot's win %); "
                       "then Welch's unequal-variance t-test of the two lists of win percentages.")
    t.add_argument("--bot", required=True, help="the bot under test, e.g. dqn")
    t.add_argument("--opponents", default="corners,walls,tracker,spinbot",
                   help="comma-separated opponents (default corners,walls,tracker,spinbot)")
    t.add_argument("--battles", default="10,100,500", help="battle counts, at least two (default 10,100,500)")
    t.add_argument("--rounds", type=POSITIVE_INT, default=1, help="rounds per battle (default 1); a battle is won by "
                   "the higher total score")
    t.add_argument("--alpha", type=_number(float, 0.0, 1.0, low_open=True, what="between 0 and 1"), default=0.05,
                   help="significance level for the critical t (default 0.05)")
    t.add_argument("--seed", type=SEED, default=0, help="seed, 0 or more (default 0)")
    t.add_argument("--workers", type=POSITIVE_INT, default=None, help="parallel battles (default: one per core)")
    t.add_argument("--backend", default="local", help="local or ray")
    t.add_argument("--db", default=DEFAULT_DB, help=f"database for the battles (default {DEFAULT_DB}); resumable")
    t.add_argument("--field", default=_settings.DEFAULT.field,
                   help=f"battlefield WIDTHxHEIGHT (default {_settings.DEFAULT.field})")
    t.add_argument("--json", metavar="PATH", help="write the t-test tables as JSON")
    t.add_argument("--quiet", action="store_true", help="no live progress view")

    from robozoo.tournament import replay as _replay
    _replay.add_parsers(sub, DEFAULT_DB)
    from robozoo.tournament.robocode import bridge as _robocode
    _robocode.add_parser(sub, POSITIVE_INT, SEED)

    ru = sub.add_parser("rumble", help="a persistent rumble (1v1 or melee): add bots, play only the missing battles",
                        description="Keep a RoboRumble-style rumble in --db: each call adds the listed bots "
                        "and plays only the battles the rumble lacks (a new bot's pairings, a new version's, "
                        "or up to --battles-per-pairing), then prints the rankings. --preset melee keeps a "
                        "melee rumble instead: battles of up to 10 bots on a 1000x1000 field.")
    ru.add_argument("--db", required=True, help="the rumble's file (created by the first call)")
    ru.add_argument("--bots", default="", help="bots to add (comma-separated; may be empty to re-rank)")
    ru.add_argument("--preset", choices=("1v1", "melee"), default=None,
                    help="1v1 (the default) or melee: battles of up to 10 bots, 1000x1000, as RoboRumble's melee "
                    "rumble (fixed by the first call)")
    ru.add_argument("--rounds", type=POSITIVE_INT, default=None,
                    help=f"rounds a battle (default {_settings.DEFAULT.rounds}; fixed by the first call)")
    ru.add_argument("--field", default=None, help="battlefield WxH (default 800x600; fixed by the first call)")
    ru.add_argument("--seed", type=SEED, default=None, help="the rumble's seed (default 0; fixed by the first call)")
    ru.add_argument("--battles-per-pairing", type=POSITIVE_INT, default=1, metavar="N",
                    help="battles each pairing (melee: each bot) should have; missing ones are played (default 1)")
    ru.add_argument("--workers", type=POSITIVE_INT, default=None, help="parallel battle processes (default: all cores)")
    ru.add_argument("--json", metavar="PATH", help="also write the rankings as JSON, with \"played\": battles this call played")
    ru.add_argument("--quiet", action="store_true", help="no live progress view")
    ru.add_argument("--wide", action="store_true", help="every column of the tables with its full header")

    si = sub.add_parser("site", help="write a static web leaderboard of a rumble or a tournament",
                        description="Write a LiteRumble-style static site: the rankings, a page per bot and a "
                        "page per pairing (with the HTML replay player where battles were recorded).")
    si.add_argument("db", help="a `tournament rumble --db` file or a `tournament run --db` database")
    si.add_argument("--out", required=True, help="folder for the site (index.html, bot/, pairing/)")
    si.add_argument("--id", help="with a tournament database: which tournament (default: the latest)")

    tr = sub.add_parser("train", help="train a learning bot (dqn, qbot, net, bl4ck)", add_help=False,
                        description="Pass the remaining arguments to the bot's training script.")
    tr.add_argument("bot", nargs="?", help="a trainable bot: dqn, qbot, net or bl4ck")
    tr.add_argument("args", nargs=argparse.REMAINDER)
    return p


# -- run --------------------------------------------------------------------------------------------
def _resolve_roster(specs: list[str], note, start_timeout: float = 20.0,
                    hellos: dict | None = None, isolate: bool = True, trusted: list[str] = ()) -> list[str]:
    """Drop (with one line each) the bots that cannot be imported or constructed.

    Built-in bots are checked here; plugins (files, exec: programs, wheel: bots, other packages'
    entry points) that will play sandboxed are imported and built only inside a sandbox
    (``robozoo.bots.sandbox.check``), never in this process, so a plugin that exits, hangs or
    patches robozoo at import cannot touch the tournament. Plugins that will play in-process
    (``--trusted``, ``--no-isolate``) are checked here, as they will be played.
    """
    from robozoo.bots import sandbox
    from robozoo.bots.battle import sandboxed
    from robozoo.bots.registry import BotError, available, resolve
    ok = []
    for spec in specs:
        if sandboxed(spec, isolate, trusted):
            try:
                hello = sandbox.check(spec, sandbox.Limits(start_timeout_s=start_timeout))
                if hellos is not None:
                    hellos[spec] = hello              # its own name and version (exec: bots' labels)
            except sandbox.SandboxError as exc:
                note(f"skipping bot '{spec}': {exc}")
                continue
            ok.append(spec)
            continue
        try:
            cls = resolve(spec)
        except BotError as exc:
            if ":" not in spec and spec.lower() not in available():
                raise UsageError(str(exc)) from None   # a typo is an error, not a skipped plugin
            note(f"skipping bot '{spec}': {exc}")
            continue
        try:
            cls()
        except Exception as exc:   # the arena builds one per round; a bot that cannot be built can't play
            note(f"skipping bot '{spec}': it failed to construct ({type(exc).__name__}: {exc})")
            continue
        ok.append(spec)
    return ok


def _check_output(path: str | None, flag: str, is_dir: bool = False) -> None:
    """Refuse an output path that cannot be written before anything is played (one line)."""
    if not path:
        return
    p = Path(path)
    if is_dir:
        if p.exists() and not p.is_dir():
            raise UsageError(f"{flag} {path} is a file, not a folder")
        parent = p
    else:
        if p.is_dir() or path.endswith(("/", os.sep)):
            raise UsageError(f"{flag} {path} is a folder: give a file path, e.g. {Path(path) / 'leaderboard.json'}")
        parent = p.parent
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent
    if not parent.is_dir():
        raise UsageError(f"{flag} {path}: {parent} is not a folder")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise UsageError(f"{flag} {path}: cannot write in {parent}")


def cmd_run(a: argparse.Namespace, argv: list[str]) -> int:
    from rich.console import Console

    from robozoo.tournament import robocode_files, runner, schedule, session, tables, views
    from robozoo.tournament.storage import Store

    err = Console(stderr=True)
    note = lambda line: err.print(views.plain(line), style="yellow", markup=False, highlight=False,  # noqa: E731
                                  soft_wrap=True)
    values = _settings.DEFAULT.as_dict()
    mode = a.mode
    bots = _bot_list(a.bots) if a.bots else []
    if a.battle_file:
        from robozoo.bots.registry import available
        bf = robocode_files.load(a.battle_file, lambda: available().keys())
        values.update(rounds=bf.rounds, width=bf.width, height=bf.height,
                      gun_cooling_rate=bf.gun_cooling_rate, inactivity_time=bf.inactivity_time,
                      start_positions=bf.positions)
        if bf.ignored:
            note(f"battle file: ignoring {', '.join(bf.ignored)} (not supported by robozoo)")
        if bots and [b.lower() for b in bots] != [r.lower() for r in bf.robots]:
            raise UsageError(f"--bots {','.join(bots)} and the battle file's robots ({','.join(bf.robots)}) "
                             f"disagree: give one of them (the file's robots are used without --bots)")
        bots = bots or bf.robots
        mode = mode or ("series" if len(bf.robots) == 2 else "melee")
    if not bots:
        raise UsageError("give the bots to play with --bots A,B,C (or a Robocode --battle-file); "
                         "see `tournament bots`")
    mode = mode or "round-robin"
    if mode not in schedule.MODES:
        raise UsageError(f"unknown mode '{mode}'; choose one of: {', '.join(schedule.MODES)}")
    if a.backend not in runner.BACKENDS:
        raise UsageError(f"unknown backend '{a.backend}'; choose one of: {', '.join(runner.BACKENDS)}")
    if a.field:
        values["width"], values["height"] = parse_field(a.field)
    for key in ("rounds", "gun_cooling_rate", "inactivity_time"):
        if getattr(a, key) is not None:
            values[key] = getattr(a, key)
    if a.workers is not None and a.workers < 1:
        raise UsageError(f"--workers must be at least 1 (got {a.workers})")
    if a.turn_budget_ms is not None and a.turn_budget_ms <= 0:
        raise UsageError(f"--turn-budget-ms must be positive (got {a.turn_budget_ms:g})")
    if a.backend == "ray" and importlib.util.find_spec("ray") is None:
        raise UsageError("the ray backend needs Ray: pip install 'robozoo[ray]' (or use --backend local)")

    for path, flag, is_dir in ((a.json, "--json", False), (a.results, "--results", False), (a.out, "--out", True)):
        _check_output(path, flag, is_dir)
    trusted = _bot_list(a.trusted)
    hellos: dict = {}
    roster = _resolve_roster(bots, note if a.skip_broken else
                             (lambda line: note(line.replace("skipping bot", "cannot play bot", 1))),
                             a.plugin_start_timeout, hellos, isolate=not a.no_isolate, trusted=trusted)
    if len(roster) < len(bots) and not a.skip_broken:
        raise UsageError(f"{len(bots) - len(roster)} of the bots cannot play (above): fix them, or pass "
                         f"--skip-broken to play the tournament without them")
    try:
        settings = schedule.Settings(turn_budget_ms=a.turn_budget_ms, max_skipped_turns=a.max_skipped_turns,
                                     bot_time_per_round_s=a.bot_time_per_round, **values)
    except ValueError as exc:       # e.g. a battle file's field outside Robocode's limits
        raise UsageError(str(exc)) from None
    try:
        names = {spec: str(h.get("name") or "") for spec, h in hellos.items() if spec.startswith(("exec:", "wheel:"))}
        t = schedule.schedule(mode, schedule.make_entrants(roster, names=names), settings, seed=a.seed,
                              battles=a.battles)
    except schedule.ScheduleError as exc:
        if len(roster) < len(bots):
            raise UsageError(f"{exc} after skipping the bots above") from None
        raise UsageError(str(exc)) from None
    command = "tournament " + " ".join(shlex.quote(x) for x in argv)
    run = runner.make_runner(a.backend, a.workers, battle_timeout=a.battle_timeout,
                             isolation={"isolate": not a.no_isolate, "trusted": trusted})
    run.record = a.record
    with Store(a.db) as store:
        lb = session.play(t, store, run, command=command, live=not a.quiet, console=err, verbose=a.verbose)
        battles = store.results(t.id)[0] if a.results else None
    views.show(lb, wide=a.wide)
    for line in tables.crash_summary(lb):
        note(views.plain(line))
    try:
        written = session.write_outputs(lb, json_path=a.json, out_dir=a.out or None, stem=a.name,
                                        results_path=a.results, battles=battles)
    except OSError as exc:
        raise UsageError(f"cannot write {exc.filename or 'the outputs'}: {exc.strerror}; the results are "
                         f"stored in {a.db} (`tournament show --db {a.db} --id {t.id[:8]}`)") from None
    for p in written:
        err.print(f"wrote {p}", markup=False, highlight=False, soft_wrap=True)
    return 0


# -- bots, show -------------------------------------------------------------------------------------
def cmd_bots(a: argparse.Namespace) -> int:
    from rich.console import Console
    from rich.table import Table

    from robozoo.bots.registry import available
    bots = available()
    if a.json:
        print(json.dumps([{"name": b.name, "kind": b.kind, "origin": b.origin} for b in bots.values()], indent=2))
        return 0
    t = Table(title="robozoo bots")
    for h in ("name", "kind", "origin"):
        t.add_column(h)
    for b in bots.values():
        t.add_row(b.name, b.kind, b.origin)
    Console().print(t)
    return 0


def _show_log(lb, bot: str | None) -> int:
    from robozoo.tournament import views
    names = [r.name for r in lb.rows]
    if bot is not None:
        bot = {n.lower(): n for n in names}.get(bot.lower(), bot)
    if bot is not None and bot not in names:
        import difflib
        close = difflib.get_close_matches(bot, names, n=1)
        raise UsageError(f"no bot '{bot}' in this tournament" + (f": did you mean {close[0]}?" if close else
                         f"; its bots: {', '.join(names)}"))
    shown = 0
    for name in ([bot] if bot else names):
        for entry in lb.consoles.get(name, []):
            print(views.console_text(name, entry))
            shown += 1
    if not shown:
        print(f"{'no console output from ' + bot if bot else 'no bot printed, warned or crashed'} in this tournament")
    return 0


def cmd_rumble(a: argparse.Namespace) -> int:
    from rich.console import Console

    from robozoo.bots.registry import bot_name, fingerprint
    from robozoo.tournament import rumble, runner, schedule, views
    from robozoo.tournament.views import LiveView
    err = Console(stderr=True)
    note = lambda line: err.print(views.plain(line), style="yellow", markup=False, highlight=False,  # noqa: E731
                                  soft_wrap=True)
    _check_output(a.json, "--json")
    specs = _bot_list(a.bots) if a.bots else []
    ok = _resolve_roster(specs, lambda line: note(line.replace("skipping bot", "cannot play bot", 1)))
    if len(ok) < len(specs):
        raise UsageError(f"{len(specs) - len(ok)} of the bots cannot play (above): fix them; the rumble is unchanged")
    field = parse_field(a.field) if a.field else None
    try:
        with rumble.Rumble(a.db) as r:
            d = _settings.DEFAULT
            width, height = rumble.MELEE_FIELD if a.preset == "melee" else (d.width, d.height)
            cfg = r.settings({"rounds": a.rounds, "width": field[0] if field else None,
                              "height": field[1] if field else None, "seed": a.seed, "mode": a.preset},
                             {"rounds": d.rounds, "width": width, "height": height, "seed": 0, "mode": "1v1"})
            joining = [rumble.Participant(rumble.canonical_name(s), schedule._spec_path(s) if ":" in s else bot_name(s),
                                          fingerprint(s)) for s in ok]
            names = [p.name for p in joining]
            if len(set(names)) != len(names):
                raise UsageError(f"two of the bots share the name {next(n for n in names if names.count(n) > 1)!r}: "
                                 f"a rumble knows each bot once")
            for name in r.join(joining):
                note(f"{name}: a new version (its code or weights changed): its pairings play again")
            settings = schedule.Settings(rounds=cfg["rounds"], width=cfg["width"], height=cfg["height"])
            if len(r.participants()) < 2:
                raise UsageError("a rumble needs at least two bots: add more with --bots")
            run = runner.make_runner("local", a.workers, isolation={"isolate": True, "trusted": []})
            todo = len(r.missing(cfg["seed"], a.battles_per_pairing))
            with LiveView(total=todo, done=0, rounds_per_battle=cfg["rounds"], console=err,
                          enabled=not a.quiet) as view:
                lb, played = rumble.play(r, run, settings, cfg["seed"], a.battles_per_pairing,
                                         live=lambda o: view.battle_done(len(o.result.rounds) if o.result else 0))
    except rumble.RumbleError as exc:
        raise UsageError(str(exc)) from None
    views.show(lb, wide=a.wide)
    err.print(f"played {played} battle(s) this call; {lb.extra['battles']} in the rankings "
              f"({len(lb.rows)} bots)", markup=False, highlight=False)
    if a.json:
        from robozoo.tournament import tables
        Path(a.json).write_text(json.dumps({**tables.to_json(lb), "played": played,
                                            "field": f"{settings.width}x{settings.height}"}, indent=2))
        err.print(f"wrote {a.json}", markup=False, highlight=False)
    return 0


def cmd_site(a: argparse.Namespace) -> int:
    from robozoo.tournament import site
    from robozoo.tournament.storage import StorageError
    _check_output(a.out, "--out", is_dir=True)
    try:
        index = site.write(a.db, a.out, a.id)
    except (site.SiteError, StorageError) as exc:
        raise UsageError(str(exc)) from None
    print(f"wrote {index}")
    return 0


def cmd_show(a: argparse.Namespace) -> int:
    from rich.console import Console

    from robozoo.tournament import session, tables, views
    from robozoo.tournament.storage import Store
    if a.tournament and a.id and a.tournament != a.id:
        raise UsageError(f"two tournament ids, {a.tournament} and --id {a.id}: give one")
    a.id = a.id or a.tournament
    if a.json and a.db is None:
        try:
            doc = json.loads(Path(a.json).read_text())
            lb = tables.from_json(doc)
        except OSError as exc:
            raise UsageError(f"cannot read {a.json}: {exc.strerror}") from None
        except (ValueError, KeyError, TypeError) as exc:
            raise UsageError(f"{a.json} is not a `tournament run --json` document ({type(exc).__name__}: {exc})") from None
        views.show(lb, wide=a.wide)
        return 0
    db = a.db or DEFAULT_DB
    if not Path(db).is_file():
        raise UsageError(f"no tournament database at {db}: run `tournament run ... --db {db}` first")
    with Store(db) as store:
        if a.list:
            from rich.table import Table

            from robozoo.tournament.views import plain, wide_console
            t = Table(title=f"tournaments in {db}")
            for h in ("id", "date (UTC)", "mode", "seed", "battles", "bots"):
                t.add_column(h, overflow="fold", no_wrap=h != "bots")
            for row in store.list_tournaments():
                when = time.strftime("%Y-%m-%d %H:%M", time.gmtime(row["updated"]))
                t.add_row(row["id"][:12], when, row["mode"], str(row["seed"]), f"{row['done']}/{row['total']}",
                          plain(", ".join(row["bots"])))
            wide_console().print(t)
            return 0
        lb = session.leaderboard(store, a.id)
    if a.log or a.bot:
        return _show_log(lb, a.bot)
    views.show(lb, wide=a.wide)
    if a.json:
        session.write_outputs(lb, json_path=a.json)
        Console(stderr=True).print(f"wrote {a.json}", markup=False, highlight=False)
    return 0


# -- ttest ------------------------------------------------------------------------------------------
def cmd_ttest(a: argparse.Namespace) -> int:
    from rich.console import Console

    from robozoo.tournament import runner, ttest, views
    counts = _int_list(a.battles, "--battles")
    if len(counts) < 2:
        raise UsageError("--battles needs at least two counts for a t-test, e.g. 10,100,500")
    opponents = _bot_list(a.opponents)
    if not opponents:
        raise UsageError("--opponents needs at least one bot, e.g. corners,walls")
    if a.rounds < 1:
        raise UsageError(f"--rounds must be at least 1 (got {a.rounds})")
    if a.backend not in runner.BACKENDS:
        raise UsageError(f"unknown backend '{a.backend}'; choose one of: {', '.join(runner.BACKENDS)}")
    w, h = parse_field(a.field)
    err = Console(stderr=True)
    note = lambda line: err.print(views.plain(line), style="yellow", markup=False, highlight=False,  # noqa: E731
                                  soft_wrap=True)
    roster = _resolve_roster([a.bot] + [o for o in opponents if o != a.bot], note)
    if a.bot not in roster:
        raise UsageError(f"the bot under test '{a.bot}' cannot play (see above)")
    opponents = [o for o in opponents if o in roster]
    if not opponents:
        raise UsageError("none of the opponents can play (see above)")
    report = ttest.run_ttest(a.bot, opponents, counts, rounds=a.rounds, seed=a.seed, width=w, height=h,
                                alpha=a.alpha, db=a.db,
                                runner=runner.make_runner(a.backend, a.workers), live=not a.quiet,
                                console=err)
    ttest.show(report)
    if a.json:
        from robozoo.tournament.session import clean_nan
        Path(a.json).parent.mkdir(parents=True, exist_ok=True)
        Path(a.json).write_text(json.dumps(clean_nan(report), indent=2) + "\n")
        err.print(f"wrote {a.json}", markup=False, highlight=False)
    return 0


# -- train ------------------------------------------------------------------------------------------
def cmd_train(a: argparse.Namespace) -> int:
    from robozoo.bots.registry import trainers
    TRAINERS = trainers()
    if a.bot in (None, "-h", "--help"):
        print(f"usage: tournament train BOT [ARGS...]   (BOT: {', '.join(TRAINERS)}; "
              f"ARGS go to the bot's training script, try `tournament train dqn --help`)")
        return 0
    module = TRAINERS.get(a.bot)
    if module is None:
        raise UsageError(f"no trainer for '{a.bot}'; trainable bots: {', '.join(TRAINERS)}")
    try:
        found = importlib.util.find_spec(module) is not None
    except ModuleNotFoundError:
        found = False
    if not found:
        raise UsageError(f"the trainer for '{a.bot}' ({module}) is not in this install yet")
    main = getattr(importlib.import_module(module), "main", None)
    if main is None:
        raise UsageError(f"{module} has no main(argv) function")
    rc = main(list(a.args))
    return int(rc or 0)


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``tournament`` command."""
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser()
    try:
        a = parser.parse_args(argv)
        if a.command is None:
            parser.print_help()
            return 2
        if a.command == "run":
            return cmd_run(a, argv)
        if a.command == "bots":
            return cmd_bots(a)
        if a.command == "show":
            return cmd_show(a)
        if a.command == "ttest":
            return cmd_ttest(a)
        if a.command == "rumble":
            return cmd_rumble(a)
        if a.command == "site":
            return cmd_site(a)
        if a.command == "robocode":
            from robozoo.tournament.robocode import bridge
            return bridge.cmd_robocode(a, argv, UsageError)
        if a.command in ("replay", "watch"):
            from robozoo.tournament import replay
            return (replay.cmd_replay(a) if a.command == "replay"
                    else replay.cmd_watch(a, parse_field, _bot_list))
        return cmd_train(a)
    except UsageError as exc:
        print(f"tournament: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("tournament: interrupted; run the same command again to resume", file=sys.stderr)
        return 130
    except Exception as exc:   # one line for the known failure kinds
        from robozoo.bots.registry import BotError
        from robozoo.tournament.robocode_files import BattleFileError
        from robozoo.tournament.storage import StorageError
        from robozoo.tournament.replay import ReplayError, ReplayUsageError
        if isinstance(exc, (BotError, BattleFileError, StorageError, ReplayError, ReplayUsageError)):
            print(f"tournament: error: {exc}", file=sys.stderr)
            return 2
        raise


if __name__ == "__main__":
    sys.exit(main())
