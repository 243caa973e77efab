"""Differential testing of robozoo against the real Robocode engine (Debian's ``robocode`` 1.9.3.9).

The same battles run headless in real Robocode (one JVM per battle, ``-DRANDOMSEED`` for
repeatability) and in robozoo (``robozoo.bots.battle.run_battle``); ``leaderboards/fidelity.md`` compares
them. Real-engine results are cached in ``tests/data/fidelity-real.json`` keyed by
(robots, rounds, seed), so the report can be regenerated without Java (``--robozoo-only``).
The real engine is run and read by ``robozoo.tournament.robocode`` (``engine``, ``battle``).

    python -m tools.fidelity                       # all 55 pairs + melee, seeds 1,2, 35 rounds
    python -m tools.fidelity --real-only --jobs 1  # only fill the real-engine cache
    python -m tools.fidelity --robozoo-only        # no Java: cached real results vs robozoo
    python -m tools.fidelity --trace corners,walls --seed 1 --trace-ticks 50   # per-tick JSON
    python -m tools.fidelity --speed               # real-engine timings (leaderboards/real-engine-speed.md)
"""
from __future__ import annotations

import argparse
import itertools
import json
import math
import os
import shlex
import statistics
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Iterable, Sequence

from robozoo.arena import results as arena_results
from robozoo.arena.settings import DEFAULT
from robozoo.bots import table
from robozoo.tournament import robocode_files
from robozoo.tournament.robocode import battle as real_battle
from robozoo.tournament.robocode.engine import CPU_CONSTANT_NS, EngineError, RealEngine, find_engine, prepare_workdir
from robozoo.tournament.robocode.robots import SAMPLE_CLASSES, robozoo_name
from tools.paths import curated

# the real engine's results, cached: a test fixture too (tests/test_fidelity.py), so it lives in tests/data
DEFAULT_CACHE = Path(__file__).resolve().parent.parent / "tests" / "data" / "fidelity-real.json"
DEFAULT_REPORT = curated("fidelity.md")
DEFAULT_SPEED_REPORT = curated("real-engine-speed.md")
DEFAULT_WORKDIR = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "robozoo" / "robocode"

PAIR_BOTS = [b for b in table.SAMPLE_BOTS if b != "target"]   # the 11 bots of the measured pairs
MELEE_BOTS = ["corners", "walls", "tracker", "spinbot", "ramfire", "crazy", "velocirobot", "myfirstrobot"]
COMMENT = "Battle Properties (written by tools.fidelity)"


# ------------------------------------------------------------------------------------------------
# The real engine (robozoo.tournament.robocode.battle runs it)
# ------------------------------------------------------------------------------------------------

def run_real_battle(engine: RealEngine, wd: Path, bots: Sequence[str], rounds: int, seed: int,
                    record_ticks: bool = True, timeout_s: float = 1800, width: int = DEFAULT.width,
                    height: int = DEFAULT.height) -> dict:
    """Run one battle of sample bots in real Robocode and return its cache entry."""
    classes = [SAMPLE_CLASSES[b] for b in bots]
    run = real_battle.run(engine, wd, classes, rounds, seed, tag=f"{'+'.join(bots)}-r{rounds}-s{seed}",
                          width=width, height=height, record=record_ticks, timeout_s=timeout_s, comment=COMMENT)
    ticks = []
    if run.record is not None:
        ticks = real_battle.read_ticks_per_round(run.record)
        run.record.unlink()
    scores = {}
    for row in run.rows:
        row = dict(row)
        scores[robozoo_name(row.pop("name"))] = row
    return {"robots": list(bots), "classes": classes, "rounds": rounds, "seed": seed, "width": width,
            "height": height, "scores": scores, "ticks_per_round": ticks, "wall_s": run.wall_s,
            "cpu_s": run.cpu_s, "recorded": record_ticks, "results_text": run.results_text}


# ------------------------------------------------------------------------------------------------
# Cache of real-engine results
# ------------------------------------------------------------------------------------------------

def cache_key(bots: Sequence[str], rounds: int, seed: int) -> str:
    return f"{'+'.join(bots)}|r{rounds}|s{seed}"


def load_cache(path: Path) -> dict:
    if not path.exists():
        return {"engine": "Robocode 1.9.3.9 (Debian package robocode), OpenJDK 17",
                "settings": f"robocode.cpu.constant={CPU_CONSTANT_NS} (no skipped turns); "
                            "ticks_per_round = <turns> of the -recordXML header (includes turn 0)",
                "battles": {}}
    try:
        data = json.loads(path.read_text())
        data["battles"]
    except (ValueError, KeyError, TypeError):
        raise EngineError(f"{path} is not a fidelity cache: delete it to rebuild it from the real engine") from None
    return data


def save_cache(path: Path, cache: dict) -> None:
    cache["battles"] = dict(sorted(cache["battles"].items()))
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(cache, indent=1) + "\n")
    tmp.replace(path)


