"""Compiled kernel of the pair grid strategy: answer slacks minimised over the guard's reachable posts."""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["answer_slack"]


@njit(cache=True)
def answer_slack(dist, occupied, cap, targets, reach, ptr, idx, q, out):
    """`out[l, x] = reach[l] - min(cap[t, x], min over posts p in idx[ptr[l, q]:ptr[l, q + 1]] with
    occupied[t, p] of dist[t, p, x])`, `t = targets[l]` (`-inf` where the guard at `q` reaches no
    post). `dist (n, Q, N)` is read only on occupied rows: an empty row is `cap[t]`, the walk into
    capture, whatever the post. `out (L, N)`."""
    N = dist.shape[2]
    for l in range(targets.shape[0]):
        t = targets[l]
        lo, hi = ptr[l, q], ptr[l, q + 1]
        if lo == hi:
            for x in range(N):
                out[l, x] = -np.inf
            continue
        for x in range(N):
            out[l, x] = cap[t, x]
        for k in range(lo, hi):
            p = idx[k]
            if not occupied[t, p]:
                continue
            row = dist[t, p]
            for x in range(N):
                if row[x] < out[l, x]:
                    out[l, x] = row[x]
        for x in range(N):
            out[l, x] = reach[l] - out[l, x]
