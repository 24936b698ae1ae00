"""Compiled kernel of the ring certificate's solver: which cells a pass is never intercepted from."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ._lens_directions import bearing_window, nth_direction

__all__ = ["never_intercepted", "ramp", "ramps", "lens_support"]


@njit(cache=True)
def ramp(s0, tau, a, v):
    """Most `e . (x(tau) - x)` (distance) for a unit `e` with `e . x'(0) = s0 <= v`, `|x''| <= a` and
    `|x'| <= v`: the speed along `e` is at most `min(v, s0 + a t)`. At most `v tau`; convex in `tau`."""
    ramp_end = (v - s0) / a
    if tau <= ramp_end:
        return s0 * tau + 0.5 * a * tau * tau
    return v * tau - (v - s0) * (v - s0) / (2 * a)


@njit(cache=True)
def ramps(s0, tau, a, v):
    """`ramp` per element of the array `s0`, at one time `tau`."""
    out = np.empty_like(s0)
    for i in range(s0.shape[0]):
        out[i] = ramp(s0[i], tau, a, v)
    return out


@njit(cache=True)
def lens_support(ex, ey, cx, cy, r1, v):
    """Most `e . u` over the lens `Disc(c, r1) & Disc(0, v)` (speed) for a unit `e`: the top of one
    disc if the other holds it, else the better crossing point of the two circles (the lens's
    corners). An empty lens gives `min(e . c + r1, v)`."""
    px, py = cx + r1 * ex, cy + r1 * ey
    if px * px + py * py <= v * v:
        return cx * ex + cy * ey + r1
    qx, qy = v * ex - cx, v * ey - cy
    if qx * qx + qy * qy <= r1 * r1:
        return v
    d = math.sqrt(cx * cx + cy * cy)
    if d > r1 + v or d == 0.0:
        return min(cx * ex + cy * ey + r1, v)
    along = (d * d + v * v - r1 * r1) / (2 * d)
    height = math.sqrt(max(v * v - along * along, 0.0))
    ux, uy = cx / d, cy / d
    base = along * (ux * ex + uy * ey)
    side = height * (uy * ex - ux * ey)
    return base + abs(side)


@njit(cache=True)
def _extend_gain(gain, j, upto, k_to, ex, ey, wx, wy, dw, a, v, half):
    """Fill `gain[j, upto + 1 .. k_to]`: the most `e_j . (x(t) - x(0))` at `t = 2 k half`, from the
    midpoint value of the lens support per interval (the support is concave in time, since the
    lens at a mean time holds the mean of the lenses: so each interval's midpoint value times its
    length bounds its integral)."""
    for k in range(upto + 1, k_to + 1):
        t_mid = (2 * k - 1) * half
        gain[j, k] = gain[j, k - 1] + 2 * half * lens_support(ex, ey, wx, wy, dw + a * t_mid, v)


@njit(cache=True)
def never_intercepted(ox, oy, wx, wy, dx, dw, bvx, bvy, T, samples, a, v, ve, clearance, directions, window,
                      ok):
    """Clear `ok[i]` unless the ball stays out of cell `i`'s reach on every one of `samples` time
    intervals of `[0, T]` (see `ring._Tester.lane_ok`).

    `(ox, oy)`: ball minus the cell's position centre at `tau = 0`; `(wx, wy)`, `dx`, `dw`: velocity
    centre and the position and velocity blurs; `(bvx, bvy)`: the ball's velocity; `clearance`:
    `r + eps`. On the interval `[tau - h, tau + h]`,
    `max(|o + (b_v - w) tau| - |b_v - w| h - (dx + dw e + a e^2 / 2), |o + b_v tau| - v_e h - dx - D)`
    must exceed `clearance`, with `e = tau + h` in the first term and `D` the larger of
    `ramp(min(v, u . w + dw), tau -+ h)`, `u` the unit vector from the centre to the ball at `tau`:
    along `u` the pursuer gains at most `ramp`, which is convex in time and at most `v tau`.

    Where both fail, the lens bound: the velocity at `t` lies in `Disc(w, dw + a t) & Disc(0, v)`,
    so along a unit `e` the pursuer gains at most `H_e(t)`, the integral of that lens's support
    (`_extend_gain`; convex in `t`, so below the chord of its bounds at the interval's ends). The
    interval is clear if `e . (b - x_c) - H_e - dx > clearance` at both its ends (that chord
    from a linear term) for one of the
    `directions` angles `2 pi j / directions` between the bearings of the ball from `x_c` and from
    `x_c + w t`, widened by `window` steps, after the angle that cleared the interval before and
    its two neighbours on each side (`directions = 0`: no lens bound).
    Rows already False are skipped; each row stops at its first failure.
    """
    half = 0.5 * T / samples
    K = directions
    gain = np.zeros((K, samples + 1))
    upto = np.zeros(K, np.int64)
    cosines = np.array([math.cos(2 * math.pi * j / K) for j in range(K)])
    sines = np.array([math.sin(2 * math.pi * j / K) for j in range(K)])
    for i in range(ox.shape[0]):
        if not ok[i]:
            continue
        upto[:] = 0
        previous = -1
        rx, ry = bvx - wx[i], bvy - wy[i]
        rel_speed = math.sqrt(rx * rx + ry * ry)
        for k in range(samples):
            tau = (2 * k + 1) * half
            end = tau + half
            px, py = ox[i] + bvx * tau, oy[i] + bvy * tau
            qx, qy = ox[i] + rx * tau, oy[i] + ry * tau
            f1 = math.sqrt(qx * qx + qy * qy) - rel_speed * half - (dx[i] + dw[i] * end + 0.5 * a * end * end)
            dist = math.sqrt(px * px + py * py)
            s0 = v
            if dist > 0:
                s0 = min(v, (px * wx[i] + py * wy[i]) / dist + dw[i])
            reach = max(ramp(s0, tau - half, a, v), ramp(s0, end, a, v))
            f2 = dist - ve * half - dx[i] - reach
            if max(f1, f2) > clearance:
                continue
            if K == 0:
                ok[i] = False
                break
            centre, tries = bearing_window(px, py, qx, qy, K, window)
            clear = False
            for n in range(5 + tries):
                j = nth_direction(n, previous, centre, tries, K)
                if j < 0:
                    continue
                if upto[j] < k + 1:
                    _extend_gain(gain, j, upto[j], k + 1, cosines[j], sines[j], wx[i], wy[i], dw[i], a, v, half)
                    upto[j] = k + 1
                ex, ey = cosines[j], sines[j]
                lo = ex * (ox[i] + bvx * (tau - half)) + ey * (oy[i] + bvy * (tau - half))
                hi = ex * (ox[i] + bvx * end) + ey * (oy[i] + bvy * end)
                if min(lo - gain[j, k], hi - gain[j, k + 1]) - dx[i] > clearance:
                    clear, previous = True, j
                    break
            if not clear:
                ok[i] = False
                break