def fill_real_cache(engine: RealEngine, workdir: Path, cache: dict, cache_path: Path,
                    battles: list[tuple[tuple[str, ...], int, int]], jobs: int = 1,
                    refresh: bool = False, record_ticks: bool = True) -> None:
    """Run every battle not yet cached (at most ``jobs`` JVMs at once), saving after each."""
    todo = [b for b in battles if refresh or cache_key(*b) not in cache["battles"]]
    if not todo:
        return
    wds = [prepare_workdir(engine, workdir / f"job{i}") for i in range(max(1, jobs))]
    from rich.progress import Progress
    with Progress() as progress, ThreadPoolExecutor(max_workers=len(wds)) as pool:
        task = progress.add_task("real Robocode", total=len(todo))
        free = list(wds)

        def one(b):
            wd = free.pop()
            try:
                return b, run_real_battle(engine, wd, b[0], b[1], b[2], record_ticks=record_ticks)
            finally:
                free.append(wd)

        for b, entry in pool.map(one, todo):
            cache["battles"][cache_key(*b)] = entry
            save_cache(cache_path, cache)
            progress.advance(task)


# ------------------------------------------------------------------------------------------------
# The robozoo side
# ------------------------------------------------------------------------------------------------

def run_robozoo_battle(bots: Sequence[str], rounds: int, seed: int) -> dict:
    """Run one battle in robozoo and return an entry shaped like a real-engine cache entry."""
    from robozoo.bots.battle import run_battle
    t0 = time.perf_counter()
    result = run_battle(list(bots), rounds=rounds, seed=seed)
    wall = time.perf_counter() - t0
    totals = result.totals
    scores = {}
    for rank, name in enumerate(result.ranking(), 1):
        d = totals[name].as_dict()
        scores[name] = {"rank": rank, **{k: d[k] for k in robocode_files.SCORE_KEYS}, "total": d["total"]}
    return {"robots": list(bots), "rounds": rounds, "seed": seed, "scores": scores,
            "ticks_per_round": [r.ticks for r in result.rounds], "wall_s": round(wall, 2),
            "crashes": dict(result.crashes)}


def robozoo_available() -> str | None:
    """None if ``robozoo.bots.battle.run_battle`` can be imported, else the reason."""
    try:
        from robozoo.bots.battle import run_battle
    except Exception as e:  # noqa: BLE001 - any import failure means "not available yet"
        return f"robozoo.arena.battle not importable ({type(e).__name__}: {e})"
    return None if callable(run_battle) else "robozoo.bots.battle.run_battle is not callable"


def run_robozoo_all(battles: list[tuple[tuple[str, ...], int, int]]) -> dict[str, dict]:
    """Run every battle in robozoo; a battle that cannot run maps to {'error': one line}."""
    out: dict[str, dict] = {}
    reason = robozoo_available()
    from rich.progress import Progress
    with Progress() as progress:
        task = progress.add_task("robozoo", total=len(battles))
        for b in battles:
            key = cache_key(*b)
            if reason:
                out[key] = {"error": reason}
            else:
                try:
                    out[key] = run_robozoo_battle(*b)
                except Exception as e:  # noqa: BLE001 - recorded in the report, the run goes on
                    msg = str(e).splitlines()[0] if str(e) else ""
                    out[key] = {"error": f"{type(e).__name__}: {msg}"[:200]}
            progress.advance(task)
    return out


# ------------------------------------------------------------------------------------------------
# Comparison and report
# ------------------------------------------------------------------------------------------------

def share(entry: dict, a: str, b: str) -> float:
    """Score share of ``a`` in a 1v1 entry: total_a / (total_a + total_b)."""
    return arena_results.share(entry["scores"][a]["total"], entry["scores"][b]["total"])


def melee_shares(entry: dict) -> dict[str, float]:
    return arena_results.shares({n: s["total"] for n, s in entry["scores"].items()})


def _mean(xs: Iterable[float]) -> float:
    xs = list(xs)
    return sum(xs) / len(xs) if xs else math.nan


def _f(x: float, nd: int = 3) -> str:
    return "—" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{nd}f}"


def _sum_field(entries: list[dict], name: str, key: str) -> float:
    """Per-battle mean of one score field over seeds."""
    return _mean(e["scores"][name][key] for e in entries)


def compare_pair(a: str, b: str, real: list[dict], rz: list[dict]) -> dict:
    """Figures for one pair: real shares per seed, noise, robozoo shares, difference."""
    rs = [share(e, a, b) for e in real]
    zs = [share(e, a, b) for e in rz]
    row = {"a": a, "b": b, "real_shares": rs, "real_share": _mean(rs),
           "real_noise": (max(rs) - min(rs)) if len(rs) > 1 else math.nan,
           "rz_shares": zs, "rz_share": _mean(zs) if zs else math.nan,
           "rz_noise": (max(zs) - min(zs)) if len(zs) > 1 else math.nan}
    row["diff"] = row["rz_share"] - row["real_share"] if zs else math.nan
    for side, entries in (("real", real), ("rz", rz)):
        for key in ("firsts", "bullet_damage", "ram_damage", "total"):
            row[f"{side}_{key}"] = ((_sum_field(entries, a, key), _sum_field(entries, b, key))
                                    if entries else (math.nan, math.nan))
        # the real record counts turn 0 (the start snapshot) too; robozoo counts ticks played
        off = 1 if side == "real" else 0
        ticks = [t - off for e in entries for t in e.get("ticks_per_round", [])]
        row[f"{side}_ticks"] = _mean(ticks) if ticks else math.nan
    return row


