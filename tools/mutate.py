"""Mutation check of the engine quirks: change one line, run the quirk tests, restore the file.

Each mutation breaks one of the real-engine details the project exists for; the golden-trace and
quirk tests must fail on every one. The file is always restored (``finally``, and a backup copy
next to it is used if the process was killed mid-run: rerunning restores it first).

    python -m tools.mutate                    # all mutations; prints the score, exit 1 if any survived
    python -m tools.mutate --list
    python -m tools.mutate halt aging         # some of them
    python -m tools.mutate --engine native    # the same on the native core: each mutated tick module
                                              # is recompiled before the tests, and again after
    python -m tools.mutate --engine lanes     # the same quirks in the vector env's batch core (C),
                                              # against tests/test_native_lanes.py

The native core is compiled from the very files mutated here (``setup.py``), so a mutation of
``arena/engine.py`` is a mutation of both engines; ``--engine`` picks the one the tests play
(``ROBOZOO_ENGINE``). The vector env's batch core, ``arena/native_lanes.h``, is a second home of
the same rules in C; ``--engine lanes`` mutates it (``LANE_MUTATIONS``: the same quirks, and the
bot API's event order) and runs its differential test against the loop core.
"""
from __future__ import annotations

import argparse
import os
import shlex
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).absolute().parent.parent
TESTS = ["tests/test_quirks.py", "tests/test_golden.py", "tests/test_rules.py"]
NATIVE_SOURCES = ("arena/rules.py", "arena/geometry.py", "arena/values.py", "arena/engine.py")   # setup.py's NATIVE


@dataclass(frozen=True)
class Mutation:
    name: str
    what: str
    path: str
    old: str
    new: str


MUTATIONS = (
    # the five of the issue
    Mutation("halt", "robots halted one tick early (endTimer > 119)", "arena/engine.py",
             "if self.end_timer == rules.WIN_HALT_TICKS + 2:",
             "if self.end_timer == rules.WIN_HALT_TICKS + 1:"),
    Mutation("aging", "events kept one tick longer (dropped after 3 ticks)", "bots/api.py",
             "e.time > now - rules.EVENT_MAX_AGE]",
             "e.time > now - rules.EVENT_MAX_AGE - 1]"),
    Mutation("fire-assist", "fire assist without the radar-turned-with-gun condition", "arena/engine.py",
             "not b.advanced and b.turned_radar_with_gun",
             "not b.advanced"),
    Mutation("ram-box", "the hit box follows the robot back after a ram", "arena/engine.py",
             "            b.y -= v * libm.cos(h)\n",
             "            b.y -= v * libm.cos(h); b.box_x, b.box_y = b.x, b.y\n"),
    Mutation("kill-bonus", "bullet kill bonus of 30 % (the ram kill fraction)", "arena/engine.py",
             "rules.BULLET_KILL_BONUS_FRACTION * owner.damage_to",
             "rules.RAM_KILL_BONUS_FRACTION * owner.damage_to"),
    # the two real-engine details ported for issue 12
    Mutation("f32-box", "double-precision hit-box corners", "arena/engine.py",
             "    return libm.single(c - _HALF) + _HALF\n", "    return c\n"),
    Mutation("interruptible", "interruptible flags reset every round", "bots/driver.py",
             "peer = _Peer(bot, status, self.interruptible, self.saved_stop)",
             "peer = _Peer(bot, status, None, self.saved_stop)"),
    Mutation("saved-stop", "the movement saved by stop() forgotten between rounds", "bots/driver.py",
             "peer = _Peer(bot, status, self.interruptible, self.saved_stop)",
             "peer = _Peer(bot, status, self.interruptible)"),
    Mutation("score-freeze", "results taken at the round's end, not at the last death", "arena/engine.py",
             "            self.final_scores = {b.name: _replace(b.score) for b in self.bodies}\n",
             "            pass\n"),
    Mutation("inactivity-carry", "the inactivity energy reset every round", "arena/engine.py",
             "        self.inactive_turns = 0\n        # not self.inactivity_energy:",
             "        self.inactive_turns = 0\n        self.inactivity_energy = 0.0\n        # not self.inactivity_energy:"),
    Mutation("died-in-scan", "a robot that dies inside scan() keeps the flag too", "bots/driver.py",
             "            self.peer.interruptible.discard(ScannedRobotEvent.priority)\n", "            pass\n"),
)


