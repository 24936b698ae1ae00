"""Independent re-verification of a ranked pursuer strategy (docs/model.md section 2).

This module shares no code with the synthesis: interception is decided in the *time* domain, by
the quadratic `|x - b(tau)|^2 - (r' + v_p tau)^2 <= 0` on `[0, T]` (the synthesis uses a
closed-form arc-length maximiser), and every edge is checked with the pursuer labels stored in
the strategy, nothing else.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..game import Game
from ..numerics import CHECK_TOL
from .strategy import Caps

__all__ = ["CheckReport", "intercepts", "check_nodes", "check_strategy"]


@dataclass(frozen=True)
class CheckReport:
    """`ok` iff `violations` is empty; counts of what was checked."""

    ok: bool
    violations: tuple[str, ...]
    nodes_checked: int
    edges_checked: int


def intercepts(game: Game, source: int, target: int, point, slack: float) -> bool:
    """Can a pursuer at `point` reach the ball on pass source->target with `slack` to spare?

    True iff some `tau in [0, T]` has `|point - b(tau)| <= r - slack + v_p tau` (distance units).
    """
    p = game.layout.anchors
    ve, vp = game.evader_speed, game.pursuer_speed
    dx, dy = p[target][0] - p[source][0], p[target][1] - p[source][1]
    length = math.hypot(dx, dy)
    ux, uy = dx / length, dy / length
    T = length / ve
    wx, wy = point[0] - p[source][0], point[1] - p[source][1]
    r = game.capture_radius - slack
    tau0 = max(0.0, -r / vp)  # the reachable radius must be non-negative
    if tau0 > T:
        return False
    # q(tau) = (ve^2 - vp^2) tau^2 - 2 tau (ve w.u + r vp) + |w|^2 - r^2
    a = ve * ve - vp * vp
    b = -2.0 * (ve * (wx * ux + wy * uy) + r * vp)
    c = wx * wx + wy * wy - r * r
    candidates = [tau0, T]
    if a > 0:
        candidates.append(min(max(-b / (2 * a), tau0), T))
    return min(a * t * t + b * t + c for t in candidates) <= 0.0


def check_nodes(game: Game, strategy, *, closes_in, held, response, tol: float) -> CheckReport:
    """The checks common to every motion model: shapes, ranks, anchors, labels and the hub.

    With `game.evader_waits` False a node of rank > 0 may have no reposition: the evader leaves
    at once, so every lane must be blocked or answered from the node itself.
    The model supplies `closes_in(s, x, slack) -> [problem, ...]` for a rank-0 node,
    `held(s, t, x, y, slack) -> bool` for a lane through a reposition `x -> y`, and
    `response(s, t, x, y, z) -> problem | None` for a response node `z` (`x, y, z` are `(m, 2)`).
    """
    n, m = game.layout.n, game.pursuers
    p = game.layout.anchors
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
        if node.reposition is None and (node.rank == 0 or game.evader_waits):
            if node.rank != 0:
                bad.append(f"{where}: no reposition but rank {node.rank} != 0")
            bad += [f"{where}: {problem}" for problem in closes_in(s, x, slack)]
            continue
        if node.reposition is None:  # an evader that may not wait leaves at once: no move, x = y
            y = x
        else:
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
        for t in (t for t in range(n) if t != s):
            if held(s, t, x, y, slack):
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
            problem = response(s, t, x, y, np.asarray(z.positions, float))
            if problem:
                bad.append(f"{where}: response to {t} {problem}")
    if strategy.hub is not None:
        hub = np.asarray(strategy.hub, float)
        have = {node.anchor for node in nodes if np.array_equal(np.asarray(node.positions, float), hub)}
        missing = sorted(set(range(n)) - have)
        if missing:
            bad.append(f"hub is not a node at anchors {missing}")
    return CheckReport(not bad, tuple(bad), len(nodes), edges)


def check_strategy(game: Game, strategy, *, tol: float = CHECK_TOL) -> CheckReport:
    """Re-verify every node and edge of `strategy` for `game`, at the strategy's speed cap.

    `tol` (relative to the layout diameter) is the slack a blocking pursuer must have.
    """
    caps = getattr(strategy, "caps", None) or Caps()
    problem = caps.violation(game.pursuer_speed)
    if problem:
        return CheckReport(False, (problem,), 0, 0)
    game = game.with_speed(caps.resolve(game.pursuer_speed)[0])  # the pursuers hold themselves to the cap
    p, m = game.layout.anchors, game.pursuers

    def closes_in(s, x, slack):
        if any(math.dist(x[j], p[s]) <= game.capture_radius for j in range(m)):
            return []
        return [f"closes in but lane {s}->{t} is not blocked" for t in range(game.layout.n)
                if t != s and not any(intercepts(game, s, t, x[j], slack) for j in range(m))]

    def held(s, t, x, y, slack):
        # pursuer j's move may end within r of p_s, in capture: its margin is concave and >= 0 there,
        # so a lane it blocks at the start stays blocked until the capture (docs/model.md section 2)
        return any(intercepts(game, s, t, x[j], slack)
                   and (math.dist(y[j], p[s]) <= game.capture_radius or intercepts(game, s, t, y[j], slack))
                   for j in range(m))

    def response(s, t, x, y, z):
        reach = game.pursuer_speed * game.pass_time(s, t)
        longest = max(max(math.dist(x[j], z[j]), math.dist(y[j], z[j])) for j in range(m))
        return f"needs a move of {longest:.9g} > {reach:.9g}" if longest > reach else None

    return check_nodes(game, strategy, closes_in=closes_in, held=held, response=response, tol=tol)
