"""Golden traces: short real-Robocode ``-recordXML`` excerpts that robozoo must replay tick for tick.

Recording needs Java and Debian's ``robocode`` (run and read by ``robozoo.tournament.robocode``:
``engine.find_engine``, ``battle.run``, ``battle.read_turn``); replaying needs neither, so the committed traces in ``tests/golden/`` run in CI (``tests/test_golden.py``).

A trace is a gzip'd JSON document::

    {"name", "quirk", "bots", "positions", "rounds", "seed", "width", "height", "engine",
     "rounds_recorded": [{"round": 0, "ticks_total": 326,
                          "ticks": [{"turn": 1, "robots": {...}, "bullets": [...]}, ...]}]}

Every round starts at ``positions`` (Robocode's ``initialPositions``), so robozoo starts there too
(``run_battle(..., start_positions=...)``). Each tick holds every robot's x, y, headings (radians,
as the engine keeps them), velocity, energy, gun heat, state and round score components, and
every bullet in flight. ``compare`` lists every field that differs beyond ``TOLERANCE``.

    python -m tools.golden record NAME --bots tracker,sittingduck --positions "(200,200,0),(500,450,90)" \\
        --quirk "..." [--rounds 1] [--ticks 400] [--from-tick 0]
    python -m tools.golden check [NAME ...]       # replay committed traces, print the first differences
"""
from __future__ import annotations

import argparse
import gzip
import json
import math
import sys
from pathlib import Path
from typing import Callable, Sequence

from robozoo.arena.settings import DEFAULT, parse_field
from robozoo.tournament import robocode_files
from robozoo.tournament.robocode import battle as real_battle
from robozoo.tournament.robocode.robots import robozoo_name

ROOT = Path(__file__).absolute().parent.parent
GOLDEN_DIR = ROOT / "tests" / "golden"

# absolute tolerances: the engines do the same double arithmetic, so agreement is to the last bits
TOLERANCE = {"x": 1e-6, "y": 1e-6, "heading": 1e-9, "gun_heading": 1e-9, "radar_heading": 1e-9,
             "velocity": 1e-9, "energy": 1e-6, "gun_heat": 1e-9}
SCORE_TOLERANCE = 1e-6
LIVE_BULLETS = ("FIRED", "MOVING")
ORDER_SEEDS = (2, 3, 4, 5, 6)


# ------------------------------------------------------------------------------------------------
# Reading a real record
# ------------------------------------------------------------------------------------------------

def _snapshot(el, name_of) -> dict:
    """A ``<turn>`` as a trace stores it: robots as recorded (radians, score components), bullets in flight."""
    t = real_battle.read_turn(el, name_of)
    bullets = [{k: b[k] for k in ("owner", "power", "x", "y")} for b in t["bullets"] if b["state"] in LIVE_BULLETS]
    return {"turn": t["turn"], "robots": t["robots"], "bullets": bullets}


def read_record(xml_path: Path, keep, name_of: Callable[[str], str] = robozoo_name) -> list[dict]:
    """Rounds of a ``-recordXML`` file; ``keep(round, turn)`` picks the ticks stored (turn 0 is dropped);
    ``name_of`` maps Robocode's robot names to the trace's (default: the sample bots' robozoo names)."""
    rounds: dict[int, dict] = {}
    for el in real_battle.iter_turns(xml_path):
        rnd, turn = int(el.get("round")), int(el.get("turn"))
        entry = rounds.setdefault(rnd, {"round": rnd, "ticks_total": 0, "start": None, "ticks": []})
        entry["ticks_total"] = max(entry["ticks_total"], turn)
        if turn == 0:
            entry["start"] = _snapshot(el, name_of)["robots"]
        elif keep(rnd, turn):
            entry["ticks"].append(_snapshot(el, name_of))
    return [rounds[k] for k in sorted(rounds)]


def record(name: str, bots: Sequence[str], positions: str, quirk: str, rounds: int = 1, seed: int = 1,
           ticks: int = 200, from_tick: int = 0, rounds_kept: Sequence[int] | None = None,
           width: int = DEFAULT.width, height: int = DEFAULT.height, workdir: Path | None = None,
           out_dir: Path = GOLDEN_DIR,
           stride: int = 1) -> Path:
    """Run a short real battle with ``-recordXML`` and store ticks ``from_tick+1 .. from_tick+ticks``.

    ``stride`` keeps only every n-th tick (and the last) of every round but the last one: robozoo
    still plays those rounds in full, the trace only checks them more sparsely.
    """
    from robozoo.tournament.robocode.engine import find_engine, prepare_workdir
    from robozoo.tournament.robocode.robots import SAMPLE_CLASSES
    from tools import fidelity as fd
    engine = find_engine()
    wd = prepare_workdir(engine, workdir or fd.DEFAULT_WORKDIR / "golden")
    run = real_battle.run(engine, wd, [SAMPLE_CLASSES[b] for b in bots], rounds, seed, tag=name, width=width,
                          height=height, positions=positions, record=True, timeout_s=600,
                          comment="Battle Properties (written by tools.golden)")
    kept = set(range(rounds)) if rounds_kept is None else set(rounds_kept)
    recorded = read_record(run.record, lambda r, t: r in kept and from_tick < t <= from_tick + ticks)
    run.record.unlink()
    for rec in recorded[:-1]:
        if stride > 1 and rec["ticks"]:
            last = rec["ticks"][-1]
            rec["ticks"] = [t for t in rec["ticks"] if t["turn"] % stride == 0 and t is not last] + [last]
    doc = {"name": name, "quirk": quirk, "bots": list(bots), "positions": fd.parse_positions(positions),
           "rounds": rounds, "seed": seed, "width": width, "height": height,
           "engine": "Robocode 1.9.3.9 (Debian package robocode), OpenJDK 17, -recordXML",
           "results": run.results_text,
           "rounds_recorded": recorded}
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / f"{name}.json.gz"
    with gzip.open(path, "wt", encoding="utf-8", compresslevel=9) as f:
        json.dump(doc, f, separators=(",", ":"))
    return path


