"""Draw replays with OpenCV, and write them as GIF or MP4.

``frame(replay, g, scale)`` is one RGB picture of global tick ``g``: the arena (robots with body,
gun and radar, the radar's sweep this tick, bullets, energy bars, names), a score panel (round,
tick, each robot's energy, round score and battle total) and, when the replay carries an overlay,
the learning bot's input frame and Q-values beside it. Several replays side by side
(``frames_side_by_side``) are matched by round and turn, so robozoo and real Robocode from the
same start show the same moment. ``write_gif`` (Pillow) and ``write_mp4`` (OpenCV's ``mp4v``)
take any iterable of frames.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Iterable, Iterator, Sequence

import cv2
import numpy as np

from robozoo.arena.render import _COLORS as COLORS
from robozoo.arena.replay import ALIVE, FIRED, HIT_BY_BULLET, ROBOT_FIELDS, Replay
from robozoo.arena.rules import HALF_ROBOT

BACKGROUND = (30, 30, 30)
PANEL = (18, 18, 24)
TEXT = (230, 230, 230)
DIM = (150, 150, 150)
PANEL_W = 170
_FONT = cv2.FONT_HERSHEY_SIMPLEX
_RAD = math.pi / 180.0
_SHIFT = 3
_ONE = 1 << _SHIFT
_F = {f: i for i, f in enumerate(ROBOT_FIELDS)}


def color(i: int) -> tuple[int, int, int]:
    """Robot i's colour (RGB), the same in every export and in the browser viewer."""
    return COLORS[i % len(COLORS)]


def _sweep_color(c) -> tuple[int, int, int]:
    return tuple(int(0.25 * a + 0.75 * b) for a, b in zip(c, BACKGROUND))


def _text(img, s: str, x: int, y: int, scale: float = 0.4, col=TEXT) -> None:
    cv2.putText(img, s, (x, y), _FONT, scale, col, 1, cv2.LINE_AA)


def draw_arena(replay: Replay, g: int, scale: float) -> np.ndarray:
    """The battlefield at global tick ``g`` (H x W x 3 RGB, y up as in Robocode)."""
    w, h = replay.width, replay.height
    H, W = int(round(h * scale)), int(round(w * scale))
    img = np.empty((H, W, 3), np.uint8)
    img[:] = BACKGROUND
    k = scale * _ONE
    rows, flags = replay.robots[g], replay.flags[g]
    prev = replay.robots[g - 1] if g > 0 and replay.locate(g - 1)[0] == replay.locate(g)[0] else rows
    for i in range(len(replay.names)):           # radar sweeps first, under everything
        if not flags[i] & ALIVE:
            continue
        cx, cy = rows[i, 0] * scale, (h - rows[i, 1]) * scale
        a0, a1 = prev[i, _F["radar_heading"]], rows[i, _F["radar_heading"]]
        d = (a1 - a0 + 180.0) % 360.0 - 180.0
        if abs(d) > 0.01:
            r = int(1200 * scale)
            start = a0 - 90.0 if d > 0 else a1 - 90.0
            cv2.ellipse(img, (int(cx), int(cy)), (r, r), 0, start, start + abs(d), _sweep_color(color(i)), -1)
    half_l, half_w = HALF_ROBOT * 0.9 * k, HALF_ROBOT * 0.75 * k
    thick = max(1, int(round(2 * scale)))
    for i, name in enumerate(replay.labels):
        if not flags[i] & ALIVE:
            continue
        x, y = rows[i, 0], rows[i, 1]
        col = color(i)
        cx, cy = x * k, (h - y) * k
        hr = rows[i, _F["heading"]] * _RAD
        s, c = math.sin(hr), math.cos(hr)
        fx, fy, rx, ry = s * half_l, -c * half_l, c * half_w, s * half_w
        pts = np.array(((cx + fx + rx, cy + fy + ry), (cx + fx - rx, cy + fy - ry),
                        (cx - fx - rx, cy - fy - ry), (cx - fx + rx, cy - fy + ry)), dtype=np.int32)
        cv2.fillConvexPoly(img, pts, col, cv2.LINE_8, _SHIFT)
        if flags[i] & HIT_BY_BULLET:
            cv2.polylines(img, [pts], True, (255, 255, 255), 1, cv2.LINE_8, _SHIFT)
        centre = (int(cx), int(cy))
        for field, length, lc in (("radar_heading", 26, (255, 255, 255)), ("gun_heading", 24, (20, 20, 20))):
            a = rows[i, _F[field]] * _RAD
            tip = (int(cx + length * k * math.sin(a)), int(cy - length * k * math.cos(a)))
            cv2.line(img, centre, tip, (255, 200, 80) if field == "gun_heading" and flags[i] & FIRED else lc,
                     thick, cv2.LINE_8, _SHIFT)
        px, py = int(x * scale), int((h - y) * scale)
        energy = rows[i, _F["energy"]]
        bar = int(36 * scale * min(max(energy, 0.0), 100.0) / 100.0)
        top, left = max(1, py - int(28 * scale) - 2), px - int(18 * scale)
        if bar > 0:
            cv2.rectangle(img, (left, top), (left + bar, top + max(1, int(3 * scale))),
                          (0, 220, 0) if energy > 30 else (240, 160, 0) if energy > 10 else (240, 40, 40), -1)
        _text(img, name[:14], max(0, left), min(H - 3, py + int(30 * scale) + 6), max(0.3, 0.4 * scale), TEXT)
    for bx, by, power, _owner in replay.bullets_at(g):
        r = max(1, int(round((1 + power) * scale)))
        cv2.circle(img, (int(bx * scale), int((h - by) * scale)), r, (255, 255, 255), -1)
    return img


