"""Independent re-verification of a strategy for acceleration-bounded pursuers.

It shares no code with the dynamic synthesis. Interception is decided in the time domain, by the
quadratic `|x - b(tau)|^2 - rho(tau)^2` on the linear part of the reach. Braking delays are
taken per pursuer from the length of its own move: a rest-to-rest move of length `d` peaks at
`min(v, sqrt(a d))`, so braking from it takes at most that over `a`. Response times are computed
forwards, with the closed-form rest-to-rest time. Ranks, anchors, fixed pursuer labels and the
hub are checked by the skeleton shared with the kinematic checker (`check_nodes`).
"""

from __future__ import annotations

import math


from ..game import Game
from ..kinematic.checker import CheckReport, check_nodes
from .limits import Limits

__all__ = ["check_strategy", "inside_inner", "move_time"]


def _peak_brake(d: float, v: float, a: float) -> float:
    return min(v, math.sqrt(a * d)) / a


def move_time(d: float, v: float, a: float) -> float:
    """Rest-to-rest time over distance `d` (bang-coast-bang), time units."""
    return 2.0 * math.sqrt(d / a) if d <= v * v / a else d / v + v / a


def inside_inner(game: Game, limits: Limits, source: int, target: int, point, delay: float, slack: float) -> bool:
    """Does a pursuer that brakes for at most `delay` and stops at `point` intercept source->target?

    True iff some `tau >= delay + v/a` has `|point - b(tau)| <= r + v (tau - delay) - v^2/(2a) - slack`,
    or `|point - p_t| <= r + D(T - delay) - slack` (the disc at the target).
    """
    p = game.layout.anchors
    ve, v, a, r = game.evader_speed, game.pursuer_speed, limits.max_acceleration, game.capture_radius
    dx, dy = p[target][0] - p[source][0], p[target][1] - p[source][1]
    length = math.hypot(dx, dy)
    T = length / ve
    if T < delay:
        return False
    rest = T - delay
    reach = 0.5 * a * rest * rest if rest <= v / a else v * rest - 0.5 * v * v / a
    if math.dist(point, p[target]) <= r + reach - slack:
        return True
    t1 = delay + v / a
    if T < t1:
        return False
    ux, uy = dx / length, dy / length
    wx, wy = point[0] - p[source][0], point[1] - p[source][1]
    rho = r - v * delay - 0.5 * v * v / a - slack  # radius rho + v tau
    lo = max(t1, -rho / v)
    if lo > T:
        return False
    qa = ve * ve - v * v
    qb = -2.0 * (ve * (wx * ux + wy * uy) + rho * v)
    qc = wx * wx + wy * wy - rho * rho
    candidates = [lo, T] + ([min(max(-qb / (2 * qa), lo), T)] if qa > 0 else [])
    return min(qa * t * t + qb * t + qc for t in candidates) <= 0.0


def check_strategy(game: Game, limits: Limits, strategy, *, tol: float = 1e-12) -> CheckReport:
    """Re-verify every node and edge of `strategy` for pursuers bounded by `limits`.

    `tol` (relative to the layout diameter) is the slack a blocking pursuer must have.
    """
    p, m = game.layout.anchors, game.pursuers
    v, a, r = game.pursuer_speed, limits.max_acceleration, game.capture_radius

    def inside(s, t, point, delay, slack):
        return inside_inner(game, limits, s, t, point, delay, slack)

    def closes_in(s, x, slack):
        if any(math.dist(x[j], p[s]) <= r for j in range(m)):
            return []
        if r <= 0:
            return ["closes in, but with capture radius 0 no pursuer is at the anchor"]
        problems = []
        for t in (t for t in range(game.layout.n) if t != s):
            ok = False
            for j in range(m):
                d = math.dist(x[j], p[s])
                q = p[s] + (x[j] - p[s]) * (0.5 * r / d)
                delay = _peak_brake(d - 0.5 * r, v, a)
                if inside(s, t, x[j], delay, slack) and inside(s, t, q, delay, slack):
                    ok = True
                    break
            if not ok:
                problems.append(f"closes in but lane {s}->{t} is not held on the walk in")
        return problems

    def held(s, t, x, y, slack):
        return any(inside(s, t, x[j], _peak_brake(math.dist(x[j], y[j]), v, a), slack)
                   and inside(s, t, y[j], _peak_brake(math.dist(x[j], y[j]), v, a), slack) for j in range(m))

    def response(s, t, x, y, z):
        T = game.pass_time(s, t)
        worst = max(_peak_brake(math.dist(x[j], y[j]), v, a)
                    + move_time(max(math.dist(x[j], z[j]), math.dist(y[j], z[j])), v, a) for j in range(m))
        return f"needs {worst:.9g} > pass time {T:.9g}" if worst > T else None

    return check_nodes(game, strategy, closes_in=closes_in, held=held, response=response, tol=tol)
