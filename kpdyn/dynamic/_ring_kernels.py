"""Compiled kernel of the ring certificate's solver: which cells a pass is never intercepted from."""

from __future__ import annotations

import math

from numba import njit

__all__ = ["never_intercepted"]


@njit(cache=True)
def never_intercepted(ox, oy, wx, wy, dx, dw, bvx, bvy, T, samples, a, v, ve, clearance, ok):
    """Clear `ok[i]` unless the ball stays out of cell `i`'s reach on every one of `samples` time
    intervals of `[0, T]` (see `ring._Tester.lane_ok`).

    `(ox, oy)`: ball minus the cell's position centre at `tau = 0`; `(wx, wy)`, `dx`, `dw`: velocity
    centre and the position and velocity blurs; `(bvx, bvy)`: the ball's velocity; `clearance`:
    `r + eps`. On the interval about `tau` of half width `h`, ending at `e`,
    `max(|o + (b_v - w) tau| - |b_v - w| h - (dx + dw e + a e^2 / 2), |o + b_v tau| - v_e h - (dx + v e))`
    must exceed `clearance`. Rows already False are skipped; each row stops at its first failure.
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
            f2 = math.sqrt(px * px + py * py) - ve * half - (dx[i] + v * end)
            if max(f1, f2) <= clearance:
                ok[i] = False
                break
