"""One home for the physics the dynamic synthesis uses: how far and how fast a pursuer moves.

A `MotionModel` answers, for straight-line motion with top speed `v` (distance / time):

- `reach(tau)`: farthest distance from rest in time `tau`, free final state. It is convex and
  non-decreasing, and linear after `ramp_time`: `reach(tau) = ramp_distance + v (tau - ramp_time)`.
  That linear tail is what makes the inner regions of `interception` convex;
- `rest_to_rest_distance(T)`, `rest_to_rest_time(d)`: time-optimal moves that end at rest;
- `brake_time(u)`: a sound upper bound on the time to rest from any state of a creeping move
  (top speed `u`, top acceleration `creep_acceleration(u)`), and `brake_offset(u)`: how far
  from its segment the pursuer can stop.

`model_for(speed, limits)` picks the implementation: `DoubleIntegrator` (`|x''| <= a`) or
`JerkLimited` (`|x''| <= a`, `|x'''| <= j`; creeping moves are planned with acceleration at most
`min(a, sqrt(u j))`). A box bound (`limits.norm == "box"`) allows every Euclidean motion, so the
Euclidean model is used for it: sound, and conservative. The independent checker keeps its own
formulas (`checker`); the jerk-limited closed forms here are tested against Ruckig.
"""

from __future__ import annotations

import math
from typing import Protocol

import numpy as np

from .limits import Limits

__all__ = ["MotionModel", "DoubleIntegrator", "JerkLimited", "model_for"]


class MotionModel(Protocol):
    speed: float
    ramp_time: float
    ramp_distance: float

    def reach(self, tau): ...

    def rest_to_rest_distance(self, time): ...

    def rest_to_rest_time(self, distance): ...

    def peak_speed(self, distance: float) -> float: ...

    def brake_time(self, creep: float) -> float: ...

    def brake_offset(self, creep: float) -> float: ...

    def creep_acceleration(self, creep: float) -> float: ...


class DoubleIntegrator:
    """`|x'| <= speed`, `|x''| <= acceleration`: bang-coast-bang (docs/model.md section 5)."""

    def __init__(self, speed: float, acceleration: float):
        self.speed, self.acceleration = float(speed), float(acceleration)
        self.ramp_time = self.speed / self.acceleration
        self.ramp_distance = 0.5 * self.speed * self.ramp_time

    def reach(self, tau):
        t, v, a = np.asarray(tau, float), self.speed, self.acceleration
        return np.where(t <= v / a, 0.5 * a * t * t, v * t - 0.5 * v * v / a)

    def rest_to_rest_distance(self, time):
        T, v, a = np.maximum(np.asarray(time, float), 0.0), self.speed, self.acceleration
        return np.where(T <= 2.0 * v / a, 0.25 * a * T * T, v * (T - v / a))

    def rest_to_rest_time(self, distance):
        d, v, a = np.asarray(distance, float), self.speed, self.acceleration
        return np.where(d <= v * v / a, 2.0 * np.sqrt(d / a), d / v + v / a)

    def peak_speed(self, distance: float) -> float:
        """Top speed of the time-optimal rest-to-rest move over `distance`: `min(v, sqrt(a d))`."""
        return min(self.speed, math.sqrt(self.acceleration * max(float(distance), 0.0)))

    def brake_time(self, creep: float) -> float:
        return min(creep, self.speed) / self.acceleration

    def brake_offset(self, creep: float) -> float:
        return 0.0  # braking along the segment stops on it (the plan itself stops at its end)

    def creep_acceleration(self, creep: float) -> float:
        """Top acceleration of a creeping move (distance / time^2): the full bound."""
        return self.acceleration


