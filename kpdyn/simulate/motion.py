"""Pursuer motion as pieces of constant acceleration, and exact first-contact times.

Every motion the simulator produces is a sequence of *pieces*: on `[t0, t1]` a pursuer is at
`p0 + v0 s + acc s^2 / 2 + jerk s^3 / 6`, `s = t - t0`. Kinematic pursuers only have straight
lines at full speed and holds (`acc = jerk = 0`); acceleration-bounded ones also brake, move
time-optimally and accelerate towards an interception point, each piece one phase of Ruckig's
profile (constant acceleration, or constant jerk with a jerk bound; `line_moves`). The ball
moves at a constant velocity. So on a piece the squared distance from a pursuer to the ball is
a polynomial in time (degree 2 for kinematic pieces, 4 with acceleration, 6 with jerk), and the
first time it falls to `R^2` is a root: `first_entry` solves it in closed form (degree 2) or
from the polynomial's roots, polished by Newton steps. No time stepping is involved.
"""

from __future__ import annotations

import math
import operator
from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from ..numerics import ROUND_OFF, SAMPLE_TOL

__all__ = ["HUB", "LegKind", "Piece", "Ball", "Leg", "hold", "first_entry", "first_root", "squared"]

#: Goal marker of a leg whose pursuers walk to the strategy's hub.
HUB = -1
_INF = math.inf
_ZERO = np.zeros(2)
_ZERO.setflags(write=False)


class LegKind(str, Enum):
    """Why the pursuers fly a leg."""

    HUB = "hub"                # walk to the hub (start not covered, or after a lost pass)
    REPOSITION = "reposition"  # node -> its reposition node while the evader rests
    CLOSE_IN = "close-in"      # rank-0 node: walk to the anchor
    RESPONSE = "response"      # answer a pass: walk to the response node
    INTERCEPT = "intercept"    # go for the earliest interception point of the ball
    RECOVER = "recover"        # a pass neither answered nor held (strategy played too slow)
    START = "start"            # the start configuration, before anything moves


