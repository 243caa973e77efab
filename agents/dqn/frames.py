"""Frames drawn from what the agent knows (section 3.3): never from screenshots.

The 800x600 battlefield is drawn at a scale of 0.1 into an 80x60 grey-scale image with OpenCV,
robots as filled triangles pointing along their heading and bullets as dots, and padded with
black rows (10 above, 10 below) to 80x80. Two variants draw the same knowledge differently:
``aim_ray`` adds the gun's line of fire; ``render_egocentric`` centres the agent and turns the
picture so that its gun points up, at a scale of 0.08, with the ground beyond the walls grey;
there "the gun is on the rival" is "the rival is on the centre column". ``render_egocentric(...,
fit=True)`` draws the same picture with distances compressed, d -> 38 d / (d + 300) pixels, so
that the whole battlefield fits and a far rival's distance stays legible (the linear view pins
every rival beyond about 475 px to its edge); ``true_size=True`` draws each rival at the scale of
its own distance, so that its icon spans the angle the rival truly spans. ``FRAME_STYLES`` names every style for ``--obs``.
``FrameStack`` keeps the last 4 frames of one round; a new round (a new bot instance) starts with
its first frame repeated 4 times, so a stack never spans a death or a round boundary. The env wrappers (``wrappers``, ``gym_frames``) pad their stacks the same way.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Iterable

import cv2
import numpy as np

from robozoo.arena.settings import DEFAULT

SIZE = 80                 # output is SIZE x SIZE
SELF_SHADE = 255          # grey levels: the agent, its rivals, bullets
ENEMY_SHADE = 150
BULLET_SHADE = 90
RAY_SHADE = 60            # the aim ray: the line of fire from the agent's gun to the field's edge
WALL_SHADE = 40           # egocentric frames: the ground beyond the battlefield's walls
EGO_SCALE = 0.08          # egocentric frames: pixels per arena px (the frame spans 1000 px)
FIT_EDGE = 38.0           # fitted egocentric frames: the radius (px) that infinitely far points approach
FIT_HALFWAY = 300.0       # fitted egocentric frames: a point this far (arena px) is drawn halfway to FIT_EDGE
ROBOT_LENGTH = 40.0       # triangle tip-to-base, arena px (a robot is 36 px wide)
ROBOT_WIDTH = 32.0
_SHIFT = 4                # fixed-point bits for sub-pixel polygon vertices
_ONE = 1 << _SHIFT


@dataclass
class RobotView:
    """A robot as the agent knows it: centre (arena px, y up) and heading (deg, 0 = north, clockwise)."""

    x: float
    y: float
    heading: float


@dataclass
class Scene:
    """Everything one frame shows."""

    me: RobotView
    enemies: list[RobotView] = field(default_factory=list)
    bullets: list[tuple[float, float]] = field(default_factory=list)
    width: float = DEFAULT.width
    height: float = DEFAULT.height
    gun_heading: float | None = None   # drawn as the aim ray when ``render(..., aim_ray=True)``


def geometry(width: float, height: float) -> tuple[float, int, int]:
    """(scale, drawn height in px, top padding in px) for a battlefield of this size."""
    scale = SIZE / max(width, height)
    drawn_h = int(round(height * scale))
    return scale, drawn_h, (SIZE - drawn_h) // 2


def to_pixel(x: float, y: float, width: float = DEFAULT.width, height: float = DEFAULT.height) -> tuple[float, float]:
    """Arena point -> (column, row) in the 80x80 frame, as floats."""
    scale, _, pad = geometry(width, height)
    return x * scale, pad + (height - y) * scale


def _fixed(points) -> np.ndarray:
    """(column, row) float points -> OpenCV's fixed-point int32 vertices (``_SHIFT`` bits)."""
    return np.array([[round(c * _ONE), round(r * _ONE)] for c, r in points], dtype=np.int32)


def _triangle(robot: RobotView, width: float, height: float) -> np.ndarray:
    h = math.radians(robot.heading)
    fx, fy = math.sin(h), math.cos(h)          # forward, arena coordinates
    px, py = fy, -fx                           # to the right of forward
    half = ROBOT_LENGTH / 2
    pts = [(robot.x + fx * half, robot.y + fy * half),
           (robot.x - fx * half + px * ROBOT_WIDTH / 2, robot.y - fy * half + py * ROBOT_WIDTH / 2),
           (robot.x - fx * half - px * ROBOT_WIDTH / 2, robot.y - fy * half - py * ROBOT_WIDTH / 2)]
    return _fixed(to_pixel(x, y, width, height) for x, y in pts)


def render(scene: Scene, aim_ray: bool = False) -> np.ndarray:
    """Draw one 80x80 uint8 frame of ``scene``; ``aim_ray`` adds the gun's line of fire.

    Without the ray a robot is a triangle of about 4x3 pixels, so the agent's heading is legible
    only to some tens of degrees (``tools.dqn.probe``), far coarser than a shot needs."""
    img = np.zeros((SIZE, SIZE), dtype=np.uint8)
    w, h = scene.width, scene.height
    if aim_ray:
        g = math.radians(scene.me.heading if scene.gun_heading is None else scene.gun_heading)
        reach = math.hypot(w, h)
        c0, r0 = to_pixel(scene.me.x, scene.me.y, w, h)
        c1, r1 = to_pixel(scene.me.x + reach * math.sin(g), scene.me.y + reach * math.cos(g), w, h)
        cv2.line(img, (round(c0 * _ONE), round(r0 * _ONE)), (round(c1 * _ONE), round(r1 * _ONE)),
                 RAY_SHADE, 1, cv2.LINE_AA, _SHIFT)
    for enemy in scene.enemies:
        cv2.fillPoly(img, [_triangle(enemy, w, h)], ENEMY_SHADE, cv2.LINE_AA, _SHIFT)
    cv2.fillPoly(img, [_triangle(scene.me, w, h)], SELF_SHADE, cv2.LINE_AA, _SHIFT)
    for bx, by in scene.bullets:
        c, r = to_pixel(bx, by, w, h)
        cv2.circle(img, (round(c * _ONE), round(r * _ONE)), _ONE, BULLET_SHADE, -1, cv2.LINE_AA, _SHIFT)
    return img


