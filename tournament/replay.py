"""``tournament replay`` (stored replays to GIF, MP4, a web page) and ``tournament watch`` (a battle
drawn while it runs).

``tournament run ... --record`` stores every battle's replay (``robozoo.arena.replay``) in the tournament
database, table ``replays``, keyed by tournament id and battle index; a battle is named
``TOURNAMENT:INDEX`` (an id prefix will do, ``INDEX`` alone is a battle of the latest tournament
with replays; none: the latest recorded battle). ``--dqn`` replays the battle again with the DQN
robot logging its decisions and draws its 80x80 input frames and Q-values beside the arena (the
rerun is checked against the recording, tick by tick).
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from robozoo.arena.replay import ALIVE, ROBOT_FIELDS, Recorder, Replay, ReplayError


class ReplayUsageError(Exception):
    """Bad input for replay/watch; the message is one line."""


# -- the store ------------------------------------------------------------------------------------
def recorded(store, tid: str) -> set[int]:
    """Indices of the battles of tournament ``tid`` that have a stored replay."""
    return {r[0] for r in store.db.execute("SELECT idx FROM replays WHERE tournament = ?", (tid,))}


def list_replays(store) -> list[dict]:
    """Every stored replay, newest first: id, labels, seed, size."""
    out = []
    rows = store.db.execute("SELECT r.tournament, r.idx, r.created, length(r.data), b.spec FROM replays r "
                            "LEFT JOIN battles b ON b.tournament = r.tournament AND b.idx = r.idx "
                            "ORDER BY r.created DESC, r.idx DESC").fetchall()
    for tid, idx, created, size, spec in rows:
        s = json.loads(spec) if spec else {}
        out.append({"id": f"{tid[:8]}:{idx}", "tournament": tid, "index": idx, "labels": s.get("labels", []),
                    "seed": s.get("seed"), "bytes": size, "created": created})
    return out


def find(store, battle: str | None) -> tuple[str, int, bytes]:
    """(tournament id, battle index, replay file) of ``battle`` (see the module docstring)."""
    if battle is None:
        row = store.db.execute("SELECT tournament, idx, data FROM replays ORDER BY created DESC, idx DESC "
                               "LIMIT 1").fetchone()
        if row is None:
            raise ReplayUsageError(f"{store.path} holds no replays: run `tournament run ... --record "
                                   f"--db {store.path}` first")
        return row[0], int(row[1]), bytes(row[2])
    tid, _, idx = battle.strip().rpartition(":")
    try:
        index = int(idx)
    except ValueError:
        tid, index = battle.strip(), None
    if not tid:
        row = store.db.execute("SELECT tournament FROM replays ORDER BY created DESC LIMIT 1").fetchone()
        if row is None:
            raise ReplayUsageError(f"{store.path} holds no replays: run `tournament run ... --record` first")
        tid = row[0]
    rows = store.db.execute("SELECT tournament, idx, data FROM replays WHERE (tournament = ? OR tournament LIKE ?)"
                            + (" AND idx = ?" if index is not None else "") + " ORDER BY idx",
                            (tid, tid + "%") + ((index,) if index is not None else ())).fetchall()
    if not rows:
        raise ReplayUsageError(f"no replay of battle '{battle}' in {store.path} (`tournament replay --list` "
                               f"shows the recorded ones)")
    if len({r[0] for r in rows}) > 1:
        raise ReplayUsageError(f"'{tid}' matches more than one tournament; give more of its id")
    return rows[0][0], int(rows[0][1]), bytes(rows[0][2])


def battle_setup(store, tid: str, index: int) -> tuple[dict, dict]:
    """(the battle's spec, the ``run_battle`` keyword arguments of its tournament)."""
    row = store.db.execute("SELECT spec FROM battles WHERE tournament = ? AND idx = ?", (tid, index)).fetchone()
    t = store.tournament(tid)
    from robozoo.tournament.schedule import Settings
    return json.loads(row[0]), Settings(**t["config"]["settings"]).battle_kwargs()


# -- the DQN overlay ------------------------------------------------------------------------------
def with_dqn_overlay(replay: Replay, bots: list, seed: int, battle_kwargs: dict,
                     which: int | None = None) -> tuple[Replay, str | None]:
    """Play the battle again with the (first, or ``which``-th) DQN robot logging its decisions;
    returns the replay with the overlay, and a warning when the rerun is not the recorded battle."""
    from robozoo.agents.dqn.overlay import DecisionLog, is_dqn, watching
    from robozoo.bots.battle import run_battle
    from robozoo.bots.registry import bot_name, is_plugin, resolve
    specs = list(bots)
    candidates = [i for i, s in enumerate(specs) if not is_plugin(s) and is_dqn(resolve(s))]
    if which is not None:
        candidates = [i for i in candidates if i == which]
    if not candidates:
        raise ReplayUsageError(f"no DQN robot in this battle ({', '.join(map(str, specs))}); --dqn needs one")
    i = candidates[0]
    log = DecisionLog()
    specs[i] = watching(resolve(specs[i]), log, name=bot_name(specs[i]))
    rec = Recorder()
    run_battle(specs, seed=seed, on_tick=rec, **battle_kwargs)
    again = rec.replay()
    warning = None
    n = min(again.ticks, replay.ticks)
    diff = np.abs(again.robots[:n, :, :2] - replay.robots[:n, :, :2]).max(axis=(1, 2)) if n else np.zeros(0)
    bad = np.nonzero(diff > 0.01)[0]
    if again.ticks != replay.ticks or len(bad):
        at = int(bad[0]) if len(bad) else n
        warning = (f"the rerun differs from the recorded battle from tick {at} of {replay.ticks} "
                   f"(a bot that is not deterministic?); the overlay shows the rerun's decisions")
    start = {r["round"]: (r["start"], r["first_turn"], r["ticks"]) for r in replay.rounds}
    ticks, keep = [], []
    for j, (rnd, t) in enumerate(log.when):
        if rnd in start and 0 <= t - start[rnd][1] < start[rnd][2]:
            ticks.append(start[rnd][0] + t - start[rnd][1])
            keep.append(j)
    if not keep:
        raise ReplayUsageError("the DQN made no decision in the recorded ticks")
    out = Replay(**{**replay.__dict__})
    out.overlay = {"robot": i, "actions": list(log.actions), "title": f"what {replay.labels[i][:10]} sees",
                   "ticks": np.asarray(ticks, np.int64), "frames": np.stack([log.frames[j] for j in keep]),
                   "q": np.stack([log.q[j] for j in keep]), "chosen": np.asarray([log.chosen[j] for j in keep])}
    return out, warning


# -- the command ----------------------------------------------------------------------------------
def add_parsers(sub, default_db: str) -> None:
    """Add ``replay`` and ``watch`` to the ``tournament`` command's subparsers."""
    p = sub.add_parser("replay", help="draw a recorded battle: GIF, MP4 or a web page",
                       description="Export a battle recorded by `tournament run ... --record` (or a replay file) "
                       "as a GIF, an MP4 (OpenCV) or one self-contained HTML page with a canvas player.")
    p.add_argument("battle", nargs="?", help="TOURNAMENT:INDEX (an id prefix will do; INDEX alone: the latest "
                   "tournament with replays); default: the latest recorded battle")
    p.add_argument("--db", default=default_db, help=f"tournament database (default {default_db})")
    p.add_argument("--file", metavar="PATH", help="a replay file (.rzr) instead of the database")
    p.add_argument("--list", action="store_true", help="list the recorded battles")
    p.add_argument("--gif", metavar="PATH", help="write a looping GIF")
    p.add_argument("--mp4", metavar="PATH", help="write an MP4 video")
    p.add_argument("--html", metavar="PATH", help="write a web page that plays the replay (no network needed)")
    p.add_argument("--save", metavar="PATH", help="write the replay file itself (.rzr)")
    p.add_argument("--vs", metavar="PATH", action="append", default=[],
                   help="another replay file to show side by side, matched by round and turn (e.g. real "
                   "Robocode's, from `python -m tools.replay_real`)")
    p.add_argument("--dqn", action="store_true", help="replay the battle again with the DQN robot logging its "
                   "decisions, and draw its 80x80 input frames and Q-values beside the arena")
    p.add_argument("--strip", metavar="PNG", help="with --dqn: write a strip of the DQN's input frames (--strip-frames of them)")
    p.add_argument("--strip-frames", type=int, default=8, metavar="N", help="frames in --strip (default 8)")
    p.add_argument("--rounds", metavar="R,S", help="rounds to draw, 1-based (default: all)")
    p.add_argument("--every", type=int, default=None, metavar="K",
                   help="draw every K-th tick (default: 3 for --gif, 1 for --mp4)")
    p.add_argument("--max-frames", type=int, default=None, metavar="N", help="at most N frames (GIF, MP4)")
    p.add_argument("--fps", type=float, default=None, help="frames per second (default 30 / K)")
    p.add_argument("--scale", type=float, default=0.5, help="pixels per battlefield unit (default 0.5)")

    w = sub.add_parser("watch", help="watch a battle while it runs, in the terminal or a window",
                       description="Play one battle in this process and draw it as it runs: in the terminal "
                       "(rich), or in a window (--window, pygame).")
    w.add_argument("--bots", required=True, metavar="A,B", help="the bots, as for `tournament run`")
    w.add_argument("--rounds", type=int, default=3, help="rounds (default 3)")
    w.add_argument("--seed", type=int, default=0, help="battle seed (default 0)")
    w.add_argument("--field", default=None, metavar="WxH", help="battlefield size (default 800x600)")
    w.add_argument("--speed", type=float, default=30.0, metavar="TPS",
                   help="ticks per second (default 30, Robocode's; 0: as fast as it goes)")
    w.add_argument("--window", action="store_true", help="draw in a window (pygame) instead of the terminal")
    w.add_argument("--record", metavar="PATH", help="also save the battle's replay file (.rzr)")
    w.add_argument("--max-ticks", type=int, default=None, help="stop after N ticks in all")


def _rounds_arg(text: str | None, replay: Replay) -> list[int] | None:
    if not text:
        return None
    try:
        wanted = {int(v) - 1 for v in text.split(",") if v.strip()}
    except ValueError:
        raise ReplayUsageError(f"--rounds takes 1-based round numbers, e.g. 1,2 (got '{text}')") from None
    picked = [k for k, r in enumerate(replay.rounds) if r["round"] in wanted]
    if not picked:
        raise ReplayUsageError(f"the replay has no round {text} (it has {len(replay.rounds)})")
    return picked


def cmd_replay(a: argparse.Namespace) -> int:
    import sqlite3
    try:
        return _cmd_replay(a)
    except sqlite3.Error as exc:
        raise ReplayUsageError(f"{a.db} is damaged or not a tournament database ({exc})") from None


def _cmd_replay(a: argparse.Namespace) -> int:
    from robozoo.arena import replay_html, replay_video
    from robozoo.tournament.storage import Store
    err = lambda line: print(line, file=sys.stderr)  # noqa: E731
    for v, flag in ((a.every, "--every"), (a.max_frames, "--max-frames")):
        if v is not None and v < 1:
            raise ReplayUsageError(f"{flag} must be at least 1 (got {v})")
    if not 0.05 <= a.scale <= 4 or (a.fps is not None and not 0 < a.fps <= 240):
        raise ReplayUsageError("--scale takes 0.05..4 and --fps 0..240")
    spec = kwargs = None
    if a.file:
        replay = Replay.load(a.file)
        where = a.file
    else:
        if not Path(a.db).is_file():
            raise ReplayUsageError(f"no tournament database at {a.db}: run `tournament run ... --record` first")
        with Store(a.db) as store:
            if a.list:
                rows = list_replays(store)
                if not rows:
                    print(f"no replays in {a.db}: run `tournament run ... --record`")
                for r in rows:
                    print(f"{r['id']:14s} {' vs '.join(r['labels']):40s} seed {r['seed']}  {r['bytes'] / 1024:.0f} KiB")
                return 0
            tid, index, blob = find(store, a.battle)
            replay = Replay.from_bytes(blob)
            where = f"battle {tid[:8]}:{index} of {a.db}"
            spec, kwargs = battle_setup(store, tid, index)
            replay.meta.update(bots=list(spec["bots"]), seed=spec["seed"], battle_kwargs=kwargs,
                               tournament=tid, battle=index)
    if a.dqn:
        if spec is None:
            if "bots" not in replay.meta or "seed" not in replay.meta or "battle_kwargs" not in replay.meta:
                raise ReplayUsageError("--dqn needs a battle from the database (or a file saved with its bots and seed)")
            spec, kwargs = {"bots": replay.meta["bots"], "seed": replay.meta["seed"]}, replay.meta["battle_kwargs"]
        replay, warning = with_dqn_overlay(replay, list(spec["bots"]), spec["seed"], kwargs)
        if warning:
            err(f"warning: {warning}")
    others = [Replay.load(p) for p in a.vs]
    rounds = _rounds_arg(a.rounds, replay)
    n_rounds = len(replay.rounds)
    err(f"{where}: {' vs '.join(replay.labels)}, {n_rounds} round{'s' * (n_rounds != 1)}, {replay.ticks} ticks")
    if not (a.gif or a.mp4 or a.html or a.save or a.strip):
        err("nothing to write: give --gif, --mp4, --html or --save")
        return 0
    if a.strip:
        if not a.dqn:
            raise ReplayUsageError("--strip draws the DQN's input frames: add --dqn")
        import cv2
        pic = replay_video.strip(replay, max(1, a.strip_frames), rounds)
        Path(a.strip).parent.mkdir(parents=True, exist_ok=True)
        if not cv2.imwrite(str(a.strip), cv2.cvtColor(pic, cv2.COLOR_RGB2BGR)):
            raise ReplayUsageError(f"cannot write {a.strip} (give a .png path)")
        err(f"wrote {a.strip} ({pic.shape[1]}x{pic.shape[0]})")
    titles = [replay.meta.get("title") or replay.meta.get("engine", "robozoo")] + \
        [o.meta.get("title") or o.meta.get("engine", "replay") for o in others]
    if a.save:
        replay.save(a.save)
        err(f"wrote {a.save} ({Path(a.save).stat().st_size / 1024:.0f} KiB)")
    for path, default_every in ((a.gif, 3), (a.mp4, 1)):
        if not path:
            continue
        every = a.every or default_every
        ticks = replay_video.pick_ticks(replay, rounds, every, a.max_frames)
        pics = (replay_video.frames_side_by_side([replay] + others, ticks, titles, scale=a.scale) if others
                else replay_video.frames(replay, ticks, scale=a.scale))
        fps = a.fps or 30.0 / every
        try:
            n = (replay_video.write_gif if path == a.gif else replay_video.write_mp4)(path, pics, fps=fps)
        except (OSError, RuntimeError) as exc:
            raise ReplayUsageError(f"cannot write {path}: {exc}") from None
        err(f"wrote {path} ({n} frames, {Path(path).stat().st_size / 1024:.0f} KiB)")
    if a.html:
        note = None
        jump = None
        for o in others:
            if o.meta.get("divergence"):
                d = o.meta["divergence"]
                note = d.get("text")
                jump = {"round": d.get("round_pos", 0), "turn": d["turn"]}
        replay_html.write_html(a.html, [replay] + others, titles=titles, note=note, jump=jump,
                               scale=a.scale if a.scale != 0.5 else 0.75)
        err(f"wrote {a.html} ({Path(a.html).stat().st_size / 1024:.0f} KiB); open it in a browser")
    return 0


# -- watch --------------------------------------------------------------------------------------
_ARROWS = "↑↗→↘↓↙←↖"
_STYLES = ["bold blue", "bold red", "bold green", "bold yellow", "bold magenta", "bold cyan", "bold white"]


def terminal_view(replay_or_arena, g: int | None = None, cols: int = 80, rows: int = 24):
    """A rich Text of the battlefield (robots as arrows along their heading, bullets as dots) with
    a status line per robot; from an arena (live) or a replay's tick ``g``."""
    from rich.text import Text
    if isinstance(replay_or_arena, Replay):
        rp = replay_or_arena
        w, h = rp.width, rp.height
        k, turn = rp.locate(g)
        robots = [(rp.labels[i], rp.robots[g, i], bool(rp.flags[g, i] & ALIVE)) for i in range(len(rp.names))]
        bullets = [(b[0], b[1]) for b in rp.bullets_at(g)]
        head = f"round {rp.rounds[k]['round'] + 1}  tick {turn}"
        totals = rp.battle_scores(g)
    else:
        ar = replay_or_arena
        w, h = ar.config.width, ar.config.height
        robots = [(b.name, np.array([b.x, b.y, b.heading, b.gun_heading, b.radar_heading, b.energy, b.velocity,
                                     b.score.total]), b.alive) for b in ar.bodies]
        bullets = [(bl.x, bl.y) for bl in ar.bullets if bl.active]
        head = f"round {ar.round_num + 1}/{ar.config.rounds}  tick {ar.time}"
        totals = None
    grid = [[" "] * cols for _ in range(rows)]
    styles: dict[tuple[int, int], str] = {}

    def cell(x, y):
        return (min(rows - 1, max(0, int((h - y) / h * rows))), min(cols - 1, max(0, int(x / w * cols))))
    for x, y in bullets:
        r, c = cell(x, y)
        grid[r][c] = "•"
    for i, (name, v, alive) in enumerate(robots):
        if not alive:
            continue
        r, c = cell(v[0], v[1])
        grid[r][c] = _ARROWS[int(((v[ROBOT_FIELDS.index("heading")] + 22.5) % 360) // 45)]
        styles[(r, c)] = _STYLES[i % len(_STYLES)]
    t = Text()
    t.append("┌" + "─" * cols + "┐\n", style="dim")
    for r in range(rows):
        t.append("│", style="dim")
        for c in range(cols):
            t.append(grid[r][c], style=styles.get((r, c), "white" if grid[r][c] == "•" else None))
        t.append("│\n", style="dim")
    t.append("└" + "─" * cols + "┘\n", style="dim")
    t.append(head + "\n", style="bold")
    for i, (name, v, alive) in enumerate(robots):
        e = float(v[ROBOT_FIELDS.index("energy")])
        bar = "█" * int(min(max(e, 0), 100) / 5)
        t.append(f"■ {name[:16]:16s} ", style=_STYLES[i % len(_STYLES)])
        t.append(f"{bar:20s} {e:6.1f}  " if alive else f"{'dead':20s} {'':6s}  ")
        t.append(f"score {float(v[7]):5.0f}" + (f"  total {totals[i]:6.0f}" if totals else "") + "\n")
    return t


def cmd_watch(a: argparse.Namespace, parse_field, bot_list) -> int:
    from rich.console import Console
    from rich.live import Live

    from robozoo.bots.battle import run_battle
    from robozoo.bots.registry import BotError, resolve, is_plugin
    bots = bot_list(a.bots)
    if len(bots) < 2:
        raise ReplayUsageError("--bots needs at least two bots, e.g. dqn,walls")
    if a.rounds < 1 or a.speed < 0 or (a.max_ticks is not None and a.max_ticks < 1):
        raise ReplayUsageError("--rounds and --max-ticks take positive numbers, --speed 0 or more")
    for b in bots:
        if not is_plugin(b):
            try:
                resolve(b)
            except BotError as exc:
                raise ReplayUsageError(str(exc)) from None
    kw = {}
    if a.field:
        kw["width"], kw["height"] = parse_field(a.field)
    rec = (Recorder({"labels": bots, "bots": bots, "seed": a.seed, "battle_kwargs": {"rounds": a.rounds, **kw}})
           if a.record else None)
    console = Console()
    period = 1.0 / a.speed if a.speed > 0 else 0.0
    state = {"n": 0, "next": time.perf_counter()}

    class _Stop(Exception):
        pass

    window = None
    if a.window:
        from robozoo.arena.render import HumanWindow
        window = HumanWindow(kw.get("width", 800), kw.get("height", 600), scale=0.75,
                             fps=int(a.speed) if a.speed > 0 else 1000)

    def pace():
        if period:
            state["next"] += period
            delay = state["next"] - time.perf_counter()
            if delay > 0:
                time.sleep(delay)
            else:
                state["next"] = time.perf_counter()

    def run(draw):
        def on_tick(arena):
            if rec is not None:
                rec(arena)
            draw(arena)
            state["n"] += 1
            if a.max_ticks and state["n"] >= a.max_ticks:
                raise _Stop
        try:
            return run_battle(bots, rounds=a.rounds, seed=a.seed, on_tick=on_tick, **kw)
        except _Stop:
            return None

    try:
        if window is not None:
            from robozoo.arena.render import render_rgb
            try:
                result = run(lambda arena: window.show(render_rgb(arena, 0.75)))
            finally:
                window.close()
        else:
            cols = max(40, min(120, console.width - 4))
            rows = max(12, min(40, (console.height or 30) - len(bots) - 5))
            with Live(console=console, auto_refresh=False, transient=False) as live:
                def draw(arena):
                    if console.is_terminal or arena.round_over:
                        live.update(terminal_view(arena, cols=cols, rows=rows), refresh=True)
                    pace()
                result = run(draw)
    except KeyboardInterrupt:
        console.print("stopped")
        result = None
    except RuntimeError as exc:
        raise ReplayUsageError(str(exc)) from None
    if result is not None:
        console.print("  ".join(f"{n}: {s.total:.0f}" for n, s in result.totals.items()))
    if rec is not None:
        rp = rec.replay()
        rp.save(a.record)
        console.print(f"wrote {a.record} ({rp.ticks} ticks)")
    return 0
