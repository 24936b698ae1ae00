"""Compiled kernel of the dynamic safe set: which position-velocity cells free a lane."""

from __future__ import annotations

import math

from numba import njit

__all__ = ["free_states"]


@njit(cache=True)
def free_states(cx, cy, wx, wy, valid, kin_free, sx, sy, bx, by, T, r, rho_x, rho_w, a, v, ve, samples, eps, out):
    """Fill `out[i, j, p, q]` (bool) for one lane from `(sx, sy)` with ball velocity `(bx, by)`.

    A cell is free if at each of `samples + 1` times `tau` in `[0, T]`, `g(tau) > lip * delta / 2 + eps`,
    `g = max(|b - c - w tau| - rho_x - rho_w tau - a tau^2/2, |b - c| - rho_x - v tau) - r`,
    with `lip = ve + max(|w| + rho_w + a T, v)` a Lipschitz bound of `g` and `delta = T / samples`.
    Cells in `kin_free` (the speed cap alone keeps them off the ball) are free for every velocity.
    """
    nx, ny = cx.shape
    nv = wx.shape[0]
    delta = T / samples
    for i in range(nx):
        for j in range(ny):
            if kin_free[i, j]:
                for p in range(nv):
                    for q in range(nv):
                        out[i, j, p, q] = True
                continue
            x0, y0 = cx[i, j], cy[i, j]
            for p in range(nv):
                for q in range(nv):
                    if not valid[p, q]:
                        out[i, j, p, q] = True
                        continue
                    w0, w1 = wx[p, q], wy[p, q]
                    speed = math.sqrt(w0 * w0 + w1 * w1)
                    lip = ve + max(speed + rho_w + a * T, v)
                    need = lip * delta * 0.5 + eps
                    free = True
                    for k in range(samples + 1):
                        tau = k * delta
                        ex = sx + bx * tau - x0
                        ey = sy + by * tau - y0
                        g2 = math.sqrt(ex * ex + ey * ey) - rho_x - v * tau - r
                        dx = ex - w0 * tau
                        dy = ey - w1 * tau
                        g1 = math.sqrt(dx * dx + dy * dy) - rho_x - rho_w * tau - 0.5 * a * tau * tau - r
                        if max(g1, g2) <= need:
                            free = False
                            break
                    out[i, j, p, q] = free


@njit(cache=True)
def arrival_pairs(corner, capped, sources, p2, q2, shift, radius, pad, out):
    """Clear `out[i, j, p, q]` (bool) for each start velocity cell `(p, q)` in `sources` (`(k, 2)`)
    where the end velocity cell `(p2, q2)` may be reached at an unsafe position: the position
    cell's `capped` flag is false and, for every disc `d`, the 2x2 block at
    `(pad + i, pad + j) + shift[d, p, q, p2, q2]` has `corner` distance `<= radius[d, p, q, p2, q2]`."""
    nx, ny = capped.shape
    nd = radius.shape[0]
    for s in range(sources.shape[0]):
        p, q = sources[s, 0], sources[s, 1]
        for i in range(nx):
            for j in range(ny):
                if not out[i, j, p, q] or capped[i, j]:
                    continue
                ok = False
                for d in range(nd):
                    if corner[pad + shift[d, p, q, p2, q2, 0] + i, pad + shift[d, p, q, p2, q2, 1] + j] > radius[d, p, q, p2, q2]:
                        ok = True
                        break
                if not ok:
                    out[i, j, p, q] = False
