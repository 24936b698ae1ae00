"""Compiled kernel of the safe-set solver's cell test: the separating-direction gap from square
cells to the hull of two discs, cell by cell (the formulas of `cell_gap.cell_hull_gap`)."""

from __future__ import annotations

import math

from numba import njit

__all__ = ["hull_gaps"]

_CX = (1.0, 1.0, -1.0, -1.0)
_CY = (1.0, -1.0, 1.0, -1.0)


@njit(cache=True, inline="always")
def _phi(ux, uy, x, y, half, ax, ay, ra, bx, by, rb):
    """The separation along unit `u`: hull support minus square support."""
    return min(ux * ax + uy * ay - ra, ux * bx + uy * by - rb) - (ux * x + uy * y + half * (abs(ux) + abs(uy)))


@njit(cache=True)
def hull_gaps(cx, cy, half, ax, ay, ra, bx, by, rb, fixed, out):
    """`out[i]`: the largest separation of the square about `(cx[i], cy[i])` over the directions
    `fixed (k, 2)` and those from each corner towards each disc centre (a lower bound on the
    distance, exact when positive)."""
    for i in range(cx.shape[0]):
        x, y = cx[i], cy[i]
        best = -math.inf
        for d in range(fixed.shape[0]):
            best = max(best, _phi(fixed[d, 0], fixed[d, 1], x, y, half, ax, ay, ra, bx, by, rb))
        for centre in range(2):
            px, py = (ax, ay) if centre == 0 else (bx, by)
            for v in range(4):
                gx, gy = px - (x + half * _CX[v]), py - (y + half * _CY[v])
                length = math.hypot(gx, gy)
                ux, uy = (gx / length, gy / length) if length > 0 else (1.0, 0.0)
                best = max(best, _phi(ux, uy, x, y, half, ax, ay, ra, bx, by, rb))
        out[i] = best