def _pair_text(x: tuple[float, float], nd: int = 0) -> str:
    return "—" if any(math.isnan(v) for v in x) else f"{x[0]:.{nd}f} / {x[1]:.{nd}f}"


def render_report(command: str, pairs: list[tuple[str, str]], melee: tuple[str, ...] | None, rounds: int,
                  seeds: Sequence[int], cache: dict, rz: dict[str, dict], flag: float) -> str:
    """The Markdown report comparing both engines."""
    rows, missing_real, rz_errors = [], [], {}
    for a, b in pairs:
        real = [cache["battles"][k] for s in seeds if (k := cache_key((a, b), rounds, s)) in cache["battles"]]
        zk = [cache_key((a, b), rounds, s) for s in seeds]
        zz = [rz[k] for k in zk if k in rz and "error" not in rz[k]]
        errs = [rz[k]["error"] for k in zk if k in rz and "error" in rz[k]]
        if not real:
            missing_real.append(f"{a} vs {b}")
            continue
        if errs and not zz:
            rz_errors[f"{a} vs {b}"] = errs[0]
        rows.append(compare_pair(a, b, real, zz))
    compared = [r for r in rows if not math.isnan(r["diff"])]
    mad = _mean(abs(r["diff"]) for r in compared)
    noise = _mean(r["real_noise"] for r in rows if not math.isnan(r["real_noise"]))
    flagged = sorted((r for r in compared if abs(r["diff"]) > flag), key=lambda r: -abs(r["diff"]))

    out = ["# Fidelity: robozoo vs real Robocode 1.9.3.9", "",
           f"Produced by: `{command}`", "",
           f"Real engine: {cache.get('engine', 'Robocode 1.9.3.9')} ({cache.get('settings', '')}), "
           "headless, 800x600, gun cooling 0.1, "
           f"inactivity 450, `-DRANDOMSEED` = {', '.join(map(str, seeds))}; robozoo: `robozoo.bots.battle.run_battle` "
           f"with seed = {', '.join(map(str, seeds))}. {rounds} rounds per battle. "
           "Share = A total / (A total + B total), averaged over the seeds; "
           "real noise = |share(seed 1) − share(seed 2)| in the real engine (its own run-to-run spread); "
           "diff = robozoo share − real share. Damage and firsts are per battle (mean over seeds), A / B. "
           "Ticks = mean ticks per round (real: turns in the `-recordXML` record minus its turn 0).", "",
           "Real-engine caveats (measured while building this tool): Robocode's per-turn CPU budget "
           "(`robocode.cpu.constant`, ~4 ms as measured at first start) lets a robot whose thread is merely not "
           "scheduled in time skip turns on a loaded machine, so the working dirs pin it to 1 s. Even then the "
           "same seed does not always repeat: a first run of all 110 pair battles (measured budget, loaded "
           "machine) and this one differ in 16 (mean |Δshare| 0.003, max 0.079, velocirobot vs myfirstrobot; "
           "the melee repeated exactly), and repeating 3 of those with the 1 s budget again changed 2 "
           "(Δshare 0.008, 0.013). Two seeds also understate the spread: robozoo's crazy vs myfirstrobot share "
           "ranges 0.26–0.33 over seeds 1–8. Treat differences within a few times the noise columns as agreement.",
           "",
           "To dig into a pair: `python -m tools.fidelity --replay A,B --seed 1 --rounds 35` replays every real "
           "round in robozoo from the same start and prints the first tick where they part; `--trace A,B "
           "--trace-engine both` dumps both engines' ticks as JSON.", "",
           "## Summary", "",
           f"* pairs with real results: {len(rows)}; compared with robozoo: {len(compared)}",
           f"* mean |share diff| over compared pairs: **{_f(mad)}**",
           f"* mean real seed-to-seed noise: {_f(noise)}",
           f"* pairs off by more than {flag:.2f}: **{len(flagged)}**"
           + (": " + ", ".join(f"{r['a']} vs {r['b']} ({r['diff']:+.2f})" for r in flagged) if flagged else ""),
           ]
    if missing_real:
        out.append(f"* no real-engine result cached for: {', '.join(missing_real)}")
    if rz_errors:
        out.append(f"* not run in robozoo ({len(rz_errors)} pairs): "
                   + "; ".join(f"{p}: {e}" for p, e in list(rz_errors.items())[:5])
                   + (" …" if len(rz_errors) > 5 else ""))
    out += ["", "## Score share of A", "",
            "| A vs B | real s" + " | real s".join(map(str, seeds)) + " | real noise | robozoo | robozoo noise | diff | |",
            "|---" * (len(seeds) + 6) + "|"]
    for r in rows:
        mark = "**OFF**" if not math.isnan(r["diff"]) and abs(r["diff"]) > flag else ""
        cells = [_f(share(e, r["a"], r["b"])) if (e := cache["battles"].get(cache_key((r["a"], r["b"]), rounds, s)))
                 else "—" for s in seeds]
        out.append(f"| {r['a']} vs {r['b']} | " + " | ".join(cells)
                   + f" | {_f(r['real_noise'])} | {_f(r['rz_share'])} | {_f(r['rz_noise'])} | "
                   + ("—" if math.isnan(r["diff"]) else f"{r['diff']:+.3f}") + f" | {mark} |")
    out += ["", "## Components per pair (A / B, per battle)", "",
            "| A vs B | firsts real | firsts robozoo | bullet dmg real | bullet dmg robozoo "
            "| ram dmg real | ram dmg robozoo | ticks/round real | robozoo |",
            "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['a']} vs {r['b']} | {_pair_text(r['real_firsts'], 1)} | {_pair_text(r['rz_firsts'], 1)} "
                   f"| {_pair_text(r['real_bullet_damage'])} | {_pair_text(r['rz_bullet_damage'])} "
                   f"| {_pair_text(r['real_ram_damage'])} | {_pair_text(r['rz_ram_damage'])} "
                   f"| {_f(r['real_ticks'], 0)} | {_f(r['rz_ticks'], 0)} |")
    if melee:
        out += render_melee(melee, rounds, seeds, cache, rz)
    return "\n".join(out) + "\n"


