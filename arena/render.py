"""Draw the arena with OpenCV: robots (body, gun, radar), bullets and energy bars."""
from __future__ import annotations

import math

import cv2
import numpy as np

from arena.engine import Arena
from arena.rules import HALF_ROBOT

_COLORS = [(66, 135, 245), (245, 87, 66), (80, 200, 120), (240, 200, 60), (190, 90, 230),
           (60, 210, 220), (250, 150, 50), (200, 200, 200), (140, 100, 60), (255, 105, 180)]


def _to_px(x: float, y: float, height: int, scale: float) -> tuple[int, int]:
    return int(round(x * scale)), int(round((height - y) * scale))


def render_rgb(arena: Arena, scale: float = 1.0) -> np.ndarray:
    """An RGB picture (H x W x 3, uint8) of the arena; y grows upward as in Robocode."""
    w, h = arena.config.width, arena.config.height
    img = np.zeros((int(h * scale), int(w * scale), 3), dtype=np.uint8)
    img[:] = (30, 30, 30)
    for b in arena.bodies:
        if not b.alive:
            continue
        color = _COLORS[b.index % len(_COLORS)]
        cx, cy = _to_px(b.x, b.y, h, scale)
        box = ((cx, cy), (2 * HALF_ROBOT * scale * 0.9, 2 * HALF_ROBOT * 0.75 * scale), b.heading)
        pts = cv2.boxPoints(box).astype(np.int32)
        cv2.fillPoly(img, [pts], color)
        for heading, length, col in ((b.radar_heading, 26, (255, 255, 255)), (b.gun_heading, 24, (20, 20, 20))):
            hx = b.x + length * math.sin(math.radians(heading))
            hy = b.y + length * math.cos(math.radians(heading))
            cv2.line(img, (cx, cy), _to_px(hx, hy, h, scale), col, max(1, int(2 * scale)))
        bar_w = int(36 * scale * min(b.energy, 100.0) / 100.0)
        top = cy - int(28 * scale)
        cv2.rectangle(img, (cx - int(18 * scale), top), (cx - int(18 * scale) + bar_w, top + max(1, int(3 * scale))),
                      (0, 220, 0), -1)
        cv2.putText(img, f"{b.name} {b.energy:.0f}", (cx - int(18 * scale), cy + int(30 * scale)),
                    cv2.FONT_HERSHEY_SIMPLEX, 0.35 * scale, (230, 230, 230), 1, cv2.LINE_AA)
    for bl in arena.bullets:
        cv2.circle(img, _to_px(bl.x, bl.y, h, scale), max(1, int((1 + bl.power) * scale)), (255, 255, 255), -1)
    return img
