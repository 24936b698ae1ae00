"""`solve(game)`: a certified verdict for the kinematic game (docs/model.md section 2)."""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidInputError
from ..game import Game
from ..validation import count, fraction
from .catalog import centre, formation_catalog
from .checker import CheckReport, check_strategy
from .evader import EvaderCertificate
from .evader_verdict import angular_certificate, check_evader_method, grid_certificate
from .formations import GroupCache
from .paper import paper_catalog
from .strategy import Strategy, export_strategy
from .synthesis import synthesise
from .transitions import bottleneck_kernel, distance_matrix, greedy_bottleneck

__all__ = ["Solution", "solve", "solve_with", "OUTCOMES", "METHODS"]

OUTCOMES = ("pursuers", "evader", "undecided")
METHODS = ("general", "paper")


@dataclass(frozen=True, eq=False)
class Solution:
    """The verdict for one game, with its certificate.

    `outcome` is `"pursuers"` (a checked strategy with a hub: they win from every start),
    `"evader"` (an evader certificate) or `"undecided"`. An undecided solution may still carry a
    checked `strategy` without hub: it wins from its own nodes (`wins_from`).
    """

    game: Game
    outcome: str
    method: str
    strategy: Strategy | None
    evader_certificate: EvaderCertificate | None
    check: CheckReport | None
    message: str
    timings: dict = field(default_factory=dict)
    stats: dict = field(default_factory=dict)
    limits: object = None  # kpdyn.dynamic.Limits for a dynamic verdict, None for the kinematic game

    @property
    def success(self) -> bool:
        """True when the verdict is certified either way."""
        return self.outcome != "undecided"

    @property
    def wins_from(self) -> tuple[int, ...]:
        """Anchors at which the (checked) strategy has nodes to win from."""
        if self.strategy is None or self.check is None or not self.check.ok:
            return ()
        return self.strategy.anchors_covered

    def summary(self) -> str:
        """A few human-readable lines."""
        g = self.game
        lines = [f"layout {g.layout.name or '(points)'}: {g.layout.n} anchors, {g.pursuers} pursuer(s), "
                 f"speed ratio k = {g.speed_ratio:.6g}, capture radius {g.capture_radius:g}"
                 + (f", max acceleration {self.limits.max_acceleration:g}" if self.limits is not None else ""),
                 f"verdict: {self.outcome} ({self.method} method)", self.message]
        if self.strategy is not None:
            top = max((nd.rank for nd in self.strategy.nodes), default=0)
            lines.append(f"strategy: {len(self.strategy.nodes)} nodes, highest rank {top}, "
                         f"checker {'ok' if self.check and self.check.ok else 'FAILED'}")
        lines.append("time: " + ", ".join(f"{k} {v:.3f} s" for k, v in self.timings.items()))
        return "\n".join(lines)

    def to_json(self) -> str:
        """The solution as the text of a certificate file (`kpdyn.persistence`, `kpdyn.save`)."""
        from ..persistence import dumps

        return dumps(self)


def _greedy_assignment(starts, targets):
    return greedy_bottleneck(distance_matrix(starts, targets))


def _hub_roots(syn, hub_index):
    hub = syn.targets[hub_index]
    roots = []
    for s in range(len(syn.reached)):
        for i, node in enumerate(syn.nodes):
            if node.anchor != s:
                continue
            labels = []
            for row in hub:
                hits = [j for j in range(len(hub)) if j not in labels and np.array_equal(node.positions[j], row)]
                if not hits:
                    break
                labels.append(hits[0])
            if len(labels) == len(hub):
                roots.append((i, labels))
                break
    return hub, roots


def solve(game: Game, *, method: str = "general", tol: float = 1e-9, max_rounds: int = 16,
          evader: str = "auto", h: float | None = None) -> Solution:
    """Decide `game`: evader certificate first, else synthesise and check a pursuer strategy.

    `method="general"` grows the strategy from every single-anchor, cut and leaving-set formation
    with exact bottleneck transitions; `method="paper"` uses only the paper's chain of formations
    and its greedy assignment. `tol` (relative to the layout diameter) is the least blocking
    margin; `max_rounds` bounds the rank of the strategy.

    `evader` picks the evader certificates (`kinematic.evader_verdict`): `"auto"` tries the
    angular one first and, when no pursuer win is certified and `m = 1`, the grid safe set with
    cell side `h` (distance units; default `default_grid_h`); `"grid"` (the grid alone, `m <= 2`),
    `"angular"` or `"none"`.
    """
    if not isinstance(game, Game):
        raise InvalidInputError(f"game must be a kpdyn.Game, got {type(game).__name__}")
    return solve_with(game, method=method, tol=tol, max_rounds=max_rounds, evader=evader, h=h)


