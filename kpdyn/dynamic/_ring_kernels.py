"""Compiled kernel of the ring certificate's solver: which cells a pass is never intercepted from."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["never_intercepted", "ramp", "ramps"]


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
def never_intercepted(ox, oy, wx, wy, dx, dw, bvx, bvy, T, samples, a, v, ve, clearance, ok):
    """Clear `ok[i]` unless the ball stays out of cell `i`'s reach on every one of `samples` time
    intervals of `[0, T]` (see `ring._Tester.lane_ok`).

    `(ox, oy)`: ball minus the cell's position centre at `tau = 0`; `(wx, wy)`, `dx`, `dw`: velocity
    centre and the position and velocity blurs; `(bvx, bvy)`: the ball's velocity; `clearance`:
    `r + eps`. On the interval `[tau - h, tau + h]`,
    `max(|o + (b_v - w) tau| - |b_v - w| h - (dx + dw e + a e^2 / 2), |o + b_v tau| - v_e h - dx - D)`
    must exceed `clearance`, with `e = tau + h` in the first term and `D` the larger of
    `ramp(min(v, u . w + dw), tau -+ h)`, `u` the unit vector from the centre to the ball at `tau`:
    along `u` the pursuer gains at most `ramp`, which is convex in time and at most `v tau`.
    Rows already False are skipped; each row stops at its first failure.
    """
    half = 0.5 * T / samples
    for i in range(ox.shape[0]):
        if not ok[i]:
            continue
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
            if max(f1, f2) <= clearance:
                ok[i] = False
                break
