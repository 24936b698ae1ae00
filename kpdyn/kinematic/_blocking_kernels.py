"""Compiled kernels of `blocking`: nearest points of convex polygons, point by point, without the
`(points, edges, 2)` temporaries of a numpy version (which took 90 % of `projected_targets`)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["closest_points", "polygon_distances"]


@njit(cache=True, inline="always")
def _closest(x, y, p, lo, hi):
    """Nearest point of the convex counter-clockwise polygon `p[lo:hi]` (or point) to `(x, y)`:
    `(x, y)` itself where it is inside (left of or on every edge)."""
    if hi - lo == 1:
        return p[lo, 0], p[lo, 1]
    inside = True
    best, bx, by = math.inf, x, y
    for i in range(lo, hi):
        j = i + 1 if i + 1 < hi else lo
        ux, uy = p[i, 0], p[i, 1]
        ex, ey = p[j, 0] - ux, p[j, 1] - uy
        wx, wy = x - ux, y - uy
        if wx * ey - wy * ex > 0:
            inside = False
        t = min(max((wx * ex + wy * ey) / (ex * ex + ey * ey), 0.0), 1.0)
        fx, fy = ux + t * ex, uy + t * ey
        d = math.hypot(x - fx, y - fy)
        if d < best:
            best, bx, by = d, fx, fy
    if inside:
        return x, y
    return bx, by


@njit(cache=True)
def closest_points(x, p):
    """Nearest points `(N, 2)` of the polygon `p (E, 2)` (no zero-length edges) to `x (N, 2)`."""
    out = np.empty_like(x)
    for k in range(x.shape[0]):
        out[k, 0], out[k, 1] = _closest(x[k, 0], x[k, 1], p, 0, p.shape[0])
    return out


@njit(cache=True)
def polygon_distances(x, vertices, offsets):
    """Distances `(N, P)` from `x (N, 2)` to the polygons `vertices[offsets[i]:offsets[i + 1]]`."""
    out = np.empty((x.shape[0], offsets.shape[0] - 1))
    for k in range(x.shape[0]):
        for i in range(offsets.shape[0] - 1):
            cx, cy = _closest(x[k, 0], x[k, 1], vertices, offsets[i], offsets[i + 1])
            out[k, i] = math.hypot(x[k, 0] - cx, x[k, 1] - cy)
    return out

