"""Compiled kernel of the pair grid strategy: answer slacks minimised over the guard's reachable posts."""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["answer_slack"]


@njit(cache=True)
def answer_slack(dist, targets, reach, ptr, idx, q, out):
    """`out[l, x] = reach[l] - min over posts p in idx[ptr[l, q]:ptr[l, q + 1]] of dist[targets[l], p, x]`
    (`-inf` where the guard at post `q` reaches no post). `dist (n, Q, N)`, `out (L, N)`."""
    N = dist.shape[2]
    for l in range(targets.shape[0]):
        t = targets[l]
        lo, hi = ptr[l, q], ptr[l, q + 1]
        for x in range(N):
            out[l, x] = np.inf
        for k in range(lo, hi):
            row = dist[t, idx[k]]
            for x in range(N):
                if row[x] < out[l, x]:
                    out[l, x] = row[x]
        for x in range(N):
            out[l, x] = reach[l] - out[l, x]
