"""Compiled kernel of the safe-set checker: exact distance from square cells to the hull of two
discs, cell by cell (the formulas of `safeset_check.cell_hull_distance`, without temporaries)."""

from __future__ import annotations

import math

from numba import njit

__all__ = ["square_hull_distances"]

# the square's corners, counter-clockwise
_SX = (-1.0, 1.0, 1.0, -1.0)
_SY = (-1.0, -1.0, 1.0, 1.0)


@njit(cache=True, inline="always")
def _box_distance(x, y, cx, cy, half):
    """Distance from point `(x, y)` to the closed square of half side `half` about `(cx, cy)`."""
    gx = max(abs(x - cx) - half, 0.0)
    gy = max(abs(y - cy) - half, 0.0)
    return math.hypot(gx, gy)


@njit(cache=True)
def _polygon_distance(x, y, quad, solid):
    """Distance from `(x, y)` to the convex counter-clockwise polygon `quad (4, 2)`; 0 inside
    unless the polygon has no area (`solid` False)."""
    inside = solid
    best = math.inf
    for i in range(4):
        ux, uy = quad[i, 0], quad[i, 1]
        ex, ey = quad[(i + 1) % 4, 0] - ux, quad[(i + 1) % 4, 1] - uy
        rx, ry = x - ux, y - uy
        if ex * ry - ey * rx < 0:
            inside = False
        length2 = ex * ex + ey * ey
        lam = 0.0
        if length2 > 0:
            lam = min(max((rx * ex + ry * ey) / length2, 0.0), 1.0)
        dx, dy = rx - lam * ex, ry - lam * ey
        best = min(best, math.sqrt(dx * dx + dy * dy))
    return 0.0 if inside else best


@njit(cache=True, inline="always")
def _side(ox, oy, ux, uy, wx, wy):
    return (ux - ox) * (wy - oy) - (uy - oy) * (wx - ox)


@njit(cache=True)
def _crosses(px, py, qx, qy, quad):
    """Whether segment `p q` crosses an edge of `quad` at a point inside both (strictly)."""
    for j in range(4):
        ux, uy = quad[j, 0], quad[j, 1]
        wx, wy = quad[(j + 1) % 4, 0], quad[(j + 1) % 4, 1]
        if (_side(px, py, qx, qy, ux, uy) * _side(px, py, qx, qy, wx, wy) < 0
                and _side(ux, uy, wx, wy, px, py) * _side(ux, uy, wx, wy, qx, qy) < 0):
            return True
    return False


@njit(cache=True)
def square_hull_distances(cx, cy, half, ax, ay, ra, bx, by, rb, quad, has_quad, solid, out):
    """`out[i]`: distance from the square of half side `half` about `(cx[i], cy[i])` to
    `conv(Disc(a, ra) U Disc(b, rb))`: the least of the two disc distances and, when the discs
    have a tangent quadrilateral `quad`, the polygon-polygon distance to it (0 if edges cross,
    else the least vertex-to-polygon distance either way)."""
    for i in range(cx.shape[0]):
        x, y = cx[i], cy[i]
        best = min(max(_box_distance(ax, ay, x, y, half) - ra, 0.0), max(_box_distance(bx, by, x, y, half) - rb, 0.0))
        if has_quad and best > 0:
            gap = math.inf
            for v in range(4):
                gap = min(gap, _polygon_distance(x + half * _SX[v], y + half * _SY[v], quad, solid))
                gap = min(gap, _box_distance(quad[v, 0], quad[v, 1], x, y, half))
            if gap > 0:
                for v in range(4):
                    w = (v + 1) % 4
                    if _crosses(x + half * _SX[v], y + half * _SY[v], x + half * _SX[w], y + half * _SY[w], quad):
                        gap = 0.0
                        break
            best = min(best, gap)
        out[i] = best
