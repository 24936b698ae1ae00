"""Formation transitions of acceleration-bounded pursuers: `plan_transition`, `transition_time`.

Ruckig (the default) plans each pursuer on its own, time-optimally, and with the jerk bound if
one is set:

- Euclidean norm, rest-to-rest: the straight line is optimal, so a 1-DoF problem along it is
  exact;
- Euclidean norm, moving start: a box with every limit scaled by `1/sqrt(2)` is a sound *inner*
  model (its moves respect the Euclidean bounds). It gives an upper bound on the least time.
  Pursuers faster than `v/sqrt(2)` first brake along their velocity. The unscaled box is an *outer*
  model, and it gives a lower bound (`transition_time(..., bound="lower")`);
- box norm: the per-axis problem is what Ruckig solves exactly.

Pursuers that arrive early wait at rest. `method="collocation"` hands the request to
`collocation.plan_collocation`, which plans all pursuers at once and also takes separation and
keep-inside constraints. Every trajectory is sampled and re-checked against its bounds before it
is reported `success=True`.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InvalidInputError
from ..game import Game
from ..numerics import ROUND_OFF, SAMPLE_TOL
from ..validation import positive, pursuer_points, require_game, require_limits
from .limits import Limits
from .trajectory import Trajectory

__all__ = ["plan_transition", "transition_time", "METHODS", "CHECK_TOLERANCE"]

METHODS = ("ruckig", "collocation")
CHECK_TOLERANCE = SAMPLE_TOL  # relative slack on speed and acceleration bounds when re-checking samples
_SQRT_HALF = 1.0 / math.sqrt(2.0)
_INF = float("inf")


def _validate(starts, targets, game, limits, start_velocities, duration):
    require_game(game)
    require_limits(limits)
    m = game.pursuers
    x0, x1 = pursuer_points("starts", starts, m), pursuer_points("targets", targets, m)
    w = np.zeros((m, 2)) if start_velocities is None else pursuer_points("start_velocities", start_velocities, m)
    v = game.pursuer_speed
    if start_velocities is not None:
        rows = w.tolist()
        top = max(max(abs(x), abs(y)) if limits.norm == "box" else math.hypot(x, y) for x, y in rows)
        if top > v * (1 + ROUND_OFF):
            raise InvalidInputError(f"start_velocities must not exceed pursuer_speed {v:g} ({limits.norm} norm), "
                                    f"got {top:g}")
    if duration is not None:
        duration = positive("duration", duration)
    return x0, x1, w, duration


_ENUMS: list = []


def _ruckig_enums():
    """`(ControlInterface, (Result.Working, Result.Finished))`, imported once."""
    if not _ENUMS:
        from ruckig import ControlInterface, Result

        _ENUMS.extend((ControlInterface, (Result.Working, Result.Finished)))
    return _ENUMS[0], _ENUMS[1]


class _Otg:
    """Reusable Ruckig objects per number of degrees of freedom."""

    _cache: dict = {}

    @classmethod
    def get(cls, dofs: int):
        if dofs not in cls._cache:
            from ruckig import InputParameter, Ruckig, Trajectory as RTrajectory

            cls._cache[dofs] = (Ruckig(dofs), InputParameter(dofs), RTrajectory)
        return cls._cache[dofs]

    _straight = None
    _reused: dict = {}
    position_bounds = None  # the bounds last set on the reused 2-DoF input (position control)

    @classmethod
    def reused(cls, dofs: int):
        """`(Ruckig, InputParameter, Trajectory)` kept for duration-only solves (not thread-safe)."""
        if dofs not in cls._reused:
            from ruckig import InputParameter, Ruckig, Trajectory as RTrajectory

            cls._reused[dofs] = (Ruckig(dofs), InputParameter(dofs), RTrajectory(dofs))
        return cls._reused[dofs]

    @classmethod
    def straight_duration(cls, dist: float, v: float, a: float, j: float) -> float:
        """Least rest-to-rest time along a line (1-DoF Ruckig with reused objects); inf on failure."""
        if cls._straight is None:
            from ruckig import InputParameter, Result, Ruckig, Trajectory as RTrajectory

            inp = InputParameter(1)
            inp.current_velocity, inp.current_acceleration = [0.0], [0.0]
            inp.target_velocity, inp.target_acceleration = [0.0], [0.0]
            cls._straight = (Ruckig(1), inp, RTrajectory(1), (Result.Working, Result.Finished))
        otg, inp, tr, good = cls._straight
        inp.current_position, inp.target_position = [0.0], [dist]
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = [v], [a], [j]
        return float(tr.duration) if otg.calculate(inp, tr) in good else _INF


def _ruckig(p0, v0, p1, vmax, amax, jmax, minimum=None, *, velocity_target=None):
    """One Ruckig solve; returns the Ruckig trajectory or None. Lists per DoF."""
    from ruckig import ControlInterface, Result

    dofs = len(p0)
    otg, inp, RTrajectory = _Otg.get(dofs)
    inp.current_position, inp.current_velocity, inp.current_acceleration = list(p0), list(v0), [0.0] * dofs
    inp.max_velocity, inp.max_acceleration = list(vmax), list(amax)
    inp.max_jerk = list(jmax)
    if velocity_target is None:
        inp.control_interface = ControlInterface.Position
        inp.target_position, inp.target_velocity = list(p1), [0.0] * dofs
    else:
        inp.control_interface = ControlInterface.Velocity
        inp.target_velocity = list(velocity_target)
    inp.target_acceleration = [0.0] * dofs
    inp.minimum_duration = minimum
    tr = RTrajectory(dofs)
    try:
        result = otg.calculate(inp, tr)
    except RuntimeError:
        return None
    return tr if result in (Result.Working, Result.Finished) else None


class _Piece:
    """A pursuer's plan as consecutive Ruckig pieces, each mapped to the plane."""

    def __init__(self):
        self.parts = []  # (t0, duration, fn(t) -> (pos, vel, acc) in the plane)

    def add(self, duration, fn):
        t0 = self.parts[-1][0] + self.parts[-1][1] if self.parts else 0.0
        self.parts.append((t0, duration, fn))

    @property
    def duration(self):
        return self.parts[-1][0] + self.parts[-1][1] if self.parts else 0.0

    def state(self, t):
        for t0, dur, fn in self.parts:
            if t <= t0 + dur:
                return fn(min(max(t - t0, 0.0), dur))
        t0, dur, fn = self.parts[-1]
        pos, _, _ = fn(dur)
        return pos, np.zeros(2), np.zeros(2)


