"""Benchmark the engines side by side in one run: native core, Python engine and real Robocode.

    python -m tools.bench                  # everything below, 5 alternating runs of each whole process
    python -m tools.bench --runs 3 --no-real
    python -m tools.bench --profile        # where the time of a native tick goes

Printed, each as a median of alternating runs on this machine, with the ratios beside them:

* the kept bar: ``tournament run --bots corners,walls --mode series --rounds 35`` as a whole
  process (start-up, storage and tables included), native and Python, against real Robocode's
  whole process on the same battle (Debian's robocode, JVM start included);
* the same battle in-process (``run_battle``), native and Python, in ticks/s, and the engine's
  tick alone inside it (a clock read around each tick; the rest of a tick is the bots' Python);
* a 10-bot melee in-process, native and Python;
* a sandboxed bot against the same bot in-process (Corners as a file plugin), per tick;
* the start-up of ``tournament run``: the imports before the first battle.

Run it with nothing else running: two cores, and every number here is a wall time.
"""
from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from robozoo.arena.settings import DEFAULT

ROOT = Path(__file__).resolve().parent.parent
MELEE = ["corners", "walls", "spinbot", "tracker", "ramfire", "crazy", "fire", "trackfire", "velocirobot",
         "myfirstrobot"]
HEAVY = ("torch", "cv2", "matplotlib", "ray", "scipy", "rich", "pygame", "numpy", "gymnasium", "pettingzoo")


def _env(engine: str, runs: Path) -> dict[str, str]:
    return {**os.environ, "ROBOZOO_ENGINE": engine, "ROBOZOO_RUNS": str(runs)}


def _child_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def tournament_process(engine: str, bots: list[str], rounds: int, seed: int) -> tuple[float, float]:
    """Wall and CPU seconds of ``tournament run`` as a new user runs it, in a fresh process and database."""
    with tempfile.TemporaryDirectory(prefix="robozoo-bench-") as tmp:
        exe = Path(sys.executable).with_name("tournament")
        cmd = [str(exe) if exe.exists() else sys.executable, *([] if exe.exists() else ["-m", "robozoo.tournament"]),
               "run", "--bots", ",".join(bots), "--mode", "series", "--rounds", str(rounds), "--seed", str(seed),
               "--db", str(Path(tmp) / "t.sqlite")]
        start, cpu = time.perf_counter(), _child_cpu()
        proc = subprocess.run(cmd, cwd=tmp, env=_env(engine, Path(tmp)), capture_output=True, text=True)
        if proc.returncode != 0:
            raise SystemExit(f"tournament run failed ({engine}): {proc.stderr.strip()[-500:]}")
        return time.perf_counter() - start, _child_cpu() - cpu


def in_process(engine: str, bots: list[str], rounds: int, seed: int, **kw) -> tuple[float, int]:
    from robozoo.bots.battle import run_battle
    start = time.perf_counter()
    result = run_battle(bots, rounds=rounds, seed=seed, engine=engine, **kw)
    return time.perf_counter() - start, result.ticks


def tick_alone(engine: str, bots: list[str], rounds: int, seed: int) -> float:
    """Seconds a tick of the engine alone takes inside ``run_battle`` (a clock read around each tick)."""
    from robozoo.arena.engines import arena_class, compiled
    battle = compiled("battle", engine)     # the battle loop run_battle plays with this engine
    base, spent = arena_class(engine), [0.0, 0]

    class Timed(base):
        def tick(self, intents):
            t = time.perf_counter()
            events = base.tick(self, intents)
            spent[0] += time.perf_counter() - t
            spent[1] += 1
            return events

    chosen = battle.arena_class
    battle.arena_class = lambda name=None: Timed
    try:
        in_process(engine, bots, rounds, seed, native_bots=False)   # the loop, not the batch core
    finally:
        battle.arena_class = chosen
    if not spent[1]:
        raise RuntimeError(f"the {engine} battle loop never called the timed tick: tools.bench must patch "
                           f"the loop run_battle plays")
    return spent[0] / spent[1]


