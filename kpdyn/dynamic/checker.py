"""Independent re-verification of a strategy for acceleration-bounded pursuers.

It shares no code with the dynamic synthesis. Interception is decided in the time domain, by the
quadratic `|x - b(tau)|^2 - rho(tau)^2` on the linear part of the reach. Braking delays are
taken per pursuer from the length of its own move: a rest-to-rest move of length `d` peaks at
`min(u, sqrt(a d))` (`u` the strategy's creep speed for repositions and close-ins), so braking
from it takes at most that over `a`. Speed, acceleration and creep are the strategy's caps, after
checking that the game and limits allow them. Response times are computed
forwards, with the closed-form rest-to-rest time. A close-in walk that leaves the convex inner
region is checked in the exact region instead, by witnesses on a fine time grid at samples of the
walk (`walk_holds`, a Lipschitz argument). Ranks, anchors, fixed pursuer labels and the
hub are checked by the skeleton shared with the kinematic checker (`check_nodes`).
"""

from __future__ import annotations

import math

import numpy as np

from ..game import Game
from ..kinematic.checker import CheckReport, check_nodes
from ..kinematic.strategy import Caps, Tolerances
from ..numerics import CHECK_TOL
from .limits import Limits

__all__ = ["check_strategy", "inside_inner", "move_time", "creep_brake", "margin_lower_bounds", "walk_holds"]


def _peak_brake(d: float, v: float, a: float) -> float:
    """Braking time from the peak speed of a rest-to-rest move of length `d` capped at speed `v`."""
    return min(v, math.sqrt(a * max(d, 0.0))) / a


def _speed_ramp(w: float, a: float, j: float | None) -> float:
    """Least time to change speed by `w` with zero acceleration at both ends."""
    if j is None:
        return w / a
    return w / a + a / j if w * j >= a * a else 2.0 * math.sqrt(max(w, 0.0) / j)


def _reach(t, v: float, a: float, j: float | None = None):
    """Farthest distance from rest in time `t >= 0` (vectorised): ramp to `v` as fast as possible,
    then coast. With jerk, the velocity of the ramp is integrated phase by phase."""
    t = np.asarray(t, float)
    if j is None:
        return np.where(t <= v / a, 0.5 * a * t * t, v * t - 0.5 * v * v / a)
    ramp = _speed_ramp(v, a, j)
    top = min(a, math.sqrt(v * j))  # the highest acceleration of the ramp
    rise = top / j  # jerk-up (and jerk-down) phase
    hold = ramp - 2 * rise  # at `top`
    # velocity: j t^2/2 on [0, rise], then + top (t - rise), then the mirror image; positions:
    x1, w1 = j * rise ** 3 / 6, 0.5 * top * rise
    x2, w2 = x1 + w1 * hold + 0.5 * top * hold * hold, w1 + top * hold
    s1, s2, s3 = np.minimum(t, rise), np.clip(t - rise, 0, hold), np.clip(t - rise - hold, 0, rise)
    up = j * s1 ** 3 / 6
    mid = np.where(t > rise, w1 * s2 + 0.5 * top * s2 * s2, 0.0)
    down = np.where(t > rise + hold, w2 * s3 + 0.5 * top * s3 * s3 - j * s3 ** 3 / 6, 0.0)
    dist_ramp = x2 + w2 * rise + 0.5 * top * rise * rise - j * rise ** 3 / 6
    return np.where(t <= ramp, up + mid + down, dist_ramp + v * (t - ramp))


def move_time(d: float, v: float, a: float, j: float | None = None) -> float:
    """Rest-to-rest time over distance `d`, time units: bang-coast-bang, or with jerk an S-curve
    (peak speed by bisection on `d = w * ramp(w)`, a symmetric ramp covering `w ramp / 2` each way)."""
    if j is None:
        return 2.0 * math.sqrt(d / a) if d <= v * v / a else d / v + v / a
    ramp = _speed_ramp(v, a, j)
    if d >= v * ramp:
        return d / v + ramp
    lo, hi = 0.0, v
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if mid * _speed_ramp(mid, a, j) <= d else (lo, mid)
    return 2.0 * _speed_ramp(hi, a, j)


def creep_brake(u: float, a: float, j: float | None) -> tuple[float, float]:
    """`(time, offset)`: braking from any state of a creeping move (speed `<= u`) takes at most
    `time`, and the stop lies within `offset` of the segment. Without jerk: `u/a`, on the segment.
    With jerk (creep acceleration `<= A = min(a, sqrt(u j))`): zero the acceleration in `A/j`
    (speed change `<= A^2/(2j) <= u/2`), then stop from `<= 1.5 u`; the pursuer never goes faster
    than `1.5 u`, so it moves at most `1.5 u` times that."""
    if j is None:
        return u / a, 0.0
    A = min(a, math.sqrt(u * j))
    t = A / j + _speed_ramp(1.5 * u, a, j)
    return t, 1.5 * u * t


