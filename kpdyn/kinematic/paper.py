"""The paper's chain (Algorithm 3): formations against `ceil(n/2)` consecutive anchors down to 1.

`Formations(i)` blocks every lane leaving a run of `i` consecutive anchors (all rotations), so the
evader is confined there; the chain shrinks `i` one step at a time. kpdyn keeps only this catalogue
and the paper's greedy assignment, then certifies the result like any other strategy.
"""

from __future__ import annotations

import math

from ..game import Game
from .catalog import contiguous_sets, formations_of
from .formations import Formation, GroupCache

__all__ = ["paper_catalog"]


def paper_catalog(game: Game, *, cache: GroupCache | None = None) -> list[Formation]:
    """Formations against runs of i = ceil(n/2), ..., 1 consecutive anchors."""
    cache = cache or GroupCache(game)
    n = game.layout.n
    return (formations_of(game, "anchor", [(s,) for s in range(n)], cache)
            + formations_of(game, "leaving", contiguous_sets(game, range(2, math.ceil(n / 2) + 1)), cache))
