"""Symmetries of a layout: isometries of the plane that map the anchors onto themselves.

A regular n-gon has 2n of them (rotations and reflections about its centre). They map lanes onto
lanes, interception regions onto regions and margins onto equal margins, so a formation against
lane set `L` maps to a formation against its image (`catalog.formations_of` uses this to solve one
lane set per orbit). Every image is re-measured before use, never trusted.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from ..layout import Layout

__all__ = ["Symmetry", "layout_symmetries", "SYMMETRY_TOL"]

# anchors count as mapped onto each other within this fraction of the layout's diameter: far above
# the rounding of a rotation (~1e-16), far below any anchor spacing kpdyn accepts
SYMMETRY_TOL = 1e-9


@dataclass(frozen=True, eq=False)
class Symmetry:
    """The isometry `x -> centre + matrix (x - centre)`; it maps anchor `i` to anchor `perm[i]`."""

    perm: tuple[int, ...]
    matrix: np.ndarray
    centre: np.ndarray

    def apply(self, points) -> np.ndarray:
        """Images of `points (..., 2)`."""
        return self.centre + (np.asarray(points, dtype=float) - self.centre) @ self.matrix.T


def _candidates(d_ref: np.ndarray, d_to: np.ndarray):
    """The rotation and the reflection (about the centre) that map offset `d_ref` to `d_to`."""
    turn = np.arctan2(d_to[1], d_to[0]) - np.arctan2(d_ref[1], d_ref[0])
    c, s = np.cos(turn), np.sin(turn)
    yield np.array([[c, -s], [s, c]])
    mid = np.arctan2(d_to[1], d_to[0]) + np.arctan2(d_ref[1], d_ref[0])  # mirror through angle mid / 2
    c, s = np.cos(mid), np.sin(mid)
    yield np.array([[c, s], [s, -c]])


def layout_symmetries(layout: Layout, *, tol: float = SYMMETRY_TOL) -> list[Symmetry]:
    """Every isometry other than the identity that maps the anchors onto themselves.

    An isometry permuting the anchors fixes their centroid, so it is found by where it sends the
    anchor farthest from the centroid; each candidate is kept if every anchor lands within
    `tol * diameter` of a distinct anchor. Cost: O(n^2 log n) for n anchors.
    """
    p = layout.anchors
    centre = p.mean(axis=0)
    d = p - centre
    radius = np.hypot(d[:, 0], d[:, 1])
    ref = int(np.argmax(radius))
    eps = tol * layout.scale
    tree = cKDTree(d)
    found = []
    for b in np.flatnonzero(np.abs(radius - radius[ref]) <= eps):
        for q in _candidates(d[ref], d[b]):
            dist, perm = tree.query(d @ q.T)
            if dist.max() > eps or len(set(perm.tolist())) != len(perm):
                continue
            if np.array_equal(perm, np.arange(len(perm))):
                continue  # the identity
            found.append(Symmetry(tuple(int(i) for i in perm), q, centre))
    return found
