"""Compiled kernel of the grid pursuer strategy: one round of reposition growth at one anchor."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["grow_round"]

# the 8 grid neighbours (row step, column step)
_STEPS = np.array([[-1, -1], [-1, 0], [-1, 1], [0, -1], [0, 1], [1, -1], [1, 0], [1, 1]], dtype=np.int64)


@njit(cache=True)
def _edge_ok(held_x, held_y, slack, q, y, d, delta, lanes):
    """Move from point `q` to point `y` (`-1`: the capture point) `d` away: every lane held at both
    ends, or answered from one end with `d + delta` to spare, so that the same node answers the
    other (`slack[l, q]`: reach minus the distance to the nearest answering node)."""
    both = held_x & held_y
    for l in range(lanes):
        if (both >> l) & 1:
            continue
        if slack[l, q] < d + delta and (y < 0 or slack[l, y] < d + delta):
            return False
    return True


@njit(cache=True)
def grow_round(rank, parent, held, slack, base, ny, nx, h, delta, lanes, seeds, seed_dist, capture_held, capture_id):
    """Grow the ranked points of one anchor by 8-connected moves; returns how many were added.

    `rank (N,)` (-1: unranked) and `parent (N,)` are updated in place for the `ny * nx` grid of
    side `h`; `held (N,)` are lane bit masks; `slack (lanes, N)` as in `_edge_ok`. Every point
    ranked before the call is a depth-0 source; a new point gets rank `base + depth`. `seeds`
    are points tried first, at depth 1, for a straight move to the capture point (id
    `capture_id`, bit mask `capture_held`) at distances `seed_dist`.
    """
    n = ny * nx
    depth = np.full(n, -1, dtype=np.int64)
    queue = np.empty(n, dtype=np.int64)
    head, tail = 0, 0
    for q in range(n):
        if rank[q] >= 0:
            depth[q] = 0
            queue[tail] = q
            tail += 1
    added = 0
    for i in range(seeds.shape[0]):
        q = seeds[i]
        if rank[q] < 0 and depth[q] < 0 and _edge_ok(held[q], capture_held, slack, q, -1, seed_dist[i], delta,
                                                     lanes):
            depth[q] = 1
            rank[q] = base + 1
            parent[q] = capture_id
            queue[tail] = q
            tail += 1
            added += 1
    diag = h * math.sqrt(2.0)
    while head < tail:
        y = queue[head]
        head += 1
        iy, ix = y // nx, y % nx
        for k in range(8):
            jy, jx = iy + _STEPS[k, 0], ix + _STEPS[k, 1]
            if jy < 0 or jy >= ny or jx < 0 or jx >= nx:
                continue
            x = jy * nx + jx
            if depth[x] >= 0:
                continue
            d = diag if _STEPS[k, 0] != 0 and _STEPS[k, 1] != 0 else h
            if _edge_ok(held[x], held[y], slack, x, y, d, delta, lanes):
                depth[x] = depth[y] + 1
                rank[x] = base + depth[x]
                parent[x] = y
                queue[tail] = x
                tail += 1
                added += 1
    return added