def load(path: Path) -> dict:
    with gzip.open(path, "rt", encoding="utf-8") as f:
        return json.load(f)


def traces(directory: Path = GOLDEN_DIR) -> list[Path]:
    return sorted(directory.glob("*.json.gz"))


# ------------------------------------------------------------------------------------------------
# Replaying in robozoo
# ------------------------------------------------------------------------------------------------

def _state(body) -> str:
    from robozoo.arena.events import HitWallEvent
    if not body.alive:
        return "DEAD"
    return "HIT_WALL" if any(isinstance(e, HitWallEvent) for e in body.events) else "ACTIVE"


def replay(doc: dict, seed: int | None = None) -> dict[int, dict[int, dict]]:
    """Play the trace's battle in robozoo from the same start: {round: {turn: snapshot}} for the stored turns.

    ``seed`` (default: the trace's) only changes robozoo's random processing order of robots and
    bullets; a good trace does not depend on it (``record`` checks a few).
    """
    from robozoo.bots.battle import run_battle
    wanted = {r["round"]: {t["turn"] for t in r["ticks"]} for r in doc["rounds_recorded"]}
    last_round = max(wanted)
    out: dict[int, dict[int, dict]] = {r: {} for r in wanted}

    class _Done(Exception):
        pass

    def on_tick(arena) -> None:
        rnd = arena.round_num
        if arena.time in wanted.get(rnd, ()):
            out[rnd][arena.time] = {
                "robots": {b.name: {"x": b.x, "y": b.y, "heading": b.heading_rad, "gun_heading": b.gun_heading_rad,
                                    "radar_heading": b.radar_heading_rad, "velocity": b.velocity,
                                    "energy": b.energy, "gun_heat": b.gun_heat, "state": _state(b),
                                    "score": {f: getattr(b.score, f) for f in real_battle.RECORD_SCORES.values()}}
                           for b in arena.bodies},
                "bullets": [{"owner": bl.owner.name, "power": bl.power, "x": bl.x, "y": bl.y}
                            for bl in arena.bullets if bl.active]}
            if rnd == last_round and len(out[rnd]) == len(wanted[rnd]):
                raise _Done

    positions = [tuple(p) for p in doc["positions"]]
    try:
        run_battle(list(doc["bots"]), rounds=doc["rounds"], seed=doc["seed"] if seed is None else seed,
                   width=doc["width"],
                   height=doc["height"], on_tick=on_tick, start_positions=positions)
    except _Done:
        pass
    return out


def complete(doc: dict) -> bool:
    """Every round of the battle is stored to its last tick (so the whole battle was checked)."""
    recs = doc["rounds_recorded"]
    return (len(recs) == doc["rounds"] and all(r["ticks"] and r["ticks"][-1]["turn"] == r["ticks_total"]
                                               for r in recs))


def compare_results(doc: dict) -> list[str]:
    """The real ``-results`` file against robozoo's battle results, as Robocode prints them
    (integers); only for ``complete`` traces."""
    from robozoo.bots.battle import run_battle
    res = run_battle(list(doc["bots"]), rounds=doc["rounds"], seed=doc["seed"], width=doc["width"],
                     height=doc["height"], start_positions=[tuple(p) for p in doc["positions"]])
    totals = res.totals
    diffs = []
    for row in robocode_files.parse_results(doc["results"]):
        name = robozoo_name(row["name"])
        s = totals[name]
        for key in robocode_files.SCORE_KEYS + ("total",):
            mine = getattr(s, key)
            mine = mine if key in ("firsts", "seconds", "thirds") else robocode_files.rounded(mine)
            if mine != row[key]:
                diffs.append(f"results {name}.{key}: real {row[key]} robozoo {mine}")
    return diffs


def _angle_diff(a: float, b: float) -> float:
    d = abs(a - b) % (2 * math.pi)
    return min(d, 2 * math.pi - d)