def real_process(bots: list[str], rounds: int, seed: int) -> tuple[float, float] | str:
    """Wall and CPU seconds of Debian's robocode running the same battle headless, or why not."""
    from robozoo.tournament.robocode.engine import EngineError, find_engine, prepare_workdir
    from tools.fidelity import run_real_battle
    try:
        engine = find_engine()
        wd = prepare_workdir(engine, Path(tempfile.gettempdir()) / "robozoo-bench-robocode")
        entry = run_real_battle(engine, wd, bots, rounds, seed, record_ticks=False)
    except EngineError as exc:
        return str(exc)
    return entry["wall_s"], entry["cpu_s"]


def startup() -> tuple[float, list[str]]:
    """Seconds to import the ``tournament`` command (the imports before the first battle), and
    which of the heavy libraries that pulled in."""
    code = ("import sys, time; t = time.perf_counter(); import robozoo.tournament.cli; "
            "print(time.perf_counter() - t); print(','.join(sorted({m.split('.')[0] for m in sys.modules} & set(%r))))"
            % (HEAVY,))
    times, heavy = [], ""
    for _ in range(3):
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split("\n")
        times.append(float(out[0]))
        heavy = out[1]
    return statistics.median(times), [h for h in heavy.split(",") if h]


def alternate(fns: dict[str, callable], runs: int) -> dict[str, list]:
    """Call each function ``runs`` times, alternating, so drift of the machine hits all alike."""
    out: dict[str, list] = {k: [] for k in fns}
    for _ in range(runs):
        for k, fn in fns.items():
            out[k].append(fn())
    return out


