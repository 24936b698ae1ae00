"""A uniform grid of closed square cells over the anchors' bounding box (evader certificates).

Cell `(i, j)` is the closed square `origin + h * ([i, i+1] x [j, j+1])` (distance units). The
cells cover the bounding box `B` of the anchors. `B` is convex and holds every anchor and lane,
so a pursuer outside `B` is dominated by its projection onto `B` (the projection is 1-Lipschitz
and fixes every point the ball can occupy): the grid never needs cells outside `B`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..layout import Layout
from ..numerics import COUNT_EPS
from ..validation import positive

__all__ = ["CellGrid", "cell_grid"]


@dataclass(frozen=True, eq=False)
class CellGrid:
    """`shape = (nx, ny)` cells of side `h`; cell `(0, 0)` has its lower-left corner at `origin`."""

    origin: tuple[float, float]
    h: float
    shape: tuple[int, int]

    @property
    def cells(self) -> int:
        return self.shape[0] * self.shape[1]

    @property
    def half_diagonal(self) -> float:
        """Radius of the disc about a cell centre that holds the cell (distance units)."""
        return self.h / math.sqrt(2.0)

    def centres(self) -> np.ndarray:
        """Cell centres `(nx, ny, 2)`."""
        x = self.origin[0] + self.h * (np.arange(self.shape[0]) + 0.5)
        y = self.origin[1] + self.h * (np.arange(self.shape[1]) + 0.5)
        return np.stack(np.meshgrid(x, y, indexing="ij"), axis=-1)

    def distance_to_point(self, point) -> np.ndarray:
        """Euclidean distance `(nx, ny)` from each (closed) cell to `point`; 0 for the cells holding it."""
        c = self.centres()
        gap = np.maximum(np.abs(c - np.asarray(point, float)) - 0.5 * self.h, 0.0)
        return np.hypot(gap[..., 0], gap[..., 1])


def cell_grid(layout: Layout, h: float) -> CellGrid:
    """Cells of side `h` covering the bounding box of `layout`'s anchors, centred on it."""
    h = positive("h", h)
    lo, hi = layout.anchors.min(axis=0), layout.anchors.max(axis=0)
    shape = tuple(max(1, math.ceil((hi[d] - lo[d]) / h - COUNT_EPS)) for d in range(2))
    mid = 0.5 * (lo + hi)
    origin = tuple(float(mid[d] - 0.5 * h * shape[d]) for d in range(2))
    return CellGrid(origin, h, shape)

