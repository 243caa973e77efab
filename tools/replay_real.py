"""Real Robocode battles in robozoo's replay viewer, alone or beside robozoo from the same start.

A real ``-recordXML`` record (or a committed golden trace, ``tests/golden/``) becomes an ordinary
replay (``robozoo.arena.replay.Replay.from_snapshots``), so ``tournament replay --file``, the GIF/MP4
exports and the web page show it like any robozoo battle. ``--side-by-side`` plays the same round
in robozoo from the real round's start positions (as ``tools.fidelity --trace`` does) and shows
both, with the fidelity tool's first divergence (``tools.fidelity.first_divergence``) as a note
and a button on the page::

    python -m tools.replay_real --run corners,walls --seed 1 --side-by-side --html cw.html   # needs Java + robocode
    python -m tools.replay_real --xml record.xml --out real.rzr                               # any -recordXML file
    python -m tools.replay_real --golden corners-walls --side-by-side --html cw.html --gif cw.gif

The XML is read by ``tools.golden.read_record`` (robots with their score components, bullets);
the real engine is run by ``robozoo.tournament.robocode`` (``engine.find_engine``, ``battle.run``).
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Sequence

from robozoo.arena.replay import Recorder, Replay
from robozoo.tournament.robocode import battle as real_battle
from robozoo.tournament.robocode.engine import EngineError, find_engine, prepare_workdir
from robozoo.tournament.robocode.robots import SAMPLE_CLASSES
from tools import fidelity as fd
from tools import golden

REAL = "real Robocode 1.9.3.9"


def _real_rounds(rounds: list[dict]) -> list[tuple[int, list[dict]]]:
    """golden/read_record rounds -> (round, snapshots from turn 0) in radians, as recorded."""
    out = []
    for r in rounds:
        ticks = list(r["ticks"])
        if r.get("start") and (not ticks or ticks[0]["turn"] == 1):
            ticks = [{"turn": 0, "robots": r["start"], "bullets": []}] + ticks
        for j in range(1, len(ticks)):          # a replay's turns are consecutive: stop at a gap
            if ticks[j]["turn"] != ticks[j - 1]["turn"] + 1:
                ticks = ticks[:j]
                break
        out.append((r["round"], ticks))
    return out


def from_record_rounds(names: Sequence[str], width: int, height: int, rounds: list[dict], meta: dict) -> Replay:
    return Replay.from_snapshots(names, width, height, _real_rounds(rounds), meta=meta, radians=True)


def load_xml(path: str | Path, width: int = 800, height: int = 600) -> Replay:
    """A real ``-recordXML`` file as a replay (every round, every turn from 0)."""
    rounds = golden.read_record(Path(path), lambda r, t: True)
    if not rounds or not rounds[0]["ticks"]:
        raise EngineError(f"{path} holds no recorded turns")
    names = list((rounds[0].get("start") or rounds[0]["ticks"][0]["robots"]).keys())
    return from_record_rounds(names, width, height, rounds, {"engine": REAL, "title": REAL,
                                                              "rounds_total": len(rounds)})


def load_golden(name_or_path: str) -> tuple[Replay, dict]:
    """A committed golden trace as a replay, and the trace itself."""
    p = Path(name_or_path)
    if not p.exists():
        p = golden.GOLDEN_DIR / f"{name_or_path}.json.gz"
    if not p.exists():
        raise EngineError(f"no golden trace {name_or_path!r} (in {golden.GOLDEN_DIR}: "
                               f"{', '.join(t.name.split('.')[0] for t in golden.traces())})")
    doc = golden.load(p)
    rp = from_record_rounds(doc["bots"], doc["width"], doc["height"], doc["rounds_recorded"],
                            {"engine": REAL, "title": f"{REAL} (golden)", "rounds_total": doc["rounds"],
                             "seed": doc["seed"]})
    return rp, doc


def run_real(bots: Sequence[str], seed: int, rounds: int = 1, positions: str | None = None,
             workdir: Path | None = None) -> Path:
    """Play a battle in the real engine with ``-recordXML``; returns the record's path."""
    engine = find_engine()
    wd = prepare_workdir(engine, workdir or fd.DEFAULT_WORKDIR / "replay")
    return real_battle.run(engine, wd, [SAMPLE_CLASSES[b] for b in bots], rounds, seed, tag="viewer",
                           positions=positions, record=True,
                           comment="Battle Properties (written by tools.replay_real)").record


def _degrees(ticks: list[dict]) -> dict:
    """Snapshots in radians (golden) -> the degree traces ``fidelity.first_divergence`` reads."""
    out = []
    for t in ticks:
        robots = {n: {**r, **{k: math.degrees(r[k]) for k in ("heading", "gun_heading", "radar_heading")}}
                  for n, r in t["robots"].items()}
        out.append({"turn": t["turn"], "robots": robots})
    return {"ticks": out}


def robozoo_beside(real: Replay, bots: Sequence[str], seed: int, round_pos: int = 0) -> tuple[Replay, dict | None]:
    """Robozoo playing the ``round_pos``-th stored real round from its start (turn 0 positions);
    returns the replay and the first divergence (``fidelity.first_divergence``) against ``real``."""
    from robozoo.bots.battle import run_battle
    r = real.rounds[round_pos]
    if r["first_turn"] != 0:
        raise EngineError("the real record has no turn 0 (start positions) for that round")
    g0 = r["start"]
    start = [(float(real.robots[g0, i, 0]), float(real.robots[g0, i, 1]), float(real.robots[g0, i, 2]))
             for i in range(len(real.names))]
    rec = Recorder({"engine": "robozoo", "title": "robozoo, same start", "rounds_total": 1})
    run_battle(list(bots), rounds=1, seed=seed, width=real.width, height=real.height, on_tick=rec,
               start_positions=start)
    zoo = rec.replay()
    return zoo, start


