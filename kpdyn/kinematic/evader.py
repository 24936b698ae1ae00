"""Evader certificates: proofs that the pursuers cannot pin the evader down.

With capture radius 0 and `k < 1`, a pursuer at `x != p_s` can block a lane out of `s` only if the
lane's direction is within `arcsin(k)` of the direction from `p_s` to `x` (the region lies in that
sector). So `m` pursuers block all lanes out of `s` only if `m` closed arcs of width `2 arcsin k`
cover the lane directions. If at every anchor they cannot, some lane is always free: the evader
leaves along it at once, every time, and is never caught (from any start with no pursuer already
on the ball). The smallest cover width `w_s(m)` is computed exactly.

The evader may also keep to a subset `A` of anchors (using only lanes inside `A`); the certificate
takes the best such subset (all subsets for `n <= 12`), and then holds for starts in `A`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..game import Game
from ..layout import Layout
from ..numerics import ANGLE_TOL

__all__ = ["EvaderCertificate", "cover_width", "evader_speed_bound", "evader_certificate"]


@dataclass(frozen=True)
class EvaderCertificate:
    """The evader escapes from every start at speed ratios `k < speed_bound`.

    `widths[i]` is the smallest width (rad) of `m` arcs covering the lane directions out of
    `anchors[i]` towards the other anchors of `anchors`.
    """

    pursuers: int
    widths: tuple[float, ...]
    speed_bound: float
    reason: str
    anchors: tuple[int, ...] = ()
    kind: str = "angular"


def cover_width(directions, arcs: int) -> float:
    """Smallest `w` (rad) such that `arcs` closed arcs of width `w` cover the given angles."""
    a = np.sort(np.mod(np.asarray(directions, float), 2 * np.pi))
    n = len(a)
    if arcs >= n:
        return 0.0
    ext = np.concatenate([a, a + 2 * np.pi])
    best = 2 * np.pi
    for start in range(n):  # an optimal cover has an arc starting at some direction
        window = ext[start:start + n]
        # widths needed when splitting the circular sequence starting here into `arcs` runs:
        # binary search over candidate widths window[j] - window[i]
        cands = np.unique((window[None, :] - window[:, None])[np.triu_indices(n)])
        lo, hi = 0, len(cands) - 1
        while lo < hi:
            mid = (lo + hi) // 2
            if _runs(window, cands[mid]) <= arcs:
                hi = mid
            else:
                lo = mid + 1
        best = min(best, float(cands[lo]))
    return best


def _runs(window, width) -> int:
    count, i, n = 0, 0, len(window)
    while i < n:
        count += 1
        j = i
        while j < n and window[j] - window[i] <= width:
            j += 1
        i = j
    return count


def _directions(layout: Layout, s: int, among) -> np.ndarray:
    d = layout.anchors[[t for t in among if t != s]] - layout.anchors[s]
    return np.arctan2(d[:, 1], d[:, 0])


def _bound(width: float) -> float:
    return 1.0 if width >= math.pi else math.sin(width / 2)


def evader_speed_bound(layout: Layout, pursuers: int, capture_radius: float = 0.0) -> EvaderCertificate:
    """The angular certificate for a layout: the evader wins below `speed_bound` from starts in
    `anchors`, keeping to those anchors.

    Memoised on the anchors' coordinates: a bracket asks for it at every probe, and with n = 12
    its 4,095 subsets take about 5 s.
    """
    a = np.ascontiguousarray(layout.anchors, dtype=float)
    return _speed_bound(a.tobytes(), len(a), int(pursuers), capture_radius > 0)


@lru_cache(maxsize=64)
def _speed_bound(anchors: bytes, n: int, pursuers: int, radius: bool) -> EvaderCertificate:
    layout = Layout(np.frombuffer(anchors, dtype=float).reshape(n, 2))
    full = tuple(range(n))
    subsets = [full]
    if n <= 12:
        subsets = [tuple(i for i in range(n) if mask >> i & 1) for mask in range(1, 1 << n)]
        subsets = [a for a in subsets if len(a) >= 2]
    best = None
    for among in subsets:
        widths = tuple(cover_width(_directions(layout, s, among), pursuers) for s in among)
        value = _bound(min(widths))
        if best is None or value > best[0] + 1e-15 or (value >= best[0] - 1e-15 and len(among) > len(best[1])):
            best = (value, among, widths)
    bound, among, widths = best
    if radius:
        return EvaderCertificate(pursuers, widths, 0.0, "capture radius > 0: the angular argument does not apply",
                                 among)
    s = among[int(np.argmin(widths))]
    return EvaderCertificate(pursuers, widths, bound,
                             f"{pursuers} arcs of width 2 asin(k) cannot cover the lane directions at any "
                             f"anchor of {list(among)} for k < {bound:.6g} (tightest at anchor {s})", among)


def evader_certificate(game: Game, *, tol: float = ANGLE_TOL) -> EvaderCertificate | None:
    """The certificate if it proves an evader win in `game` (with angular slack `tol` rad)."""
    cert = evader_speed_bound(game.layout, game.pursuers, game.capture_radius)
    k = game.speed_ratio
    if k >= 1 or cert.speed_bound <= 0:
        return None
    if 2 * math.asin(k) + tol < min(cert.widths):
        return cert
    return None
