"""Symmetries of a layout: isometries of the plane that map the anchors onto themselves.

A regular n-gon has 2n of them (rotations and reflections about its centre). They map lanes onto
lanes, interception regions onto regions and margins onto equal margins, so a formation against
lane set `L` maps to a formation against its image (`catalog.formations_of` uses this to solve one
lane set per orbit). Every image is re-measured before use, never trusted.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import maximum_bipartite_matching
from scipy.spatial import cKDTree

from ..layout import Layout

__all__ = ["Symmetry", "layout_symmetries", "anchor_rotations", "rotation_closure", "configuration_images",
           "SYMMETRY_TOL", "IMAGE_TOL"]

# anchors count as mapped onto each other within this fraction of the layout's diameter: far above
# the rounding of a rotation (~1e-16), far below any anchor spacing kpdyn accepts
SYMMETRY_TOL = 1e-9
# a configuration counts as another's image within this fraction of the diameter: far above the
# rounding of a rotation, far below the synthesis's least margin and reach slack (1e-9), so a node
# moved onto the image configuration keeps its margins up to 1e-12 of the diameter
IMAGE_TOL = 1e-12


@dataclass(frozen=True, eq=False)
class Symmetry:
    """The isometry `x -> centre + matrix (x - centre)`; it maps anchor `i` to anchor `perm[i]`.

    An image within `snap` of one of `anchors` is that anchor exactly: a pursuer standing on an
    anchor stays on it (with capture radius 0 a capture is `distance <= 0`, which rounding breaks).
    """

    perm: tuple[int, ...]
    matrix: np.ndarray
    centre: np.ndarray
    anchors: np.ndarray | None = None
    snap: float = 0.0

    def apply(self, points) -> np.ndarray:
        """Images of `points (..., 2)`."""
        out = self.centre + (np.asarray(points, dtype=float) - self.centre) @ self.matrix.T
        if self.anchors is not None and out.size:
            d = np.linalg.norm(out[..., None, :] - self.anchors, axis=-1)  # (..., n)
            near = d.argmin(axis=-1)
            on = d.min(axis=-1) <= self.snap
            out[on] = self.anchors[near[on]]
        return out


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


def anchor_rotations(layout: Layout, *, tol: float = SYMMETRY_TOL) -> list[Symmetry] | None:
    """Rotations `g[s]` with `g[s]` mapping anchor 0 to anchor `s`, closed under composition
    (`g[s] g[u] = g[g[s].perm[u]]`), or None if the layout has no such group (a regular polygon
    has one: its n rotations). `g[0]` is the identity. Their images of points within `tol` of
    the diameter from an anchor are that anchor exactly (`Symmetry.snap`)."""
    n = layout.n
    centre = layout.anchors.mean(axis=0)
    found = {0: Symmetry(tuple(range(n)), np.eye(2), centre, layout.anchors, tol * layout.scale)}
    for g in layout_symmetries(layout, tol=tol):
        if np.linalg.det(g.matrix) > 0:
            found.setdefault(g.perm[0], Symmetry(g.perm, g.matrix, centre, layout.anchors, tol * layout.scale))
    if n < 2 or len(found) != n:
        return None
    rotations = [found[s] for s in range(n)]
    perm = np.array([g.perm for g in rotations])  # (n, n)
    # g[s] after g[u] sends anchor i to perm[s, perm[u, i]]; it must be g[perm[s, u]]
    if not np.array_equal(perm[:, perm], perm[perm]):
        return None
    return rotations


def rotation_closure(rotations: list[Symmetry], configurations: np.ndarray, scale: float, *,
                     tol: float = IMAGE_TOL):
    """`configurations (W, m, 2)` with the images under `rotations` that are not among them (to
    within `tol * scale`, up to the order of points) appended, and `added`: `(w, s)` per appended
    configuration, the image of configuration `w` under `rotations[s]`."""
    x = np.asarray(configurations, dtype=float)
    eps = tol * scale
    out, added = list(x), []
    centroids = np.empty((len(x) * len(rotations), 2))  # of `out`, filled up to len(out)
    centroids[:len(x)] = x.mean(axis=1)
    for w in range(len(x)):
        for s, g in enumerate(rotations[1:], start=1):
            moved = g.apply(x[w])
            centroid = moved.mean(axis=0)
            near = np.flatnonzero(np.hypot(*(centroids[:len(out)] - centroid).T) <= eps)
            if not any(_rows_onto(moved, out[c], eps) is not None for c in near):
                centroids[len(out)] = centroid
                out.append(moved)
                added.append((w, s))
    return np.array(out).reshape(-1, *x.shape[1:]), added


def configuration_images(rotations: list[Symmetry], configurations: np.ndarray, scale: float, *,
                         tol: float = IMAGE_TOL):
    """Where each rotation sends each configuration `(W, m, 2)`, as configurations of the list.

    Returns `(image, rows)`, `(n, W)` and `(n, W, m)`: `rotations[s]` maps point `i` of
    configuration `w` to within `tol * scale` of point `rows[s, w, i]` of configuration
    `image[s, w]` (each `image[s]` a permutation), or None if some image is not in the list.
    """
    x = np.asarray(configurations, dtype=float)
    W, m = x.shape[:2]
    eps = tol * scale
    tree = cKDTree(x.mean(axis=1))
    image, rows = np.zeros((len(rotations), W), dtype=int), np.zeros((len(rotations), W, m), dtype=int)
    for s, g in enumerate(rotations):
        moved = g.apply(x)
        pairs, found = [], {}
        for w, candidates in enumerate(tree.query_ball_point(moved.mean(axis=1), eps)):
            for c in candidates:
                match = _rows_onto(moved[w], x[c], eps)
                if match is not None:
                    pairs.append((w, c))
                    found[w, c] = match
        if not pairs:
            return None
        # near-equal configurations in the list: each image used once, by a maximum matching
        w_of, c_of = np.array(pairs).T
        graph = csr_matrix((np.ones(len(pairs)), (w_of, c_of)), shape=(W, W))
        onto = maximum_bipartite_matching(graph, perm_type="column")
        if (onto < 0).any():
            return None
        image[s] = onto
        rows[s] = [found[w, int(c)] for w, c in enumerate(onto)]
    return image, rows


def _rows_onto(a: np.ndarray, b: np.ndarray, eps: float):
    """A bijection `f` of rows with `|a[i] - b[f[i]]| <= eps` (greedy, nearest free row), or None."""
    free = list(range(len(b)))
    out = []
    for point in a:
        d = [float(np.hypot(*(point - b[j]))) for j in free]
        best = int(np.argmin(d))
        if d[best] > eps:
            return None
        out.append(free.pop(best))
    return np.array(out, dtype=int)