def render_melee(melee: tuple[str, ...], rounds: int, seeds: Sequence[int], cache: dict,
                 rz: dict[str, dict]) -> list[str]:
    real = [cache["battles"][k] for s in seeds if (k := cache_key(melee, rounds, s)) in cache["battles"]]
    zz = [rz[k] for s in seeds if (k := cache_key(melee, rounds, s)) in rz and "error" not in rz[k]]
    out = ["", f"## Melee of {len(melee)} ({rounds} rounds)", ""]
    if not real:
        return out + ["No real-engine result cached."]
    rsh = [melee_shares(e) for e in real]
    zsh = [melee_shares(e) for e in zz]
    mean_r = {n: _mean(s[n] for s in rsh) for n in melee}
    mean_z = {n: _mean(s[n] for s in zsh) for n in melee} if zsh else {}
    rank_r = {n: i for i, n in enumerate(sorted(melee, key=lambda n: -mean_r[n]), 1)}
    rank_z = {n: i for i, n in enumerate(sorted(melee, key=lambda n: -mean_z[n]), 1)} if mean_z else {}
    out += ["| real rank | bot | real share s" + " | real share s".join(map(str, seeds))
            + " | robozoo share | robozoo rank | diff | firsts real | firsts robozoo |",
            "|---" * (len(seeds) + 7) + "|"]
    for n in sorted(melee, key=lambda n: rank_r[n]):
        fr = _mean(e["scores"][n]["firsts"] for e in real)
        fz = _mean(e["scores"][n]["firsts"] for e in zz) if zz else math.nan
        d = (mean_z[n] - mean_r[n]) if mean_z else math.nan
        out.append(f"| {rank_r[n]} | {n} | " + " | ".join(_f(s[n]) for s in rsh)
                   + f" | {_f(mean_z.get(n, math.nan))} | {rank_z.get(n, '—')} | "
                   + ("—" if math.isnan(d) else f"{d:+.3f}") + f" | {_f(fr, 1)} | {_f(fz, 1)} |")
    if mean_z:
        mad = _mean(abs(mean_z[n] - mean_r[n]) for n in melee)
        out += ["", f"Mean |share diff| in the melee: {_f(mad)}; ranks equal for "
                    f"{sum(rank_r[n] == rank_z[n] for n in melee)} of {len(melee)} bots."]
    return out


# ------------------------------------------------------------------------------------------------
# Per-tick traces from the real engine (-recordXML)
# ------------------------------------------------------------------------------------------------

HEADINGS = ("heading", "gun_heading", "radar_heading")


def _turn_snapshot(el) -> dict:
    """One ``<turn>`` element as robots (by robozoo name) and bullets; headings in degrees."""
    t = real_battle.read_turn(el)
    t["robots"] = {n: {k: math.degrees(v) if k in HEADINGS else v for k, v in r.items() if k != "score"}
                   for n, r in t["robots"].items()}
    return t


def iter_record_rounds(xml_path: Path, max_ticks: int | None = None):
    """Yield ``(round_index, ticks)`` for every round of a ``-recordXML`` record, streaming.

    ``ticks`` holds at most ``max_ticks`` snapshots (turn 0 = the start of the round).
    """
    current, ticks = None, []
    for el in real_battle.iter_turns(xml_path):
        rnd = int(el.get("round"))
        if rnd != current:
            if current is not None:
                yield current, ticks
            current, ticks = rnd, []
        if max_ticks is None or len(ticks) < max_ticks:
            ticks.append(_turn_snapshot(el))
    if current is not None:
        yield current, ticks