LANES = "arena/native_lanes.h"
LANE_TESTS = ["tests/test_native_lanes.py"]
LANE_MUTATIONS = (
    Mutation("halt", "robots halted one tick early", LANES,
             "if (a->end_timer == WIN_HALT_TICKS + 2)", "if (a->end_timer == WIN_HALT_TICKS + 1)"),
    Mutation("aging", "events kept one tick longer", LANES,
             "bot->queue[i].time > now - EVENT_MAX_AGE", "bot->queue[i].time > now - EVENT_MAX_AGE - 1"),
    Mutation("fire-assist", "fire assist without the radar-turned-with-gun condition", LANES,
             "if (b->has_assist && !b->advanced && b->turned_radar_with_gun) {", "if (b->has_assist && !b->advanced) {"),
    Mutation("ram-box", "the hit box follows the robot back after a ram", LANES,
             "b->x -= v * sin(h); b->y -= v * cos(h);", "b->x -= v * sin(h); b->y -= v * cos(h); b->box_x = b->x; b->box_y = b->y;"),
    Mutation("kill-bonus", "bullet kill bonus of 30 %", LANES,
             "BULLET_KILL_BONUS_FRACTION * owner->damage_to[vi]", "RAM_KILL_BONUS_FRACTION * owner->damage_to[vi]"),
    Mutation("f32-box", "double-precision hit-box corners", LANES,
             "return single(c - HALF_ROBOT) + HALF_ROBOT;", "return c;"),
    Mutation("interruptible", "interruptible flags reset every round", LANES,
             "int keep = bot->interruptible_scanned, kind = bot->kind,", "int keep = 0, kind = bot->kind,"),
    Mutation("score-freeze", "results taken at the round's end, not at the last death", LANES,
             "r->scores[k] = a->has_final ? a->final_scores[k] : a->bodies[k].score;", "r->scores[k] = a->bodies[k].score;"),
    Mutation("inactivity-carry", "the inactivity energy reset every round", LANES,
             "a->has_final = 0; a->inactive_turns = 0;", "a->has_final = 0; a->inactive_turns = 0; a->inactivity_energy = 0.0;"),
    Mutation("died-in-scan", "a robot that dies inside scan() keeps the flag too", LANES,
             "if (bot->rescan_was == 0) bot->interruptible_scanned = 0;", "(void)0;"),
    Mutation("event-order", "events of one tick dispatched lowest priority first", LANES,
             "return EV_PRIORITY[x->kind] > EV_PRIORITY[y->kind];", "return EV_PRIORITY[x->kind] < EV_PRIORITY[y->kind];"),
    Mutation("wall-damage", "a basic Robot takes wall damage", LANES,
             "if (b->advanced) set_energy(a, b, b->energy - wall_hit_damage", "if (1) set_energy(a, b, b->energy - wall_hit_damage"),
)


def _backup(path: Path) -> Path:
    return path.with_name(path.name + ".mutation-backup")


def restore_leftovers() -> None:
    """Put back any file a killed run left mutated."""
    for m in MUTATIONS + LANE_MUTATIONS:
        path = ROOT / m.path
        bak = _backup(path)
        if bak.exists():
            shutil.copyfile(bak, path)
            bak.unlink()
            print(f"restored {m.path} from a previous interrupted run", file=sys.stderr)


