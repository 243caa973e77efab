"""The floor of a sandboxed bot's tick: one pipe round trip between two processes, nothing else.

    python -m tools.bench_pipe            # 20,000 round trips of a 300-byte line, as a tick's message

A sandboxed bot's tick is at least this (the parent writes the tick, the child wakes, answers,
the parent wakes), before any encoding or bot code. Compare it with the in-process tick of
``python -m tools.bench`` to see how close to the sandbox target (1.5x in-process) any encoding
can come on this machine.
"""
from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time

CHILD = ("import os, sys\n"
         "r, w = int(sys.argv[1]), int(sys.argv[2])\n"
         "while True:\n"
         "    data = os.read(r, 65536)\n"
         "    if not data: break\n"
         "    os.write(w, b'{\"type\":\"intent\"}\\n')\n")


def round_trips(n: int, size: int) -> float:
    """Median microseconds of a write-then-read-the-answer between this process and a child."""
    to_child_r, to_child_w = os.pipe()
    to_parent_r, to_parent_w = os.pipe()
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(to_child_r), str(to_parent_w)],
                             pass_fds=(to_child_r, to_parent_w))
    os.close(to_child_r)
    os.close(to_parent_w)
    msg = b"x" * (size - 1) + b"\n"
    times = []
    for _ in range(n):
        t = time.perf_counter()
        os.write(to_child_w, msg)
        os.read(to_parent_r, 65536)
        times.append(time.perf_counter() - t)
    os.close(to_child_w)
    child.wait()
    os.close(to_parent_r)
    return 1e6 * statistics.median(times)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.bench_pipe", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--n", type=int, default=20000)
    p.add_argument("--size", type=int, default=300, help="bytes of the tick message (default 300)")
    a = p.parse_args(argv)
    print(f"pipe round trip, {a.size}-byte message, median of {a.n}: {round_trips(a.n, a.size):.1f} us "
          f"({os.cpu_count()} cores)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
