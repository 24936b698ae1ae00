"""The formations a strategy is built from: single-anchor, cut and leaving-set formations.

Sets of anchors are taken *contiguous* in the angular order about the anchors' centroid (for a
regular polygon: runs of consecutive vertices), which keeps the catalogue at O(n^2) lane sets.
Lane sets that a symmetry of the layout maps onto each other are solved once per orbit: the
formation's image is re-measured (`margins`) and used if it keeps the margin.
"""

from __future__ import annotations

import numpy as np

from ..game import Game
from ..numerics import MARGIN_TOL
from .formations import Formation, GroupCache, cut_lanes, formation_for_lanes, leaving_lanes, single_anchor_lanes
from .regions import margins
from .symmetry import Symmetry, layout_symmetries

__all__ = ["angular_order", "contiguous_sets", "formations_of", "formation_catalog", "centre"]


def angular_order(game: Game) -> list[int]:
    """Anchor indices sorted counter-clockwise about the centroid."""
    p = game.layout.anchors
    c = p.mean(axis=0)
    return [int(i) for i in np.argsort(np.arctan2(p[:, 1] - c[1], p[:, 0] - c[0]), kind="stable")]


def contiguous_sets(game: Game, sizes) -> list[tuple[int, ...]]:
    """Runs of angularly consecutive anchors of the given sizes (each set once, sorted)."""
    order, n = angular_order(game), game.layout.n
    out = []
    for size in sizes:
        for start in range(n):
            side = tuple(sorted(order[(start + i) % n] for i in range(size)))
            if side not in out:
                out.append(side)
    return out


def centre(game: Game) -> np.ndarray:
    """Every pursuer at the centroid of the anchors, `(m, 2)`."""
    return np.repeat(game.layout.anchors.mean(axis=0)[None, :], game.pursuers, axis=0)


_LANES = {"anchor": lambda game, side: single_anchor_lanes(game, side[0]), "cut": cut_lanes,
          "leaving": leaving_lanes}


def formations_of(game: Game, kind: str, sides, cache: GroupCache) -> list[Formation]:
    """The existing formations of one `kind` ("anchor", "cut", "leaving") over anchor sets `sides`."""
    images = _Images(game, cache)
    found = []
    for side in sides:
        label = f"anchor {side[0]}" if kind == "anchor" else f"{kind} {set(side)}"
        lanes = _LANES[kind](game, side)
        known, f = images.formation(lanes, kind, label)
        if not known:
            f = formation_for_lanes(game, lanes, kind=kind, label=label, cache=cache)
            images.add(f, lanes)
        if f is not None:
            found.append(f)
    return found


class _Images:
    """Formations (or their absence) known by symmetry, keyed by the set of global lane indices."""

    def __init__(self, game: Game, cache: GroupCache):
        self.game, self.cache = game, cache
        self.symmetries = [g for g in layout_symmetries(game.layout) if self._maps_regions(g)]
        self.known: dict[frozenset, tuple[Symmetry, Formation | None]] = {}

    def _maps_regions(self, g: Symmetry) -> bool:
        """Whether `g` maps every lane's region onto its image lane's (radii may differ per lane)."""
        ls, index = self.cache.lanes, self.cache.index
        image = [index[(g.perm[int(s)], g.perm[int(t)])] for s, t in zip(ls.sources, ls.targets)]
        return bool(np.allclose(np.broadcast_to(ls.radius(), ls.lengths.shape),
                                np.broadcast_to(ls.radius(), ls.lengths.shape)[image], rtol=0,
                                atol=1e-12 * self.game.layout.scale))

    def _keys(self, lanes) -> frozenset:
        return frozenset(self.cache.index[(lane.source, lane.target)] for lane in lanes)

    def add(self, f: Formation | None, lanes) -> None:
        """Record the images of `f`, the best formation against `lanes` (None: there is none)."""
        for g in self.symmetries:
            key = frozenset(self.cache.index[(g.perm[lane.source], g.perm[lane.target])] for lane in lanes)
            self.known.setdefault(key, (g, f))

    def formation(self, lanes, kind: str, label: str) -> tuple[bool, Formation | None]:
        """`(True, image)` of the formation known against `lanes`, `(True, None)` if the search found
        none for a lane set mapped onto `lanes` (leaving one out can only weaken the pursuers), and
        `(False, None)` if nothing is known or the image, re-measured, falls short of the original's
        margin (by more than rounding) or of the tolerance."""
        hit = self.known.get(self._keys(lanes))
        if hit is None:
            return False, None
        g, f = hit
        if f is None:
            return True, None
        all_lanes, index = self.game.layout.lanes, self.cache.index
        groups = tuple(tuple(sorted((all_lanes[index[(g.perm[l.source], g.perm[l.target])]] for l in group),
                                    key=lambda l: index[(l.source, l.target)])) for group in f.groups)
        positions = g.apply(f.positions)
        margin = min((float(margins(self.cache.lanes, positions[j])[[index[(l.source, l.target)] for l in group]].min())
                      for j, group in enumerate(groups) if group), default=np.inf)
        if not (margin > self.cache.tol and margin >= f.margin - 1e-9 * self.game.layout.scale):
            return False, None
        return True, Formation(tuple(lanes), positions, groups, margin, kind, label)


def formation_catalog(game: Game, *, cache: GroupCache | None = None, tol: float = MARGIN_TOL) -> list[Formation]:
    """Every existing single-anchor, contiguous cut and contiguous leaving-set formation."""
    cache = cache or GroupCache(game, tol=tol)
    n = game.layout.n
    return (formations_of(game, "anchor", [(s,) for s in range(n)], cache)
            + formations_of(game, "cut", contiguous_sets(game, range(1, n // 2 + 1)), cache)
            + formations_of(game, "leaving", contiguous_sets(game, range(2, n)), cache))
