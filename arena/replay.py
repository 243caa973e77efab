"""Battle replays: a compact record of every tick, the recorder that writes it, and the reader.

A replay holds what is needed to redraw every tick of a battle: each robot's position, body, gun
and radar headings, energy, velocity, round score and a few flags (alive, hit a wall, rammed, hit
by a bullet, fired, scanned someone); every bullet in flight; every event a robot received (with
the other robot it names); and each round's final scores. It is engine-neutral: robozoo's
``Recorder`` writes one from a battle (``play_battle(..., on_tick=recorder)``), and
``Replay.from_snapshots`` builds one from any per-tick snapshots (``tools.replay_real`` reads a
real Robocode ``-recordXML`` that way). Optional ``overlay`` arrays carry a learning bot's view
(the DQN's 80x80 input frames and Q-values), drawn beside the arena by the exports.

The file (``Replay.to_bytes``; ``.rzr``) is::

    b"RZREPLAY1\\n" + uint32 LE header length + header (JSON) + zlib(arrays)

The header names every array (``name``, ``dtype`` ``i4`` or ``u1``, ``shape``, byte ``offset``
in the inflated payload, ``delta``: stored as differences along the first axis). Numbers are
fixed-point: ``value * 100`` rounded (positions to 0.01 px, angles to 0.01 degree), Q-values
``* 1000``. The browser viewer (``robozoo.arena.replay_html``) reads this same format.

Recording costs an unrecorded battle nothing: the engine is untouched, and without ``on_tick``
the battle loop never calls anything (``python -m tools.bench_replay`` measures both).
"""
from __future__ import annotations

import json
import struct
import zlib
from array import array
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

MAGIC = b"RZREPLAY1\n"
VERSION = 1
SCALE = 100
Q_SCALE = 1000
ROBOT_FIELDS = ("x", "y", "heading", "gun_heading", "radar_heading", "energy", "velocity", "score")
# flags (the last column of the robot array)
ALIVE, HIT_WALL, HIT_ROBOT, HIT_BY_BULLET, FIRED, SCANNED = 1, 2, 4, 8, 16, 32
FLAG_NAMES = {"alive": ALIVE, "hit_wall": HIT_WALL, "hit_robot": HIT_ROBOT, "hit_by_bullet": HIT_BY_BULLET,
              "fired": FIRED, "scanned": SCANNED}
EVENT_TYPES = ("ScannedRobotEvent", "HitByBulletEvent", "HitWallEvent", "HitRobotEvent", "BulletHitEvent",
               "BulletHitBulletEvent", "BulletMissedEvent", "RobotDeathEvent", "WinEvent", "DeathEvent",
               "SkippedTurnEvent", "RoundEndedEvent", "StatusEvent", "CustomEvent", "Other")
_EVENT_CODE = {n: i for i, n in enumerate(EVENT_TYPES)}
_EVENT_FLAG = {"HitWallEvent": HIT_WALL, "HitRobotEvent": HIT_ROBOT, "HitByBulletEvent": HIT_BY_BULLET,
               "ScannedRobotEvent": SCANNED}


class ReplayError(ValueError):
    """A file or blob that is not a replay (the message is one line)."""


