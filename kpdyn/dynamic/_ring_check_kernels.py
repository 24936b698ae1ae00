"""Compiled kernel of the ring checker's lens test (written apart from the solver's kernels).

The bound is by weak duality: for a unit `e`, any vector `f` and any velocity `u` in
`Disc(c, R) & Disc(0, v)`, `e . u = f . (u - c) + f . c + (e - f) . u <= f . c + R |f| + v |e - f|`.
With `u = x'(t)`, `c` the velocity centre, `R = dw + a t` (the velocity blur plus what thrust
adds) and one `f` per piece of time, the bound is linear in `t` on each piece, so its integral is
exact. Any `f` is sound; the checker takes the one that makes the bound tight at the piece's
middle (`dual_vector`), found by its own angle formulas.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ._lens_directions import bearing_window, nth_direction

__all__ = ["dual_vector", "lens_pass_clear", "ramp_gain", "ramp_gains"]


@njit(cache=True)
def _wrap(angle):
    """`angle` moved into `(-pi, pi]` (rad)."""
    return angle - 2 * math.pi * math.floor((angle + math.pi) / (2 * math.pi))


@njit(cache=True)
def _dual_bound(fx, fy, ex, ey, cx, cy, R, v):
    """`f . c + R |f| + v |e - f|`: an upper bound of `e . u` over `Disc(c, R) & Disc(0, v)`."""
    return fx * cx + fy * cy + R * math.hypot(fx, fy) + v * math.hypot(ex - fx, ey - fy)


@njit(cache=True)
def _corner_bound(ux, uy, ex, ey, cx, cy, R, v):
    """`(bound, fx, fy)` for the corner `u` of the lens: `e = l1 n1 + l2 n2` over the outward normals
    `n1 = (u - c) / R`, `n2 = u / v` there, `f = l1 n1`; `inf` if `e` is not in their cone."""
    n1x, n1y = (ux - cx) / R, (uy - cy) / R
    n2x, n2y = ux / v, uy / v
    det = n1x * n2y - n1y * n2x
    if abs(det) < 1e-12:
        return math.inf, 0.0, 0.0
    l1 = (ex * n2y - ey * n2x) / det
    l2 = (n1x * ey - n1y * ex) / det
    if l1 < 0.0 or l2 < 0.0:
        return math.inf, 0.0, 0.0
    return _dual_bound(l1 * n1x, l1 * n1y, ex, ey, cx, cy, R, v), l1 * n1x, l1 * n1y


@njit(cache=True)
def dual_vector(ex, ey, cx, cy, R, v):
    """A dual vector `f` for the support along unit `e` of `Disc(c, R) & Disc(0, v)`, and its bound.

    The best point of the lens lies on the speed circle's arc inside `Disc(c, R)` (angles within
    `acos((v^2 + |c|^2 - R^2) / (2 v |c|))` of `c`'s) or on the other circle's arc inside the
    speed disc (angles within `pi - acos((v^2 - |c|^2 - R^2) / (2 R |c|))` of `-c`'s): `e`'s angle
    clipped to each arc. Inside the first arc `f = 0`, inside the second `f = e`; at a corner `u`,
    `e = l1 n1 + l2 n2` over the circles' normals there and `f = l1 n1`. The least of those bounds
    is returned, so a degenerate corner only costs tightness."""
    rho = math.hypot(cx, cy)
    beta = math.atan2(ey, ex)
    best_fx, best_fy = 0.0, 0.0
    best = _dual_bound(0.0, 0.0, ex, ey, cx, cy, R, v)
    val = _dual_bound(ex, ey, ex, ey, cx, cy, R, v)
    if val < best:
        best, best_fx, best_fy = val, ex, ey
    if 2 * v * rho == 0.0 or 2 * R * rho == 0.0:  # a disc about 0 or a point: f = 0 or e is exact
        return best_fx, best_fy, best
    alpha = math.atan2(cy, cx)
    c_speed = (v * v + rho * rho - R * R) / (2 * v * rho)  # the speed circle's arc in Disc(c, R)
    if -1.0 < c_speed <= 1.0:
        gamma = math.acos(c_speed)
        delta = _wrap(beta - alpha)
        if abs(delta) > gamma:
            ang = alpha + math.copysign(gamma, delta)
            val, fx, fy = _corner_bound(v * math.cos(ang), v * math.sin(ang), ex, ey, cx, cy, R, v)
            if val < best:
                best, best_fx, best_fy = val, fx, fy
    c_thrust = (v * v - rho * rho - R * R) / (2 * R * rho)  # the other circle's arc in the speed disc
    if -1.0 <= c_thrust < 1.0:
        kappa = math.pi - math.acos(c_thrust)
        delta = _wrap(beta - alpha - math.pi)
        if abs(delta) > kappa:
            ang = alpha + math.pi + math.copysign(kappa, delta)
            val, fx, fy = _corner_bound(cx + R * math.cos(ang), cy + R * math.sin(ang), ex, ey, cx, cy, R, v)
            if val < best:
                best, best_fx, best_fy = val, fx, fy
    return best_fx, best_fy, best


@njit(cache=True)
def ramp_gain(s0, tau, a, v):
    """Most `e . (x(tau) - x(0))` (distance) for a unit `e` with `e . x'(0) <= s0 <= v`: the dual
    bound with `f = e` while `s0 + a t < v`, then `f = 0`, is `min(v, s0 + a t)`. Its integral is
    `v tau` less the ramp-up's deficit `(v - s0)^2 / (2 a)`, of which the part after `tau` is
    given back. Convex in `tau`."""
    late = max(v - s0 - a * tau, 0.0)
    return v * tau - ((v - s0) * (v - s0) - late * late) / (2 * a)


@njit(cache=True)
def ramp_gains(s0, tau, a, v):
    """`ramp_gain` per element of the equally long arrays `s0` and `tau`."""
    out = np.empty_like(s0)
    for i in range(s0.shape[0]):
        out[i] = ramp_gain(s0[i], tau[i], a, v)
    return out


@njit(cache=True)
def _fixed_clear(ex, ey, ox, oy, bvx, bvy, lo, hi, g_lo, g_hi, dx, radius):
    """The piece test along `e` with gain bounds `g_lo`, `g_hi` at its ends: the ball's term less a
    gain bound convex on the piece is concave there, so its least value is at an end."""
    ball_lo = ex * (ox + bvx * lo) + ey * (oy + bvy * lo)
    ball_hi = ex * (ox + bvx * hi) + ey * (oy + bvy * hi)
    return min(ball_lo - g_lo, ball_hi - g_hi) - dx > radius


@njit(cache=True)
def _extend(gain, j, upto, k_to, ex, ey, cx, cy, dw, a, v, width):
    """Fill `gain[j, upto + 1 .. k_to]`: bounds of `e . (x(t) - x(0))` at `t = k width`, each piece
    adding the exact integral of its dual bound `f . c + (dw + a t) |f| + v |e - f|` (linear in
    `t`, so its middle value times `width`) with `f` from `dual_vector` at the middle."""
    for k in range(upto + 1, k_to + 1):
        t_mid = (k - 0.5) * width
        fx, fy, _ = dual_vector(ex, ey, cx, cy, dw + a * t_mid, v)
        gain[j, k] = gain[j, k - 1] + width * _dual_bound(fx, fy, ex, ey, cx, cy, dw + a * t_mid, v)


@njit(cache=True)
def lens_pass_clear(ox, oy, wx, wy, dx, dw, bvx, bvy, T, pieces, directions, window, a, v, radius, clear):
    """Set `clear[i]` iff on every one of `pieces` equal pieces `[l, h]` of `[0, T]` some unit `e`
    has `e . (b(t) - x_c) - G_e(t) - dx > radius` at `t = l` and `t = h`: `G_e(t)` bounds
    `e . (x(t) - x_c)` and is convex on the piece, and the ball's term is linear, so the least
    value of their difference there is at an end. Tried in turn: the bearing `q` of the ball at the middle from
    `x_c + w_c t` with the constant dual `f = e`, `G = (e . w_c + dw) t + a t^2 / 2` (the outer
    reach); the bearing `u` from `x_c` with `ramp_gain`; then the angles `2 pi j / directions`
    within `window` steps of those two bearings (after the angle that cleared the piece before and
    its neighbours), then all of them, with the dual bound of
    `_extend` (quadratic with a non-negative leading term per piece). `(ox, oy)`: ball minus
    centre at 0; `(wx, wy)`, `dx`, `dw`: velocity centres and the blurs."""
    width = T / pieces
    K = directions
    gain = np.zeros((K, pieces + 1))
    upto = np.zeros(K, np.int64)
    step = 2 * math.pi / K
    for i in range(ox.shape[0]):
        upto[:] = 0
        clear[i] = True
        previous = -1
        for k in range(pieces):
            lo, hi = k * width, (k + 1) * width
            mid = 0.5 * (lo + hi)
            px, py = ox[i] + bvx * mid, oy[i] + bvy * mid
            qx, qy = px - wx[i] * mid, py - wy[i] * mid
            nq, nu = math.hypot(qx, qy), math.hypot(px, py)
            if nq > 0:
                ex, ey = qx / nq, qy / nq
                s0 = ex * wx[i] + ey * wy[i] + dw[i]
                if _fixed_clear(ex, ey, ox[i], oy[i], bvx, bvy, lo, hi, s0 * lo + 0.5 * a * lo * lo,
                                s0 * hi + 0.5 * a * hi * hi, dx[i], radius):
                    continue
            if nu > 0:
                ex, ey = px / nu, py / nu
                s0 = min(v, ex * wx[i] + ey * wy[i] + dw[i])
                if _fixed_clear(ex, ey, ox[i], oy[i], bvx, bvy, lo, hi, ramp_gain(s0, lo, a, v),
                                ramp_gain(s0, hi, a, v), dx[i], radius):
                    continue
            centre, tries = bearing_window(px, py, qx, qy, K, window)
            found = False
            for n in range(5 + tries + K):
                j = nth_direction(n, previous, centre, tries, K)
                if j < 0:
                    continue
                ex, ey = math.cos(j * step), math.sin(j * step)
                if upto[j] < k + 1:
                    _extend(gain, j, upto[j], k + 1, ex, ey, wx[i], wy[i], dw[i], a, v, width)
                    upto[j] = k + 1
                if _fixed_clear(ex, ey, ox[i], oy[i], bvx, bvy, lo, hi, gain[j, k], gain[j, k + 1], dx[i], radius):
                    found, previous = True, j
                    break
            if not found:
                clear[i] = False
                break
