"""Input checks of the collocation planner: every bad field is named before CasADi is touched."""

from __future__ import annotations

import math

import numpy as np

from ..errors import InvalidInputError
from ..numerics import GEOMETRY_EPS
from ..validation import positive, pursuer_points, require_game, require_limits
from .trajectory import Trajectory

def _cross(u, w):
    return u[:, 0] * w[:, 1] - u[:, 1] * w[:, 0]


def _polygon(name, value):
    """Outward unit normals `(K, 2)` and offsets `(K,)` of a convex polygon: inside iff `n.x <= b`."""
    try:
        p = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be a (K, 2) array of vertices, got {value!r}") from None
    if p.ndim != 2 or p.shape[1] != 2 or p.shape[0] < 3:
        raise InvalidInputError(f"{name} must be a (K, 2) array of K >= 3 vertices, got shape {p.shape}")
    if not np.all(np.isfinite(p)):
        raise InvalidInputError(f"{name} has a vertex that is not finite: {p.tolist()}")
    scale = max(float(np.ptp(p, axis=0).max()), 1e-300)
    area2 = _cross(p, np.roll(p, -1, axis=0)).sum()
    if abs(area2) <= GEOMETRY_EPS * scale * scale:
        raise InvalidInputError(f"{name} has zero area: {p.tolist()}")
    p = p if area2 > 0 else p[::-1]  # counter-clockwise
    e = np.roll(p, -1, axis=0) - p
    length = np.hypot(e[:, 0], e[:, 1])
    if length.min() <= GEOMETRY_EPS * scale:
        raise InvalidInputError(f"{name} repeats vertex {p[int(np.argmin(length))].tolist()}")
    e2 = np.roll(e, -1, axis=0)
    turn = _cross(e, e2)
    winding = np.arctan2(turn, np.einsum("ij,ij->i", e, e2)).sum() / (2 * math.pi)  # 1 if simple
    if turn.min() < -GEOMETRY_EPS * scale * scale or abs(winding - 1) > 1e-6:
        raise InvalidInputError(f"{name} is not a simple convex polygon: {p.tolist()}")
    normals = np.column_stack([e[:, 1], -e[:, 0]]) / length[:, None]
    return normals, np.einsum("ij,ij->i", normals, p)


def _validate(starts, targets, game, limits, start_velocities, duration, separation, keep_inside,
              intervals, warm_start, tolerance):
    """Checked arrays `(x0, y, w, T, s, polygons, intervals)`; `tolerance`: slack on the start speed."""
    require_game(game)
    require_limits(limits)
    m, v = game.pursuers, game.pursuer_speed
    x0, y = pursuer_points("starts", starts, m), pursuer_points("targets", targets, m)
    w = np.zeros((m, 2)) if start_velocities is None else pursuer_points("start_velocities", start_velocities, m)
    speed = np.abs(w).max(axis=1) if limits.norm == "box" else np.hypot(w[:, 0], w[:, 1])
    if speed.max() > v + tolerance:
        j = int(np.argmax(speed))
        raise InvalidInputError(f"start_velocities[{j}] = {w[j].tolist()} exceeds pursuer_speed {v!r}")
    if isinstance(intervals, bool) or not isinstance(intervals, (int, np.integer)) or intervals < 2:
        raise InvalidInputError(f"intervals must be an integer >= 2, got {intervals!r}")
    T = None if duration is None else positive("duration", duration)
    s = None if separation is None else positive("separation", separation, allow_zero=True)
    polygons = [None] * m
    if keep_inside is not None:
        if isinstance(keep_inside, np.ndarray) or not hasattr(keep_inside, "__len__") or len(keep_inside) != m:
            raise InvalidInputError(f"keep_inside must be a list of {m} polygons or None, got {keep_inside!r}")
        polygons = [None if q is None else _polygon(f"keep_inside[{j}]", q) for j, q in enumerate(keep_inside)]
    if warm_start is not None:
        ok = isinstance(warm_start, Trajectory) and warm_start.positions.ndim == 3 and \
            warm_start.positions.shape[1:] == (m, 2) and len(warm_start.times) >= 2 and \
            math.isfinite(warm_start.duration) and warm_start.duration > 0 and \
            np.all(np.isfinite(warm_start.positions)) and np.all(np.isfinite(warm_start.velocities))
        if not ok:
            raise InvalidInputError(f"warm_start must be a finite Trajectory of {m} pursuers with duration > 0, "
                                    f"got {warm_start!r}")
    return x0, y, w, T, s, polygons, int(intervals)
