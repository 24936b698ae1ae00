"""Largest common margin of a group of lanes: a small second-order cone program.

    maximise  t  over  x in R^2, u_l in [0, d_l]
    subject to  |x - p_l - u_l e_l| <= r + k u_l - t   for every lane l in the group

Its optimum is `max_x min_l margin_l(x)` exactly (the margins are partial maxima over `u_l`).
Solved with Clarabel (interior point); the result is re-evaluated with the closed-form margin, so
the reported margin never depends on the solver's own accuracy claims. A solve that ends neither
`Solved` nor `AlmostSolved` (solved to reduced accuracy, which the re-evaluation makes harmless)
gives no point: an iteration or time limit, numerical trouble or an infeasibility claim returns the
start of the first lane instead, as a non-finite solution does, with its own closed-form margin.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .regions import LaneSet, margins

__all__ = ["best_common_point"]

_SETTINGS = None


def _settings():
    global _SETTINGS
    if _SETTINGS is None:
        import clarabel

        s = clarabel.DefaultSettings()
        s.verbose = False
        s.tol_gap_abs = s.tol_gap_rel = s.tol_feas = 1e-10
        _SETTINGS = s
    return _SETTINGS


def best_common_point(lanes: LaneSet, index) -> tuple[np.ndarray, float]:
    """The point maximising the smallest margin over lanes `index` of `lanes`, and that margin.

    The margin is the closed-form value at the returned point (distance units).
    """
    import clarabel

    index = np.asarray(index, dtype=int)
    g = len(index)
    if g == 1:  # one lane: the far end of the region is best, margin r + k d
        i = index[0]
        x = lanes.ends[i].copy()
        return x, float(margins(lanes, x)[i])
    k = lanes.speed_ratio
    nv = 3 + g  # x, y, t, u_1..u_g
    rows, cols, vals, b = [], [], [], []
    row = 0
    for j, i in enumerate(index):  # bounds 0 <= u <= d as nonnegative slacks
        rows += [row, row + 1]
        cols += [3 + j, 3 + j]
        vals += [-1.0, 1.0]
        b += [0.0, lanes.lengths[i]]
        row += 2
    for j, i in enumerate(index):  # (r + k u - t, x - p - u e) in the second-order cone
        p, e = lanes.starts[i], lanes.directions[i]
        rows += [row, row, row + 1, row + 1, row + 2, row + 2]
        cols += [3 + j, 2, 0, 3 + j, 1, 3 + j]
        vals += [-k, 1.0, -1.0, e[0], -1.0, e[1]]
        b += [float(lanes.radius(i)), -p[0], -p[1]]
        row += 3
    A = sp.csc_matrix((vals, (rows, cols)), shape=(row, nv))
    P = sp.csc_matrix((nv, nv))
    q = np.zeros(nv)
    q[2] = -1.0
    cones = [clarabel.NonnegativeConeT(2 * g)] + [clarabel.SecondOrderConeT(3)] * g
    sol = clarabel.DefaultSolver(P, q, A, np.array(b), cones, _settings()).solve()
    solved = sol.status in (clarabel.SolverStatus.Solved, clarabel.SolverStatus.AlmostSolved)
    x = np.array(sol.x[:2], dtype=float) if solved else None
    if x is None or not np.all(np.isfinite(x)):  # no solution: a fallback point, its margin computed exactly
        x = lanes.starts[index[0]].copy()
    return x, float(margins(lanes, x)[index].min())
