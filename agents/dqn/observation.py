"""What the DQN sees: the paper's stacked frames, or the same knowledge as a short vector.

Both are built only from what a Robocode robot knows (its status, its events, and the
``Knowledge`` built from them), so they carry the same information; the vector form writes it
out as numbers instead of drawing it into 80x80 pixels. ``leaderboards/dqn/diagnosis.md`` shows
why the difference matters: in a frame a robot is a 4x3-pixel triangle, so its heading and the
rival's bearing are barely legible.

Vector layout (``VECTOR_FEATURES``, every entry in [-1, 1]):

| index | feature |
| --- | --- |
| 0-1 | own position, x / width and y / height, mapped to [-1, 1] |
| 2-3 | own heading: sin, cos |
| 4 | own velocity / 8 |
| 5 | own energy / 100 (clipped) |
| 6 | gun heat / 1.6 (clipped) |
| 7-8 | bearing to the rival relative to the body: sin, cos (0, 0 before the first scan) |
| 9 | distance to the rival / field diagonal |
| 10 | rival energy / 100 (clipped) |
| 11-12 | rival heading relative to the line from us to it: sin, cos |
| 13 | rival velocity / 8 (from two scans) |
| 14 | age of the last scan / 16 ticks (clipped) |
| 15 | the rival's last shot power / 3 (an energy drop of 0.1-3 between scans), decaying over its flight |
| 16 | own energy minus rival energy, / 100 (clipped) |
| 17 | distance to the nearest wall / 200 (clipped) |
| 18 | orbit direction of the tactics macros (+1 clockwise, -1 counter-clockwise, 0 otherwise) |
"""
from __future__ import annotations

import math

import numpy as np

from robozoo.arena import rules

from robozoo.agents.dqn.frames import FRAME_STYLES

VECTOR_FEATURES = 19
OBS_KINDS = (*FRAME_STYLES, "vector")   # every frame style (robozoo.agents.dqn.frames) and the knowledge vector


def vector_observation(status, knowledge, move_dir: int = 0) -> np.ndarray:
    """The agent's knowledge as ``VECTOR_FEATURES`` float32 numbers in [-1, 1]."""
    w, h = status.battlefield_width, status.battlefield_height
    out = np.zeros(VECTOR_FEATURES, dtype=np.float32)
    hd = math.radians(status.heading)
    out[0] = 2.0 * status.x / w - 1.0
    out[1] = 2.0 * status.y / h - 1.0
    out[2], out[3] = math.sin(hd), math.cos(hd)
    out[4] = status.velocity / rules.MAX_VELOCITY
    out[5] = min(status.energy / rules.START_ENERGY, 1.0)
    out[6] = min(status.gun_heat / 1.6, 1.0)
    rival_energy = 0.0
    seen = [e for e in knowledge.enemies.values() if e.alive and e.seen]
    if seen:
        en = min(seen, key=lambda e: math.hypot(e.x - status.x, e.y - status.y))
        dx, dy = en.x - status.x, en.y - status.y
        absb = math.atan2(dx, dy)
        rel = absb - hd
        out[7], out[8] = math.sin(rel), math.cos(rel)
        out[9] = math.hypot(dx, dy) / math.hypot(w, h)
        rival_energy = en.energy
        out[10] = min(en.energy / rules.START_ENERGY, 1.0)
        rh = math.radians(en.heading) - absb
        out[11], out[12] = math.sin(rh), math.cos(rh)
        out[13] = max(-1.0, min(1.0, en.velocity / rules.MAX_VELOCITY))
        out[14] = min((status.time - en.time) / 16.0, 1.0)
    else:
        rival_energy = knowledge.rival_energy(status.others)
    shot = knowledge.last_shot
    if shot is not None:
        flight = max(status.time - shot[1], 0)
        out[15] = shot[0] / 3.0 * max(0.0, 1.0 - flight / 40.0)
    out[16] = max(-1.0, min(1.0, (status.energy - rival_energy) / rules.START_ENERGY))
    wall = min(status.x, status.y, w - status.x, h - status.y)
    out[17] = min(wall / 200.0, 1.0)
    out[18] = float(move_dir)
    return out
