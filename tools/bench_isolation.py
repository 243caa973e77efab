"""The cost of isolation: the same battle with a plugin played in-process and sandboxed.

    python -m tools.bench_isolation                       # SpinBot as a file plugin vs Walls, 10 rounds
    python -m tools.bench_isolation --rounds 35 --repeat 3

The plugin is a sample bot's own source file named as ``path.py:Class``, so both runs play the
very same code and give the very same battle (checked). Printed side by side: seconds per
battle, microseconds per tick, the extra cost per tick of the sandbox (JSON encode/decode and a
pipe round trip to another process), and the one-off start of the sandbox (jail, namespaces,
Python start, importing robozoo and the plugin). ``exec:examples/protocol_bot.py`` (a program
that speaks the protocol itself, no robozoo inside) is timed too.
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def timed(bots, rounds, seed, isolate):
    from robozoo.bots.battle import run_battle
    t0 = time.perf_counter()
    result = run_battle(bots, rounds=rounds, seed=seed, isolate=isolate)
    return time.perf_counter() - t0, result


def start_cost(spec: str, n: int = 3) -> float:
    from robozoo.bots import sandbox
    best = float("inf")
    for _ in range(n):
        t0 = time.perf_counter()
        sandbox.check(spec)
        best = min(best, time.perf_counter() - t0)
    return best


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.bench_isolation", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--plugin", default=f"{ROOT / 'bots/standard/spinbot.py'}:SpinBot",
                   help="the plugin file spec (default: the SpinBot sample as a file plugin)")
    p.add_argument("--opponent", default="walls")
    p.add_argument("--rounds", type=int, default=10)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--repeat", type=int, default=2, help="runs of each, the best is reported (default 2)")
    a = p.parse_args(argv)
    bots = [a.plugin, a.opponent]

    inproc = min((timed(bots, a.rounds, a.seed, False) for _ in range(a.repeat)), key=lambda r: r[0])
    boxed = min((timed(bots, a.rounds, a.seed, True) for _ in range(a.repeat)), key=lambda r: r[0])
    same = inproc[1].as_dict() == boxed[1].as_dict()
    ticks = inproc[1].ticks
    start = start_cost(a.plugin)
    exec_spec = f"exec:{ROOT / 'examples/protocol_bot.py'}"
    ex = timed([exec_spec, a.opponent], a.rounds, a.seed, True)
    ex_start = start_cost(exec_spec)

    from robozoo.bots import sandbox
    jail = sandbox.check(a.plugin)["jail"]
    us = lambda s, n: 1e6 * s / max(n, 1)   # noqa: E731
    per_tick_boxed = us(boxed[0] - start, ticks)
    print(f"battle: {a.plugin.rsplit('/', 1)[-1]} vs {a.opponent}, {a.rounds} rounds, seed {a.seed}: "
          f"{ticks} ticks; same result in-process and sandboxed: {same}")
    print(f"{'':28s} {'s/battle':>9s} {'us/tick':>9s}")
    print(f"{'in-process':28s} {inproc[0]:9.2f} {us(inproc[0], ticks):9.1f}")
    print(f"{'sandboxed':28s} {boxed[0]:9.2f} {us(boxed[0], ticks):9.1f}   "
          f"(ticks alone, start excluded: {per_tick_boxed:.1f})")
    print(f"isolation cost per tick      {per_tick_boxed - us(inproc[0], ticks):9.1f} us "
          f"({(per_tick_boxed / max(us(inproc[0], ticks), 1e-9)):.1f}x the in-process tick)")
    print(f"sandbox start (once a battle) {start:8.2f} s")
    print(f"exec:protocol_bot.py          {ex[0]:8.2f} s/battle, {ex[1].ticks} ticks, "
          f"{us(ex[0] - ex_start, ex[1].ticks):.1f} us/tick, start {ex_start:.2f} s")
    print(sandbox.describe_jail(jail))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
