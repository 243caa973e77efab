"""Hit tests on the robots' 36x36 axis-aligned boxes: bullets, rams and radar sweeps."""
from __future__ import annotations

from robozoo.arena import libm, rules


def boxes_overlap(x1: float, y1: float, x2: float, y2: float) -> bool:
    """Two robot boxes centred at (x1, y1) and (x2, y2) overlap (touching is not overlap)."""
    return abs(x1 - x2) < rules.ROBOT_SIZE and abs(y1 - y2) < rules.ROBOT_SIZE


def box_intersects_segment(cx: float, cy: float, x1: float, y1: float, x2: float, y2: float) -> bool:
    """The segment (x1, y1)-(x2, y2) touches the robot box centred at (cx, cy) (Liang-Barsky).

    NaN-safe: a segment or box with a NaN (or infinite) coordinate touches nothing. (Every
    comparison with NaN is False, so without this check NaN fell through to "hit".)
    """
    if not libm.isfinite(x1 + y1 + x2 + y2 + cx + cy):
        return False
    xmin, xmax = cx - rules.HALF_ROBOT, cx + rules.HALF_ROBOT
    ymin, ymax = cy - rules.HALF_ROBOT, cy + rules.HALF_ROBOT
    if max(x1, x2) < xmin or min(x1, x2) > xmax or max(y1, y2) < ymin or min(y1, y2) > ymax:
        return False
    dx, dy = x2 - x1, y2 - y1
    ok, t0, t1 = _clip(-dx, x1 - xmin, 0.0, 1.0)        # left side
    if ok:
        ok, t0, t1 = _clip(dx, xmax - x1, t0, t1)       # right
    if ok:
        ok, t0, t1 = _clip(-dy, y1 - ymin, t0, t1)      # bottom
    if ok:
        ok, t0, t1 = _clip(dy, ymax - y1, t0, t1)       # top
    return ok


def _clip(p: float, q: float, t0: float, t1: float) -> tuple[bool, float, float]:
    """One side of Liang-Barsky: the part [t0, t1] of the segment still inside this side's
    half-plane (``p``: the side's share of the direction, ``q``: how far inside the start is),
    and False when nothing is left."""
    if p == 0.0:
        return not q < 0.0, t0, t1
    t = q / p
    if p < 0.0:
        if t > t1:
            return False, t0, t1
        return True, (t if t > t0 else t0), t1
    if t < t0:
        return False, t0, t1
    return True, t0, (t if t < t1 else t1)


def segments_intersect(ax: float, ay: float, bx: float, by: float,
                       cx: float, cy: float, dx: float, dy: float) -> bool:
    """Bullet segments AB and CD cross (Robocode's ``BulletPeer.intersect``).

    Solved parametrically, so parallel or collinear segments (and a zero-length one, like a
    bullet that has not moved yet) never intersect: two bullets flying along the same line in
    opposite directions pass through each other, as in Robocode.
    """
    denom = (dy - cy) * (bx - ax) - (dx - cx) * (by - ay)
    if denom == 0.0:
        return False
    ua = ((dx - cx) * (ay - cy) - (dy - cy) * (ax - cx)) / denom
    if ua < 0.0 or ua > 1.0:
        return False
    ub = ((bx - ax) * (ay - cy) - (by - ay) * (ax - cx)) / denom
    return 0.0 <= ub <= 1.0


def _heading_to(x: float, y: float, px: float, py: float) -> float:
    return libm.degrees(libm.atan2(px - x, py - y))


def _within_sweep(heading: float, start: float, extent: float) -> bool:
    rel = rules.normalize(heading - start)
    if extent >= 0.0:
        return -1e-12 <= rel <= extent + 1e-12
    return extent - 1e-12 <= rel <= 1e-12


def sector_intersects_box(x: float, y: float, radius: float, start: float, extent: float,
                          cx: float, cy: float) -> bool:
    """A radar sweep hits a robot box.

    The sweep is the pie slice of ``radius`` around (x, y) from heading ``start`` turning by
    ``extent`` degrees (clockwise positive), plus its starting ray, so that a radar that did not
    turn still sees along its line (as Robocode's scan does).
    """
    hs = libm.radians(start)
    if box_intersects_segment(cx, cy, x, y, x + radius * libm.sin(hs), y + radius * libm.cos(hs)):
        return True
    if extent == 0.0:
        return False
    he = libm.radians(start + extent)
    if box_intersects_segment(cx, cy, x, y, x + radius * libm.sin(he), y + radius * libm.cos(he)):
        return True
    r2 = radius * radius
    left, right = cx - rules.HALF_ROBOT, cx + rules.HALF_ROBOT
    bottom, top = cy - rules.HALF_ROBOT, cy + rules.HALF_ROBOT
    if (_corner_in_sweep(x, y, r2, left, bottom, start, extent) or _corner_in_sweep(x, y, r2, right, bottom, start, extent)
            or _corner_in_sweep(x, y, r2, right, top, start, extent) or _corner_in_sweep(x, y, r2, left, top, start, extent)):
        return True
    # the arc itself may cross a box edge while all corners lie outside the circle
    return (_arc_crosses_edge(x, y, radius, left, bottom, right, bottom, start, extent)
            or _arc_crosses_edge(x, y, radius, right, bottom, right, top, start, extent)
            or _arc_crosses_edge(x, y, radius, right, top, left, top, start, extent)
            or _arc_crosses_edge(x, y, radius, left, top, left, bottom, start, extent))


def _corner_in_sweep(x: float, y: float, r2: float, px: float, py: float, start: float, extent: float) -> bool:
    """The box corner (px, py) lies in the swept slice (within the radius, inside the sweep)."""
    return (px - x) ** 2 + (py - y) ** 2 <= r2 and _within_sweep(_heading_to(x, y, px, py), start, extent)


def _arc_crosses_edge(x: float, y: float, r: float, ax: float, ay: float, bx: float, by: float,
                      start: float, extent: float) -> bool:
    """The radar's circle of radius ``r`` around (x, y) meets the box edge (ax, ay)-(bx, by) at
    a point inside the sweep (the two roots of |a + t (b - a) - (x, y)| = r, in order)."""
    dx, dy = bx - ax, by - ay
    fx, fy = ax - x, ay - y
    a = dx * dx + dy * dy
    b = 2 * (fx * dx + fy * dy)
    c = fx * fx + fy * fy - r * r
    disc = b * b - 4 * a * c
    if a == 0.0 or disc < 0.0:
        return False
    s = libm.sqrt(disc)
    t = (-b - s) / (2 * a)
    if 0.0 <= t <= 1.0 and _within_sweep(_heading_to(x, y, ax + t * dx, ay + t * dy), start, extent):
        return True
    t = (-b + s) / (2 * a)
    return 0.0 <= t <= 1.0 and _within_sweep(_heading_to(x, y, ax + t * dx, ay + t * dy), start, extent)
