"""Interception regions of lanes and their signed margins (docs/model.md section 1).

The region of lane `l = (s, t)` is `C_l = conv(Disc(p_s, r) U Disc(p_t, r + k |p_t - p_s|))`.
Its *margin* at a point `x` is

    margin_l(x) = max_{0 <= u <= |p_t - p_s|} ( r + k u - |x - p_s - u e_l| )

(distance units; `e_l` the unit lane direction): the largest slack by which a pursuer starting at
`x` reaches the ball in time. Outside `C_l` it is minus the Euclidean distance to `C_l`; inside it
is positive and the disc of that radius about `x` lies in `C_l`. It is concave in `x`, so every
superlevel set `{margin_l >= delta}` is convex. The maximiser `u*` has a closed form, which makes
the margin exact up to rounding.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..game import Game
from ..layout import Lane
from ..numerics import MARGIN_TOL

__all__ = ["LaneSet", "lane_set", "lane_margin", "margins", "paired_margins", "LevelHull", "level_hull", "exit_steps", "blocked_lanes", "region_polygon"]


@dataclass(frozen=True, eq=False)
class LaneSet:
    """Lanes as arrays for vectorised geometry: `starts`, `ends`, unit `directions` `(L, 2)`, `lengths (L,)`.

    `capture_radius` is a number, or one radius per lane `(L,)` (the dynamic layer's inner regions).
    """

    sources: np.ndarray
    targets: np.ndarray
    starts: np.ndarray
    ends: np.ndarray
    directions: np.ndarray
    lengths: np.ndarray
    speed_ratio: float
    capture_radius: float

    def __len__(self) -> int:
        return len(self.lengths)

    def radius(self, index=slice(None)):
        """Capture radius of lanes `index` (a number when it is shared)."""
        r = self.capture_radius
        return r[index] if np.ndim(r) else r


def lane_set(game: Game, lanes=None) -> LaneSet:
    """Arrays for `lanes` (default: every lane of the layout) of `game`."""
    lanes = game.layout.lanes if lanes is None else tuple(lanes)
    p = game.layout.anchors
    src = np.array([lane.source for lane in lanes], dtype=int)
    dst = np.array([lane.target for lane in lanes], dtype=int)
    vec = p[dst] - p[src] if len(lanes) else np.zeros((0, 2))
    length = np.hypot(vec[:, 0], vec[:, 1])
    return LaneSet(src, dst, p[src] if len(lanes) else vec, p[dst] if len(lanes) else vec, vec / np.where(length > 0, length, 1)[:, None],
                   length, game.speed_ratio, game.capture_radius)


def _kernel(lanes: LaneSet, index, x) -> np.ndarray:
    """Margins of offsets-to-be `x (..., I, 2)` against lanes `index` (broadcast over `...`)."""
    x = x - lanes.starts[index]
    e = lanes.directions[index]
    along = x[..., 0] * e[:, 0] + x[..., 1] * e[:, 1]
    across = np.abs(x[..., 0] * e[:, 1] - x[..., 1] * e[:, 0])
    k, r = lanes.speed_ratio, lanes.radius(index)
    d = lanes.lengths[index]
    if k < 1.0:
        u = np.clip(along + across * (k / np.sqrt(1.0 - k * k)), 0.0, d)
    else:
        u = np.broadcast_to(d, along.shape)
    return r + k * u - np.hypot(along - u, across)


def margins(lanes: LaneSet, points) -> np.ndarray:
    """Margins of `points (..., 2)` against every lane: array `(..., L)`, distance units."""
    return _kernel(lanes, slice(None), np.asarray(points, dtype=float)[..., None, :])


def paired_margins(lanes: LaneSet, index, points) -> np.ndarray:
    """Margin of each point `points[..., i, :]` against lane `index[i]` only: array `(..., I)`."""
    return _kernel(lanes, np.asarray(index, dtype=int), np.asarray(points, dtype=float))


def lane_margin(game: Game, lane: Lane, points) -> np.ndarray:
    """Margin of `points (..., 2)` against one lane of `game` (positive inside its region)."""
    return margins(lane_set(game, [lane]), points)[..., 0]


def blocked_lanes(game: Game, positions, *, tol: float = MARGIN_TOL) -> tuple[Lane, ...]:
    """Lanes blocked by a configuration `positions (m, 2)`: some pursuer has margin >= `tol`."""
    ls = lane_set(game)
    m = margins(ls, np.asarray(positions, float).reshape(-1, 2)).max(axis=0)
    return tuple(lane for lane, value in zip(game.layout.lanes, m) if value >= tol)


def region_polygon(game: Game, lane: Lane, *, inner: bool = True, segments: int = 64) -> np.ndarray:
    """A convex polygon `(K, 2)` inside (`inner=True`) or containing the region of `lane`.

    Inner: hull of points on the two circles. Outer: hull of the circumscribed regular polygons.
    """
    from scipy.spatial import ConvexHull

    p = game.layout.anchors
    k, r = game.speed_ratio, game.capture_radius
    angles = 2 * np.pi * np.arange(segments) / segments
    ring = np.column_stack([np.cos(angles), np.sin(angles)])
    grow = 1.0 if inner else 1.0 / np.cos(np.pi / segments)
    r_end = r + k * lane.length
    pts = [p[lane.target] + grow * r_end * ring]
    pts.append(p[lane.source] + grow * r * ring if r > 0 else p[lane.source][None, :])
    pts = np.vstack(pts)
    return pts[ConvexHull(pts).vertices]


@dataclass(frozen=True, eq=False)
class LevelHull:
    """The superlevel sets `{margin_l >= level}` of a lane set as hulls of two discs.

    Disc centres `a0, a1 (L, 2)`, radii `r0, r1 (L,)`; `planes` are four `(normal (L, 2),
    offset (L,))` half-planes bounding the trapezoid between the discs; `trapezoid` marks lanes
    where it exists (the small disc is not inside the big one).
    """

    a0: np.ndarray
    a1: np.ndarray
    r0: np.ndarray
    r1: np.ndarray
    planes: tuple
    trapezoid: np.ndarray


def level_hull(lanes: LaneSet, level: float) -> LevelHull:
    """The superlevel sets at `level` (distance units) of every lane of `lanes`."""
    k, r = lanes.speed_ratio, lanes.radius()
    e, p, L = lanes.directions, lanes.starts, lanes.lengths
    u0 = np.minimum(np.maximum(0.0, (level - r) / k), L)
    a0, a1 = p + u0[:, None] * e, p + L[:, None] * e
    r0, r1 = r + k * u0 - level, r + k * L - level
    D = L - u0
    with np.errstate(invalid="ignore", divide="ignore"):
        sphi = np.where(D > 0, (r1 - r0) / D, 2.0)
    cphi = np.sqrt(np.clip(1 - sphi * sphi, 0, None))
    perp = np.column_stack([-e[:, 1], e[:, 0]])
    planes = []
    for sign in (1.0, -1.0):
        n = -sphi[:, None] * e + sign * cphi[:, None] * perp
        planes.append((n, np.einsum("ij,ij->i", n, a0) + r0))
    planes.append((-e, -(np.einsum("ij,ij->i", e, a0) - r0 * sphi)))
    planes.append((e, np.einsum("ij,ij->i", e, a1) - r1 * sphi))
    return LevelHull(a0, a1, r0, r1, tuple(planes), sphi < 1.0)


def exit_steps(hull: LevelHull, index, starts, moves) -> np.ndarray:
    """Largest `lam in [0, 1]` with `starts[i] + lam moves[i]` in the superlevel set of lane `index[i]`.

    Closed form: the set is the two discs and the trapezoid between their outer tangents; the
    exit along a ray is the largest exit from those three pieces. Assumes every start is in the
    set (else -inf or a value from a piece the ray meets later). Vectorised over `i`.
    """
    i = np.asarray(index, dtype=int)
    q, v = np.asarray(starts, float), np.asarray(moves, float)
    A = np.einsum("ij,ij->i", v, v)

    def disc_exit(c, rad):
        w = q - c
        B = 2 * np.einsum("ij,ij->i", w, v)
        C = np.einsum("ij,ij->i", w, w) - rad * rad
        disc = B * B - 4 * A * C
        with np.errstate(invalid="ignore", divide="ignore"):
            root = (-B + np.sqrt(np.maximum(disc, 0.0))) / (2 * A)
        root = np.where(A > 0, root, np.where(C <= 0, np.inf, -np.inf))
        return np.where((disc >= 0) & (rad >= 0), root, -np.inf)

    out = np.maximum(disc_exit(hull.a0[i], hull.r0[i]), disc_exit(hull.a1[i], hull.r1[i]))
    lo, hi = np.zeros(len(i)), np.full(len(i), np.inf)
    inside = hull.trapezoid[i].copy()
    for n, h in hull.planes:
        n, h = n[i], h[i]
        nv = np.einsum("ij,ij->i", n, v)
        slack = h - np.einsum("ij,ij->i", n, q)
        with np.errstate(invalid="ignore", divide="ignore"):
            t = slack / nv
        hi = np.where(nv > 0, np.minimum(hi, t), hi)
        lo = np.where(nv < 0, np.maximum(lo, t), lo)
        inside &= (nv != 0) | (slack >= 0)
    trap_exit = np.where(inside & (lo <= hi), hi, -np.inf)
    return np.minimum(np.maximum(out, trap_exit), 1.0)
