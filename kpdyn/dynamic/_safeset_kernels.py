"""Compiled kernel of the dynamic safe set: which position-velocity cells free a lane."""

from __future__ import annotations

import math

from numba import njit

__all__ = ["free_states"]


@njit(cache=True)
def free_states(cx, cy, wx, wy, valid, kin_free, sx, sy, bx, by, T, r, half_x, half_w, a, v, ve, samples, eps, out):
    """Fill `out[i, j, p, q]` (bool) for one lane from `(sx, sy)` with ball velocity `(bx, by)`.

    A cell is free if at each of `samples + 1` times `tau` in `[0, T]`, `g(tau) > lip * delta / 2 + eps`,
    `g = max(box(b - c - w tau, hx/2 + tau hv/2) - a tau^2/2, box(b - c, hx/2) - v tau) - r`, where
    `box(d, s)` is the distance from `d` to the square of half side `s` about 0 (the position cell
    plus `tau` times the velocity cell is that square about `c + w tau`), with `lip = ve +
    max(|w| + rho_w + a T, v)` a Lipschitz bound of `g` and `delta = T / samples`. Cells in
    `kin_free` (the speed cap alone keeps them off the ball) are free for every velocity.
    """
    nx, ny = cx.shape
    nv = wx.shape[0]
    delta = T / samples
    rho_w = half_w * math.sqrt(2.0)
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
                        gx = max(abs(ex) - half_x, 0.0)
                        gy = max(abs(ey) - half_x, 0.0)
                        g2 = math.sqrt(gx * gx + gy * gy) - v * tau - r
                        half = half_x + half_w * tau
                        gx = max(abs(ex - w0 * tau) - half, 0.0)
                        gy = max(abs(ey - w1 * tau) - half, 0.0)
                        g1 = math.sqrt(gx * gx + gy * gy) - 0.5 * a * tau * tau - r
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
