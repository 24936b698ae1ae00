"""Independent re-verification of a strategy for acceleration-bounded pursuers.

It shares no code with the dynamic synthesis. Interception is decided in the time domain, by the
quadratic `|x - b(tau)|^2 - rho(tau)^2` on the linear part of the reach. Braking delays are
taken per pursuer from the length of its own move: a rest-to-rest move of length `d` peaks at
`min(v, sqrt(a d))`, so braking from it takes at most that over `a`. Response times are computed
forwards, with the closed-form rest-to-rest time. Everything else is as in
`kpdyn.kinematic.checker`: ranks, anchors, fixed pursuer labels, the hub.
"""

from __future__ import annotations

import math

import numpy as np

from ..game import Game
from ..kinematic.checker import CheckReport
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
    n, m = game.layout.n, game.pursuers
    p = game.layout.anchors
    v, a, r = game.pursuer_speed, limits.max_acceleration, game.capture_radius
    slack = tol * max(math.dist(p[i], p[j]) for i in range(n) for j in range(n))
    bad: list[str] = []
    edges = 0
    nodes = strategy.nodes
    for idx, node in enumerate(nodes):
        x = np.asarray(node.positions, float)
        where = f"node {idx} (anchor {node.anchor}, rank {node.rank})"
        if x.shape != (m, 2) or not np.all(np.isfinite(x)):
            bad.append(f"{where}: positions must be finite ({m}, 2), got shape {x.shape}")
            continue
        s = node.anchor
        out = [t for t in range(n) if t != s]
        if node.reposition is None:
            if node.rank != 0:
                bad.append(f"{where}: no reposition but rank {node.rank} != 0")
            if any(math.dist(x[j], p[s]) <= r for j in range(m)):
                continue
            if r <= 0:
                bad.append(f"{where}: closes in, but with capture radius 0 no pursuer is at the anchor")
                continue
            for t in out:
                ok = False
                for j in range(m):
                    d = math.dist(x[j], p[s])
                    q = p[s] + (x[j] - p[s]) * (0.5 * r / d)
                    delay = _peak_brake(d - 0.5 * r, v, a)
                    if inside_inner(game, limits, s, t, x[j], delay, slack) and inside_inner(game, limits, s, t, q, delay, slack):
                        ok = True
                        break
                if not ok:
                    bad.append(f"{where}: closes in but lane {s}->{t} is not held on the walk in")
            continue
        edges += 1
        y_id = node.reposition
        if not 0 <= y_id < len(nodes):
            bad.append(f"{where}: reposition to missing node {y_id}")
            continue
        target = nodes[y_id]
        y = np.asarray(target.positions, float)
        if target.anchor != s:
            bad.append(f"{where}: reposition to node {y_id} at another anchor {target.anchor}")
        if not target.rank < node.rank:
            bad.append(f"{where}: reposition to node {y_id} of rank {target.rank}, not lower")
        delays = [_peak_brake(math.dist(x[j], y[j]), v, a) for j in range(m)]
        for t in out:
            if any(inside_inner(game, limits, s, t, x[j], delays[j], slack)
                   and inside_inner(game, limits, s, t, y[j], delays[j], slack) for j in range(m)):
                continue
            z_id = node.responses.get(t)
            if z_id is None or not 0 <= z_id < len(nodes):
                bad.append(f"{where}: lane {s}->{t} neither held nor answered")
                continue
            edges += 1
            z = nodes[z_id]
            if z.anchor != t:
                bad.append(f"{where}: response to {t} is node {z_id} at anchor {z.anchor}")
            if not z.rank < node.rank:
                bad.append(f"{where}: response to {t} is node {z_id} of rank {z.rank}, not lower")
            zp = np.asarray(z.positions, float)
            T = game.pass_time(s, t)
            worst = max(delays[j] + move_time(max(math.dist(x[j], zp[j]), math.dist(y[j], zp[j])), v, a)
                        for j in range(m))
            if worst > T:
                bad.append(f"{where}: response to {t} needs {worst:.9g} > pass time {T:.9g}")
    if strategy.hub is not None:
        hub = np.asarray(strategy.hub, float)
        have = {node.anchor for node in nodes if np.array_equal(np.asarray(node.positions, float), hub)}
        missing = sorted(set(range(n)) - have)
        if missing:
            bad.append(f"hub is not a node at anchors {missing}")
    return CheckReport(not bad, tuple(bad), len(nodes), edges)