@dataclass
class Replay:
    """A whole battle, tick by tick (``ticks`` in all, over every round, in order).

    ``robots[g, i]`` holds robot i's ``ROBOT_FIELDS`` at global tick g and ``flags[g, i]`` its
    flags; ``bullets[bullet_start[g]:bullet_start[g + 1]]`` the bullets in flight then (x, y,
    power, owner index); ``events`` rows (tick, robot, event code, other robot or -1);
    ``rounds`` per round: ``round``, ``first_turn``, ``ticks``, ``start`` (its first global tick),
    ``result`` (final score per robot) and ``survivors``.
    """

    names: list[str]
    width: int
    height: int
    rounds: list[dict]
    robots: np.ndarray                      # (T, N, len(ROBOT_FIELDS)) float64
    flags: np.ndarray                       # (T, N) int32
    bullet_start: np.ndarray                # (T + 1,) int64
    bullets: np.ndarray                     # (B, 4) float64: x, y, power, owner
    events: np.ndarray                      # (E, 4) int32
    meta: dict = field(default_factory=dict)
    overlay: dict | None = None             # {"robot", "ticks" (K,), "frames" (K,h,w) u1, "q" (K,A), "actions", "chosen" (K,)}

    # ------------------------------------------------------------------ views
    @property
    def ticks(self) -> int:
        return int(self.robots.shape[0])

    @property
    def labels(self) -> list[str]:
        return list(self.meta.get("labels") or self.names)

    def locate(self, g: int) -> tuple[int, int]:
        """(round index in ``rounds``, turn) of global tick ``g``."""
        g = min(max(int(g), 0), self.ticks - 1)
        for k, r in enumerate(self.rounds):
            if g < r["start"] + r["ticks"]:
                return k, r["first_turn"] + g - r["start"]
        r = self.rounds[-1]
        return len(self.rounds) - 1, r["first_turn"] + r["ticks"] - 1

    def tick_of(self, round_pos: int, turn: int) -> int | None:
        """The global tick of ``turn`` in the ``round_pos``-th stored round (None if not stored)."""
        if not 0 <= round_pos < len(self.rounds):
            return None
        r = self.rounds[round_pos]
        k = turn - r["first_turn"]
        return r["start"] + k if 0 <= k < r["ticks"] else None

    def bullets_at(self, g: int) -> np.ndarray:
        return self.bullets[self.bullet_start[g]:self.bullet_start[g + 1]]

    def events_at(self, g: int) -> np.ndarray:
        lo, hi = np.searchsorted(self.events[:, 0], [g, g + 1]) if len(self.events) else (0, 0)
        return self.events[lo:hi]

    def battle_scores(self, g: int) -> list[float]:
        """Each robot's battle total at tick ``g``: earlier rounds' results plus this round's score."""
        k, _ = self.locate(g)
        out = [0.0] * len(self.names)
        for r in self.rounds[:k]:
            for i, n in enumerate(self.names):
                out[i] += float((r.get("result") or {}).get(n, 0.0))
        r = self.rounds[k]
        final = r.get("result") if g == r["start"] + r["ticks"] - 1 else None
        for i, n in enumerate(self.names):   # the round's last tick: its result (frozen at the last death)
            out[i] += float(final[n]) if final and n in final else float(self.robots[g, i, ROBOT_FIELDS.index("score")])
        return out

    def overlay_at(self, g: int) -> int | None:
        """Index of the overlay's latest decision at or before tick ``g`` in the same round."""
        ov = self.overlay
        if not ov or len(ov["ticks"]) == 0:
            return None
        j = int(np.searchsorted(ov["ticks"], g, side="right")) - 1
        if j < 0:
            return None
        k, _ = self.locate(g)
        return j if ov["ticks"][j] >= self.rounds[k]["start"] else None

    def positions(self, round_pos: int) -> np.ndarray:
        """(ticks, N, 2) x, y of one stored round."""
        r = self.rounds[round_pos]
        return self.robots[r["start"]:r["start"] + r["ticks"], :, :2]

    # ------------------------------------------------------------------ the file
    def to_bytes(self) -> bytes:
        arrays: list[tuple[str, np.ndarray, bool]] = [
            ("robots", _fixed(self.robots, SCALE), True),
            ("flags", self.flags.astype(np.int32), False),
            ("bullet_counts", np.diff(self.bullet_start).astype(np.int32), False),
            ("bullets", _fixed(self.bullets, SCALE), False),
            ("events", self.events.astype(np.int32).reshape(-1, 4), False),
        ]
        ov_meta = None
        if self.overlay:
            ov = self.overlay
            arrays += [("overlay_ticks", np.asarray(ov["ticks"], np.int32), False),
                       ("overlay_frames", np.asarray(ov["frames"], np.uint8), False),
                       ("overlay_q", _fixed(np.asarray(ov["q"], np.float64), Q_SCALE), False),
                       ("overlay_chosen", np.asarray(ov["chosen"], np.int32), False)]
            ov_meta = {"robot": int(ov["robot"]), "actions": list(ov["actions"]), "title": ov.get("title", "")}
        parts, specs, offset = [], [], 0
        for name, arr, delta in arrays:
            data = arr
            if delta and len(arr):
                data = arr.copy()
                data[1:] = arr[1:] - arr[:-1]
            raw = np.ascontiguousarray(data).astype("<" + data.dtype.str[1:], copy=False).tobytes()
            pad = (-len(raw)) % 4
            specs.append({"name": name, "dtype": data.dtype.str[1:], "shape": list(arr.shape),
                          "offset": offset, "nbytes": len(raw), "delta": delta})
            parts.append(raw + b"\0" * pad)
            offset += len(raw) + pad
        header = {"format": "robozoo-replay", "version": VERSION, "names": self.names, "width": self.width,
                  "height": self.height, "rounds": self.rounds, "fields": list(ROBOT_FIELDS), "scale": SCALE,
                  "q_scale": Q_SCALE, "flags": FLAG_NAMES, "events": list(EVENT_TYPES), "meta": self.meta,
                  "overlay": ov_meta, "arrays": specs}
        head = json.dumps(header, separators=(",", ":"), allow_nan=False).encode()
        return MAGIC + struct.pack("<I", len(head)) + head + zlib.compress(b"".join(parts), 6)

    @classmethod
    def from_bytes(cls, blob: bytes) -> "Replay":
        if not isinstance(blob, (bytes, bytearray, memoryview)) or bytes(blob[:len(MAGIC)]) != MAGIC:
            raise ReplayError("not a robozoo replay (no RZREPLAY1 header)")
        blob = bytes(blob)
        try:
            (n,) = struct.unpack_from("<I", blob, len(MAGIC))
            start = len(MAGIC) + 4
            header = json.loads(blob[start:start + n])
            payload = zlib.decompress(blob[start + n:])
            arrays = {}
            for s in header["arrays"]:
                a = np.frombuffer(payload, dtype="<" + s["dtype"], count=s["nbytes"] // np.dtype(s["dtype"]).itemsize,
                                  offset=s["offset"]).reshape(s["shape"])
                if s["delta"] and len(a):
                    a = np.cumsum(a, axis=0, dtype=np.int64)
                arrays[s["name"]] = a
        except (struct.error, ValueError, KeyError, TypeError, zlib.error) as exc:
            raise ReplayError(f"damaged replay ({type(exc).__name__}: {str(exc)[:100]})") from None
        scale = header["scale"]
        overlay = None
        if header.get("overlay"):
            om = header["overlay"]
            overlay = {"robot": om["robot"], "actions": om["actions"], "title": om.get("title", ""),
                       "ticks": arrays["overlay_ticks"].astype(np.int64), "frames": arrays["overlay_frames"],
                       "q": arrays["overlay_q"] / header.get("q_scale", Q_SCALE),
                       "chosen": arrays["overlay_chosen"].astype(np.int64)}
        counts = arrays["bullet_counts"].astype(np.int64)
        return cls(names=list(header["names"]), width=int(header["width"]), height=int(header["height"]),
                   rounds=list(header["rounds"]), robots=arrays["robots"] / scale,
                   flags=arrays["flags"].astype(np.int32),
                   bullet_start=np.concatenate([[0], np.cumsum(counts)]).astype(np.int64),
                   bullets=(arrays["bullets"] / scale).reshape(-1, 4),
                   events=arrays["events"].astype(np.int32).reshape(-1, 4), meta=dict(header.get("meta") or {}),
                   overlay=overlay)

    def save(self, path: str | Path) -> Path:
        p = Path(path)
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_bytes(self.to_bytes())
        return p

    @classmethod
    def load(cls, path: str | Path) -> "Replay":
        try:
            return cls.from_bytes(Path(path).read_bytes())
        except OSError as exc:
            raise ReplayError(f"cannot read {path}: {exc.strerror}") from None

    # ------------------------------------------------------------------ other engines
    @classmethod
    def from_snapshots(cls, names: Sequence[str], width: int, height: int, rounds: Iterable[tuple[int, list[dict]]],
                       meta: dict | None = None, radians: bool = False) -> "Replay":
        """A replay from per-tick snapshots, the generic format: for each ``(round, ticks)``,
        ``ticks`` is a list of ``{"turn", "robots": {name: {x, y, heading, gun_heading,
        radar_heading, energy, velocity?, score?, state?}}, "bullets": [{owner, x, y, power}]}``
        (headings in degrees, or radians with ``radians=True``; ``state`` as Robocode's
        ``RobotState``: ``DEAD``, ``HIT_WALL``, ``HIT_ROBOT``, ``ACTIVE``; ``score`` a number or
        a dict of components)."""
        names = list(names)
        index = {n: i for i, n in enumerate(names)}
        rows, flags, counts, bullets, infos = [], [], [], [], []
        k = 180.0 / np.pi if radians else 1.0
        for rnd, ticks in rounds:
            if not ticks:
                continue
            infos.append({"round": int(rnd), "first_turn": int(ticks[0]["turn"]), "ticks": len(ticks),
                          "start": len(rows), "result": {}, "survivors": []})
            for t in ticks:
                row, fl = [], []
                for n in names:
                    r = t["robots"].get(n)
                    if r is None:
                        row.append([0.0] * len(ROBOT_FIELDS))
                        fl.append(0)
                        continue
                    score = r.get("score", 0.0)
                    if isinstance(score, dict):
                        score = sum(score.values())
                    state = r.get("state", "ACTIVE")
                    f = 0 if state == "DEAD" else ALIVE
                    f |= HIT_WALL if state == "HIT_WALL" else 0
                    f |= HIT_ROBOT if state == "HIT_ROBOT" else 0
                    row.append([r["x"], r["y"], (r["heading"] * k) % 360, (r["gun_heading"] * k) % 360,
                                (r["radar_heading"] * k) % 360, r["energy"], r.get("velocity", 0.0), score])
                    fl.append(f)
                rows.append(row)
                flags.append(fl)
                bl = [(b["x"], b["y"], b.get("power", 1.0), index.get(b.get("owner"), -1))
                      for b in t.get("bullets", ()) if b.get("state", "MOVING") in ("FIRED", "MOVING")]
                counts.append(len(bl))
                bullets.extend(bl)
            last = ticks[-1]["robots"]
            info = infos[-1]
            info["survivors"] = [n for n in names if n in last and last[n].get("state", "ACTIVE") != "DEAD"]
            info["result"] = {n: float(rows[-1][i][7]) for i, n in enumerate(names)}
        if not rows:
            raise ReplayError("no ticks to replay")
        return cls(names=names, width=int(width), height=int(height), rounds=infos,
                   robots=np.asarray(rows, np.float64), flags=np.asarray(flags, np.int32),
                   bullet_start=np.concatenate([[0], np.cumsum(counts)]).astype(np.int64),
                   bullets=np.asarray(bullets, np.float64).reshape(-1, 4),
                   events=np.zeros((0, 4), np.int32), meta=dict(meta or {}))


