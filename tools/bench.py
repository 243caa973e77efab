"""Benchmark the arena: ticks per second and seconds per battle, optionally beside real Robocode.

    python -m tools.bench                      # corners vs walls, 35 rounds
    python -m tools.bench --real               # the same battle in Debian's robocode, side by side
    python -m tools.bench --profile            # where the time of a tick goes
"""
from __future__ import annotations

import argparse
import cProfile
import io
import pstats
import subprocess
import sys
import time

from robozoo.arena.settings import DEFAULT


def robozoo_in_process(bots: list[str], rounds: int, seed: int) -> tuple[float, int]:
    from robozoo.bots.battle import run_battle
    start = time.perf_counter()
    result = run_battle(bots, rounds=rounds, seed=seed)
    return time.perf_counter() - start, result.ticks


def robozoo_whole_process(bots: list[str], rounds: int, seed: int) -> float:
    """Wall time of a fresh Python process that imports robozoo and runs the battle."""
    code = (f"from robozoo.bots.battle import run_battle; run_battle({bots!r}, rounds={rounds}, seed={seed}); "
            "import sys; assert 'torch' not in sys.modules")
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], check=True)
    return time.perf_counter() - start


def real_whole_process(bots: list[str], rounds: int, seed: int) -> tuple[float, int] | str:
    """Wall time and ticks of Debian's robocode running the same battle headless, or why not."""
    import tempfile
    from pathlib import Path

    from tools.fidelity import FidelityError, find_engine, prepare_workdir, run_real_battle
    try:
        engine = find_engine()
        wd = prepare_workdir(engine, Path(tempfile.gettempdir()) / "robozoo-bench-robocode")
        entry = run_real_battle(engine, wd, bots, rounds, seed, record_ticks=True)
        # the tick count needs -recordXML, which slows the engine: time a second, unrecorded run
        timed = run_real_battle(engine, wd, bots, rounds, seed, record_ticks=False)
    except FidelityError as exc:
        return str(exc)
    return timed["wall_s"], sum(entry["ticks_per_round"])


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.bench", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--bots", default="corners,walls", help="comma-separated bots of the 1v1 (default corners,walls)")
    p.add_argument("--rounds", type=int, default=DEFAULT.rounds, help=f"rounds of the battle (default {DEFAULT.rounds})")
    p.add_argument("--seed", type=int, default=1, help="battle seed (default 1)")
    p.add_argument("--repeat", type=int, default=3, help="in-process repetitions, best is reported (default 3)")
    p.add_argument("--real", action="store_true", help="also time real Robocode on the same battle")
    p.add_argument("--profile", action="store_true", help="print the top functions of a cProfile run")
    args = p.parse_args(argv)
    bots = [b.strip() for b in args.bots.split(",")]

    runs = [robozoo_in_process(bots, args.rounds, args.seed) for _ in range(args.repeat)]
    best, ticks = min(runs)
    whole = robozoo_whole_process(bots, args.rounds, args.seed)
    print(f"battle: {' vs '.join(bots)}, {args.rounds} rounds, seed {args.seed}: {ticks} ticks "
          f"({ticks / args.rounds:.0f} per round)")
    print(f"robozoo in-process : {best:7.2f} s/battle  {ticks / best:9.0f} ticks/s  "
          f"{1e6 * best / ticks:6.1f} us/tick")
    print(f"robozoo whole proc : {whole:7.2f} s/battle  {ticks / whole:9.0f} ticks/s (python start + imports included)")
    if args.real:
        real = real_whole_process(bots, args.rounds, args.seed)
        if isinstance(real, str):
            print(f"real Robocode      : not available ({real})")
        else:
            wall, real_ticks = real
            print(f"real Robocode      : {wall:7.2f} s/battle  {real_ticks / wall:9.0f} ticks/s (JVM start "
                  f"included; {real_ticks} ticks, {real_ticks / args.rounds:.0f} per round)")
            print(f"speed-up, whole process: {wall / whole:.2f}x per battle")
    if args.profile:
        prof = cProfile.Profile()
        prof.enable()
        robozoo_in_process(bots, max(1, args.rounds // 5), args.seed)
        prof.disable()
        out = io.StringIO()
        pstats.Stats(prof, stream=out).sort_stats("tottime").print_stats(18)
        print(out.getvalue())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