def parse_record_xml(xml_path: Path, round_index: int = 0, max_ticks: int = 100) -> list[dict]:
    """Per-tick snapshots (robots and bullets) of one round of a ``-recordXML`` record.

    Headings are converted to degrees (0 = north, clockwise). Reading stops after ``max_ticks``.
    """
    ticks: list[dict] = []
    for el in real_battle.iter_turns(xml_path):
        rnd = int(el.get("round"))
        if rnd == round_index:
            ticks.append(_turn_snapshot(el))
        if rnd > round_index or len(ticks) >= max_ticks:
            break
    return ticks


def real_trace(engine: RealEngine, workdir: Path, bots: Sequence[str], seed: int, max_ticks: int,
               round_index: int = 0, positions: str | None = None) -> dict:
    """Run a short real battle with ``-recordXML`` and return the first ticks of one round."""
    wd = prepare_workdir(engine, workdir / "trace")
    xml = real_battle.run(engine, wd, [SAMPLE_CLASSES[b] for b in bots], round_index + 1, seed, tag="trace",
                          positions=positions, record=True, timeout_s=600, comment=COMMENT).record
    ticks = parse_record_xml(xml, round_index, max_ticks)
    xml.unlink()
    return {"engine": "real Robocode 1.9.3.9", "robots": list(bots), "seed": seed, "round": round_index,
            "positions": positions, "units": "px, degrees (0 = north, clockwise), px/tick", "ticks": ticks}


class _StopTrace(Exception):
    pass


def parse_positions(text: str) -> list[tuple[float, float, float]]:
    """``"(x,y,h),(x,y,h)"`` -> [(x, y, h), ...] (Robocode's initialPositions syntax, without its '?':
    both engines must start from the same known spot)."""
    try:
        out = robocode_files.parse_positions(text)
    except robocode_files.RobocodeFileError:
        out = []
    if not out or any(v is None for p in out for v in p):
        raise EngineError(f"bad --positions {text!r}: write (x,y,heading),(x,y,heading) with numbers")
    return out


def _state(body) -> str:
    """Robocode's RobotState for a robozoo body: DEAD, HIT_WALL, HIT_ROBOT (this tick) or ACTIVE."""
    from robozoo.arena.events import HitRobotEvent, HitWallEvent
    if not body.alive:
        return "DEAD"
    if any(isinstance(e, HitWallEvent) for e in body.events):
        return "HIT_WALL"
    if any(isinstance(e, HitRobotEvent) for e in body.events):
        return "HIT_ROBOT"
    return "ACTIVE"


def robozoo_trace(bots: Sequence[str], seed: int, max_ticks: int, round_index: int = 0,
                  positions: list[tuple[float, float, float]] | None = None) -> dict:
    """The same per-tick snapshots as ``real_trace``, from robozoo's engine (turns 1..max_ticks)."""

    from robozoo.bots.battle import run_battle
    ticks: list[dict] = []

    def on_tick(arena) -> None:
        if arena.round_num != round_index:
            return
        robots = {b.name: {"x": b.x, "y": b.y, "heading": b.heading, "gun_heading": b.gun_heading,
                           "radar_heading": b.radar_heading, "velocity": b.velocity, "energy": b.energy,
                           "gun_heat": b.gun_heat, "state": _state(b)}
                  for b in arena.bodies}
        bullets = [{"owner": bl.owner.name, "power": bl.power, "x": bl.x, "y": bl.y, "active": bl.active}
                   for bl in arena.bullets]
        ticks.append({"round": round_index, "turn": arena.time, "robots": robots, "bullets": bullets})
        if len(ticks) >= max_ticks:
            raise _StopTrace

    try:
        run_battle(list(bots), rounds=round_index + 1, seed=seed, on_tick=on_tick, start_positions=positions)
    except _StopTrace:
        pass
    return {"engine": "robozoo", "robots": list(bots), "seed": seed, "round": round_index,
            "positions": positions, "units": "px, degrees (0 = north, clockwise), px/tick", "ticks": ticks}


TRACE_TOLERANCE = {"x": 0.01, "y": 0.01, "heading": 0.01, "gun_heading": 0.01, "radar_heading": 0.01,
                   "velocity": 0.001, "energy": 0.001, "gun_heat": 0.001}


