"""Blocking sets of an anchor as products of convex polygons, and distances to them.

The configurations of `m` pursuers that block every lane out of anchor `s` (some pursuer in each
lane's region, docs/model.md section 1) are a union over partitions of the lanes into `m` groups
(some empty) of products: pursuer `j` stands in the intersection of its group's regions. Regions
are polygons (`regions.region_polygon`: inscribed, so every point found here blocks, or
circumscribed). Where a group's regions meet only at the anchor (capture radius 0), the set is the
anchor itself.

`BlockingSets(game, s)(x)` is the distance from configurations `x` to that union in the norm
`max_j |x_j - y_j|` (distance units); `nearest` gives a configuration where it is attained.
Used to propose synthesis targets (`projected.projected_targets`) and by the diagnostics in
`benchmarks/level_set_probe.py`. Nothing here is trusted by a verdict: every strategy built on it
is checked by `checker.check_strategy`.
"""

from __future__ import annotations

import itertools

import numpy as np

from ..game import Game
from ._blocking_kernels import closest_points, polygon_distances
from .regions import region_polygon

__all__ = ["BlockingSets", "level_samples"]


def _covers(n_lanes: int, m: int, index: dict):
    """Ordered partitions of the lanes into `m` groups that are keys of `index` (or empty), as tuples
    of `index` values (-1 for an empty group): lanes are placed one at a time, pruned as soon as a
    group's lanes have no common point. The keys must be closed under subsets (regions that meet
    have subsets that meet); the whole set met only at the anchor is added by the caller."""
    groups = [()] * m

    def place(lane):
        if lane == n_lanes:
            yield tuple(index[g] if g else -1 for g in groups)
            return
        for j in range(m):
            trial = groups[j] + (lane,)
            if trial in index:
                groups[j] = trial
                yield from place(lane + 1)
                groups[j] = trial[:-1]

    yield from place(0)


def _ccw(p: np.ndarray) -> np.ndarray:
    twice_area = np.dot(p[:, 0], np.roll(p[:, 1], -1)) - np.dot(p[:, 1], np.roll(p[:, 0], -1))
    return p if twice_area > 0 else p[::-1]


