"""The paper's chain (Algorithm 3): formations against `ceil(n/2)` consecutive anchors down to 1.

`Formations(i)` blocks every lane leaving a run of `i` consecutive anchors (all rotations), so the
evader is confined there; the chain shrinks `i` one step at a time. kpdyn keeps only this catalogue
and the paper's greedy assignment, then certifies the result like any other strategy.
"""

from __future__ import annotations

import math

from ..game import Game
from .catalog import contiguous_sets
from .formations import Formation, GroupCache, formation_for_lanes, leaving_lanes, single_anchor_lanes

__all__ = ["paper_catalog"]


def paper_catalog(game: Game, *, cache: GroupCache | None = None) -> list[Formation]:
    """Formations against runs of i = ceil(n/2), ..., 1 consecutive anchors."""
    cache = cache or GroupCache(game)
    n = game.layout.n
    found = []
    for s in range(n):
        f = formation_for_lanes(game, single_anchor_lanes(game, s), kind="anchor", label=f"anchor {s}", cache=cache)
        if f is not None:
            found.append(f)
    for side in contiguous_sets(game, range(2, math.ceil(n / 2) + 1)):
        f = formation_for_lanes(game, leaving_lanes(game, side), kind="leaving", label=f"leaving {set(side)}",
                                cache=cache)
        if f is not None:
            found.append(f)
    return found
