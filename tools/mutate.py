"""Mutation check of the engine quirks: change one line, run the quirk tests, restore the file.

Each mutation breaks one of the real-engine details the project exists for; the golden-trace and
quirk tests must fail on every one. The file is always restored (``finally``, and a backup copy
next to it is used if the process was killed mid-run: rerunning restores it first).

    python -m tools.mutate                    # all mutations; prints the score, exit 1 if any survived
    python -m tools.mutate --list
    python -m tools.mutate halt aging         # some of them
    python -m tools.mutate --engine native    # the same on the native core: each mutated tick module
                                              # is recompiled before the tests, and again after

The native core is compiled from the very files mutated here (``setup.py``), so a mutation of
``arena/engine.py`` is a mutation of both engines; ``--engine`` picks the one the tests play
(``ROBOZOO_ENGINE``).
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


def _backup(path: Path) -> Path:
    return path.with_name(path.name + ".mutation-backup")


def restore_leftovers() -> None:
    """Put back any file a killed run left mutated."""
    for m in MUTATIONS:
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
    rebuild = engine == "native" and m.path in NATIVE_SOURCES
    try:
        path.write_text(original.replace(m.old, m.new))
        if rebuild:
            build_native(python)
        proc = subprocess.run(command or [python, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", *tests],
                              cwd=ROOT, capture_output=True, text=True, env={**os.environ, "ROBOZOO_ENGINE": engine})
    finally:
        path.write_text(original)
        bak.unlink(missing_ok=True)
        if rebuild:
            build_native(python)
    lines = proc.stdout.strip().splitlines()
    failed = [ln for ln in lines if ln.startswith(("FAILED", "ERROR")) or "DIFFERS" in ln]
    return proc.returncode != 0, failed[0] if failed else (lines[-1] if lines else "")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.mutate", description=__doc__.split("\n\n")[0])
    p.add_argument("names", nargs="*", help="mutations to run (default: all)")
    p.add_argument("--list", action="store_true")
    p.add_argument("--tests", default=",".join(TESTS), help="comma-separated test files")
    p.add_argument("--engine", choices=("python", "native"), default="python",
                   help="the engine the tests play (native: the core is rebuilt around each mutation)")
    p.add_argument("--command", default=None, help="run this shell-split command instead of pytest "
                   "(a non-zero exit kills the mutation), e.g. 'python -m tools.golden check --dir DIR'")
    args = p.parse_args(argv)
    if args.list:
        for m in MUTATIONS:
            print(f"{m.name:12} {m.path}: {m.what}")
        return 0
    restore_leftovers()
    if args.engine == "native":
        build_native()           # the core of the files as they are (a killed run may have left a mutated one)
    tests = args.tests.split(",")
    command = shlex.split(args.command) if args.command else None
    base = subprocess.run(command or [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *tests],
                          cwd=ROOT, capture_output=True, text=True, env={**os.environ, "ROBOZOO_ENGINE": args.engine})
    if base.returncode != 0:
        print("the tests fail without any mutation: fix them first\n" + base.stdout[-2000:], file=sys.stderr)
        return 2
    chosen = [m for m in MUTATIONS if not args.names or m.name in args.names]
    killed = 0
    for m in chosen:
        dead, detail = run_one(m, tests, command=command, engine=args.engine)
        killed += dead
        print(f"{'killed  ' if dead else 'SURVIVED'} {m.name:12} {m.what}" + (f"\n         {detail}" if detail else ""))
    print(f"mutation score ({args.engine} engine): {killed}/{len(chosen)} killed")
    return 0 if killed == len(chosen) else 1


if __name__ == "__main__":
    sys.exit(main())