def divergence(real_ticks: list[dict], bots: Sequence[str], seed: int, start, width: int, height: int) -> dict | None:
    zoo = fd.robozoo_trace(list(bots), seed, 100_000, 0, start)
    return fd.first_divergence(_degrees(real_ticks), zoo)


def side_by_side(real: Replay, real_rounds: list[dict], bots: Sequence[str], seed: int,
                 round_pos: int = 0) -> tuple[Replay, Replay]:
    """(real round alone, robozoo from its start) with the divergence in the robozoo replay's meta."""
    zoo, start = robozoo_beside(real, bots, seed, round_pos)
    d = divergence(real_rounds[round_pos]["ticks"], bots, seed, start, real.width, real.height)
    r = real.rounds[round_pos]
    one = Replay(names=real.names, width=real.width, height=real.height,
                 rounds=[{**r, "start": 0}], robots=real.robots[r["start"]:r["start"] + r["ticks"]],
                 flags=real.flags[r["start"]:r["start"] + r["ticks"]],
                 bullet_start=real.bullet_start[r["start"]:r["start"] + r["ticks"] + 1] - real.bullet_start[r["start"]],
                 bullets=real.bullets[real.bullet_start[r["start"]]:real.bullet_start[r["start"] + r["ticks"]]],
                 events=real.events[:0], meta={**real.meta, "rounds_total": 1})
    if d is None:
        text = "robozoo and real Robocode agree on every recorded tick (within tools.fidelity's tolerances)"
    else:
        text = (f"first divergence: turn {d['turn']}, {d['robot']}'s {d['field']}: real {d['real']}, "
                f"robozoo {d['robozoo']}")
    zoo.meta["divergence"] = {"round_pos": 0, "turn": d["turn"] if d else 0, "text": text, **(d or {})}
    return one, zoo


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m tools.replay_real", description=__doc__.split("\n\n")[0])
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--xml", help="a real Robocode -recordXML file")
    src.add_argument("--golden", help="a golden trace (name in tests/golden/ or a path)")
    src.add_argument("--run", metavar="A,B", help="play these sample bots in the real engine (needs Java + robocode)")
    p.add_argument("--bots", help="the robozoo bots of --xml's robots, in order (default: their names)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--rounds", type=int, default=1)
    p.add_argument("--positions", help='start positions "(x,y,heading),(x,y,heading)" for --run')
    p.add_argument("--round", type=int, default=1, help="with --side-by-side: the round to compare (1-based)")
    p.add_argument("--side-by-side", action="store_true", help="robozoo beside it, from the same start")
    p.add_argument("--out", help="write the real replay file (.rzr); --side-by-side also writes OUT.robozoo.rzr")
    p.add_argument("--html", help="write the viewer page")
    p.add_argument("--gif", help="write a GIF")
    p.add_argument("--mp4", help="write an MP4")
    p.add_argument("--every", type=int, default=2)
    p.add_argument("--max-frames", type=int, default=None)
    p.add_argument("--scale", type=float, default=0.5)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    from robozoo.arena import replay_html, replay_video
    a = build_parser().parse_args(argv)
    try:
        if a.golden:
            real, doc = load_golden(a.golden)
            rounds, bots, seed = doc["rounds_recorded"], list(doc["bots"]), doc["seed"] if a.seed == 1 else a.seed
        else:
            xml = Path(a.xml) if a.xml else run_real(fd._bot_list(a.run), a.seed, a.rounds, a.positions)
            rounds = golden.read_record(xml, lambda r, t: True)
            real = load_xml(xml)
            bots = fd._bot_list(a.bots) if a.bots else (fd._bot_list(a.run) if a.run else list(real.names))
            seed = a.seed
            if a.run:
                xml.unlink()
        replays, titles = [real], [real.meta.get("title", REAL)]
        if a.side_by_side:
            one, zoo = side_by_side(real, rounds, bots, seed, a.round - 1)
            replays, titles = [one, zoo], [REAL, "robozoo, same start"]
            print(zoo.meta["divergence"]["text"])
        if a.out:
            replays[0].save(a.out)
            if len(replays) > 1:
                replays[1].save(Path(a.out).with_suffix(".robozoo.rzr"))
        ticks = replay_video.pick_ticks(replays[0], None, a.every, a.max_frames)
        for path, writer in ((a.gif, replay_video.write_gif), (a.mp4, replay_video.write_mp4)):
            if path:
                n = writer(path, replay_video.frames_side_by_side(replays, ticks, titles, scale=a.scale),
                           fps=30.0 / a.every)
                print(f"wrote {path} ({n} frames)")
        if a.html:
            d = replays[-1].meta.get("divergence")
            replay_html.write_html(a.html, replays, titles=titles, note=d["text"] if d else None,
                                   jump={"round": 0, "turn": d["turn"]} if d and d.get("field") else None)
            print(f"wrote {a.html}")
    except EngineError as exc:
        print(f"replay_real: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