def compare(doc: dict, zoo: dict[int, dict[int, dict]] | None = None, limit: int = 10) -> list[str]:
    """The first ``limit`` differences between the trace and robozoo's replay (empty: tick-exact)."""
    zoo = replay(doc) if zoo is None else zoo
    diffs: list[str] = []
    for rec in doc["rounds_recorded"]:
        rnd = rec["round"]
        for t in rec["ticks"]:
            where = f"round {rnd} turn {t['turn']}"
            z = zoo.get(rnd, {}).get(t["turn"])
            if z is None:
                diffs.append(f"{where}: robozoo's round ended before this turn")
                return diffs[:limit]
            for name, r in t["robots"].items():
                zr = z["robots"][name]
                if (r["state"] == "DEAD") != (zr["state"] == "DEAD") or (
                        (r["state"] == "HIT_WALL") != (zr["state"] == "HIT_WALL")):
                    diffs.append(f"{where} {name}.state: real {r['state']} robozoo {zr['state']}")
                if r["state"] == "DEAD":
                    continue   # a dead robot's snapshot keeps stale numbers
                for field, tol in TOLERANCE.items():
                    a, b = r[field], zr[field]
                    d = _angle_diff(a, b) if "heading" in field else abs(a - b)
                    if not d <= tol:
                        diffs.append(f"{where} {name}.{field}: real {a!r} robozoo {b!r}")
                for field, a in r["score"].items():
                    b = zr["score"][field]
                    if not abs(a - b) <= SCORE_TOLERANCE:
                        diffs.append(f"{where} {name}.score.{field}: real {a!r} robozoo {b!r}")
            key = lambda bl: (bl["owner"], round(bl["x"], 3), round(bl["y"], 3))  # noqa: E731 (ulps apart: same order)
            real_b, zoo_b = sorted(t["bullets"], key=key), sorted(z["bullets"], key=key)
            if len(real_b) != len(zoo_b):
                diffs.append(f"{where}: {len(real_b)} bullets in flight in real, {len(zoo_b)} in robozoo")
            else:
                for a, b in zip(real_b, zoo_b):
                    if (a["owner"] != b["owner"] or abs(a["power"] - b["power"]) > 1e-9
                            or abs(a["x"] - b["x"]) > TOLERANCE["x"] or abs(a["y"] - b["y"]) > TOLERANCE["y"]):
                        diffs.append(f"{where}: bullet real {a} robozoo {b}")
                        break
            if len(diffs) >= limit:
                return diffs[:limit]
    return diffs


# ------------------------------------------------------------------------------------------------
# CLI
# ------------------------------------------------------------------------------------------------

def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.golden", description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("record", help="record a trace from the real engine (needs Java and robocode)")
    r.add_argument("name")
    r.add_argument("--bots", required=True)
    r.add_argument("--positions", required=True, help="(x,y,heading),(x,y,heading): every round starts there")
    r.add_argument("--quirk", required=True, help="what the trace pins (stored in the file)")
    r.add_argument("--rounds", type=int, default=1)
    r.add_argument("--keep-rounds", default=None, help="rounds stored, e.g. 1 (default: all)")
    r.add_argument("--seed", type=int, default=1)
    r.add_argument("--ticks", type=int, default=200)
    r.add_argument("--from-tick", type=int, default=0)
    r.add_argument("--stride", type=int, default=1, help="store every n-th tick of all rounds but the last")
    r.add_argument("--field", default=DEFAULT.field)
    r.add_argument("--dir", type=Path, default=GOLDEN_DIR, help="where the trace is written")
    c = sub.add_parser("check", help="replay committed traces in robozoo and list differences")
    c.add_argument("names", nargs="*")
    c.add_argument("--dir", type=Path, default=GOLDEN_DIR)
    args = p.parse_args(argv)
    if args.cmd == "record":
        w, h = parse_field(args.field)
        kept = [int(v) for v in args.keep_rounds.split(",")] if args.keep_rounds else None
        path = record(args.name, [b.strip() for b in args.bots.split(",")], args.positions, args.quirk,
                      args.rounds, args.seed, args.ticks, args.from_tick, kept, w, h, out_dir=args.dir, stride=args.stride)
        doc = load(path)
        print(f"wrote {path} ({path.stat().st_size} bytes); rounds: "
              + ", ".join(f"{r['round']}: {r['ticks_total']} ticks" for r in doc["rounds_recorded"]))
        diffs = compare(doc)
        print("robozoo replays it tick for tick" if not diffs else "robozoo differs:\n  " + "\n  ".join(diffs))
        if not diffs:   # the robots' processing order is random in both engines: a trace must not hang on it
            sensitive = [s for s in ORDER_SEEDS if compare(doc, replay(doc, s), 1)]
            print("independent of the processing order (robozoo seeds " + ", ".join(map(str, ORDER_SEEDS)) + ")"
                  if not sensitive else f"ORDER-SENSITIVE: differs with robozoo seeds {sensitive}")
        return 0
    status = 0
    for path in traces(args.dir):
        name = path.name[:-len(".json.gz")]
        if args.names and name not in args.names:
            continue
        diffs = compare(load(path))
        status |= bool(diffs)
        print(f"{name}: " + ("ok" if not diffs else "DIFFERS\n  " + "\n  ".join(diffs)))
    return status


if __name__ == "__main__":
    sys.exit(main())
