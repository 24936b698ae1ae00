"""Interception of a pass by acceleration-bounded pursuers (docs/model.md section 5).

A pursuer at rest at `x` when pass `l = (s, t)` starts intercepts iff some `tau in [0, T_l]` has
`|x - b(tau)| <= r + D(tau)` (`b` the ball, `D` the farthest distance from rest). Its *margin*

    mu_l(x) = max_{0 <= tau <= T_l} ( r + D(tau) - |x - b(tau)| )      (distance units)

is positive inside; outside it is minus the distance to the region (a union of discs). The
region is not convex. The maximum over `tau` is found by branch and bound: `D` is convex, so on a
time cell it lies below its chord, and chord minus distance is concave with a closed-form maximiser.
That gives an upper bound per cell, and the value at the maximiser a lower bound. The result is the
lower bound (a value actually attained, so `mu > 0` proves interception), within `tol` of the
true maximum.

From a moving state `(z, w)` the pursuer may *brake, then go*: it stops after `|w|/a` at
`z + w |w| / (2a)` and starts afresh. That is a feasible control, so its margin is a sound
*inner* value. `Disc(z + w tau, a tau^2/2)` and `Disc(z, v tau)` both contain every reachable
point, which gives an *outer* value. A verdict built on the inner value is never optimistic.

`inner_lanes` turns this into convex regions for the solver. Write `t1 = delay + v/a`, with
`delay` an upper bound on the braking time. The discs for `tau >= t1` have radius
`r + v (tau - delay) - v^2/(2a)`, which is linear in `tau`, so their union is the convex hull of
its two end discs: a kinematic region of a lane shortened to start at `b(t1)`, with capture radius
`r + v^2/(2a)`. Lanes shorter than that keep only the disc at their target.

With a jerk bound (`limits.max_jerk`) `D` is the jerk-limited reach of `motion_models.JerkLimited`,
still convex and linear after its ramp, so `inner_lanes` and `lane_margin_from_rest` take it;
`moving_lane_margins` models double integrators only.
"""

from __future__ import annotations

import numpy as np

from ..errors import InvalidInputError
from ..game import Game
from ..kinematic.regions import LaneSet, lane_set, margins
from ..layout import Lane
from ..numerics import MARGIN_TOL, ROUND_OFF
from ..validation import require_game, require_limits
from .limits import Limits, require_motion
from .motion_models import DoubleIntegrator, model_for

__all__ = ["lane_margin_from_rest", "moving_lane_margins", "inner_lanes", "maximise_reach"]


def _check(game: Game, limits: Limits, jerk: bool = False):
    require_game(game)
    require_limits(limits)
    require_motion(limits, jerk=jerk, box=True, what="the interception-region model")


def _points(name: str, values) -> np.ndarray:
    try:
        x = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be an array of 2-D points, got {values!r}") from None
    if x.ndim == 0 or x.shape[-1] != 2:
        raise InvalidInputError(f"{name} must have shape (..., 2), got {x.shape}")
    if not np.all(np.isfinite(x)):
        raise InvalidInputError(f"{name} must be finite")
    return x


def _lane_geometry(game: Game, lane: Lane):
    if not isinstance(lane, Lane) or not (0 <= lane.source < game.layout.n and 0 <= lane.target < game.layout.n):
        raise InvalidInputError(f"lane must be a kpdyn Lane of the layout, got {lane!r}")
    p = game.layout.anchors
    vec = p[lane.target] - p[lane.source]
    length = float(np.hypot(*vec))
    return p[lane.source], vec / length, length / game.evader_speed


def _argmax_concave(c0, c1, alpha, beta, lo, hi):
    """Maximiser on `[lo, hi]` of `c0 + c1 tau - |alpha + beta tau|` (`c1 >= 0`), vectorised."""
    s2 = np.einsum("ij,ij->i", beta, beta)
    s = np.sqrt(s2)
    with np.errstate(invalid="ignore", divide="ignore"):
        tf = -np.einsum("ij,ij->i", alpha, beta) / s2
        foot = alpha + beta * tf[:, None]
        h = np.hypot(foot[:, 0], foot[:, 1])
        q = c1 / s
        tau = tf + q * h / (s * np.sqrt(1.0 - q * q))
    tau = np.where((s2 > 0) & (q < 1.0), tau, hi)
    return np.clip(np.nan_to_num(tau, nan=hi, posinf=hi, neginf=lo), lo, hi)