def inside_inner(game: Game, limits: Limits, source: int, target: int, point, delay: float, slack: float) -> bool:
    """Does a pursuer that brakes for at most `delay` and stops at `point` intercept source->target?

    With `t_v, d_v` the time and distance of the ramp to full speed (`v/a`, `v^2/(2a)` without
    jerk): true iff some `tau >= delay + t_v` has `|point - b(tau)| <= r + d_v + v (tau - delay - t_v)
    - slack`, or `|point - p_t| <= r + D(T - delay) - slack` (the disc at the target).
    """
    p = game.layout.anchors
    ve, v, a, r = game.evader_speed, game.pursuer_speed, limits.max_acceleration, game.capture_radius
    j = limits.max_jerk
    dx, dy = p[target][0] - p[source][0], p[target][1] - p[source][1]
    length = math.hypot(dx, dy)
    T = length / ve
    if T < delay:
        return False
    rest = T - delay
    if math.dist(point, p[target]) <= r + float(_reach(rest, v, a, j)) - slack:
        return True
    t_v = _speed_ramp(v, a, j)
    d_v = float(_reach(t_v, v, a, j))
    t1 = delay + t_v
    if T < t1:
        return False
    ux, uy = dx / length, dy / length
    wx, wy = point[0] - p[source][0], point[1] - p[source][1]
    rho = r + d_v - v * t1 - slack  # radius rho + v tau
    lo = max(t1, -rho / v)
    if lo > T:
        return False
    qa = ve * ve - v * v
    qb = -2.0 * (ve * (wx * ux + wy * uy) + rho * v)
    qc = wx * wx + wy * wy - rho * rho
    candidates = [lo, T] + ([min(max(-qb / (2 * qa), lo), T)] if qa > 0 else [])
    return min(qa * t * t + qb * t + qc for t in candidates) <= 0.0


def margin_lower_bounds(game: Game, limits: Limits, source: int, target: int, points, delay: float,
                        resolution: float) -> np.ndarray:
    """Lower bounds `(P,)` (distance units) on the margin of pursuers that brake for `delay`, stop
    at `points (P, 2)` and start from rest: `max_tau r + D(tau - delay) - |x - b(tau)|` over
    `delay <= tau <= T`, `-inf` if `delay > T`.

    Every value is attained at some `tau` (a witness), so it is a lower bound whatever the shape
    of the function. The witnesses are a grid with spacing `resolution / (v + v_e)` (the function
    is `(v + v_e)`-Lipschitz in `tau`, so the bound is within `resolution / 2` of the maximum),
    refined by golden-section steps around the best one.
    """
    p = game.layout.anchors
    ve, v, a, r = game.evader_speed, game.pursuer_speed, limits.max_acceleration, game.capture_radius
    x = np.asarray(points, float).reshape(-1, 2)
    d = p[target] - p[source]
    T = math.hypot(d[0], d[1]) / ve
    if delay > T:
        return np.full(len(x), -np.inf)
    velocity = d / T  # of the ball
    rel = x - p[source]

    def value(tau):  # tau (P, G)
        bx, by = velocity[0] * tau, velocity[1] * tau
        return r + _reach(np.maximum(tau - delay, 0.0), v, a, limits.max_jerk) - np.hypot(rel[:, :1] - bx,
                                                                                          rel[:, 1:] - by)

    step = resolution / (v + ve)
    count = int(min(max(math.ceil((T - delay) / step), 8), 20000)) + 1
    grid = np.linspace(delay, T, count)
    vals = value(np.broadcast_to(grid, (len(x), count)))
    best = vals.max(axis=1)
    centre = grid[vals.argmax(axis=1)]
    width = (T - delay) / (count - 1)
    lo, hi = np.maximum(centre - width, delay), np.minimum(centre + width, T)
    g = (math.sqrt(5) - 1) / 2
    for _ in range(30):
        m1, m2 = hi - g * (hi - lo), lo + g * (hi - lo)
        f = value(np.stack([m1, m2], axis=1))
        best = np.maximum(best, f.max(axis=1))
        left = f[:, 0] >= f[:, 1]
        lo, hi = np.where(left, lo, m1), np.where(left, m2, hi)
    return best


