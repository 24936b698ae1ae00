"""The order in which the ring's lens bound tries its angles `2 pi j / K` (solver and checker).

It only decides which directions are tried first: every direction gives a sound bound, so the
order costs time or completeness, never soundness.
"""

from __future__ import annotations

import math

from numba import njit

__all__ = ["bearing_window", "nth_direction"]


@njit(cache=True)
def bearing_window(px, py, qx, qy, K, window):
    """`(centre, tries)`: the middle angle index between the bearings of `(px, py)` and `(qx, qy)`
    (the shorter way round) and how many indices cover both, widened by `window` on each side."""
    step = 2 * math.pi / K
    iu = int(math.floor(math.atan2(py, px) / step + 0.5))
    iq = int(math.floor(math.atan2(qy, qx) / step + 0.5))
    span = (iq - iu) % K
    if span > K // 2:
        iu, span = iq, K - span
    return iu + span // 2, 2 * window + span + 1


@njit(cache=True)
def nth_direction(n, previous, centre, tries, K):
    """The `n`-th angle index to try, or -1 to skip: first `previous` (the last that worked, -1 if
    none) and its two neighbours on each side, then `tries` indices from `centre` outwards, then
    all `K` in turn."""
    if n < 5:
        if previous < 0:
            return -1
        return (previous + (n + 1) // 2 * (1 if n % 2 else -1)) % K
    m = n - 5
    if m < tries:
        return (centre + (m + 1) // 2 * (1 if m % 2 else -1)) % K
    return (m - tries) % K