def _cell_bounds(g, alpha, beta, pid, lo, hi):
    """Per cell `[lo, hi]` of point `pid`: the maximiser `tau` of chord minus distance, the
    distance there, and that (upper-bound) value. `g` is convex, so it lies below its chord."""
    g_lo, g_hi = g(lo, pid), g(hi, pid)
    width = hi - lo
    c1 = np.maximum(np.where(width > 0, (g_hi - g_lo) / np.where(width > 0, width, 1.0), 0.0), 0.0)
    c0 = g_lo - c1 * lo
    al, be = alpha[pid], beta[pid]
    tau = _argmax_concave(c0, c1, al, be, lo, hi)
    dist = np.hypot(*(al + be * tau[:, None]).T)
    return tau, dist, c0 + c1 * tau - dist


def maximise_reach(g, alpha, beta, lo, hi, tol: float, *, cells: int = 16, max_iter: int = 60):
    """Branch and bound for `max_{lo <= tau <= hi} g(tau, i) - |alpha_i + beta_i tau|` per point `i`.

    `g(tau, i)` must be convex and non-decreasing in `tau` (vectorised over paired `tau, i`);
    `alpha, beta (P, 2)`, `lo, hi (P,)`. Returns `(lower, upper)` `(P,)`: `lower` is attained,
    `upper - lower <= tol` unless `max_iter` ran out. Points with `lo > hi` get `-inf`.
    """
    P = len(lo)
    lower = np.full(P, -np.inf)
    ok = lo <= hi
    pid = np.repeat(np.flatnonzero(ok), cells)
    frac = np.tile(np.arange(cells + 1) / cells, (int(ok.sum()), 1))
    edges = lo[ok][:, None] + frac * (hi[ok] - lo[ok])[:, None]
    a_lo, a_hi = edges[:, :-1].ravel(), edges[:, 1:].ravel()
    upper = np.full(P, -np.inf)
    for _ in range(max_iter):
        if not len(pid):
            break
        tau, dist, cell_upper = _cell_bounds(g, alpha, beta, pid, a_lo, a_hi)
        np.maximum.at(lower, pid, g(tau, pid) - dist)
        keep = cell_upper > lower[pid] + tol
        gone = ~keep
        np.maximum.at(upper, pid[gone], np.minimum(cell_upper[gone], lower[pid[gone]] + tol))
        pid, a_lo, a_hi = pid[keep], a_lo[keep], a_hi[keep]
        mid = 0.5 * (a_lo + a_hi)
        pid = np.concatenate([pid, pid])
        a_lo, a_hi = np.concatenate([a_lo, mid]), np.concatenate([mid, a_hi])
    if len(pid):  # out of iterations: the remaining cells bound the maximum from above
        np.maximum.at(upper, pid, _cell_bounds(g, alpha, beta, pid, a_lo, a_hi)[2])
    return lower, np.maximum(upper, lower)


def _reach_function(r: float, v: float, a: float, start, capped: bool = True, motion=None):
    """`g(tau, i) = r + D(tau - start_i)` (D capped at speed v, or `motion.reach`) or the uncapped
    `r + a tau^2 / 2`."""
    start = np.asarray(start, float)
    motion = motion or DoubleIntegrator(v, a)

    def g(tau, i):
        t = np.maximum(tau - start[i], 0.0)
        if not capped:
            return r + 0.5 * a * t * t
        return r + motion.reach(t)

    return g


def _tolerance(game: Game, tol) -> float:
    if tol is None:
        return MARGIN_TOL * game.layout.scale
    t = float(tol)
    if not np.isfinite(t) or t <= 0:
        raise InvalidInputError(f"tol must be finite and > 0, got {tol!r}")
    return t