def solve_with(game: Game, *, method: str, tol: float, max_rounds: int, lanes=None, model=None,
               checker=check_strategy, limits=None, evader: str = "auto", h=None) -> Solution:
    """The pipeline of `solve` with another motion model (the dynamic layer uses it).

    `lanes`: the convex regions formations are built in (default the game's); `model`: the
    synthesis model (default kinematic); `checker(game, strategy) -> CheckReport` certifies the
    result; `limits` is recorded on the solution. The evader certificates are kinematic: they
    hold for every motion model that is no stronger than the kinematic pursuers.
    """
    if method not in METHODS:
        raise InvalidInputError(f"method must be one of {METHODS}, got {method!r}")
    tol, max_rounds = fraction("tol", tol), count("max_rounds", max_rounds, 1)
    check_evader_method(evader)
    timings = {}
    t0 = time.perf_counter()
    cert = angular_certificate(game, evader)
    timings["evader certificate"] = time.perf_counter() - t0
    if cert is not None:
        return Solution(game, "evader", method, None, cert, None, cert.reason, timings, limits=limits)
    sol = _pursuer_side(game, method, tol, max_rounds, lanes, model, checker, limits, timings)
    if sol.outcome == "pursuers":
        return sol
    t0 = time.perf_counter()
    cert, note = grid_certificate(game, evader, h=h)
    timings["grid certificate"] = time.perf_counter() - t0
    if cert is None:
        message = sol.message + (f"; {note}" if note else "")
        return Solution(game, sol.outcome, method, sol.strategy, None, sol.check, message, timings, sol.stats,
                        limits)
    message = cert.reason
    if sol.strategy is not None and sol.check is not None and sol.check.ok:
        message += f"; a checked pursuer strategy without hub still wins from its own {len(sol.strategy.nodes)} nodes"
    return Solution(game, "evader", method, sol.strategy, cert, sol.check, message, timings, sol.stats, limits)


def _pursuer_side(game, method, tol, max_rounds, lanes, model, checker, limits, timings) -> Solution:
    """Synthesise and check a pursuer strategy (no evader certificate)."""
    t0 = time.perf_counter()
    cache = GroupCache(game, tol=tol, lanes=lanes)
    if method == "general":
        catalog = formation_catalog(game, cache=cache)
        targets = [f.positions for f in catalog] + [centre(game)]
        labels = [f.label for f in catalog] + ["centre"]
        assignment = bottleneck_kernel
    else:
        catalog = paper_catalog(game, cache=cache)
        targets = [f.positions for f in catalog]
        labels = [f.label for f in catalog]
        assignment = _greedy_assignment
    timings["formations"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    syn = synthesise(game, targets, labels, tol=tol, max_rounds=max_rounds, assignment=assignment, model=model)
    timings["synthesis"] = time.perf_counter() - t0
    stats = {"formations": len(catalog), "rounds": syn.rounds, "synthesis nodes": len(syn.nodes),
             "line searches": syn.line_searches, "group solves": cache.solves}
    if not syn.nodes:
        return Solution(game, "undecided", method, None, None, None,
                        "no formation closes in at any anchor, and no evader certificate either", timings, stats,
                        limits)
    if syn.hub is not None:
        hub, roots = _hub_roots(syn, syn.hub)
        strategy = export_strategy(syn, roots, hub)
        message = f"pursuers win from every start: hub '{labels[syn.hub]}' is a node at every anchor"
    else:
        strategy = export_strategy(syn, [(i, range(game.pursuers)) for i in range(len(syn.nodes))])
        message = (f"no hub found in {syn.rounds} rounds; the strategy wins only from its own "
                   f"{len(strategy.nodes)} nodes")
    t0 = time.perf_counter()
    report = checker(game, strategy)
    timings["check"] = time.perf_counter() - t0
    if not report.ok:
        return Solution(game, "undecided", method, strategy, None, report,
                        f"the synthesised strategy failed its check ({len(report.violations)} violations): "
                        f"{report.violations[0]}", timings, stats, limits)
    outcome = "pursuers" if strategy.hub is not None else "undecided"
    return Solution(game, outcome, method, strategy, None, report, message, timings, stats, limits)