class JerkLimited:
    """`|x'| <= speed`, `|x''| <= acceleration`, `|x'''| <= jerk`: seven-phase S-curves.

    The speed ramp `0 -> w` with zero end accelerations takes `w/a + a/j` if `w >= a^2/j`, else
    `2 sqrt(w/j)`, and its velocity is point-symmetric about its middle, so it covers `w T_w / 2`.
    """

    def __init__(self, speed: float, acceleration: float, jerk: float):
        self.speed, self.acceleration, self.jerk = float(speed), float(acceleration), float(jerk)
        self.ramp_time = float(self._ramp(self.speed))
        self.ramp_distance = 0.5 * self.speed * self.ramp_time

    def _ramp(self, w):
        """Time of the speed ramp `0 -> w` (vectorised)."""
        w, a, j = np.asarray(w, float), self.acceleration, self.jerk
        return np.where(w >= a * a / j, w / a + a / j, 2.0 * np.sqrt(np.maximum(w, 0.0) / j))

    def reach(self, tau):
        """Position along the time-optimal ramp to full speed, then coasting."""
        t = np.asarray(tau, float)
        v, a, j = self.speed, self.acceleration, self.jerk
        if v >= a * a / j:
            t1, t2 = a / j, v / a  # end of jerk-up, start of jerk-down (t2 >= t1)
            p1, w1 = j * t1 ** 3 / 6, 0.5 * a * t1
            p2, w2 = p1 + w1 * (t2 - t1) + 0.5 * a * (t2 - t1) ** 2, w1 + a * (t2 - t1)
            s = t - t2  # jerk-down phase
            ramp = np.where(t <= t1, j * t ** 3 / 6, np.where(
                t <= t2, p1 + w1 * (t - t1) + 0.5 * a * (t - t1) ** 2,
                p2 + w2 * s + 0.5 * a * s * s - j * s ** 3 / 6))
        else:
            h = math.sqrt(v / j)  # peak acceleration j h < a
            s = t - h
            ramp = np.where(t <= h, j * t ** 3 / 6, j * h ** 3 / 6 + 0.5 * j * h * h * s + 0.5 * j * h * s * s
                            - j * s ** 3 / 6)
        T = self.ramp_time
        return np.where(t <= T, ramp, self.ramp_distance + v * (t - T))

    def _peaks(self, d):
        """Top speed of the rest-to-rest S-curve over distances `d` (vectorised): `v` once `d`
        holds both ramps, else the `w` with `d = w T_w(w)`."""
        d = np.maximum(np.asarray(d, float), 0.0)
        v, a, j = self.speed, self.acceleration, self.jerk
        w_acc = 0.5 * a * (-a / j + np.sqrt(a * a / (j * j) + 4 * d / a))  # if w >= a^2/j
        w_jerk = (0.5 * d * math.sqrt(j)) ** (2.0 / 3.0)
        w = np.where(w_acc >= a * a / j, w_acc, w_jerk)
        return np.where(d >= 2 * self.ramp_distance, v, np.minimum(w, v))

    def peak_speed(self, distance: float) -> float:
        return float(self._peaks(distance))

    def rest_to_rest_time(self, distance):
        d = np.asarray(distance, float)
        full = d >= 2 * self.ramp_distance  # reaches top speed
        return np.where(full, d / self.speed + self.ramp_time, 2.0 * self._ramp(self._peaks(d)))

    def rest_to_rest_distance(self, time):
        """Inverse of `rest_to_rest_time` (monotone), by bisection to 1e-13 relative."""
        T = np.maximum(np.asarray(time, float), 0.0)
        lo, hi = np.zeros_like(T), self.speed * T
        for _ in range(64):
            mid = 0.5 * (lo + hi)
            ok = self.rest_to_rest_time(mid) <= T
            lo, hi = np.where(ok, mid, lo), np.where(ok, hi, mid)
        return lo

    def creep_acceleration(self, creep: float) -> float:
        """Top acceleration of a creeping move at speed `creep`: `min(a, sqrt(u j))`, which
        keeps `brake_time` short (distance / time^2)."""
        return min(self.acceleration, math.sqrt(min(creep, self.speed) * self.jerk))

    def brake_time(self, creep: float) -> float:
        """From any state of a creep at speed `<= u` and acceleration `<= A = min(a, sqrt(u j))`:
        bring the acceleration to 0 (`<= A/j`, the speed changes by `<= A^2/(2j) <= u/2`), then
        stop from at most `1.5 u` along the line (or from `u/2` backwards)."""
        u = min(creep, self.speed)
        return self.creep_acceleration(u) / self.jerk + float(self._ramp(1.5 * u))

    def brake_offset(self, creep: float) -> float:
        """At most `1.5 u` for `brake_time(u)`: the stop may lie past the segment's end."""
        u = min(creep, self.speed)
        return 1.5 * u * self.brake_time(u)


def model_for(speed: float, limits: Limits) -> MotionModel:
    """The motion model of pursuers with top speed `speed` bounded by `limits`."""
    if limits.max_jerk is None:
        return DoubleIntegrator(speed, limits.max_acceleration)
    return JerkLimited(speed, limits.max_acceleration, limits.max_jerk)