def first_divergence(real: dict, rz: dict) -> dict | None:
    """The first turn and field where the two traces disagree beyond ``TRACE_TOLERANCE``."""
    rz_by_turn = {t["turn"]: t for t in rz["ticks"]}
    for t in real["ticks"]:
        z = rz_by_turn.get(t["turn"])
        if z is None:
            continue
        for name, r in t["robots"].items():
            zr = z["robots"].get(name)
            if zr is None:
                continue
            for state in ("DEAD", "HIT_WALL"):  # real states: ACTIVE, HIT_WALL, HIT_ROBOT, DEAD
                if (r["state"] == state) != (zr["state"] == state):
                    return {"turn": t["turn"], "robot": name, "field": "state", "real": r["state"],
                            "robozoo": zr["state"]}
            if r["state"] == "DEAD":  # a dead robot's snapshot keeps stale numbers (real: its last velocity)
                continue
            for field, tol in TRACE_TOLERANCE.items():
                a, b = r[field], zr[field]
                d = abs(a - b)
                if "heading" in field:
                    d = min(d, 360 - d)
                if d > tol:
                    return {"turn": t["turn"], "robot": name, "field": field, "real": a, "robozoo": b}
    return None


def replay_rounds(engine: RealEngine, workdir: Path, bots: Sequence[str], seed: int, rounds: int) -> list[dict]:
    """Replay every real round in robozoo from the same start; per round: ticks, survivors, divergence.

    Each real round is replayed as a one-round robozoo battle starting where the real round
    started, so per-battle state (Corners' corner) is not carried over from earlier rounds.
    """
    wd = prepare_workdir(engine, workdir / "replay")
    xml = real_battle.run(engine, wd, [SAMPLE_CLASSES[b] for b in bots], rounds, seed, tag="replay", record=True,
                          comment=COMMENT).record
    out = []
    from rich.progress import Progress
    with Progress(transient=True) as progress:
        task = progress.add_task("replaying rounds in robozoo", total=rounds)
        for rnd, ticks in iter_record_rounds(xml):
            first = ticks[0]["robots"]
            start = [(first[b]["x"], first[b]["y"], first[b]["heading"]) for b in bots]
            zoo = robozoo_trace(bots, seed, 100_000, 0, start)
            out.append({
                "round": rnd, "start": start,
                "real_ticks": ticks[-1]["turn"], "robozoo_ticks": zoo["ticks"][-1]["turn"] if zoo["ticks"] else 0,
                "real_survivors": [n for n, r in ticks[-1]["robots"].items() if r["state"] != "DEAD"],
                "robozoo_survivors": [n for n, r in zoo["ticks"][-1]["robots"].items() if r["state"] != "DEAD"]
                if zoo["ticks"] else [],
                "real_energy": {n: r["energy"] for n, r in ticks[-1]["robots"].items()},
                "robozoo_energy": {n: r["energy"] for n, r in zoo["ticks"][-1]["robots"].items()}
                if zoo["ticks"] else {},
                "first_divergence": (d := first_divergence({"ticks": ticks}, zoo)),
                # both engines' snapshots around the divergence, for reading
                "window": None if d is None else {
                    "real": [t for t in ticks if d["turn"] - 6 <= t["turn"] <= d["turn"] + 2],
                    "robozoo": [t for t in zoo["ticks"] if d["turn"] - 6 <= t["turn"] <= d["turn"] + 2]},
            })
            progress.advance(task)
    xml.unlink()
    return out


def render_replay(rows: list[dict]) -> str:
    """A plain-text table of ``replay_rounds`` output."""
    lines = ["round  real-ticks  robozoo-ticks  real-survivors      robozoo-survivors   first divergence"]
    for r in rows:
        d = r["first_divergence"]
        dv = "none" if d is None else (f"turn {d['turn']} {d['robot']}.{d['field']}: real {d['real']!r:.12} "
                                      f"robozoo {d['robozoo']!r:.12}")
        lines.append(f"{r['round']:>5}  {r['real_ticks']:>10}  {r['robozoo_ticks']:>13}  "
                     f"{','.join(r['real_survivors']) or '-':<18}  {','.join(r['robozoo_survivors']) or '-':<18}  {dv}")
    same = sum(r["first_divergence"] is None for r in rows)
    won = sum(r["real_survivors"] == r["robozoo_survivors"] for r in rows)
    lines.append(f"{same} of {len(rows)} rounds identical tick for tick; same survivors in {won}")
    return "\n".join(lines)


# ------------------------------------------------------------------------------------------------
# Real-engine speed (issue 2)
# ------------------------------------------------------------------------------------------------

def speed_figures(engine: RealEngine, workdir: Path, bots: Sequence[str], rounds_list: Sequence[int],
                  repeat: int, seed: int = 1) -> dict:
    """Whole-process wall time of real battles (no recording), plus the ticks they ran (recorded once)."""
    wd = prepare_workdir(engine, workdir / "speed")
    run_real_battle(engine, wd, bots, 1, seed, record_ticks=False)   # warm-up: robot database, CPU constant
    rows = []
    for rounds in rounds_list:
        runs = [run_real_battle(engine, wd, bots, rounds, seed, record_ticks=False) for _ in range(repeat)]
        walls, cpus = [r["wall_s"] for r in runs], [r["cpu_s"] for r in runs]
        per_round = run_real_battle(engine, wd, bots, rounds, seed, record_ticks=True)["ticks_per_round"]
        ticks = sum(per_round) - len(per_round)   # the record also counts turn 0 of each round
        rows.append({"rounds": rounds, "wall_s": walls, "median_s": statistics.median(walls),
                     "cpu_s": cpus, "median_cpu_s": statistics.median(cpus), "ticks": ticks})
    # wall(rounds) ~ start + per_tick * ticks: least squares over the configurations
    fit = {}
    for key in ("median_s", "median_cpu_s"):
        xs, ys = [r["ticks"] for r in rows], [r[key] for r in rows]
        if len(rows) >= 2:
            mx, my = _mean(xs), _mean(ys)
            slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
            fit[key] = (my - slope * mx, slope)
        else:
            fit[key] = (math.nan, math.nan)
    return {"bots": list(bots), "rows": rows, "fit": fit, "load": os.getloadavg()}