def draw_panel(replay: Replay, g: int, height: int, title: str | None = None) -> np.ndarray:
    """The score panel: engine, round, tick, and per robot energy, round score and battle total."""
    img = np.empty((height, PANEL_W, 3), np.uint8)
    img[:] = PANEL
    k, turn = replay.locate(g)
    rnd = replay.rounds[k]
    total_rounds = replay.meta.get("rounds_total") or len(replay.rounds)
    _text(img, (title or replay.meta.get("title") or replay.meta.get("engine") or "replay")[:24], 6, 14, 0.4, TEXT)
    _text(img, f"round {rnd['round'] + 1}/{total_rounds}", 6, 32, 0.4, DIM)
    _text(img, f"tick {turn}", 6, 48, 0.4, DIM)
    totals = replay.battle_scores(g)
    y = 66
    for i, name in enumerate(replay.labels):
        if y + 34 > height:
            break
        alive = replay.flags[g, i] & ALIVE
        cv2.rectangle(img, (6, y - 8), (14, y), color(i), -1)
        _text(img, name[:18], 18, y, 0.38, TEXT if alive else DIM)
        e = replay.robots[g, i, _F["energy"]]
        _text(img, f"energy {e:5.1f}" if alive else "dead", 18, y + 14, 0.35, DIM)
        _text(img, f"score {replay.robots[g, i, _F['score']]:4.0f}  total {totals[i]:5.0f}", 18, y + 28, 0.35, DIM)
        y += 42
    return img


def draw_overlay(replay: Replay, g: int, height: int) -> np.ndarray | None:
    """The overlay column: the learning bot's latest input frame (x2) and its Q-values."""
    ov = replay.overlay
    if not ov:
        return None
    width = 2 * ov["frames"].shape[2] + 12
    img = np.empty((height, width, 3), np.uint8)
    img[:] = PANEL
    _text(img, (ov.get("title") or "what the DQN sees")[:22], 6, 14, 0.38, TEXT)
    j = replay.overlay_at(g)
    if j is None:
        return img
    f = ov["frames"][j]
    big = cv2.resize(f, (f.shape[1] * 2, f.shape[0] * 2), interpolation=cv2.INTER_NEAREST)
    fh = min(big.shape[0], height - 24)
    img[22:22 + fh, 6:6 + big.shape[1]] = big[:fh, :, None]
    q, chosen = ov["q"][j], int(ov["chosen"][j])
    y = 22 + fh + 16
    if len(q):
        lo, hi = float(np.min(q)), float(np.max(q))
        span = max(hi - lo, 1e-9)
        for a, (name, v) in enumerate(zip(ov["actions"], q)):
            if y > height - 4:
                break
            bar = int((width - 96) * (float(v) - lo) / span)
            col = (255, 200, 80) if a == chosen else (110, 110, 130)
            cv2.rectangle(img, (90, y - 8), (90 + max(bar, 1), y - 1), col, -1)
            _text(img, name.replace("_", " ")[:16], 4, y, 0.3, TEXT if a == chosen else DIM)
            y += 12
    return img


def frame(replay: Replay, g: int, scale: float = 0.5, panel: bool = True, overlay: bool = True,
          title: str | None = None) -> np.ndarray:
    """One RGB picture of global tick ``g``: arena, score panel, overlay (if any)."""
    g = min(max(int(g), 0), replay.ticks - 1)
    parts = [draw_arena(replay, g, scale)]
    h = parts[0].shape[0]
    if panel:
        parts.append(draw_panel(replay, g, h, title))
    if overlay:
        ov = draw_overlay(replay, g, h)
        if ov is not None:
            parts.append(ov)
    return np.ascontiguousarray(np.hstack(parts))


def pick_ticks(replay: Replay, rounds: Sequence[int] | None = None, every: int = 1,
               max_frames: int | None = None) -> list[int]:
    """Global ticks to draw: every ``every``-th tick of the chosen stored rounds (all by default)."""
    out = []
    for k, r in enumerate(replay.rounds):
        if rounds is not None and k not in rounds:
            continue
        out.extend(range(r["start"], r["start"] + r["ticks"], max(1, every)))
        if out[-1] != r["start"] + r["ticks"] - 1:
            out.append(r["start"] + r["ticks"] - 1)
    return out[:max_frames] if max_frames else out


