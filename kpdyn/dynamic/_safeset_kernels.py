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
