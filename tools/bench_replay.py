"""What recording costs: the same battle through the tournament's ``play``, unrecorded and recorded,
beside ``play`` as it was before recording existed (its body, copied here).

    python -m tools.bench_replay [--bots corners,walls] [--rounds 10] [--repeats 5]

All run in this process, interleaved (each of the three goes first in turn, after a garbage
collection), so load on the machine hits them alike; it prints the median and best seconds per battle side by side, the cost
of recording per tick, and the replay's size. An unrecorded battle runs the engine and the loop
exactly as before recording existed (``on_tick`` is None, nothing is called per tick); the only
difference on its path is one dictionary lookup per battle.
"""
from __future__ import annotations

import argparse
import gc
import statistics
import time


def play_before(spec_d: dict, settings_d: dict) -> tuple[dict, float]:
    """``robozoo.tournament.runner.play`` before ``--record`` (commit 0fd9f37), for the baseline."""
    from robozoo.bots import hygiene
    from robozoo.bots.battle import run_battle
    from robozoo.tournament.runner import relabel
    from robozoo.tournament.schedule import BattleSpec
    base = hygiene.baseline()
    spec = BattleSpec.from_dict(spec_d)
    t0 = time.perf_counter()
    try:
        res = run_battle(list(spec.bots), seed=spec.seed, **settings_d)
        out = relabel(res, spec.labels).as_dict()
    finally:
        base.restore()
    return out, time.perf_counter() - t0


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.bench_replay", description=__doc__.split("\n\n")[0])
    p.add_argument("--bots", default="corners,walls")
    p.add_argument("--rounds", type=int, default=10)
    p.add_argument("--repeats", type=int, default=9)
    p.add_argument("--seed", type=int, default=1)
    a = p.parse_args(argv)
    from robozoo.tournament.runner import play
    from robozoo.tournament.schedule import BattleSpec, Settings
    bots = [b.strip() for b in a.bots.split(",") if b.strip()]
    spec = BattleSpec(0, tuple(bots), "bench", tuple(bots), tuple(bots), 0, a.seed).as_dict()
    plain = Settings(rounds=a.rounds).battle_kwargs()
    recorded = {**plain, "record": True}
    play(spec, plain)                                   # warm up (imports, caches)
    times: dict[str, list[float]] = {"before": [], "unrecorded": [], "recorded": []}
    size = ticks = 0
    runs = [("before", play_before, plain), ("unrecorded", play, plain), ("recorded", play, recorded)]
    for rep in range(a.repeats):
        for name, fn, kw in runs[rep % 3:] + runs[:rep % 3]:      # each goes first in turn
            gc.collect()
            t0 = time.perf_counter()
            out, _wall = fn(spec, kw)
            times[name].append(time.perf_counter() - t0)
            if name == "recorded":
                size = len(out["replay"])
            ticks = sum(r["ticks"] for r in out["rounds"])
    med = {k: statistics.median(v) for k, v in times.items()}
    best = {k: min(v) for k, v in times.items()}
    print(f"{' vs '.join(bots)}, {a.rounds} rounds ({ticks} ticks), {a.repeats} runs each, interleaved")
    cols = ("before", "unrecorded", "recorded")
    print(f"{'':12s}" + "".join(f"{c:>14s}" for c in ("before --record", "unrecorded", "recorded")))
    print(f"{'median s':12s}" + "".join(f"{med[c]:14.3f}" for c in cols))
    print(f"{'best s':12s}" + "".join(f"{best[c]:14.3f}" for c in cols))
    print(f"{'ticks/s':12s}" + "".join(f"{ticks / med[c]:14.0f}" for c in cols))
    print(f"unrecorded vs before: {100 * (med['unrecorded'] / med['before'] - 1):+.1f}% median, "
          f"{100 * (best['unrecorded'] / best['before'] - 1):+.1f}% best")
    extra = (med["recorded"] - med["unrecorded"]) / ticks * 1e6
    print(f"recording adds {100 * (med['recorded'] / med['unrecorded'] - 1):+.1f}% ({extra:.1f} us a tick, "
          f"median); replay {size / 1024:.1f} KiB ({size / ticks:.1f} bytes a tick)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