def _line(origin, direction, tr):
    def fn(t):
        p, v, a = tr.at_time(t)
        return origin + p[0] * direction, v[0] * direction, a[0] * direction
    return fn


def _plane(tr):
    def fn(t):
        p, v, a = tr.at_time(t)
        return np.array(p), np.array(v), np.array(a)
    return fn


def _plan_one(x0, w, x1, v, a, j, norm, model, minimum):
    """A pursuer's `_Piece`, or None if Ruckig fails. `model`: "inner" or "outer" (moving starts)."""
    piece = _Piece()
    jerk = _INF if j is None else j
    d = x1 - x0
    dist = float(math.hypot(*d))
    if norm == "euclidean" and not np.any(w):
        if dist == 0.0:
            piece.add(0.0 if minimum is None else minimum, lambda t: (x1.copy(), np.zeros(2), np.zeros(2)))
            return piece
        tr = _ruckig([0.0], [0.0], [dist], [v], [a], [jerk], minimum)
        if tr is None:
            return None
        piece.add(tr.duration, _line(x0, d / dist, tr))
        return piece
    scale = 1.0 / math.sqrt(2.0) if (norm == "euclidean" and model == "inner") else 1.0
    start = x0
    speed = float(math.hypot(*w))
    if norm == "euclidean" and model == "inner" and np.abs(w).max() > v * scale:
        u = w / speed  # brake along the velocity until each component is within the scaled box
        tr = _ruckig([0.0], [speed], None, [v], [a], [jerk], velocity_target=[v * scale])
        if tr is None:
            return None
        piece.add(tr.duration, _line(x0, u, tr))
        start, _, _ = piece.state(tr.duration)
        w = u * v * scale
    rest = None if minimum is None else max(minimum - piece.duration, 0.0)
    tr = _ruckig(list(start), list(w), list(x1), [v * scale] * 2, [a * scale] * 2, [jerk * scale] * 2, rest)
    if tr is None:
        return None
    piece.add(tr.duration, _plane(tr))
    return piece


