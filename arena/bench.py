"""Benchmark the arena: ticks per second and seconds per battle, optionally beside real Robocode.

    python -m arena.bench                      # corners vs walls, 35 rounds
    python -m arena.bench --real               # the same battle in Debian's robocode, side by side
    python -m arena.bench --profile            # where the time of a tick goes
"""
from __future__ import annotations

import argparse
import cProfile
import io
import pstats
import subprocess
import sys
import time


def robozoo_in_process(bots: list[str], rounds: int, seed: int) -> tuple[float, int]:
    from arena.battle import run_battle
    start = time.perf_counter()
    result = run_battle(bots, rounds=rounds, seed=seed)
    return time.perf_counter() - start, result.ticks


def robozoo_whole_process(bots: list[str], rounds: int, seed: int) -> float:
    """Wall time of a fresh Python process that imports robozoo and runs the battle."""
    code = (f"from arena.battle import run_battle; run_battle({bots!r}, rounds={rounds}, seed={seed}); "
            "import sys; assert 'torch' not in sys.modules")
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], check=True)
    return time.perf_counter() - start


def real_whole_process(bots: list[str], rounds: int, seed: int) -> float | None:
    """Wall time of Debian's robocode running the same battle headless (None if not installed)."""
    try:
        from arena.fidelity import time_real_battle
    except ImportError:
        return None
    return time_real_battle(bots, rounds=rounds, seed=seed)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m arena.bench", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--bots", default="corners,walls", help="comma-separated bots of the 1v1 (default corners,walls)")
    p.add_argument("--rounds", type=int, default=35, help="rounds of the battle (default 35)")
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
        if real is None:
            print("real Robocode      : not available (arena.fidelity could not run it)")
        else:
            print(f"real Robocode      : {real:7.2f} s/battle (JVM start included; ticks per round differ "
                  f"from robozoo's, see leaderboards/fidelity.md)")
            print(f"speed-up, whole process: {real / whole:.2f}x")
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