def _med(xs) -> float:
    return statistics.median(x[0] if isinstance(x, tuple) else x for x in xs)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.bench", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--bots", default="corners,walls", help="the 1v1 (default corners,walls)")
    p.add_argument("--rounds", type=int, default=DEFAULT.rounds, help=f"rounds (default {DEFAULT.rounds})")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--runs", type=int, default=5, help="alternating runs of each measurement (default 5)")
    p.add_argument("--no-real", action="store_true", help="leave real Robocode out")
    p.add_argument("--profile", action="store_true", help="print the top functions of a native battle")
    a = p.parse_args(argv)
    bots = [b.strip() for b in a.bots.split(",")]
    from robozoo.arena.engines import native_engine
    if native_engine() is None:
        print("the native core is not built (pip install -e . builds it); only the Python engine is timed")
    rows: list[tuple[str, float, str]] = []

    procs = {"native": lambda: tournament_process("native", bots, a.rounds, a.seed),
             "python": lambda: tournament_process("python", bots, a.rounds, a.seed)}
    real_note = "left out (--no-real)"
    if not a.no_real:
        first = real_process(bots, a.rounds, a.seed)
        if isinstance(first, str):
            real_note = f"not available: {first}"
        else:
            procs["real"] = lambda: real_process(bots, a.rounds, a.seed)
    whole = alternate(procs, a.runs)
    # run_battle of two sample bots plays them in the batch core (C, both bots native); "native" is the
    # native engine with the bots' own Python code, as any other bot plays
    inproc = alternate({"batch": lambda: in_process("native", bots, a.rounds, a.seed),
                        "native": lambda: in_process("native", bots, a.rounds, a.seed, native_bots=False),
                        "python": lambda: in_process("python", bots, a.rounds, a.seed)}, a.runs)
    ticks = inproc["native"][0][1]
    alone = alternate({"native": lambda: tick_alone("native", bots, a.rounds, a.seed),
                       "python": lambda: tick_alone("python", bots, a.rounds, a.seed)}, a.runs)
    melee_rounds = max(1, a.rounds // 7)
    melee = alternate({"native": lambda: in_process("native", MELEE, melee_rounds, a.seed),
                       "python": lambda: in_process("python", MELEE, melee_rounds, a.seed)}, max(1, a.runs // 2))
    plugin = [f"{ROOT / 'bots/standard' / bots[0]}.py:{bots[0].capitalize()}", *bots[1:]]
    short = max(1, a.rounds // 7)
    # a sandboxed tick's cost is the marginal one: (long battle - short battle) / (their tick difference),
    # so the sandbox's start (jail, interpreter, imports) cancels out
    box = alternate({f"{k}-{n}": (lambda k=k, n=n: in_process("native", plugin, n, a.seed, isolate=k == "sandboxed"))
                     for k in ("in-process", "sandboxed") for n in (short, a.rounds)}, max(1, a.runs // 2))
    imports_s, heavy = startup()

    print(f"battle: {' vs '.join(bots)}, {a.rounds} rounds, seed {a.seed}: {ticks} ticks; "
          f"medians of {a.runs} alternating runs; {os.cpu_count()} cores")
    print()
    print(f"{'whole process (tournament run ... --mode series)':48s} {'wall s':>7s} {'CPU s':>6s} "
          f"{'vs real, wall':>14s} {'vs real, CPU':>13s} {'vs python':>10s}")
    cpu = lambda k: statistics.median(x[1] for x in whole[k])   # noqa: E731
    for k in ("real", "native", "python"):
        if k not in whole:
            continue
        t = _med(whole[k])
        label = {"real": "real Robocode 1.9 (JVM start included)", "native": "robozoo, native core",
                 "python": "robozoo, Python engine"}[k]
        vs_wall = f"{_med(whole['real']) / t:13.2f}x" if "real" in whole else "           n/a"
        vs_cpu = f"{cpu('real') / cpu(k):12.2f}x" if "real" in whole else "          n/a"
        print(f"  {label:46s} {t:7.2f} {cpu(k):6.2f} {vs_wall} {vs_cpu} {_med(whole['python']) / t:9.2f}x")
    if "real" in whole:
        print(f"  (each real run, wall s: {', '.join(f'{x[0]:.2f}' for x in whole['real'])}; "
              f"CPU s: {', '.join(f'{x[1]:.2f}' for x in whole['real'])})")
    if "real" not in whole:
        print(f"  real Robocode: {real_note}")
    print()
    print(f"{'in-process (run_battle)':52s} {'s/battle':>9s} {'ticks/s':>9s} {'us/tick':>8s} {'vs python':>10s}")
    labels = {"batch": "batch core (run_battle's default for two sample bots)",
              "native": "native core, the bots' Python code", "python": "python"}
    for k in ("batch", "native", "python"):
        t = _med(inproc[k])
        print(f"  {labels[k]:50s} {t:9.3f} {ticks / t:9.0f} {1e6 * t / ticks:8.1f} {_med(inproc['python']) / t:9.2f}x")
    for k in ("native", "python"):
        t = _med(alone[k])
        print(f"  {'  its engine tick alone, ' + k:50s} {'':9s} {1 / t:9.0f} {1e6 * t:8.1f} {_med(alone['python']) / t:9.2f}x")
    mticks = melee["native"][0][1]
    print()
    print(f"{f'10-bot melee, {melee_rounds} rounds, {mticks} ticks (in-process)':52s} {'s/battle':>9s} {'ticks/s':>9s} {'vs python':>10s}")
    for k in ("native", "python"):
        t = _med(melee[k])
        print(f"  {k:50s} {t:9.3f} {mticks / t:9.0f} {_med(melee['python']) / t:9.2f}x")
    print()
    per_tick = {}
    for k in ("in-process", "sandboxed"):
        long_, short_ = box[f"{k}-{a.rounds}"], box[f"{k}-{short}"]
        per_tick[k] = (_med(long_) - _med(short_)) / (long_[0][1] - short_[0][1])
    print(f"{'sandbox (' + plugin[0].rsplit('/', 1)[-1] + ' as a file plugin, native core)':52s} {'us/tick':>9s} {'vs in-process':>14s}")
    print(f"  {'in-process':50s} {1e6 * per_tick['in-process']:9.1f} {1.0:13.2f}x")
    print(f"  {'sandboxed (marginal: %d- minus %d-round battle)' % (a.rounds, short):50s} "
          f"{1e6 * per_tick['sandboxed']:9.1f} {per_tick['sandboxed'] / per_tick['in-process']:13.2f}x")
    from tools.bench_pipe import round_trips
    print(f"  {'floor: one bare pipe round trip (tools.bench_pipe)':50s} {round_trips(5000, 300):9.1f}")
    print()
    print(f"start-up of tournament run (imports before the first battle): {imports_s:.3f} s; "
          f"heavy libraries imported: {', '.join(heavy) or 'none'}")
    if a.profile:
        import cProfile
        import pstats
        prof = cProfile.Profile()
        prof.enable()
        in_process("native", bots, max(1, a.rounds // 5), a.seed)
        prof.disable()
        pstats.Stats(prof).sort_stats("tottime").print_stats(18)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