def _sample(pieces, duration, samples):
    m = len(pieces)
    times = np.linspace(0.0, duration, samples) if duration > 0 else np.zeros(1)
    pos, vel, acc = (np.zeros((len(times), m, 2)) for _ in range(3))
    for j, piece in enumerate(pieces):
        for i, t in enumerate(times):
            pos[i, j], vel[i, j], acc[i, j] = piece.state(t)
    return times, pos, vel, acc


def _recheck(times, pos, vel, acc, targets, game, limits, model):
    """Worst violated bound as a message, or '' if every sample satisfies the bounds."""
    v, a = game.pursuer_speed, limits.max_acceleration
    box = limits.norm == "box" or model == "outer"
    size = np.abs if box else (lambda z: np.hypot(z[..., 0], z[..., 1]))
    speed, accel = size(vel).max(), size(acc).max()
    end = float(np.hypot(*(pos[-1] - targets).T).max())
    scale = game.layout.scale
    if speed > v * (1 + CHECK_TOLERANCE):
        return f"speed {speed:.9g} exceeds {v:.9g}"
    if accel > a * (1 + CHECK_TOLERANCE):
        return f"acceleration {accel:.9g} exceeds {a:.9g}"
    if end > SAMPLE_TOL * scale:
        return f"ends {end:.3g} away from its target"
    if np.abs(vel[-1]).max() > SAMPLE_TOL * v:
        return "does not end at rest"
    return ""


def plan_transition(starts, targets, game: Game, limits: Limits, *, start_velocities=None, duration=None,
                    method: str = "ruckig", separation=None, keep_inside=None, samples: int = 201,
                    model: str = "inner") -> Trajectory:
    """Move pursuer `j` from `starts[j]` (velocity `start_velocities[j]`, default rest) to rest at
    `targets[j]` (`(m, 2)`, distance units), as fast as possible or in exactly `duration`.

    Returns a `Trajectory` sampled at `samples` times; `success=False` (with the reason) when the
    planner fails, `duration` is shorter than the least time, or a re-check fails. `model`
    ("inner" or "outer") chooses the box model of Euclidean moves from a moving start (module doc);
    only "inner" trajectories respect the Euclidean bounds. `separation` and `keep_inside`
    need `method="collocation"`.
    """
    x0, x1, w, duration = _validate(starts, targets, game, limits, start_velocities, duration)
    if method not in METHODS:
        raise InvalidInputError(f"method must be one of {METHODS}, got {method!r}")
    if model not in ("inner", "outer"):
        raise InvalidInputError(f"model must be 'inner' or 'outer', got {model!r}")
    if method == "collocation":
        from .collocation import plan_collocation

        return plan_collocation(x0, x1, game, limits, start_velocities=w, duration=duration,
                                separation=separation, keep_inside=keep_inside)
    if separation is not None or keep_inside is not None:
        raise InvalidInputError("separation and keep_inside need method='collocation' (Ruckig plans each pursuer alone)")
    if not isinstance(samples, int) or samples < 2:
        raise InvalidInputError(f"samples must be an integer >= 2, got {samples!r}")
    m = game.pursuers
    v, a, j = game.pursuer_speed, limits.max_acceleration, limits.max_jerk
    pieces = [_plan_one(x0[i], w[i], x1[i], v, a, j, limits.norm, model, duration) for i in range(m)]
    if any(p is None for p in pieces):
        return Trajectory.failed(m, "ruckig found no trajectory", "ruckig")
    total = max(p.duration for p in pieces)
    if duration is not None and total > duration * (1 + ROUND_OFF):
        return Trajectory.failed(m, f"duration {duration:.9g} is shorter than the least time {total:.9g}", "ruckig")
    total = total if duration is None else duration
    times, pos, vel, acc = _sample(pieces, total, samples)
    problem = _recheck(times, pos, vel, acc, x1, game, limits, model)
    return Trajectory(times, pos, vel, acc, total, not problem, problem or "ok", "ruckig",
                      evaluator=lambda t: tuple(np.array(z) for z in zip(*(p.state(t)[:2] for p in pieces))))