def frames(replay: Replay, ticks: Iterable[int], **kw) -> Iterator[np.ndarray]:
    for g in ticks:
        yield frame(replay, g, **kw)


def frames_side_by_side(replays: Sequence[Replay], ticks: Iterable[int], titles: Sequence[str] | None = None,
                        **kw) -> Iterator[np.ndarray]:
    """Frames of several replays next to each other, the others matched to the first by
    (stored round, turn); a replay without that moment shows its nearest earlier tick."""
    first = replays[0]
    for g in ticks:
        k, turn = first.locate(g)
        row = []
        for j, rp in enumerate(replays):
            gg = g if j == 0 else _nearest(rp, k, turn)
            row.append(frame(rp, gg, title=(titles[j] if titles else None), **kw))
        h = max(p.shape[0] for p in row)
        row = [np.pad(p, ((0, h - p.shape[0]), (0, 4), (0, 0))) for p in row]
        yield np.ascontiguousarray(np.hstack(row))


def _nearest(rp: Replay, k: int, turn: int) -> int:
    k = min(k, len(rp.rounds) - 1)
    r = rp.rounds[k]
    off = min(max(turn - r["first_turn"], 0), r["ticks"] - 1)
    return r["start"] + off


def strip(replay: Replay, count: int = 8, rounds: Sequence[int] | None = None, zoom: int = 2) -> np.ndarray:
    """The overlay's input frames as one picture: ``count`` decisions spread over the chosen
    stored rounds, each ``zoom``-times enlarged and captioned with its tick and chosen action."""
    ov = replay.overlay
    if not ov or not len(ov["ticks"]):
        raise ValueError("the replay has no overlay frames (record them with --dqn)")
    picks = [j for j, g in enumerate(ov["ticks"]) if rounds is None or replay.locate(int(g))[0] in rounds]
    if not picks:
        raise ValueError("no overlay frames in the chosen rounds")
    chosen = [picks[int(round(x))] for x in np.linspace(0, len(picks) - 1, min(count, len(picks)))]
    fh, fw = ov["frames"].shape[1:]
    cell_w, cell_h = fw * zoom + 8, fh * zoom + 34
    img = np.empty((cell_h, cell_w * len(chosen), 3), np.uint8)
    img[:] = PANEL
    for c, j in enumerate(chosen):
        big = cv2.resize(ov["frames"][j], (fw * zoom, fh * zoom), interpolation=cv2.INTER_NEAREST)
        x0 = c * cell_w + 4
        img[4:4 + fh * zoom, x0:x0 + fw * zoom] = big[:, :, None]
        _, turn = replay.locate(int(ov["ticks"][j]))
        _text(img, f"tick {turn}", x0, fh * zoom + 17, 0.35, TEXT)
        _text(img, ov["actions"][int(ov["chosen"][j])].replace("_", " ")[:18], x0, fh * zoom + 30, 0.3, DIM)
    return img


def _even(img: np.ndarray) -> np.ndarray:
    h, w = img.shape[:2]
    return np.ascontiguousarray(img[:h - h % 2, :w - w % 2])


def write_mp4(path: str | Path, pictures: Iterable[np.ndarray], fps: float = 30.0) -> int:
    """Write RGB frames as an MP4 (OpenCV, ``mp4v``); returns the number of frames written."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    writer, n = None, 0
    try:
        for img in pictures:
            img = _even(img)
            if writer is None:
                writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), float(fps),
                                         (img.shape[1], img.shape[0]))
                if not writer.isOpened():
                    raise RuntimeError(f"OpenCV cannot write MP4 to {path} (no mp4v encoder in this build)")
            writer.write(cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
            n += 1
    finally:
        if writer is not None:
            writer.release()
    return n


def write_gif(path: str | Path, pictures: Iterable[np.ndarray], fps: float = 20.0, colors: int = 64) -> int:
    """Write RGB frames as a looping GIF with one shared palette (Pillow); returns the frame count."""
    try:
        from PIL import Image
    except ImportError:
        raise RuntimeError("GIF export needs Pillow: pip install pillow (or use --mp4 / --html)") from None
    pics = list(pictures)
    if not pics:
        raise ValueError("no frames to write")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    sample = np.concatenate([pics[i] for i in np.linspace(0, len(pics) - 1, min(8, len(pics))).astype(int)], axis=0)
    palette = Image.fromarray(sample).quantize(colors=colors, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
    images = [Image.fromarray(p).quantize(palette=palette, dither=Image.Dither.NONE) for p in pics]
    images[0].save(path, save_all=True, append_images=images[1:], duration=max(20, int(round(1000 / fps))),
                   loop=0, optimize=False, disposal=1)
    return len(images)
