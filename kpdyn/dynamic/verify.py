"""`verify(game, limits, strategy)`: does a kinematic strategy survive acceleration limits?

Each move of the strategy is flown as a straight rest-to-rest move by double integrators (with the
jerk bound, if set, through Ruckig), within the strategy's caps: repositions and close-ins at most
at `caps.creep`, every move at most at `caps.speed` and `caps.acceleration`. The report has one row per edge and one per held lane.

- *Response edges* (node, lane `s -> t`, response node). The pass takes `T`. The kinematic time
  is the longest single move over the pass speed (from either end of the node's reposition). The
  dynamic time is the worst, over pursuers, of braking from the reposition (peak speed of its
  move, via Ruckig) plus the least rest-to-rest time from the farther end. That bound is sound
  for every instant of the reposition. `slack = T - dynamic time`.
- *Holds*. A lane that a node does not answer must be held by one pursuer: at rest, by the exact
  margin of `interception.lane_margin_from_rest`; during its move or close-in walk, by the
  convex inner region for its braking delay at both ends of the segment. The walk needs a
  capture radius `r > 0` and ends at `r/2` from the anchor.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidInputError
from ..game import Game
from ..kinematic.regions import margins
from ..kinematic.strategy import Strategy
from ..validation import require_game, require_limits
from .interception import inner_lanes, lane_margin_from_rest
from .limits import Limits
from .model import walk_points
from .profiles import rest_to_rest_time, stopping_time

__all__ = ["EdgeRow", "HoldRow", "VerifyReport", "verify"]


@dataclass(frozen=True)
class EdgeRow:
    """A response edge `node -> to` on lane `lane`; times in time units, `slack = pass_time - dynamic_time`."""

    kind: str
    node: int
    to: int
    lane: tuple[int, int]
    pass_time: float
    kinematic_time: float
    dynamic_time: float
    slack: float
    method: str

    @property
    def ok(self) -> bool:
        return self.slack >= 0


@dataclass(frozen=True)
class HoldRow:
    """Lane `lane` held by `pursuer` at `node`; margins in distance units (positive: held).

    `rest_margin`: exact from-rest margin at the node; `move_margin`: inner margin over the
    pursuer's move (reposition or close-in walk), `nan` when it does not move; `kind` is
    "formation" (a close-in node) or "reposition".
    """

    kind: str
    node: int
    lane: tuple[int, int]
    pursuer: int
    rest_margin: float
    move_margin: float

    @property
    def ok(self) -> bool:
        return self.rest_margin > 0 and not (self.move_margin <= 0)


@dataclass(frozen=True, eq=False)
class VerifyReport:
    """`ok` iff every edge and hold passes; `first_failure` names the worst-placed one."""

    ok: bool
    edges: tuple[EdgeRow, ...]
    holds: tuple[HoldRow, ...]
    first_failure: str | None
    timings: dict = field(default_factory=dict)

    def table(self) -> str:
        """The edge rows as an aligned text table."""
        head = f"{'kind':9} {'node':>5} {'to':>5} {'lane':>7} {'pass':>9} {'kinem.':>9} {'dynamic':>9} {'slack':>10}"
        rows = [f"{e.kind:9} {e.node:5d} {e.to:5d} {e.lane[0]:>3}->{e.lane[1]:<3} {e.pass_time:9.5f} "
                f"{e.kinematic_time:9.5f} {e.dynamic_time:9.5f} {e.slack:10.3e}" for e in self.edges]
        return "\n".join([head] + rows)


def _brake(speed: float, limits: Limits) -> float:
    return 0.0 if speed <= 0 else stopping_time(speed, limits)


def _peak(d: float, v: float, a: float) -> float:
    return min(v, math.sqrt(a * d))


def verify(game: Game, limits: Limits, strategy) -> VerifyReport:
    """Check every edge and held lane of `strategy` (a kinematic `Strategy`) under `limits`."""
    require_game(game)
    require_limits(limits)
    if not isinstance(strategy, Strategy):
        raise InvalidInputError(f"strategy must be a kpdyn Strategy (e.g. kpdyn.solve(game).strategy), got "
                                f"{type(strategy).__name__}")
    t0 = time.perf_counter()
    problem = strategy.caps.violation(game.pursuer_speed, limits.max_acceleration)
    if problem:
        raise InvalidInputError(f"strategy.caps do not fit the game and limits: {problem}")
    v, a, u = strategy.caps.resolve(game.pursuer_speed, limits.max_acceleration)
    game = game.with_speed(v)
    limits = Limits(a, limits.max_jerk, limits.norm)
    layout = game.layout
    p = layout.anchors
    nodes = strategy.nodes
    plain = Limits(a)  # regions model double integrators; the jerk bound enters the move times
    edges, holds = [], []
    inner_cache: dict = {}

    def inner_margin(s, t, point, delay):
        key = (s, round(delay, 15))
        if key not in inner_cache:
            inner_cache[key] = inner_lanes(game, plain, layout.lanes_from(s), delay=delay)
        ls = inner_cache[key]
        li = int(np.flatnonzero(ls.targets == t)[0])
        return float(margins(ls, np.asarray(point, float))[li])

    def move_time(d):
        return float(rest_to_rest_time(d, v, limits))

    for idx, node in enumerate(nodes):
        s, x = node.anchor, np.asarray(node.positions, float)
        out = [t for t in range(layout.n) if t != s]
        if node.reposition is None:
            y, kind = walk_points(game, s, x), "formation"
            if np.min(np.hypot(*(x - p[s]).T)) <= game.capture_radius:
                continue
        else:
            y, kind = np.asarray(nodes[node.reposition].positions, float), "reposition"
        lengths = np.hypot(*(y - x).T)
        delays = [_brake(_peak(d, u, a), limits) for d in lengths]
        for t in out:
            z_id = node.responses.get(t)
            if z_id is not None:
                z = np.asarray(nodes[z_id].positions, float)
                far = np.maximum(np.hypot(*(x - z).T), np.hypot(*(y - z).T))
                T = game.pass_time(s, t)
                dyn = max(delays[j] + move_time(far[j]) for j in range(len(x)))
                edges.append(EdgeRow("response", idx, z_id, (s, t), T, float(far.max()) / v, dyn, T - dyn, "ruckig"
                                     if limits.max_jerk is not None else "closed form"))
                continue
            lane = next(l for l in layout.lanes_from(s) if l.target == t)
            best = None
            for j in range(len(x)):
                rest = float(lane_margin_from_rest(game, plain, lane, x[j]))
                move = (min(inner_margin(s, t, x[j], delays[j]), inner_margin(s, t, y[j], delays[j]))
                        if lengths[j] > 0 else float("nan"))
                row = HoldRow(kind, idx, (s, t), j, rest, move)
                score = min(rest, move) if lengths[j] > 0 else rest
                if best is None or score > best[0]:
                    best = (score, row)
            holds.append(best[1])
    bad_edges = [e for e in edges if not e.ok]
    bad_holds = [h for h in holds if not h.ok]
    first = None
    if bad_edges:
        e = min(bad_edges, key=lambda e: (nodes[e.node].rank, e.node))
        first = (f"response edge node {e.node} -> node {e.to} on lane {e.lane[0]}->{e.lane[1]}: needs "
                 f"{e.dynamic_time:.6g} > pass time {e.pass_time:.6g} (short by {-e.slack:.3g})")
    elif bad_holds:
        h = min(bad_holds, key=lambda h: (nodes[h.node].rank, h.node))
        first = (f"{h.kind} node {h.node}: lane {h.lane[0]}->{h.lane[1]} not held by pursuer {h.pursuer} "
                 f"(rest margin {h.rest_margin:.3g}, move margin {h.move_margin:.3g})")
    return VerifyReport(first is None, tuple(edges), tuple(holds), first, {"verify": time.perf_counter() - t0})