def render_speed(command: str, fig: dict) -> str:
    a, b = fig["bots"]
    out = ["# Real Robocode 1.9.3.9: speed of a headless battle", "", f"Produced by: `{command}`", "",
           f"{a} vs {b} (`{SAMPLE_CLASSES[a]}`, `{SAMPLE_CLASSES[b]}`), 800x600, `-tps 10000 -nodisplay -nosound`, one JVM per battle "
           "(OpenJDK 17), no recording. Wall = whole process (JVM start, engine start, robot loading, battle, "
           "results file). Ticks counted in a separate run of the same battle with `-recordXML`. "
           "Machine: 2 shared CPU cores.", "",
           f"Load average at the end: {', '.join(f'{x:.1f}' for x in fig['load'])} (other work shared the cores; "
           "CPU seconds = user + sys of the Java process, less sensitive to that than wall time).", "",
           "| rounds | wall s (each run) | median wall s | median CPU s | ticks | ticks/round "
           "| ticks/s (wall, incl. start) |",
           "|---|---|---|---|---|---|---|"]
    for r in fig["rows"]:
        out.append(f"| {r['rounds']} | {', '.join(f'{w:.2f}' for w in r['wall_s'])} | {r['median_s']:.2f} "
                   f"| {r['median_cpu_s']:.2f} | {r['ticks']} | {r['ticks'] / r['rounds']:.0f} "
                   f"| {r['ticks'] / r['median_s']:.0f} |")
    for key, what in (("median_s", "wall"), ("median_cpu_s", "CPU")):
        start, slope = fig["fit"][key]
        if not math.isnan(slope) and slope > 0:
            out += ["", f"Linear fit of {what} time = start + ticks / rate: start (JVM + engine + robot loading) "
                        f"≈ **{start:.2f} s**, battle rate ≈ **{1 / slope:.0f} ticks/s** (both robots' code included)."]
    return "\n".join(out) + "\n"


# ------------------------------------------------------------------------------------------------
# CLI
# ------------------------------------------------------------------------------------------------

def _bot_list(text: str) -> list[str]:
    bots = [b.strip() for b in text.split(",") if b.strip()]
    unknown = [b for b in bots if b not in SAMPLE_CLASSES]
    if unknown:
        raise EngineError(f"unknown bot(s) {', '.join(unknown)}: choose from {', '.join(SAMPLE_CLASSES)}")
    return bots