def transition_time(starts, targets, game: Game, limits: Limits, *, start_velocities=None, method: str = "ruckig",
                    separation=None, keep_inside=None, bound: str = "upper") -> float:
    """Least duration (time units) of `plan_transition` with the same arguments, without sampling.

    `bound="upper"` is the time of a feasible plan (exact for rest-to-rest and for the box norm);
    `bound="lower"` is the outer model's time (Euclidean, moving start), never above the true least
    time. `inf` when no plan was found.
    """
    x0, x1, w, _ = _validate(starts, targets, game, limits, start_velocities, None)
    if bound not in ("upper", "lower"):
        raise InvalidInputError(f"bound must be 'upper' or 'lower', got {bound!r}")
    if method == "collocation":
        tr = plan_transition(x0, x1, game, limits, start_velocities=w, method=method, separation=separation,
                             keep_inside=keep_inside)
        return tr.duration if tr.success else _INF
    if method != "ruckig":
        raise InvalidInputError(f"method must be one of {METHODS}, got {method!r}")
    if separation is not None or keep_inside is not None:
        raise InvalidInputError("separation and keep_inside need method='collocation' (Ruckig plans each pursuer alone)")
    v, a, j = game.pursuer_speed, limits.max_acceleration, limits.max_jerk
    jerk = _INF if j is None else j
    starts_, targets_, velocities = x0.tolist(), x1.tolist(), w.tolist()
    if limits.norm == "euclidean" and start_velocities is None:  # straight lines: 1-DoF, exact
        return max((_Otg.straight_duration(d, v, a, jerk) if d > 0 else 0.0)
                   for d in (math.hypot(q[0] - p[0], q[1] - p[1]) for p, q in zip(starts_, targets_)))
    model = "inner" if bound == "upper" else "outer"
    return max(_duration_one(p, u, q, v, a, jerk, limits.norm, model) for p, u, q in zip(starts_, velocities, targets_))


def _duration_one(x0, w, x1, v, a, jerk, norm, model) -> float:
    """The duration of `_plan_one`'s plan from a moving start, without building it (reused Ruckig
    objects, plain lists: the hot path of `transition_time`); inf on failure."""
    ControlInterface, good = _ruckig_enums()
    if norm == "euclidean" and w[0] == 0.0 and w[1] == 0.0:  # at rest: the straight line, exact
        dist = math.hypot(x1[0] - x0[0], x1[1] - x0[1])
        return _Otg.straight_duration(dist, v, a, jerk) if dist > 0 else 0.0
    scale = _SQRT_HALF if (norm == "euclidean" and model == "inner") else 1.0
    total, start = 0.0, x0
    speed = math.hypot(w[0], w[1])
    if norm == "euclidean" and model == "inner" and max(abs(w[0]), abs(w[1])) > v * scale:
        otg, inp, tr = _Otg.reused(1)  # brake along the velocity into the scaled box
        inp.control_interface = ControlInterface.Velocity
        inp.current_position, inp.current_velocity, inp.current_acceleration = [0.0], [speed], [0.0]
        inp.target_velocity, inp.target_acceleration = [v * scale], [0.0]
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = [v], [a], [jerk]
        inp.minimum_duration = None
        if otg.calculate(inp, tr) not in good:
            return _INF
        total = tr.duration
        run = tr.at_time(total)[0][0]
        start = [x0[0] + run * w[0] / speed, x0[1] + run * w[1] / speed]
        w = [w[0] / speed * v * scale, w[1] / speed * v * scale]
    otg, inp, tr = _Otg.reused(2)
    bounds = (v * scale, a * scale, jerk * scale)
    if _Otg.position_bounds != bounds:  # the fields that stay fixed between calls, set once
        inp.control_interface = ControlInterface.Position
        inp.current_acceleration, inp.target_velocity, inp.target_acceleration = [0.0, 0.0], [0.0, 0.0], [0.0, 0.0]
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = [bounds[0]] * 2, [bounds[1]] * 2, [bounds[2]] * 2
        inp.minimum_duration = None
        _Otg.position_bounds = bounds
    inp.current_position, inp.current_velocity, inp.target_position = start, w, x1
    try:
        if otg.calculate(inp, tr) not in good:
            return _INF
    except RuntimeError:
        return _INF
    return total + tr.duration
