"""Independent re-check of a grid safe-set certificate (docs/evader-certificates.md).

The certificate is accepted iff its safe set is an *inductive invariant* of the evader's
strategy in the game checked, with every test favouring the pursuers:

1. no safe state is a capture state (some pursuer cell within `r` of the evader's anchor);
2. a safe state whose action is a pass `s -> t`: every pursuer cell lies strictly outside the
   lane's region, and every state the pursuers can reach during the pass (each pursuer to any
   cell within set distance `v_p T`) is safe at `t`;
3. a safe state whose action is to wait (only if the evader may wait): every state sharing a
   point with it (each pursuer to a cell sharing a point with its own) is safe.

Nothing here comes from the solver: the region distance is the exact distance from the cell to
the hull of two discs (discs plus the tangent trapezoid, polygon against polygon), capture uses a clamp, reach uses exact integer set
distances between cells and a row-by-row sweep, and closure a neighbourhood minimum; there is no
fixed point and no connectivity labelling.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from ..game import Game
from ..numerics import SAFE_SET_TOL
from ._hull_distance_kernels import square_hull_distances

__all__ = ["SafeSetCheck", "cell_hull_distance", "check_safe_set", "hull_distance", "reach_erosion"]


@dataclass(frozen=True)
class SafeSetCheck:
    """`ok` iff `violations` is empty; `states_checked` safe states were re-verified."""

    ok: bool
    violations: tuple[str, ...]
    states_checked: int


def hull_distance(points, a, ra: float, b, rb: float) -> np.ndarray:
    """Euclidean distance from `points (..., 2)` to `conv(Disc(a, ra) U Disc(b, rb))` (0 inside)."""
    q = np.asarray(points, float)
    a, b = np.asarray(a, float), np.asarray(b, float)
    da = np.maximum(np.linalg.norm(q - a, axis=-1) - ra, 0.0)
    db = np.maximum(np.linalg.norm(q - b, axis=-1) - rb, 0.0)
    quad = _tangent_quad(a, ra, b, rb)
    if quad is None:
        return da if ra >= rb else db
    return np.minimum(np.minimum(da, db), _polygon_distance(q, quad))


def _tangent_quad(a, ra: float, b, rb: float):
    """The quadrilateral between the outer tangents of two discs, counter-clockwise (a-side
    lower, b-side lower, b-side upper, a-side upper tangent points); None if one disc holds the
    other (the hull is that disc)."""
    d = float(np.linalg.norm(b - a))
    if d + min(ra, rb) <= max(ra, rb):
        return None
    e = (b - a) / d
    n = np.array([-e[1], e[0]])
    s = (rb - ra) / d
    c = math.sqrt(max(0.0, 1.0 - s * s))
    return np.array([a + ra * (-s * e - c * n), b + rb * (-s * e - c * n),
                     b + rb * (-s * e + c * n), a + ra * (-s * e + c * n)])


def _area2(poly) -> float:
    """Twice the signed area of polygon `poly (k, 2)`, up to sign (0 for a segment)."""
    return float(sum(poly[i][0] * poly[i - 1][1] - poly[i - 1][0] * poly[i][1] for i in range(len(poly))))


def _polygon_distance(q, poly) -> np.ndarray:
    """Distance from `q (..., 2)` to a convex counter-clockwise polygon (0 inside); a polygon of
    zero area (a segment) has no inside, only its edges."""
    inside = np.full(q.shape[:-1], _area2(poly) != 0)
    best = np.full(q.shape[:-1], np.inf)
    for i in range(len(poly)):
        u, w = poly[i], poly[(i + 1) % len(poly)]
        edge = w - u
        rel = q - u
        cross = edge[0] * rel[..., 1] - edge[1] * rel[..., 0]
        inside &= cross >= 0
        length2 = float(edge @ edge)
        lam = np.clip((rel @ edge) / length2, 0.0, 1.0) if length2 > 0 else np.zeros(q.shape[:-1])
        best = np.minimum(best, np.linalg.norm(rel - lam[..., None] * edge, axis=-1))
    return np.where(inside, 0.0, best)


def cell_hull_distance(centres, half: float, a, ra: float, b, rb: float) -> np.ndarray:
    """Exact distance from the closed squares of half side `half` about `centres (..., 2)` to
    `conv(Disc(a, ra) U Disc(b, rb))`: the least of the distances to the two discs (a clamp) and
    to the tangent quadrilateral, two convex polygons, whose distance is 0 if some edges cross
    and else the least vertex-to-polygon distance either way (compiled, cell by cell)."""
    c = np.asarray(centres, float)
    a, b = np.asarray(a, float), np.asarray(b, float)
    quad = _tangent_quad(a, ra, b, rb)
    solid = quad is not None and _area2(quad) != 0
    flat = c.reshape(-1, 2)
    out = np.empty(len(flat))
    square_hull_distances(np.ascontiguousarray(flat[:, 0]), np.ascontiguousarray(flat[:, 1]), float(half),
                          float(a[0]), float(a[1]), float(ra), float(b[0]), float(b[1]), float(rb),
                          np.zeros((4, 2)) if quad is None else np.ascontiguousarray(quad, float), quad is not None,
                          solid, out)
    return out.reshape(c.shape[:-1])


def _row_gaps(unsafe: np.ndarray, axis: int) -> np.ndarray:
    """Distance (in cells, along `axis`) from each cell to the nearest unsafe cell of its row."""
    x = np.moveaxis(unsafe, axis, -1)
    j = np.arange(x.shape[-1])
    big = 10 * x.shape[-1] + 10
    left = np.maximum.accumulate(np.where(x, j, -big), axis=-1)
    right = np.flip(np.minimum.accumulate(np.flip(np.where(x, j, 2 * big), -1), axis=-1), -1)
    return np.moveaxis(np.minimum(j - left, right - j), -1, axis)


def reach_erosion(safe: np.ndarray, radius_cells: float, axes: tuple[int, int]) -> np.ndarray:
    """Cells (along the grid `axes` of `safe`) from which every cell within set distance
    `radius_cells` (cells) is safe. Cells beyond the grid are no states and count as safe.

    The closed cells at integer offset `(di, dj)` are `h |(max(|di|-1,0), max(|dj|-1,0))|` apart.
    """
    ax_i, ax_j = axes
    gap = _row_gaps(~safe, ax_j)
    out = np.ones(safe.shape, bool)
    R = float(radius_cells)
    reach_rows = 1 + int(math.floor(R))
    n_i = safe.shape[ax_i]
    for di in range(-reach_rows, reach_rows + 1):
        a = max(abs(di) - 1, 0)
        if a > R:
            continue
        width = 1 + int(math.floor(math.sqrt(max(R * R - a * a, 0.0))))
        lo, hi = max(0, -di), min(n_i, n_i - di)
        if lo >= hi:
            continue
        dst = [slice(None)] * safe.ndim
        src = [slice(None)] * safe.ndim
        dst[ax_i], src[ax_i] = slice(lo, hi), slice(lo + di, hi + di)
        out[tuple(dst)] &= gap[tuple(src)] > width
    return out


def _cell_box_distance(grid, point) -> np.ndarray:
    x0 = grid.origin[0] + grid.h * np.arange(grid.shape[0])
    y0 = grid.origin[1] + grid.h * np.arange(grid.shape[1])
    cx = np.clip(point[0], x0, x0 + grid.h)
    cy = np.clip(point[1], y0, y0 + grid.h)
    return np.hypot((cx - point[0])[:, None], (cy - point[1])[None, :])

def _lift(cells, m, combine):
    return cells if m == 1 else combine(cells[:, :, None, None], cells[None, None, :, :])


def check_safe_set(game: Game, certificate, *, tol: float = SAFE_SET_TOL, max_reports: int = 10) -> SafeSetCheck:
    """Re-verify `certificate` (a `SafeSetCertificate`) in `game`; `tol` (relative to the layout
    diameter) is the pursuer-favourable slack of every test."""
    v: list[str] = []
    cert = certificate
    m, n = game.pursuers, game.layout.n
    grid = cert.grid
    shape = (n,) + tuple(grid.shape) * m
    if cert.pursuers != m:
        v.append(f"certificate is for {cert.pursuers} pursuer(s), the game has {m}")
    if cert.safe.shape != shape or cert.action.shape != shape or cert.safe.dtype != bool:
        v.append(f"safe/action arrays must be boolean/integer of shape {shape}, got "
                 f"{cert.safe.shape} {cert.safe.dtype} / {cert.action.shape}")
    if v:
        return SafeSetCheck(False, tuple(v), 0)
    p = game.layout.anchors
    eps = tol * game.layout.scale
    h = grid.h
    x = grid.origin[0] + h * (np.arange(grid.shape[0]) + 0.5)
    y = grid.origin[1] + h * (np.arange(grid.shape[1]) + 0.5)
    centres = np.stack(np.meshgrid(x, y, indexing="ij"), axis=-1)
    k, r = game.speed_ratio, game.capture_radius
    safe, action = cert.safe, cert.action
    allowed = set(range(n))

    def report(message):
        if len(v) < max_reports:
            v.append(message)

    bad_actions = np.unique(action[safe])
    for a in bad_actions:
        if a != -1 and int(a) not in allowed:
            report(f"action {int(a)} is not an anchor")
    if not cert.evader_waits or not getattr(game, "evader_waits", True):
        if (safe & (action == -1)).any():
            report("a safe state waits, but the evader may not wait in this check")
    for s in range(n):
        capture = _lift(_cell_box_distance(grid, p[s]) <= r + eps, m, np.logical_or)
        if (safe[s] & capture).any():
            idx = np.argwhere(safe[s] & capture)[0]
            report(f"anchor {s}: safe state {idx.tolist()} is a capture state")
        waiting = safe[s] & (action[s] == -1)
        if waiting.any():
            closed = ndimage.minimum_filter(safe[s], size=3, mode="constant", cval=True)
            if (waiting & ~closed).any():
                idx = np.argwhere(waiting & ~closed)[0]
                report(f"anchor {s}: waiting state {idx.tolist()} touches an unsafe state")
        for t in range(n):
            if t == s:
                if (safe[s] & (action[s] == s)).any():
                    report(f"anchor {s}: a safe state passes to its own anchor")
                continue
            moving = safe[s] & (action[s] == t)
            if not moving.any():
                continue
            length = float(np.hypot(*(p[t] - p[s])))
            clear = cell_hull_distance(centres, 0.5 * h, p[s], r, p[t], r + k * length) > eps
            if (moving & ~_lift(clear, m, np.logical_and)).any():
                idx = np.argwhere(moving & ~_lift(clear, m, np.logical_and))[0]
                report(f"anchor {s}: state {idx.tolist()} passes to {t} but a pursuer cell meets the lane's region")
            radius = (k * length + eps) / h
            arrive = reach_erosion(safe[t], radius, (0, 1))
            if m == 2:
                arrive = reach_erosion(arrive, radius, (2, 3))
            if (moving & ~arrive).any():
                idx = np.argwhere(moving & ~arrive)[0]
                report(f"anchor {s}: state {idx.tolist()} passes to {t} and the pursuers can reach an unsafe "
                       f"state at {t}")
    return SafeSetCheck(not v, tuple(v), int(safe.sum()))