def build_native(python: str = sys.executable) -> None:
    """Recompile the native core from the tick modules as they are now (setup.py, in place)."""
    proc = subprocess.run([python, "setup.py", "-q", "build_ext", "--inplace"], cwd=ROOT, capture_output=True, text=True)
    if proc.returncode != 0:
        raise SystemExit("the native core did not build:\n" + proc.stderr[-2000:])


def run_one(m: Mutation, tests: list[str], python: str = sys.executable,
            command: list[str] | None = None, engine: str = "python") -> tuple[bool, str]:
    """Apply ``m``, run ``tests`` (or ``command``) on ``engine``; True if a test failed (the mutation was killed)."""
    path = ROOT / m.path
    original = path.read_text()
    if original.count(m.old) != 1:
        raise SystemExit(f"mutation {m.name}: the line to mutate is not found exactly once in {m.path}; "
                         f"update tools/mutate.py")
    bak = _backup(path)
    shutil.copyfile(path, bak)
    rebuild = (engine == "native" and m.path in NATIVE_SOURCES) or (engine == "lanes" and m.path == LANES)
    try:
        path.write_text(original.replace(m.old, m.new))
        if rebuild:
            build_native(python)
        proc = subprocess.run(command or [python, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", *tests],
                              cwd=ROOT, capture_output=True, text=True, env=_env(engine))
    finally:
        path.write_text(original)
        bak.unlink(missing_ok=True)
        if rebuild:
            build_native(python)
    lines = proc.stdout.strip().splitlines()
    failed = [ln for ln in lines if ln.startswith(("FAILED", "ERROR")) or "DIFFERS" in ln]
    return proc.returncode != 0, failed[0] if failed else (lines[-1] if lines else "")


def _env(engine: str) -> dict:
    return {**os.environ, "ROBOZOO_ENGINE": "native" if engine == "lanes" else engine}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.mutate", description=__doc__.split("\n\n")[0])
    p.add_argument("names", nargs="*", help="mutations to run (default: all)")
    p.add_argument("--list", action="store_true")
    p.add_argument("--tests", default=None, help="comma-separated test files (default: the quirk tests; "
                   "with --engine lanes, tests/test_native_lanes.py)")
    p.add_argument("--engine", choices=("python", "native", "lanes"), default="python",
                   help="the engine the tests play (native: the core is rebuilt around each mutation; lanes: "
                        "the vector env's batch core is mutated and rebuilt)")
    p.add_argument("--command", default=None, help="run this shell-split command instead of pytest "
                   "(a non-zero exit kills the mutation), e.g. 'python -m tools.golden check --dir DIR'")
    args = p.parse_args(argv)
    mutations = LANE_MUTATIONS if args.engine == "lanes" else MUTATIONS
    if args.list:
        for m in mutations:
            print(f"{m.name:16} {m.path}: {m.what}")
        return 0
    restore_leftovers()
    if args.engine in ("native", "lanes"):
        build_native()           # the core of the files as they are (a killed run may have left a mutated one)
    tests = (args.tests or ",".join(LANE_TESTS if args.engine == "lanes" else TESTS)).split(",")
    command = shlex.split(args.command) if args.command else None
    base = subprocess.run(command or [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *tests],
                          cwd=ROOT, capture_output=True, text=True, env=_env(args.engine))
    if base.returncode != 0:
        print("the tests fail without any mutation: fix them first\n" + base.stdout[-2000:], file=sys.stderr)
        return 2
    chosen = [m for m in mutations if not args.names or m.name in args.names]
    killed = 0
    for m in chosen:
        dead, detail = run_one(m, tests, command=command, engine=args.engine)
        killed += dead
        print(f"{'killed  ' if dead else 'SURVIVED'} {m.name:16} {m.what}" + (f"\n         {detail}" if detail else ""))
    print(f"mutation score ({'the batch core' if args.engine == 'lanes' else args.engine + ' engine'}): "
          f"{killed}/{len(chosen)} killed")
    return 0 if killed == len(chosen) else 1


if __name__ == "__main__":
    sys.exit(main())
