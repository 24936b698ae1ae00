"""Formations (paper, section 6, Algorithm 1, generalised): configurations blocking a set of lanes.

A formation against lanes `L` is `m` points, each blocking a *group* of lanes whose regions share
a point. Finding one is a set cover. The search here is exact for the groups it considers:

1. a group's best common margin is, by Helly's theorem in the plane, the least margin of its
   triples; each pair or triple is solved once (cone program of `conic.best_common_point`) and
   memoised; pairs whose regions are too far apart to meet are pruned by a segment-distance bound;
2. an optimal cover may be taken to be a partition (dropping a lane from a group never lowers its
   margin); whether lanes split into at most `m` groups of margin >= tau is decided by an exact
   backtracking search (pairwise-incompatible lanes first, compatibility as bit masks), and the
   largest such tau by bisection, which jumps to the margin each split found achieves.

No grid sampling is involved, so slivers near the critical speed are found.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from ..game import Game
from ..layout import Lane
from ..numerics import MARGIN_TOL
from ._partition_kernels import FOUND, NEED, new_state, place
from .conic import best_common_point
from .regions import LaneSet, lane_set, margins

__all__ = ["Formation", "GroupCache", "formation_for_lanes", "single_anchor_lanes", "cut_lanes",
           "leaving_lanes"]


@dataclass(frozen=True, eq=False)
class Formation:
    """A configuration `positions (m, 2)` blocking `lanes`; pursuer `j` blocks `groups[j]`.

    `margin` is the smallest margin (distance units) of any lane at its blocking pursuer; the
    formation is valid when `margin > 0`. `kind` is `"anchor"`, `"cut"`, `"leaving"` or `"lanes"`.
    """

    lanes: tuple[Lane, ...]
    positions: np.ndarray
    groups: tuple[tuple[Lane, ...], ...]
    margin: float
    kind: str = "lanes"
    label: str = ""


def _segment_distance(a0, a1, b0, b1) -> float:
    def point_seg(p, s0, s1):
        d = s1 - s0
        t = np.clip(np.dot(p - s0, d) / max(np.dot(d, d), 1e-300), 0.0, 1.0)
        return float(np.hypot(*(p - s0 - t * d)))

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    if (cross(a0, a1, b0) * cross(a0, a1, b1) < 0) and (cross(b0, b1, a0) * cross(b0, b1, a1) < 0):
        return 0.0
    return min(point_seg(a0, b0, b1), point_seg(a1, b0, b1), point_seg(b0, a0, a1), point_seg(b1, a0, a1))


class GroupCache:
    """Best common points of lane groups of one game, memoised by the set of global lane indices.

    `lanes` (default: the game's interception regions, every lane in layout order) may be any
    other convex regions of the same lanes, such as the dynamic layer's inner regions.
    """

    def __init__(self, game: Game, *, tol: float = MARGIN_TOL, lanes: LaneSet | None = None):
        self.game = game
        self.lanes = lane_set(game) if lanes is None else lanes
        self.index = {(lane.source, lane.target): i for i, lane in enumerate(game.layout.lanes)}
        self.tol = tol * game.layout.scale
        self._best: dict[frozenset, tuple[np.ndarray, float]] = {}
        self._near = self._compatibility(self.lanes)

    @staticmethod
    def _compatibility(ls: LaneSet) -> np.ndarray:
        ends = ls.starts + ls.lengths[:, None] * ls.directions
        reach = ls.radius() + ls.speed_ratio * ls.lengths
        n = len(ls)
        near = np.zeros((n, n), dtype=bool)
        for i in range(n):
            for j in range(i + 1, n):
                d = _segment_distance(ls.starts[i], ends[i], ls.starts[j], ends[j])
                near[i, j] = near[j, i] = d <= reach[i] + reach[j]
        return near

    @property
    def solves(self) -> int:
        """Cone programs solved so far."""
        return len(self._best)

    def best(self, group: frozenset) -> tuple[np.ndarray, float]:
        """Best common point of a group of global lane indices, and its margin."""
        hit = self._best.get(group)
        if hit is None:
            hit = self._best[group] = best_common_point(self.lanes, sorted(group))
        return hit

    def margin(self, group: frozenset) -> float:
        """Common margin of a group: exact conic value for <= 3 lanes, by Helly's theorem beyond.

        In the plane, convex sets `{margin_l >= tau}` share a point iff every three of them do,
        so a group's best common margin is the least over its triples.
        """
        if len(group) <= 3:
            return self.best(group)[1]
        items = sorted(group)
        return min(self.best(frozenset(t))[1] for t in itertools.combinations(items, 3))

    def pair(self, a: int, b: int) -> float:
        """Common margin of lanes `a`, `b` (-inf if their regions are far apart)."""
        return self.best(frozenset((a, b)))[1] if self._near[a, b] else -np.inf

    def triple(self, a: int, b: int, c: int) -> float:
        """Common margin of three lanes."""
        if not (self._near[a, b] and self._near[a, c] and self._near[b, c]):
            return -np.inf
        return self.best(frozenset((a, b, c)))[1]


def _every_order(i: int, j: int, k: int):
    """Index of the six entries `(i, j, k)`, `(i, k, j)`, ... of an `(n, n, n)` array."""
    return tuple(np.array(list(itertools.permutations((i, j, k)))).T)


class _Partitioner:
    """Exact search for a split of lanes `members` (global indices) into groups with a common margin.

    Pair margins are read once into a matrix; triples come from the cache when a search needs them.
    """

    def __init__(self, members, cache: GroupCache):
        self.members, self.cache = list(members), cache
        n = len(self.members)
        self.pair = np.full((n, n), -np.inf)
        points = np.zeros((n, n, 2))
        for i, a in enumerate(self.members):
            points[i, i], self.pair[i, i] = cache.best(frozenset([a]))
            for j in range(i + 1, n):
                self.pair[i, j] = self.pair[j, i] = cache.pair(a, self.members[j])
                if self.pair[i, j] > -np.inf:
                    points[i, j] = points[j, i] = cache.best(frozenset((a, self.members[j])))[0]
        # attained lower bound of every triple margin: the best of the three pair points, each
        # at its least margin over the three lanes; a cone program only where this is not enough
        at = np.minimum(self.pair[:, :, None], margins(cache.lanes, points)[:, :, self.members])  # (n, n, n)
        self.lower = np.maximum(np.maximum(at, at.transpose(0, 2, 1)), at.transpose(2, 1, 0))
        self._values = np.full((n, n, n), np.nan)  # triple margins solved so far, in every order

    def _triple(self, i: int, j: int, k: int) -> float:
        """Common margin of lanes `i, j, k` (local indices): a cone program, cached."""
        value = self._values[i, j, k]
        if np.isnan(value):
            value = self.cache.triple(*(self.members[t] for t in sorted((i, j, k))))
            self._values[_every_order(i, j, k)] = value
        return float(value)

    def split(self, m: int, tau: float, budget: int):
        """At most `m` groups (frozensets of global indices), each of common margin >= tau; None
        if there is none or the search took more than `budget` steps."""
        ok = self.pair >= tau
        if not ok.diagonal().all():
            return None
        np.fill_diagonal(ok, False)
        order = self._order(ok, m)
        if order is None:
            return None
        groups = self._place(ok, order, m, tau, budget)
        if groups is None:
            return None
        return [frozenset(self.members[i] for i in g) for g in groups]

    @staticmethod
    def _order(ok: np.ndarray, m: int) -> list[int] | None:
        """The order lanes are placed in (local indices), or None if more than `m` groups are needed.

        Lanes that pairwise cannot share a group need groups of their own: a greedy clique of
        them goes first (no symmetric branching); more than `m` of them settles the answer.
        The rest follow by how few lanes they are compatible with.
        """
        by_freedom = [int(i) for i in np.argsort(ok.sum(axis=1), kind="stable")]
        clique = []
        for i in by_freedom:
            if all(not ok[i, c] for c in clique):
                clique.append(i)
        if len(clique) > m:
            return None
        return clique + [i for i in by_freedom if i not in clique]

    def _place(self, ok: np.ndarray, order: list[int], m: int, tau: float, budget: int) -> list[list[int]] | None:
        """Backtracking: put each lane of `order` into one of at most `m` groups whose lanes
        pairwise (`ok`) and triple-wise share a point of margin >= tau; the groups (local
        indices), or None if there are none or `budget` steps did not settle it.

        Compiled (`_partition_kernels.place`); it stops at each triple not known yet, which is
        solved here and cached, and resumes, so it takes the same steps as a plain recursion.
        """
        n = len(order)
        tri = np.where(self.lower >= tau, 1, np.where(np.isnan(self._values), -1, self._values >= tau)).astype(np.int8)
        st = new_state(n, m)
        args = (np.asarray(order, dtype=np.int64), np.ascontiguousarray(ok), tri, m, budget, st["state"], st["phase"],
                st["choice"], st["width"], st["members"], st["sizes"], st["allowed"], st["saved"], st["need"])
        while True:
            status = place(*args)
            if status != NEED:
                break
            i, j, k = (int(v) for v in st["need"])
            tri[_every_order(i, j, k)] = self._triple(i, j, k) >= tau
        if status != FOUND:
            return None
        return [[int(v) for v in st["members"][g, :st["sizes"][g]]] for g in range(int(st["state"][1]))]


def formation_for_lanes(game: Game, lanes, *, kind: str = "lanes", label: str = "",
                        cache: GroupCache | None = None, tol: float = MARGIN_TOL, bisections: int = 24,
                        budget: int = 100_000) -> Formation | None:
    """The formation against `lanes` with the largest margin, or None if none exists.

    `tol` (relative to the layout's diameter) is the least margin that counts as blocking;
    the margin is maximised to within `2**-bisections` of the largest lane margin. A partition
    search that exceeds `budget` steps counts as failed, so the result is never optimistic.
    """
    cache = cache or GroupCache(game, tol=tol)
    lanes = tuple(lanes)
    members = sorted({cache.index[(lane.source, lane.target)] for lane in lanes})
    m = game.pursuers
    if m == 1:  # one group: every lane
        whole = frozenset(members)
        x, margin = cache.best(whole)
        if margin <= cache.tol:
            return None
        return Formation(lanes, x[None, :].copy(), (lanes,), margin, kind, label)
    search = _Partitioner(members, cache)
    best = search.split(m, cache.tol, budget)
    if best is None:
        return None
    lo = min(cache.best(g)[1] for g in best)  # attained by the group's common point, so feasible
    hi = float(search.pair.diagonal().max())
    for _ in range(bisections):  # largest threshold at which a partition exists
        if hi - lo <= 2.0 ** -bisections * hi:
            break
        mid = 0.5 * (lo + hi)
        found = search.split(m, mid, budget)
        if found is None:
            hi = mid
        else:
            best, lo = found, max(mid, min(cache.best(g)[1] for g in found))
    groups = list(best)
    groups = [g for g in groups if g]
    margin = min(cache.best(g)[1] for g in groups)
    if margin <= cache.tol:  # a split accepted on bounds, whose cone points fall short by rounding
        return None
    points = [cache.best(g)[0] for g in groups]
    while len(points) < m:  # spare pursuers double the weakest group
        weakest = min(range(len(groups)), key=lambda j: cache.best(groups[j])[1] if groups[j] else np.inf)
        points.append(points[weakest].copy())
        groups.append(frozenset())
    all_lanes = game.layout.lanes
    return Formation(lanes=lanes, positions=np.array(points),
                     groups=tuple(tuple(all_lanes[i] for i in sorted(g)) for g in groups),
                     margin=margin, kind=kind, label=label)


def single_anchor_lanes(game: Game, anchor: int) -> tuple[Lane, ...]:
    """Every lane out of `anchor`: blocking them all pins the evader resting there."""
    return game.layout.lanes_from(anchor)


def cut_lanes(game: Game, side) -> tuple[Lane, ...]:
    """Every lane crossing the cut `side | rest`, in both directions."""
    side = set(side)
    return tuple(l for l in game.layout.lanes if (l.source in side) != (l.target in side))


def leaving_lanes(game: Game, side) -> tuple[Lane, ...]:
    """Every lane leaving the set `side`: confines an evader inside it."""
    side = set(side)
    return tuple(l for l in game.layout.lanes if l.source in side and l.target not in side)