def _pairs(text: str | None, bots: list[str]) -> list[tuple[str, str]]:
    if not text or text == "all":
        return list(itertools.combinations(bots, 2))
    out = []
    for p in text.split(","):
        ab = _bot_list(p.replace(":", ","))
        if len(ab) != 2:
            raise EngineError(f"bad pair {p!r}: write pairs as a:b,c:d (e.g. corners:walls)")
        out.append((ab[0], ab[1]))
    return out


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m tools.fidelity", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--pairs", default="all", help="'all' (every pair of --bots) or a:b,c:d")
    p.add_argument("--bots", default=",".join(PAIR_BOTS), help="bots whose pairs 'all' means")
    p.add_argument("--rounds", type=int, default=DEFAULT.rounds)
    p.add_argument("--seeds", default="1,2", help="seeds (-DRANDOMSEED in Robocode, seed= in robozoo)")
    p.add_argument("--melee", default=",".join(MELEE_BOTS), help="bots of the melee battle ('' = no melee)")
    p.add_argument("--real-only", action="store_true", help="only run/cache real battles; no robozoo, no report")
    p.add_argument("--robozoo-only", action="store_true", help="never start Java; use the cached real results")
    p.add_argument("--refresh", action="store_true", help="re-run real battles even if cached")
    p.add_argument("--no-ticks", action="store_true", help="skip -recordXML (no ticks/round; faster)")
    p.add_argument("--jobs", type=int, default=1, help="real-engine JVMs at once")
    p.add_argument("--flag", type=float, default=0.10, help="flag pairs whose share differs by more")
    p.add_argument("--cache", type=Path, default=DEFAULT_CACHE)
    p.add_argument("--report", type=Path, default=DEFAULT_REPORT)
    p.add_argument("--workdir", type=Path, default=DEFAULT_WORKDIR, help="Robocode working dirs live here")
    p.add_argument("--robocode-jar", default=None)
    p.add_argument("--java", default=None)
    p.add_argument("--install", action="store_true", help="apt-get install robocode if it is missing")
    g = p.add_argument_group("trace (per-tick real-engine snapshots as JSON)")
    g.add_argument("--trace", metavar="A,B", help="trace this battle instead of the comparison")
    g.add_argument("--seed", type=int, default=1, help="seed of the traced battle")
    g.add_argument("--trace-ticks", type=int, default=100)
    g.add_argument("--trace-round", type=int, default=0, help="0-based round to trace")
    g.add_argument("--positions", default=None,
                   help="fixed start '(x,y,heading),(x,y,heading)' (degrees; same every round)")
    g.add_argument("--replay", metavar="A,B", help="replay each real round of A vs B (--seed, --rounds) in "
                   "robozoo from the same start and list the rounds that differ")
    g.add_argument("--trace-engine", choices=("real", "robozoo", "both"), default="real",
                   help="both: robozoo starts where the real engine started; reports the first divergence")
    g.add_argument("--out", type=Path, default=None, help="trace JSON file (default stdout)")
    g = p.add_argument_group("speed (real-engine timings)")
    g.add_argument("--speed", action="store_true", help="time real battles and write --speed-report")
    g.add_argument("--speed-bots", default="corners,walls")
    g.add_argument("--speed-rounds", default="1,35,100")
    g.add_argument("--repeat", type=int, default=3)
    g.add_argument("--speed-report", type=Path, default=DEFAULT_SPEED_REPORT)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    args = build_parser().parse_args(argv)
    command = "python -m tools.fidelity" + ("" if not argv else " " + shlex.join(argv))
    try:
        if args.trace:
            bots = _bot_list(args.trace)
            fixed = parse_positions(args.positions) if args.positions else None
            trace: dict = {}
            if args.trace_engine in ("real", "both"):
                engine = find_engine(args.robocode_jar, args.java, args.install)
                trace = real_trace(engine, args.workdir, bots, args.seed, args.trace_ticks, args.trace_round,
                                   args.positions)
            if args.trace_engine in ("robozoo", "both"):
                if fixed is None and trace.get("ticks"):  # start robozoo where the real engine started
                    first = trace["ticks"][0]["robots"]
                    fixed = [(first[b]["x"], first[b]["y"], first[b]["heading"]) for b in bots]
                zoo = robozoo_trace(bots, args.seed, args.trace_ticks, args.trace_round, fixed)
                trace = zoo if not trace else {"real": trace, "robozoo": zoo,
                                               "first_divergence": first_divergence(trace, zoo)}
            text = json.dumps(trace, indent=1)
            if "first_divergence" in trace:
                print(f"first divergence: {trace['first_divergence']}", file=sys.stderr)
            if args.out:
                args.out.write_text(text + "\n")
                print(f"wrote {args.out}", file=sys.stderr)
            else:
                print(text)
            return 0
        if args.replay:
            bots = _bot_list(args.replay)
            engine = find_engine(args.robocode_jar, args.java, args.install)
            rows = replay_rounds(engine, args.workdir, bots, args.seed, args.rounds)
            print(render_replay(rows))
            if args.out:
                args.out.write_text(json.dumps(rows, indent=1) + "\n")
            return 0
        if args.speed:
            engine = find_engine(args.robocode_jar, args.java, args.install)
            bots = _bot_list(args.speed_bots)
            fig = speed_figures(engine, args.workdir, bots, [int(r) for r in args.speed_rounds.split(",")],
                                args.repeat)
            args.speed_report.write_text(render_speed(command, fig))
            print(f"wrote {args.speed_report}", file=sys.stderr)
            return 0
        if args.real_only and args.robozoo_only:
            raise EngineError("--real-only and --robozoo-only exclude each other: pick one")
        seeds = [int(s) for s in args.seeds.split(",") if s.strip()]
        pairs = _pairs(args.pairs, _bot_list(args.bots))
        melee = tuple(_bot_list(args.melee)) if args.melee.strip() else None
        battles = [((a, b), args.rounds, s) for a, b in pairs for s in seeds]
        if melee:
            battles += [(melee, args.rounds, s) for s in seeds]
        cache = load_cache(args.cache)
        if not args.robozoo_only:
            engine = find_engine(args.robocode_jar, args.java, args.install)
            fill_real_cache(engine, args.workdir, cache, args.cache, battles, args.jobs, args.refresh,
                            record_ticks=not args.no_ticks)
        if args.real_only:
            print(f"real-engine results cached in {args.cache}", file=sys.stderr)
            return 0
        rz = run_robozoo_all([b for b in battles if cache_key(*b) in cache["battles"]])
        args.report.write_text(render_report(command, pairs, melee, args.rounds, seeds, cache, rz, args.flag))
        print(f"wrote {args.report}", file=sys.stderr)
        return 0
    except EngineError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