def walk_holds(game: Game, limits: Limits, source: int, target: int, start, end, delay: float, slack: float,
               spacing: float, resolution: float | None = None, finest: float | None = None) -> bool:
    """Does a pursuer creeping straight from `start` to `end` (braking within `delay`) hold the lane
    `source -> target` at every point of the walk?

    The margin is 1-Lipschitz in the stop point, so between two points `l` apart with margins
    `m1, m2` it is at least `(m1 + m2 - l) / 2`: neighbours whose lower bounds sum to at least
    `l + 2 slack` prove the piece between them. Samples start `spacing` apart; a piece that is
    not proven is halved while it is longer than `finest` (default `spacing`: no halving).
    `resolution` (default `4 spacing`) is that of the witnesses (`margin_lower_bounds`); the
    golden-section refinement usually does far better.
    """
    start, end = np.asarray(start, float), np.asarray(end, float)
    length = math.dist(start, end)
    finest = spacing if finest is None else finest
    resolution = resolution or 4 * spacing

    def bounds(s):  # lower bounds at the fractions `s` of the walk
        return margin_lower_bounds(game, limits, source, target, start + (end - start) * s[:, None], delay,
                                   resolution)

    s = np.linspace(0.0, 1.0, max(math.ceil(length / spacing), 1) + 1)
    mu = bounds(s)
    lo, hi, mu_lo, mu_hi = s[:-1], s[1:], mu[:-1], mu[1:]
    while True:
        short = mu_lo + mu_hi < (hi - lo) * length + 2 * slack
        if not short.any():
            return True
        lo, hi, mu_lo, mu_hi = lo[short], hi[short], mu_lo[short], mu_hi[short]
        if (hi[0] - lo[0]) * length <= finest or min(mu_lo.min(), mu_hi.min()) < slack:
            return False
        mid = 0.5 * (lo + hi)
        mu_mid = bounds(mid)
        lo, hi = np.concatenate([lo, mid]), np.concatenate([mid, hi])
        mu_lo, mu_hi = np.concatenate([mu_lo, mu_mid]), np.concatenate([mu_mid, mu_hi])


def check_strategy(game: Game, limits: Limits, strategy, *, tol: float = CHECK_TOL) -> CheckReport:
    """Re-verify every node and edge of `strategy` for pursuers bounded by `limits`, at the
    strategy's caps (speed, acceleration, and the creep speed of repositions and close-ins).

    `tol` (relative to the layout diameter) is the slack a blocking pursuer must have. The
    strategy's `tolerates` are checked too: a position error `eps` is added to every blocking
    slack and every response distance and taken off the capture radius, a reaction delay is added
    to every braking delay.
    """
    caps = getattr(strategy, "caps", None) or Caps()
    tolerates = getattr(strategy, "tolerates", None) or Tolerances()
    eps, react = tolerates.position_error, tolerates.reaction_delay
    problem = caps.violation(game.pursuer_speed, limits.max_acceleration, limits.max_jerk)
    if problem:
        return CheckReport(False, (problem,), 0, 0)
    v, a, u = caps.resolve(game.pursuer_speed, limits.max_acceleration)
    j = caps.jerk  # a box bound allows every Euclidean motion: checked as Euclidean (sound)
    game, limits = game.with_speed(v), Limits(a, j)  # the pursuers hold themselves to the caps
    p, m = game.layout.anchors, game.pursuers
    r = game.capture_radius
    brake_time, offset = creep_brake(u, a, j)
    if j is None:
        def brake(d):  # a rest-to-rest move of length d peaks at min(u, sqrt(a d))
            return _peak_brake(d, u, a)
    else:
        def brake(d):
            return brake_time
    eps = eps + offset  # a stop off the segment counts like a position error

    def inside(s, t, point, delay, slack):  # with the tolerances
        return inside_inner(game, limits, s, t, point, delay + react, slack + eps)

    def closes_in(s, x, slack):
        if any(math.dist(x[i], p[s]) <= r - eps for i in range(m)):
            return []
        if r <= 2 * eps:
            return [f"closes in, but the capture radius {r:g} is not above twice the position error {eps:g}"]
        problems = []
        walks = []
        for i in range(m):
            d = math.dist(x[i], p[s])
            walks.append((p[s] + (x[i] - p[s]) * (0.5 * r / d), brake(d - 0.5 * r)))
        for t in (t for t in range(game.layout.n) if t != s):
            # the convex inner region (both ends suffice), else the exact region, sampled
            if not any(inside(s, t, x[i], delay, slack) and inside(s, t, q, delay, slack)
                       for i, (q, delay) in enumerate(walks)) and \
                    not any(walk_holds(game, limits, s, t, x[i], q, delay + react, slack + eps, r / 32,
                                               finest=r / 4096)
                            for i, (q, delay) in enumerate(walks)):
                problems.append(f"closes in but lane {s}->{t} is not held on the walk in")
        return problems

    def held(s, t, x, y, slack):
        return any(inside(s, t, x[i], brake(math.dist(x[i], y[i])), slack)
                   and inside(s, t, y[i], brake(math.dist(x[i], y[i])), slack) for i in range(m))

    def response(s, t, x, y, z):
        T = game.pass_time(s, t)
        worst = max(brake(math.dist(x[i], y[i])) + react
                    + move_time(max(math.dist(x[i], z[i]), math.dist(y[i], z[i])) + eps, v, a, j) for i in range(m))
        return f"needs {worst:.9g} > pass time {T:.9g}" if worst > T else None

    return check_nodes(game, strategy, closes_in=closes_in, held=held, response=response, tol=tol)