def _clip(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Intersection of convex counter-clockwise polygons `p` and `q` (Sutherland-Hodgman)."""
    out = p
    for a, b in zip(q, np.roll(q, -1, axis=0)):
        if not len(out):
            break
        side = (out - a) @ np.array([b[1] - a[1], a[0] - b[0]])  # <= 0 inside
        new = []
        for c, d, sc, sd in zip(out, np.roll(out, -1, axis=0), side, np.roll(side, -1)):
            if sc <= 0:
                new.append(c)
            if sc * sd < 0:
                new.append(c + sc / (sc - sd) * (d - c))
        out = np.array(new).reshape(-1, 2)
    return out


def _area(p: np.ndarray) -> float:
    if len(p) < 3:
        return 0.0
    return 0.5 * abs(np.dot(p[:, 0], np.roll(p[:, 1], -1)) - np.dot(p[:, 1], np.roll(p[:, 0], -1)))


def _edges_only(p: np.ndarray) -> np.ndarray:
    """Polygon `p` without its zero-length edges (a point stays a point), contiguous for the kernels."""
    if len(p) > 1:
        p = p[np.hypot(*(p - np.roll(p, -1, axis=0)).T) > 1e-12]
    return np.ascontiguousarray(p, dtype=float)


class BlockingSets:
    """`phi_s`: the blocking sets of anchor `s` as products of convex polygons, one per pursuer.

    A pursuer blocking the lanes `A` stands in the intersection of their regions; a blocking
    configuration is a partition of the lanes into `m` such sets (some empty). When the regions of
    `A` meet only at the anchor (capture radius 0), the set is the anchor itself.
    """

    def __init__(self, game: Game, s: int, *, inner: bool = False, segments: int = 96):
        lanes = game.layout.lanes_from(s)
        regions = [_ccw(region_polygon(game, lane, inner=inner, segments=segments)) for lane in lanes]
        n_lanes, m = len(lanes), game.pursuers
        polygons = {}
        for size in range(1, n_lanes + 1):
            for group in itertools.combinations(range(n_lanes), size):
                if size > 1 and any(tuple(g for g in group if g != i) not in polygons for i in group):
                    continue
                p = regions[group[0]]
                for i in group[1:]:
                    p = _clip(p, regions[i])
                if _area(p) > 1e-10 * game.layout.scale ** 2:
                    polygons[group] = p
        every = tuple(range(n_lanes))
        polygons.setdefault(every, game.layout.anchors[s][None, :])
        self.polygons = list(polygons.values())
        self._edged = [_edges_only(p) for p in self.polygons]  # what the kernels take
        self._vertices = np.concatenate(self._edged)
        self._offsets = np.cumsum([0] + [len(p) for p in self._edged])
        index = {group: i for i, group in enumerate(polygons)}
        covers = set(_covers(n_lanes, m, index))
        for j in range(m):
            covers.add(tuple(index[every] if i == j else -1 for i in range(m)))
        self.covers = np.array(sorted(covers))  # (C, m): polygon per pursuer, -1 for none

    def _cover_distances(self, x: np.ndarray) -> np.ndarray:
        """`(N, C)`: per configuration `x (N, m, 2)` and cover, the largest pursuer's distance."""
        n, m = x.shape[:2]
        d = np.zeros((n, m, len(self.polygons) + 1))  # the last column: no set, distance 0
        points = np.ascontiguousarray(x, dtype=float).reshape(-1, 2)
        d[:, :, :-1] = polygon_distances(points, self._vertices, self._offsets).reshape(n, m, len(self.polygons))
        return d[:, np.arange(m)[None, :], self.covers].max(axis=-1)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """`phi_s` of configurations `x (N, m, 2)` (distance units)."""
        return self._cover_distances(x).min(axis=1)

    def nearest(self, x: np.ndarray, inward: float = 1e-6) -> np.ndarray:
        """A nearest blocking configuration `(N, m, 2)` to each of `x (N, m, 2)`, each point moved
        `inward` (distance units) towards its polygon's vertex mean, off the boundary."""
        cover = self.covers[self._cover_distances(x).argmin(axis=1)]  # (N, m)
        y = x.copy()
        for i, (p, edged) in enumerate(zip(self.polygons, self._edged)):
            q, j = np.nonzero(cover == i)
            if len(q):
                point = closest_points(np.ascontiguousarray(x[q, j], dtype=float), edged)
                towards = p.mean(axis=0) - point  # zero for a one-point set
                y[q, j] = point + inward * towards / np.maximum(np.hypot(*towards.T), 1e-300)[:, None]
        return y

    def sample_blocking(self, rng, count: int, low, high) -> np.ndarray:
        """Random blocking configurations `(count, m, 2)`; pursuers without a set anywhere in the box."""
        covers = self.covers[rng.integers(len(self.covers), size=count)]
        y = rng.uniform(low, high, (count, covers.shape[1], 2))
        for i, p in enumerate(self.polygons):
            q, j = np.nonzero(covers == i)
            if len(q):
                y[q, j] = rng.dirichlet(np.full(len(p), 0.3), size=len(q)) @ p
        return y


def level_samples(phi_s: BlockingSets, level: float, samples: int, rng, low, high) -> np.ndarray:
    """Configurations on the level set `phi_s = level` inside the box `[low, high]`: random
    blocking configurations pushed along random directions, bisected to 30 halvings."""
    y = phi_s.sample_blocking(rng, samples, low, high)
    d = rng.normal(size=y.shape)
    d /= np.abs(d).max(axis=(1, 2), keepdims=True)
    lo, hi = np.zeros(samples), np.full(samples, 2.0 * float(np.max(high - low)))
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        below = phi_s(y + mid[:, None, None] * d) < level
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    x = y + hi[:, None, None] * d
    return x[((x >= low) & (x <= high)).all(axis=(1, 2))]  # the pursuers may be taken inside the box