def fit_scale(distance: float) -> float:
    """Fitted egocentric frames: pixels per arena px at ``distance`` arena px from the agent."""
    return FIT_EDGE / (distance + FIT_HALFWAY)


def render_egocentric(scene: Scene, fit: bool = False, true_size: bool = False) -> np.ndarray:
    """Draw one 80x80 uint8 frame centred on the agent, turned so that its gun points up.

    Linear (``fit=False``): 0.08 px per arena px, and a rival farther than the frame's edge is
    drawn on the edge in its true direction. Fitted (``fit=True``): a point d arena px away is
    drawn ``FIT_EDGE * d / (d + FIT_HALFWAY)`` px from the centre in its true direction, so every
    distance on the field is legible; robots are drawn at the scale near the centre, or with
    ``true_size`` each rival at the scale of its own distance, ``FIT_EDGE / (d + FIT_HALFWAY)``
    px per px: it then spans the angle it truly spans, so "a shot along the gun hits" is "its
    icon touches the centre column" at every distance (a far rival is a pixel or two wide)."""
    me = scene.me
    g = math.radians(me.heading if scene.gun_heading is None else scene.gun_heading)
    sg, cg = math.sin(g), math.cos(g)
    half = SIZE / 2
    icon_scale = fit_scale(0.0) if fit else EGO_SCALE

    def px(x: float, y: float) -> tuple[float, float]:
        dx, dy = x - me.x, y - me.y
        ahead, right = dx * sg + dy * cg, dx * cg - dy * sg    # along the gun / to its right
        k = fit_scale(math.hypot(ahead, right)) if fit else EGO_SCALE
        return half + right * k, half - ahead * k

    def triangle(robot: RobotView, cx: float, cy: float, scale: float = icon_scale) -> np.ndarray:
        h = math.radians(robot.heading) - g                     # heading relative to the gun
        fx, fy = math.sin(h), -math.cos(h)                       # forward in (column, row)
        rx, ry = -fy, fx
        half_len, half_w = ROBOT_LENGTH / 2 * scale, ROBOT_WIDTH / 2 * scale
        return _fixed([(cx + fx * half_len, cy + fy * half_len),
                      (cx - fx * half_len + rx * half_w, cy - fy * half_len + ry * half_w),
                      (cx - fx * half_len - rx * half_w, cy - fy * half_len - ry * half_w)])

    img = np.full((SIZE, SIZE), WALL_SHADE, dtype=np.uint8)
    w, h = scene.width, scene.height
    corners = [(0, 0), (w, 0), (w, h), (0, h)]
    steps = 32 if fit else 1                                     # fitted walls are curves: draw them as many segments
    outline = [(x0 + (x1 - x0) * i / steps, y0 + (y1 - y0) * i / steps)
             for (x0, y0), (x1, y1) in zip(corners, corners[1:] + corners[:1]) for i in range(steps)]
    cv2.fillPoly(img, [_fixed([px(x, y) for x, y in outline])], 0, cv2.LINE_AA, _SHIFT)
    for enemy in scene.enemies:
        c, r = px(enemy.x, enemy.y)
        edge = max(abs(c - half), abs(r - half)) / (half - 2)
        if edge > 1.0:                                           # off the frame: pull onto its edge
            c, r = half + (c - half) / edge, half + (r - half) / edge
        scale = fit_scale(math.hypot(enemy.x - me.x, enemy.y - me.y)) if fit and true_size else icon_scale
        cv2.fillPoly(img, [triangle(enemy, c, r, scale)], ENEMY_SHADE, cv2.LINE_AA, _SHIFT)
    cv2.fillPoly(img, [triangle(me, half, half)], SELF_SHADE, cv2.LINE_AA, _SHIFT)
    for bx, by in scene.bullets:
        c, r = px(bx, by)
        cv2.circle(img, (round(c * _ONE), round(r * _ONE)), _ONE, BULLET_SHADE, -1, cv2.LINE_AA, _SHIFT)
    return img


# every frame kind of ``--obs``, by name: each draws one 80x80 frame of a scene
FRAME_STYLES: dict[str, Callable[[Scene], np.ndarray]] = {
    "frames": render,
    "frames-aim": lambda scene: render(scene, aim_ray=True),
    "frames-ego": render_egocentric,
    "frames-ego-fit": lambda scene: render_egocentric(scene, fit=True),
    "frames-ego-true": lambda scene: render_egocentric(scene, fit=True, true_size=True),
}


class FrameStack:
    """The last ``k`` frames of one episode, oldest first; the first frame fills the stack."""

    def __init__(self, k: int = 4) -> None:
        self.k = k
        self.frames: list[np.ndarray] = []

    def push(self, frame: np.ndarray) -> np.ndarray:
        """Add the newest frame and return the stack (k, 80, 80)."""
        if not self.frames:
            self.frames = [frame] * self.k
        else:
            self.frames = self.frames[1:] + [frame]
        return np.stack(self.frames)

    def reset(self) -> None:
        """Forget the episode (the next push starts a new one)."""
        self.frames = []


def stack_frames(frames: Iterable[np.ndarray], k: int = 4) -> list[np.ndarray]:
    """The stacks FrameStack would produce for one episode's frames (for tests and checks)."""
    fs = FrameStack(k)
    return [fs.push(f) for f in frames]
