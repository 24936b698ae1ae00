"""Compiled bottleneck assignments for more pursuers than permutations can be enumerated for.

Dynamic programming over subsets of targets: `best[S]` is the least bottleneck with which rows
`0 .. |S|-1` take the targets in `S`, so `best[S] = min_{j in S} max(best[S - j], c[|S|-1, j])`.
That is exact (the same entries, compared, never summed) and costs `O(2^m m)` per pair, against
`m!` permutations: 384 steps at m = 6, 11,264 at m = 10.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["bottleneck_values_dp", "bottleneck_batch_dp", "MAX_DP_PURSUERS"]

# 2^m floats of table per call: 16 pursuers take 0.5 MB; beyond that the matching path is used
MAX_DP_PURSUERS = 16


@njit(cache=True)
def _costs(starts, targets, c):
    m = starts.shape[0]
    for i in range(m):
        for j in range(m):
            c[i, j] = math.hypot(starts[i, 0] - targets[j, 0], starts[i, 1] - targets[j, 1])


@njit(cache=True)
def _bottleneck(c, best, rows):
    """Fill `best` for cost matrix `c`; `rows[S]` = |S| - 1. Returns the bottleneck value."""
    m = c.shape[0]
    best[0] = -np.inf
    for mask in range(1, 1 << m):
        i = rows[mask]
        v = np.inf
        for j in range(m):
            if (mask >> j) & 1:
                cand = max(best[mask ^ (1 << j)], c[i, j])
                if cand < v:
                    v = cand
        best[mask] = v
    return best[(1 << m) - 1]


def _rows(m: int) -> np.ndarray:
    return np.array([bin(s).count("1") - 1 for s in range(1 << m)], dtype=np.int64)


@njit(cache=True)
def _values(starts, targets, rows):
    m = starts.shape[0]
    c = np.empty((m, m))
    best = np.empty(1 << m)
    out = np.empty(targets.shape[0])
    for w in range(targets.shape[0]):
        _costs(starts, targets[w], c)
        out[w] = _bottleneck(c, best, rows)
    return out


def bottleneck_values_dp(starts: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """Bottleneck values from `starts (m, 2)` to each of `targets (W, m, 2)`: `(W,)`, distance units."""
    s = np.ascontiguousarray(starts, dtype=float)
    t = np.ascontiguousarray(targets, dtype=float).reshape(-1, len(s), 2)
    return _values(s, t, _rows(len(s)))


@njit(cache=True)
def _batch(starts, targets, rows, perms, values):
    """Per pair: the bottleneck value, then the least-sum assignment among entries <= it."""
    B, m = starts.shape[0], starts.shape[1]
    c = np.empty((m, m))
    best = np.empty(1 << m)
    total = np.empty(1 << m)
    pick = np.empty(1 << m, dtype=np.int64)
    for b in range(B):
        _costs(starts[b], targets[b], c)
        v = _bottleneck(c, best, rows)
        values[b] = v
        total[0] = 0.0
        for mask in range(1, 1 << m):
            i = rows[mask]
            t = np.inf
            pick[mask] = -1
            for j in range(m):
                if (mask >> j) & 1 and c[i, j] <= v:
                    cand = total[mask ^ (1 << j)] + c[i, j]
                    if cand < t:
                        t, pick[mask] = cand, j
            total[mask] = t
        mask = (1 << m) - 1
        for i in range(m - 1, -1, -1):
            j = pick[mask]
            perms[b, i] = j
            mask ^= 1 << j


def bottleneck_batch_dp(starts: np.ndarray, targets: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Bottleneck assignments of pairs `starts, targets (B, m, 2)`: `(perms (B, m), values (B,))`.

    Among the assignments of least bottleneck, one of least total distance, as `bottleneck_kernel`.
    """
    s = np.ascontiguousarray(starts, dtype=float)
    t = np.ascontiguousarray(targets, dtype=float)
    B, m = s.shape[:2]
    perms = np.empty((B, m), dtype=np.intp)
    values = np.empty(B)
    _batch(s, t, _rows(m), perms, values)
    return perms, values