@dataclass(frozen=True, eq=False)
class Piece:
    """One pursuer on `[t0, t1]` (time units): position `p0 + v0 s + acc s^2/2 + jerk s^3/6`,
    `s = t - t0`."""

    t0: float
    t1: float
    p0: np.ndarray
    v0: np.ndarray
    acc: np.ndarray
    jerk: np.ndarray = field(default_factory=lambda: _ZERO)

    @property
    def still(self) -> bool:
        return self.v0 is _ZERO and self.acc is _ZERO and self.jerk is _ZERO

    def at(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Position and velocity at `t`, clamped to the piece."""
        p, v, _ = self.motion(t)
        return p, v

    def motion(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity and acceleration at `t`, clamped to the piece."""
        if self.still:
            return self.p0, _ZERO, _ZERO
        s = min(max(t - self.t0, 0.0), self.t1 - self.t0)
        if self.jerk is _ZERO:
            return self.p0 + self.v0 * s + (0.5 * s * s) * self.acc, self.v0 + s * self.acc, self.acc
        return (self.p0 + self.v0 * s + (0.5 * s * s) * self.acc + (s * s * s / 6.0) * self.jerk,
                self.v0 + s * self.acc + (0.5 * s * s) * self.jerk, self.acc + s * self.jerk)


def hold(t0: float, point) -> Piece:
    """A pursuer standing at `point` from `t0` on."""
    p = np.array(point, dtype=float)
    p.setflags(write=False)
    return Piece(t0, _INF, p, _ZERO, _ZERO)


@dataclass(frozen=True, eq=False)
class Ball:
    """The ball from `t0`: at `p0`, moving at `velocity` until `t1` (a pass), or resting (`t1 = inf`)."""

    t0: float
    p0: np.ndarray
    velocity: np.ndarray
    t1: float

    def at(self, t: float) -> np.ndarray:
        s = min(max(t - self.t0, 0.0), self.t1 - self.t0) if self.t1 < _INF else 0.0
        return self.p0 + s * self.velocity


@dataclass(frozen=True, eq=False)
class Leg:
    """All pursuers on one move, from `t0` until the last one settles at `t1`.

    `tracks[j]` are pursuer `j`'s pieces, contiguous from `t0`, the last one a hold (`t1 = inf`)
    at `targets[j]` (exact copies, so settled pursuers sit bit-for-bit on node positions).
    `node` is the strategy node whose responses apply to a pass starting during the leg
    (None: the pursuers keep going); `goal` the node they settle at (`HUB`, or None).
    """

    t0: float
    t1: float
    tracks: tuple
    targets: np.ndarray
    kind: LegKind
    node: int | None
    goal: int | None

    def state(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Positions and velocities `(m, 2)` at time `t >= t0`."""
        pos, vel, _ = self.motion(t)
        return pos, vel

    def motion(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Positions, velocities and accelerations `(m, 2)` at time `t >= t0`."""
        m = len(self.tracks)
        pos, vel, acc = np.empty((m, 2)), np.empty((m, 2)), np.empty((m, 2))
        for j, track in enumerate(self.tracks):
            for piece in track:
                if t <= piece.t1:
                    break
            pos[j], vel[j], acc[j] = piece.motion(t)
        return pos, vel, acc

    def first_contact(self, ball: Ball, ta: float, tb: float, radius: float):
        """Earliest `(time, pursuer)` in `[ta, tb]` with a pursuer within `radius` of `ball`, or None."""
        best = None
        for j, track in enumerate(self.tracks):
            for piece in track:
                lo, hi = max(ta, piece.t0), min(tb, piece.t1, best[0] if best else _INF)
                if hi < lo:
                    continue
                p, v, acc = piece.motion(lo)
                b = ball.at(lo)
                bv = ball.velocity if ball.t1 > lo else _ZERO
                hit = first_entry(p - b, v - bv, 0.5 * acc, radius, hi - lo, piece.jerk / 6.0)
                if hit is not None:
                    if best is None or lo + hit < best[0]:
                        best = (lo + hit, j)
                    break
        return best


def _dot(a, b) -> float:
    return float(a[0] * b[0] + a[1] * b[1])


def first_entry(c0, c1, c2, radius: float, length: float, c3=_ZERO) -> float | None:
    """First `s` in `[0, length]` with `|c0 + c1 s + c2 s^2 + c3 s^3| <= radius`, or None.

    Closed form when `c2 = c3 = 0`; otherwise the smallest real root of the polynomial
    `|w(s)|^2 - radius^2` (degree 4 or 6) in the interval (from its companion matrix, then
    Newton steps).
    """
    f0 = _dot(c0, c0) - radius * radius
    if f0 <= 0.0:
        return 0.0
    cubic = c3[0] != 0.0 or c3[1] != 0.0
    if c2[0] == 0.0 and c2[1] == 0.0 and not cubic:
        a, half_b = _dot(c1, c1), _dot(c0, c1)
        if a == 0.0 or half_b >= 0.0:
            return None
        # discriminant / 4 = a R^2 - (c0 x c1)^2: the cross product keeps the closest approach
        # accurate to rounding, where b^2 - 4ac would lose it for R << |c0|
        cross = c0[0] * c1[1] - c0[1] * c1[0]
        disc = a * radius * radius - cross * cross
        if disc < 0.0:
            return None
        s = f0 / (math.sqrt(disc) - half_b)  # the smaller root, without cancellation
        return s if s <= length else None
    reach = (math.hypot(c1[0], c1[1]) * length + math.hypot(c2[0], c2[1]) * length * length
             + math.hypot(c3[0], c3[1]) * length ** 3)
    if math.sqrt(f0 + radius * radius) - reach > radius:  # too far apart to meet in the interval
        return None
    if not cubic:
        coeffs = [f0, 2 * _dot(c0, c1), _dot(c1, c1) + 2 * _dot(c0, c2), 2 * _dot(c1, c2), _dot(c2, c2)]
        return first_root(coeffs, 0.0, length)
    coeffs = squared((c0, c1, c2, c3), _dot)
    coeffs[0] = f0
    return first_root(coeffs, 0.0, length)


def squared(c, product=operator.mul) -> list:
    """Ascending coefficients of the square of the polynomial with ascending coefficients `c`;
    `product` multiplies two coefficients (numbers, or a dot product for planar vectors)."""
    n = len(c)
    return [sum(product(c[i], c[k - i]) for i in range(max(0, k - n + 1), min(k, n - 1) + 1))
            for k in range(2 * n - 1)]


def _polyval(c, s: float) -> float:
    v = 0.0
    for a in reversed(c):
        v = v * s + a
    return v


def first_root(coeffs, lo: float, hi: float) -> float | None:
    """Smallest real root in `[lo, hi]` of the polynomial with ascending `coeffs`, assuming it is
    positive at `lo` (so the first root is where it first reaches zero); None if none."""
    c = [float(a) for a in coeffs]
    while c and c[-1] == 0.0:
        c.pop()
    if len(c) < 2 or not hi >= lo:
        return None
    if len(c) == 2:
        real = [-c[0] / c[1]]
    elif len(c) == 3:
        a, b, k = c[2], c[1], c[0]
        disc = b * b - 4 * a * k
        if disc < 0:
            return None
        q = -0.5 * (b + math.copysign(math.sqrt(disc), b))
        real = sorted(r for r in ((q / a) if a else math.inf, (k / q) if q else math.inf) if math.isfinite(r))
    else:
        top = c[-1]
        comp = np.diag(np.ones(len(c) - 2), -1)
        comp[:, -1] = [-a / top for a in c[:-1]]
        roots = np.linalg.eigvals(comp)
        real = sorted(float(z.real) for z in roots if abs(z.imag) <= 1e-7 * max(1.0, abs(hi)))
    scale = max(1.0, abs(hi))
    deriv = [k * a for k, a in enumerate(c)][1:]
    for s in real:
        if s < lo - SAMPLE_TOL * scale or s > hi + SAMPLE_TOL * scale:
            continue
        for _ in range(3):  # polish; keep the bracketed value if Newton wanders
            d = _polyval(deriv, s)
            if d == 0:
                break
            step = _polyval(c, s) / d
            if not math.isfinite(step) or abs(step) > 1e-6 * scale:
                break
            s -= step
        s = min(max(s, lo), hi)
        if _polyval(c, s) <= ROUND_OFF * max(1.0, abs(c[0])):
            return s
    return None