def _fixed(a: np.ndarray, scale: int) -> np.ndarray:
    return np.round(np.asarray(a, np.float64) * scale).astype(np.int32)


class Recorder:
    """``on_tick`` for ``play_battle``/``run_battle``: keeps every tick; ``replay()`` when done.

    It reads the arena after each tick and copies a few numbers per robot and bullet; the
    engine itself does not know it is being recorded.
    """

    def __init__(self, meta: dict | None = None, max_ticks: int | None = None):
        self.meta = dict(meta or {})
        self.max_ticks = max_ticks
        # flat typed arrays, not lists of tuples: nothing for the garbage collector to walk
        self._rows = array("d")
        self._flags = array("i")
        self._counts = array("i")
        self._bullets = array("d")
        self._events = array("i")
        self._ticks = 0
        self._rounds: list[dict] = []
        self._round = None
        self._seen: set[int] = set()
        self._arena = None

    def __call__(self, arena) -> None:
        if self.max_ticks is not None and self._ticks >= self.max_ticks:
            return
        if arena.round_num != self._round:
            self._round = arena.round_num
            self._arena = arena
            self._index = {b.name: b.index for b in arena.bodies}
            self._rounds.append({"round": arena.round_num, "first_turn": arena.time, "ticks": 0,
                                 "start": self._ticks, "result": {}, "survivors": []})
            self._seen = set()
            self._kept = []
        g = self._ticks
        self._ticks = g + 1
        fired = ()
        n_b = 0
        if arena.bullets:
            seen, seen_now, fired, bl_rows = self._seen, set(), set(), self._bullets
            for bl in arena.bullets:
                if bl.active:
                    key = id(bl)
                    seen_now.add(key)
                    if key not in seen:
                        fired.add(bl.owner.index)
                    bl_rows.extend((bl.x, bl.y, bl.power, bl.owner.index))
                    n_b += 1
            self._seen = seen_now
            self._kept = [bl for bl in arena.bullets if bl.active]   # alive until next tick: their ids stay unique
        elif self._seen:
            self._seen, self._kept = set(), []
        self._counts.append(n_b)
        rows, flags = self._rows, self._flags
        for b in arena.bodies:
            f = ALIVE if b.alive else 0
            if fired and b.index in fired:
                f |= FIRED
            if b.events:
                index, events_out = self._index, self._events
                for e in b.events:
                    name = type(e).__name__
                    f |= _EVENT_FLAG.get(name, 0)
                    other = getattr(e, "name", None)
                    events_out.extend((g, b.index, _EVENT_CODE.get(name, len(EVENT_TYPES) - 1),
                                       index.get(other, -1) if isinstance(other, str) else -1))
            s = b.score
            rows.extend((b.x, b.y, b.heading, b.gun_heading, b.radar_heading, b.energy, b.velocity,
                         s.survival + s.last_survivor_bonus + s.bullet_damage + s.bullet_kill_bonus
                         + s.ram_damage + s.ram_kill_bonus))
            flags.append(f)
        info = self._rounds[-1]
        info["ticks"] += 1
        if arena.round_over:
            info["result"] = {n: s.total for n, s in arena.result_scores().items()}
            info["survivors"] = [b.name for b in arena.bodies if b.alive]

    def replay(self) -> Replay:
        arena = self._arena
        if arena is None:
            raise ReplayError("nothing was recorded")
        meta = {"engine": "robozoo", "seed": None, "rounds_total": arena.config.rounds,
                "gun_cooling_rate": arena.config.gun_cooling_rate, **self.meta}
        n = len(arena.bodies)
        return Replay(names=[b.name for b in arena.bodies], width=arena.config.width, height=arena.config.height,
                      rounds=[dict(r) for r in self._rounds],
                      robots=np.frombuffer(self._rows, np.float64).reshape(self._ticks, n, len(ROBOT_FIELDS)).copy(),
                      flags=np.frombuffer(self._flags, np.intc).astype(np.int32).reshape(self._ticks, n),
                      bullet_start=np.concatenate([[0], np.cumsum(np.frombuffer(self._counts, np.intc))]).astype(np.int64),
                      bullets=np.frombuffer(self._bullets, np.float64).reshape(-1, 4).copy(),
                      events=np.frombuffer(self._events, np.intc).astype(np.int32).reshape(-1, 4), meta=meta)
