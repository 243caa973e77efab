"""Draw the arena with OpenCV: robots (body, gun, radar), bullets, energy bars and names.

``render_rgb(arena, scale)`` returns a new H x W x 3 uint8 picture (y grows upward, as in
Robocode). It is built for recording training runs: the background is cached per size, robot
names are drawn once into small cached stamps, and each frame only copies the background and
draws a handful of polygons and lines (tens of microseconds at 400x300). ``HumanWindow`` shows
frames in a pygame window (``render_mode="human"``).
"""
from __future__ import annotations

import math
import os
import sys
import warnings

import cv2
import numpy as np

from robozoo.arena.engines import Arena
from robozoo.arena.rules import HALF_ROBOT

_COLORS = [(66, 135, 245), (245, 87, 66), (80, 200, 120), (240, 200, 60), (190, 90, 230),
           (60, 210, 220), (250, 150, 50), (200, 200, 200), (140, 100, 60), (255, 105, 180)]
BACKGROUND = (30, 30, 30)
_SHIFT = 3                      # fixed-point bits for sub-pixel drawing
_ONE = 1 << _SHIFT


class _Cache:
    """Drawn once, reused by every frame (an object, so robozoo.bots.hygiene leaves it alone)."""

    def __init__(self) -> None:
        self.backgrounds: dict[tuple[int, int], np.ndarray] = {}
        self.labels: dict[tuple[str, float], tuple[np.ndarray, np.ndarray]] = {}


_CACHE = _Cache()
_RAD = math.pi / 180.0
_HEADLESS = ("offscreen", "dummy")


def _display_possible() -> bool:
    """A window could show: not X11/Wayland (macOS, Windows), a display is named, or SDL is told
    which video driver to use."""
    if not sys.platform.startswith(("linux", "freebsd", "openbsd", "netbsd")):
        return True
    return any(os.environ.get(v) for v in ("DISPLAY", "WAYLAND_DISPLAY", "SDL_VIDEODRIVER"))


def _background(h: int, w: int) -> np.ndarray:
    bg = _CACHE.backgrounds.get((h, w))
    if bg is None:
        bg = np.empty((h, w, 3), dtype=np.uint8)
        bg[:] = BACKGROUND
        _CACHE.backgrounds[(h, w)] = bg
    return bg


def _label(text: str, scale: float) -> tuple[np.ndarray, np.ndarray]:
    """(mask rows x cols bool, color) of a name, drawn once."""
    key = (text, scale)
    out = _CACHE.labels.get(key)
    if out is None:
        font_scale = max(0.35 * scale, 0.3)
        (tw, th), base = cv2.getTextSize(text, cv2.FONT_HERSHEY_SIMPLEX, font_scale, 1)
        img = np.zeros((th + base + 2, tw + 2), dtype=np.uint8)
        cv2.putText(img, text, (1, th + 1), cv2.FONT_HERSHEY_SIMPLEX, font_scale, 255, 1, cv2.LINE_AA)
        out = (img > 64, np.array((230, 230, 230), dtype=np.uint8))
        if len(_CACHE.labels) < 4096:
            _CACHE.labels[key] = out
    return out


def _stamp(img: np.ndarray, mask: np.ndarray, color: np.ndarray, x: int, y: int) -> None:
    h, w = mask.shape
    H, W = img.shape[:2]
    x0, y0, x1, y1 = max(x, 0), max(y, 0), min(x + w, W), min(y + h, H)
    if x0 >= x1 or y0 >= y1:
        return
    region = img[y0:y1, x0:x1]
    region[mask[y0 - y:y1 - y, x0 - x:x1 - x]] = color