def lane_margin_from_rest(game: Game, limits: Limits, lane: Lane, points, *, tol: float | None = None,
                          delay: float = 0.0):
    """Margin `mu_l` (distance units) of pursuers at rest at `points (..., 2)` for `lane`.

    Positive inside. The value is attained (a lower bound) and within `tol` (distance units,
    default `kpdyn.numerics.MARGIN_TOL` = 1e-9 of the layout diameter) of the exact maximum. With
    `delay > 0` (time units) the pursuers start only that long after the pass:
    `max_{delay <= tau <= T} r + D(tau - delay) - |x - b(tau)|`, the margin of a pursuer that first
    brakes for at most `delay` and stops at `x`. It is 1-Lipschitz in `x`. A jerk bound in `limits`
    is honoured.
    """
    _check(game, limits, jerk=True)
    x = _points("points", points)
    ps, e, T = _lane_geometry(game, lane)
    flat = x.reshape(-1, 2)
    P = len(flat)
    g = _reach_function(game.capture_radius, game.pursuer_speed, limits.max_acceleration, np.full(P, float(delay)),
                        motion=model_for(game.pursuer_speed, limits))
    beta = np.repeat((-game.evader_speed * e)[None, :], P, axis=0)
    low, _ = maximise_reach(g, flat - ps, beta, np.full(P, float(delay)), np.full(P, T), _tolerance(game, tol))
    return low.reshape(x.shape[:-1])


def moving_lane_margins(game: Game, limits: Limits, lane: Lane, points, velocities, *,
                        tol: float | None = None):
    """Inner and outer margins `(..., )` of pursuers at `points` moving with `velocities`.

    Inner: brake, then go (attained, so `inner > 0` proves interception). Outer: an upper bound
    from two discs that contain every reachable point (`outer < 0` proves there is none).
    """
    _check(game, limits)
    z, w = _points("points", points), _points("velocities", velocities)
    if z.shape != w.shape:
        raise InvalidInputError(f"velocities must have the shape of points {z.shape}, got {w.shape}")
    v, a, r = game.pursuer_speed, limits.max_acceleration, game.capture_radius
    speed = np.hypot(w[..., 0], w[..., 1])
    if np.any(speed > v * (1 + ROUND_OFF)):
        raise InvalidInputError(f"velocities must not exceed pursuer_speed {v:g}, got {float(speed.max()):g}")
    ps, e, T = _lane_geometry(game, lane)
    tol = _tolerance(game, tol)
    zf, wf, sp = z.reshape(-1, 2), w.reshape(-1, 2), speed.ravel()
    P = len(zf)
    ve = game.evader_speed
    beta = np.repeat((-ve * e)[None, :], P, axis=0)
    t_brake = sp / a
    z_brake = zf + wf * (sp / (2 * a))[:, None]
    inner, _ = maximise_reach(_reach_function(r, v, a, t_brake), z_brake - ps, beta, t_brake, np.full(P, T), tol)
    _, quad = maximise_reach(_reach_function(r, v, a, np.zeros(P), capped=False), zf - ps, wf + beta,
                             np.zeros(P), np.full(P, T), tol)
    cone = margins(lane_set(game, [lane]), zf)[:, 0]
    outer = np.minimum(quad, cone)
    return inner.reshape(z.shape[:-1]), outer.reshape(z.shape[:-1])


def inner_lanes(game: Game, limits: Limits, lanes=None, *, delay: float = 0.0) -> LaneSet:
    """Convex inner regions of `lanes` (default all) for pursuers that brake for at most `delay`.

    A pursuer whose braking (if any) takes at most `delay` (time units) and ends inside the region
    of lane `l` intercepts a pass on `l` that starts at that moment. With `delay = 0` these are
    inner regions for pursuers at rest. A jerk bound in `limits` is honoured (`motion_models`).
    """
    _check(game, limits, jerk=True)
    base = lane_set(game, lanes)
    motion = model_for(game.pursuer_speed, limits)
    r, ve = game.capture_radius, game.evader_speed
    T = base.lengths / ve
    t1 = delay + motion.ramp_time
    long = T >= t1
    shift = np.where(long, ve * t1, base.lengths)
    starts = base.starts + shift[:, None] * base.directions
    after = np.maximum(T - delay, 0.0)
    empty = -(10.0 * game.layout.scale + 1.0)  # no point of the layout is inside
    radius = np.where(long, r + motion.ramp_distance, np.where(T >= delay, r + motion.reach(after), empty))
    return LaneSet(base.sources, base.targets, starts, base.ends.copy(), base.directions,
                   base.lengths - shift, base.speed_ratio, radius)
