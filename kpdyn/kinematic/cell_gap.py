"""Distance from square cells to the hull of two discs, by separating directions.

For convex sets `S` and `H` and any unit vector `u`, `dist(S, H) >= min_{y in H} u.y - max_{x in
S} u.x` (weak duality), with equality at the direction `u*` from the nearest point of `S` to
the nearest point of `H`. For a square `S` (centre `c`, half side `s`) and `H = conv(Disc(a, ra)
U Disc(b, rb))` both support functions are closed forms:

    phi(u) = min(u.a - ra, u.b - rb) - u.c - s (|u_x| + |u_y|).

`u*` is one of a finite set: if the nearest point of `S` lies inside an edge, `u*` is that edge's
normal (an axis direction); if it is a corner `q`, `u*` points from `q` to its nearest point of
`H`, which lies on an arc (direction to that disc's centre) or on a tangent side (that side's
inward normal). The maximum of `phi` over these 14 directions is therefore the distance when
the sets are apart, and a lower bound always (so a cell it clears is truly clear).
"""

from __future__ import annotations

import math

import numpy as np

from ._cell_gap_kernels import hull_gaps

__all__ = ["cell_hull_gap", "cells_clear_hull"]

_AXES = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])


def _tangent_normals(a, ra, b, rb) -> np.ndarray:
    """Inward normals `(k, 2)` of the hull's two tangent sides (none when one disc holds the other)."""
    d = float(np.hypot(*(b - a)))
    if d + min(ra, rb) <= max(ra, rb):
        return np.zeros((0, 2))
    e = (b - a) / d
    n = np.array([-e[1], e[0]])
    s = (rb - ra) / d
    c = math.sqrt(max(0.0, 1.0 - s * s))
    return np.array([s * e + c * n, s * e - c * n])


def cell_hull_gap(centres, half: float, a, ra: float, b, rb: float) -> np.ndarray:
    """Lower bound (exact when positive) on the distance from each closed square of half side
    `half` about `centres (..., 2)` to `conv(Disc(a, ra) U Disc(b, rb))`; <= 0 where they may meet."""
    c = np.asarray(centres, float)
    a, b = np.asarray(a, float), np.asarray(b, float)
    fixed = np.ascontiguousarray(np.concatenate([_AXES, _tangent_normals(a, ra, b, rb)]))
    flat = c.reshape(-1, 2)
    out = np.empty(len(flat))
    hull_gaps(np.ascontiguousarray(flat[:, 0]), np.ascontiguousarray(flat[:, 1]), float(half), float(a[0]),
              float(a[1]), float(ra), float(b[0]), float(b[1]), float(rb), fixed, out)
    return out.reshape(c.shape[:-1])


def cells_clear_hull(centres, half: float, a, ra: float, b, rb: float, eps: float) -> np.ndarray:
    """Squares certainly apart from the hull by more than `eps`: the gap must exceed a thousandth
    more than `eps`, so that the checker's exact distance (computed another way, `eps` its own
    slack) cannot round the other way."""
    return cell_hull_gap(centres, half, a, ra, b, rb) > eps * (1.0 + 1e-3)
