"""The formations a strategy is built from: single-anchor, cut and leaving-set formations.

Sets of anchors are taken *contiguous* in the angular order about the anchors' centroid (for a
regular polygon: runs of consecutive vertices), which keeps the catalogue at O(n^2) lane sets.
"""

from __future__ import annotations

import numpy as np

from ..game import Game
from .formations import Formation, GroupCache, cut_lanes, formation_for_lanes, leaving_lanes, single_anchor_lanes

__all__ = ["angular_order", "contiguous_sets", "formation_catalog", "centre"]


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


def formation_catalog(game: Game, *, cache: GroupCache | None = None, tol: float = 1e-9) -> list[Formation]:
    """Every existing single-anchor, contiguous cut and contiguous leaving-set formation."""
    cache = cache or GroupCache(game, tol=tol)
    n = game.layout.n
    found = []
    for s in range(n):
        f = formation_for_lanes(game, single_anchor_lanes(game, s), kind="anchor", label=f"anchor {s}",
                                cache=cache)
        if f is not None:
            found.append(f)
    for side in contiguous_sets(game, range(1, n // 2 + 1)):
        f = formation_for_lanes(game, cut_lanes(game, side), kind="cut", label=f"cut {set(side)}", cache=cache)
        if f is not None:
            found.append(f)
    for side in contiguous_sets(game, range(2, n)):
        f = formation_for_lanes(game, leaving_lanes(game, side), kind="leaving", label=f"leaving {set(side)}",
                                cache=cache)
        if f is not None:
            found.append(f)
    return found
