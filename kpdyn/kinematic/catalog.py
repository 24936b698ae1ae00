"""The formations a strategy is built from: single-anchor, cut and leaving-set formations.

Sets of anchors are taken *contiguous* in the angular order about the anchors' centroid (for a
regular polygon: runs of consecutive vertices), which keeps the catalogue at O(n^2) lane sets.
"""

from __future__ import annotations

import numpy as np

from ..game import Game
from ..numerics import MARGIN_TOL
from .formations import Formation, GroupCache, cut_lanes, formation_for_lanes, leaving_lanes, single_anchor_lanes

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
    found = []
    for side in sides:
        label = f"anchor {side[0]}" if kind == "anchor" else f"{kind} {set(side)}"
        f = formation_for_lanes(game, _LANES[kind](game, side), kind=kind, label=label, cache=cache)
        if f is not None:
            found.append(f)
    return found


def formation_catalog(game: Game, *, cache: GroupCache | None = None, tol: float = MARGIN_TOL) -> list[Formation]:
    """Every existing single-anchor, contiguous cut and contiguous leaving-set formation."""
    cache = cache or GroupCache(game, tol=tol)
    n = game.layout.n
    return (formations_of(game, "anchor", [(s,) for s in range(n)], cache)
            + formations_of(game, "cut", contiguous_sets(game, range(1, n // 2 + 1)), cache)
            + formations_of(game, "leaving", contiguous_sets(game, range(2, n)), cache))
