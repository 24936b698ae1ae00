"""Time-optimal one-dimensional motion from rest: closed forms, or Ruckig with a jerk bound.

For a double integrator with `|x'| <= v`, `|x''| <= a` (docs/model.md section 5):

- rest-to-rest over distance `d` (bang-coast-bang): `t(d) = 2 sqrt(d/a)` for `d <= v^2/a`, else
  `d/v + v/a`; its inverse `R(T) = a T^2/4` for `T <= 2v/a`, else `v (T - v/a)`;
- farthest distance from rest in time `tau` (free final velocity): `D(tau) = a tau^2/2` for
  `tau <= v/a`, else `v tau - v^2/(2a)`.

These are one-degree-of-freedom results: along a straight line in the Euclidean model, or along
one axis of the box model. With `limits.max_jerk` set they come from Ruckig's exact 1-DoF
profiles instead (a loop over the values; use them off the hot paths), which is how the closed
forms of `motion_models` are tested. Units: distance, time.
"""

from __future__ import annotations


import numpy as np

from ..errors import InvalidInputError
from ..numerics import ROUND_OFF
from ..validation import positive, require_limits
from .limits import Limits
from .motion_models import DoubleIntegrator

__all__ = ["rest_to_rest_time", "rest_to_rest_distance", "reach_distance", "stopping_time",
           "stopping_distance"]


def _speed(speed) -> float:
    return positive("speed", speed)


def _nonnegative(name: str, values) -> np.ndarray:
    try:
        x = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be numbers, got {values!r}") from None
    if not np.all(np.isfinite(x)) or np.any(x < 0):
        bad = x[~(np.isfinite(x) & (x >= 0))].ravel()[:1] if x.ndim else x
        raise InvalidInputError(f"{name} must be finite and >= 0, got {float(np.ravel(bad)[0])!r}")
    return x


def _ruckig_rest_to_rest(d: float, v: float, a: float, j: float) -> float:
    from ruckig import InputParameter, Result, Ruckig, Trajectory

    inp, tr = InputParameter(1), Trajectory(1)
    inp.current_position, inp.current_velocity, inp.current_acceleration = [0.0], [0.0], [0.0]
    inp.target_position, inp.target_velocity, inp.target_acceleration = [d], [0.0], [0.0]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [v], [a], [j]
    result = Ruckig(1).calculate(inp, tr)
    if result not in (Result.Working, Result.Finished):
        raise RuntimeError(f"ruckig failed on a rest-to-rest move of {d!r}: {result}")
    return float(tr.duration)


def _ruckig_ramp(v0: float, v1: float, vmax: float, a: float, j: float):
    """Ruckig's time-optimal velocity change `v0 -> v1` (zero acceleration at both ends)."""
    from ruckig import ControlInterface, InputParameter, Result, Ruckig, Trajectory

    inp, tr = InputParameter(1), Trajectory(1)
    inp.control_interface = ControlInterface.Velocity
    inp.current_position, inp.current_velocity, inp.current_acceleration = [0.0], [v0], [0.0]
    inp.target_velocity, inp.target_acceleration = [v1], [0.0]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [vmax], [a], [j]
    result = Ruckig(1).calculate(inp, tr)
    if result not in (Result.Working, Result.Finished):
        raise RuntimeError(f"ruckig failed on a velocity change {v0!r} -> {v1!r}: {result}")
    return tr


def rest_to_rest_time(distance, speed, limits: Limits):
    """Least time (time units) to move `distance` from rest to rest; vectorised over `distance`."""
    d, v, lim = _nonnegative("distance", distance), _speed(speed), require_limits(limits)
    a = lim.max_acceleration
    if lim.max_jerk is None:
        return DoubleIntegrator(v, a).rest_to_rest_time(d)
    flat = [0.0 if x == 0 else _ruckig_rest_to_rest(float(x), v, a, lim.max_jerk) for x in d.ravel()]
    return np.array(flat).reshape(d.shape)


def rest_to_rest_distance(time, speed, limits: Limits):
    """Longest distance (distance units) coverable from rest to rest within `time`; vectorised."""
    T, v, lim = _nonnegative("time", time), _speed(speed), require_limits(limits)
    a = lim.max_acceleration
    if lim.max_jerk is None:
        return DoubleIntegrator(v, a).rest_to_rest_distance(T)
    out = []
    for t in T.ravel():  # invert the monotone Ruckig time by bisection, to ROUND_OFF relative
        lo, hi = 0.0, v * t
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if _ruckig_rest_to_rest(mid, v, a, lim.max_jerk) <= t else (lo, mid)
            if hi - lo <= ROUND_OFF * max(hi, 1e-300):
                break
        out.append(lo)
    return np.array(out).reshape(T.shape)


def reach_distance(time, speed, limits: Limits):
    """Farthest distance (distance units) from rest within `time`, free final velocity; vectorised.

    With a jerk bound: the position of Ruckig's time-optimal ramp from rest to full speed, which
    keeps velocity pointwise maximal, then coasting.
    """
    T, v, lim = _nonnegative("time", time), _speed(speed), require_limits(limits)
    a = lim.max_acceleration
    if lim.max_jerk is None:
        return DoubleIntegrator(v, a).reach(T)
    tr = _ruckig_ramp(0.0, v, v, a, lim.max_jerk)
    ramp = tr.duration
    end = tr.at_time(ramp)[0][0]
    flat = [tr.at_time(float(t))[0][0] if t <= ramp else end + v * (t - ramp) for t in T.ravel()]
    return np.array(flat).reshape(T.shape)


def stopping_time(speed, limits: Limits) -> float:
    """Least time (time units) to brake from `speed` to rest (zero initial acceleration)."""
    v, lim = _speed(speed), require_limits(limits)
    if lim.max_jerk is None:
        return v / lim.max_acceleration
    return float(_ruckig_ramp(v, 0.0, v, lim.max_acceleration, lim.max_jerk).duration)


def stopping_distance(speed, limits: Limits) -> float:
    """Distance (distance units) covered while braking from `speed` to rest as fast as possible."""
    v, lim = _speed(speed), require_limits(limits)
    if lim.max_jerk is None:
        return 0.5 * v * v / lim.max_acceleration
    tr = _ruckig_ramp(v, 0.0, v, lim.max_acceleration, lim.max_jerk)
    return float(tr.at_time(tr.duration)[0][0])