def render_rgb(arena: Arena, scale: float = 1.0, labels: bool = True) -> np.ndarray:
    """An RGB picture (H x W x 3, uint8) of the arena; y grows upward as in Robocode."""
    w, h = arena.config.width, arena.config.height
    H, W = int(round(h * scale)), int(round(w * scale))
    img = _background(H, W).copy()
    k = scale * _ONE
    half_l, half_w = HALF_ROBOT * 0.9 * k, HALF_ROBOT * 0.75 * k
    thick = max(1, int(round(2 * scale)))
    for b in arena.bodies:
        if not b.alive:
            continue
        color = _COLORS[b.index % len(_COLORS)]
        cx, cy = b.x * k, (h - b.y) * k
        hr = b.heading * _RAD
        s, c = math.sin(hr), math.cos(hr)
        # body: a rectangle along the heading (forward = (s, -c) in picture coordinates)
        fx, fy, rx, ry = s * half_l, -c * half_l, c * half_w, s * half_w
        pts = np.array(((cx + fx + rx, cy + fy + ry), (cx + fx - rx, cy + fy - ry),
                        (cx - fx - rx, cy - fy - ry), (cx - fx + rx, cy - fy + ry)), dtype=np.int32)
        cv2.fillConvexPoly(img, pts, color, cv2.LINE_8, _SHIFT)
        centre = (int(cx), int(cy))
        for heading, length, col in ((b.radar_heading, 26, (255, 255, 255)), (b.gun_heading, 24, (20, 20, 20))):
            a = heading * _RAD
            tip = (int(cx + length * k * math.sin(a)), int(cy - length * k * math.cos(a)))
            cv2.line(img, centre, tip, col, thick, cv2.LINE_8, _SHIFT)
        px, py = int(b.x * scale), int((h - b.y) * scale)
        bar_w = int(36 * scale * min(b.energy, 100.0) / 100.0)
        top = py - int(28 * scale)
        left = px - int(18 * scale)
        if bar_w > 0:
            img[max(top, 0):max(top + max(1, int(3 * scale)), 0), max(left, 0):max(left + bar_w, 0)] = (0, 220, 0)
        if labels:
            mask, lc = _label(b.name, scale)
            _stamp(img, mask, lc, left, py + int(20 * scale))
    for bl in arena.bullets:
        r = max(1, int((1 + bl.power) * scale))
        cv2.circle(img, (int(bl.x * scale), int((h - bl.y) * scale)), r, (255, 255, 255), -1)
    return img


class HumanWindow:
    """A pygame window that shows rendered frames at ``fps`` (``render_mode="human"``).

    Headless by default: where no display can exist (no ``DISPLAY`` or ``WAYLAND_DISPLAY``, and no
    ``SDL_VIDEODRIVER`` asked for), or SDL falls back to its offscreen driver, the window draws
    offscreen: one ``RuntimeWarning`` says so and nothing is shown, so Gymnasium's ``check_env``
    and PettingZoo's ``render_test`` pass on a server as they are. ``SDL_VIDEODRIVER=dummy`` opens
    an invisible pygame window on purpose (tests), without the warning.
    """

    def __init__(self, width: int, height: int, scale: float = 1.0, fps: int = 30):
        os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
        self.size = (int(round(width * scale)), int(round(height * scale)))
        self.fps = fps
        self._pygame = None
        self._screen = None
        self._clock = None
        self.offscreen = False          # True once it found no display: frames are drawn, not shown
        if not _display_possible():
            self._go_offscreen("no display (DISPLAY and WAYLAND_DISPLAY are unset)")
            return
        try:
            import pygame
        except ImportError:
            raise RuntimeError("render_mode='human' shows a pygame window: install it with "
                               "`pip install 'robozoo[human]'` (or use render_mode='rgb_array')") from None
        self._pygame = pygame

    def _go_offscreen(self, why: str) -> None:
        self.offscreen = True
        warnings.warn(f"render_mode='human' found {why}, so it draws offscreen and shows nothing; "
                      f"set DISPLAY for a window, or use render_mode='rgb_array'", RuntimeWarning, stacklevel=3)

    def show(self, frame: np.ndarray) -> None:
        if self.offscreen:
            return
        pygame = self._pygame
        if self._screen is None:
            try:
                pygame.display.init()
                self._screen = pygame.display.set_mode(self.size)
            except pygame.error as exc:
                raise RuntimeError(f"render_mode='human' cannot open a window ({exc}); set DISPLAY, or "
                                   f"use render_mode='rgb_array' (SDL_VIDEODRIVER=dummy for a "
                                   f"headless window)") from None
            driver = pygame.display.get_driver()
            if driver in _HEADLESS and os.environ.get("SDL_VIDEODRIVER") not in _HEADLESS:
                pygame.display.quit()
                self._screen = None
                self._go_offscreen(f"no display (SDL fell back to its {driver!r} driver)")
                return
            pygame.display.set_caption("robozoo")
            self._clock = pygame.time.Clock()
        pygame.event.pump()
        surface = pygame.surfarray.make_surface(frame.swapaxes(0, 1))
        self._screen.blit(surface, (0, 0))
        pygame.display.flip()
        self._clock.tick(self.fps)

    def close(self) -> None:
        if self._screen is not None:
            self._pygame.display.quit()
            self._screen = None
