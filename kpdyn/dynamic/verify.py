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
from .motion_models import model_for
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
    """Braking time (time units) from `speed` to rest under `limits`; 0 at rest."""
    return 0.0 if speed <= 0 else stopping_time(speed, limits)


@dataclass(frozen=True, eq=False)
class _Capped:
    """The game and limits the strategy plays under its caps, with memoised inner regions.

    `speed`, `acceleration` and `creep` are the resolved caps (distance / time units); `game`
    carries `speed`, `limits` the capped acceleration with the jerk bound, `plain` the capped
    acceleration alone (regions model double integrators; the jerk bound enters the move times).
    """

    game: Game
    limits: Limits
    plain: Limits
    speed: float
    acceleration: float
    creep: float
    inner: dict = field(default_factory=dict)

    def inner_margin(self, s: int, t: int, point, delay: float) -> float:
        """Margin (distance units) of `point` in the inner region of lane `s -> t` for a braking `delay` (time units)."""
        key = (s, round(delay, 15))
        if key not in self.inner:
            self.inner[key] = inner_lanes(self.game, self.plain, self.game.layout.lanes_from(s), delay=delay)
        ls = self.inner[key]
        li = int(np.flatnonzero(ls.targets == t)[0])
        return float(margins(ls, np.asarray(point, float))[li])

    def move_time(self, d: float) -> float:
        """Least rest-to-rest time (time units) over distance `d` at the capped speed and limits."""
        return float(rest_to_rest_time(d, self.speed, self.limits))


@dataclass(frozen=True, eq=False)
class _NodeMove:
    """The pursuers' move at a node: from `x` to `y` `(m, 2)`, `lengths (m,)` in distance units,
    braking `delays` (time units) from each move's peak speed; `kind` names the hold rows."""

    anchor: int
    kind: str
    x: np.ndarray
    y: np.ndarray
    lengths: np.ndarray
    delays: list


def _capped(game: Game, limits: Limits, strategy: Strategy) -> _Capped:
    """Check that the game and limits allow the strategy's caps, and play them."""
    problem = strategy.caps.violation(game.pursuer_speed, limits.max_acceleration)
    if problem:
        raise InvalidInputError(f"strategy.caps do not fit the game and limits: {problem}")
    v, a, u = strategy.caps.resolve(game.pursuer_speed, limits.max_acceleration)
    return _Capped(game.with_speed(v), Limits(a, limits.max_jerk, limits.norm), Limits(a), v, a, u)


def _node_move(c: _Capped, nodes, node) -> _NodeMove | None:
    """The node's reposition, or close-in walk (None if a pursuer is already within the capture radius)."""
    s, x = node.anchor, np.asarray(node.positions, float)
    if node.reposition is None:
        y, kind = walk_points(c.game, s, x), "formation"
        if np.min(np.hypot(*(x - c.game.layout.anchors[s]).T)) <= c.game.capture_radius:
            return None
    else:
        y, kind = np.asarray(nodes[node.reposition].positions, float), "reposition"
    lengths = np.hypot(*(y - x).T)
    creeping = model_for(c.creep, c.plain)  # the peak speed of the double-integrator move (jerk only lowers it)
    delays = [_brake(creeping.peak_speed(d), c.limits) for d in lengths]
    return _NodeMove(s, kind, x, y, lengths, delays)


def _edge_row(c: _Capped, idx: int, move: _NodeMove, t: int, z_id: int, z: np.ndarray) -> EdgeRow:
    """The response edge from node `idx` to node `z_id` (positions `z`) on lane `anchor -> t`; times in time units."""
    x, y, s = move.x, move.y, move.anchor
    far = np.maximum(np.hypot(*(x - z).T), np.hypot(*(y - z).T))
    T = c.game.pass_time(s, t)
    dyn = max(move.delays[j] + c.move_time(far[j]) for j in range(len(x)))
    method = "ruckig" if c.limits.max_jerk is not None else "closed form"
    return EdgeRow("response", idx, z_id, (s, t), T, float(far.max()) / c.speed, dyn, T - dyn, method)


def _hold_row(c: _Capped, idx: int, move: _NodeMove, t: int) -> HoldRow:
    """The best-placed pursuer's hold of the unanswered lane `anchor -> t` at node `idx`; margins in distance units."""
    x, y, s = move.x, move.y, move.anchor
    lane = next(l for l in c.game.layout.lanes_from(s) if l.target == t)
    best = None
    for j in range(len(x)):
        rest = float(lane_margin_from_rest(c.game, c.plain, lane, x[j]))
        move_margin = (min(c.inner_margin(s, t, x[j], move.delays[j]), c.inner_margin(s, t, y[j], move.delays[j]))
                       if move.lengths[j] > 0 else float("nan"))
        row = HoldRow(move.kind, idx, (s, t), j, rest, move_margin)
        score = min(rest, move_margin) if move.lengths[j] > 0 else rest
        if best is None or score > best[0]:
            best = (score, row)
    return best[1]


def _first_failure(edges, holds, nodes) -> str | None:
    """The message for the failing edge (else hold) at the lowest-ranked node, or None if all pass."""
    bad_edges = [e for e in edges if not e.ok]
    bad_holds = [h for h in holds if not h.ok]
    if bad_edges:
        e = min(bad_edges, key=lambda e: (nodes[e.node].rank, e.node))
        return (f"response edge node {e.node} -> node {e.to} on lane {e.lane[0]}->{e.lane[1]}: needs "
                f"{e.dynamic_time:.6g} > pass time {e.pass_time:.6g} (short by {-e.slack:.3g})")
    if bad_holds:
        h = min(bad_holds, key=lambda h: (nodes[h.node].rank, h.node))
        return (f"{h.kind} node {h.node}: lane {h.lane[0]}->{h.lane[1]} not held by pursuer {h.pursuer} "
                f"(rest margin {h.rest_margin:.3g}, move margin {h.move_margin:.3g})")
    return None


def verify(game: Game, limits: Limits, strategy) -> VerifyReport:
    """Check every edge and held lane of `strategy` (a kinematic `Strategy`) under `limits`."""
    require_game(game)
    require_limits(limits)
    if not isinstance(strategy, Strategy):
        raise InvalidInputError(f"strategy must be a kpdyn Strategy (e.g. kpdyn.solve(game).strategy), got "
                                f"{type(strategy).__name__}")
    t0 = time.perf_counter()
    c = _capped(game, limits, strategy)
    nodes = strategy.nodes
    edges, holds = [], []
    for idx, node in enumerate(nodes):
        move = _node_move(c, nodes, node)
        if move is None:
            continue
        for t in range(c.game.layout.n):
            if t == node.anchor:
                continue
            z_id = node.responses.get(t)
            if z_id is not None:
                edges.append(_edge_row(c, idx, move, t, z_id, np.asarray(nodes[z_id].positions, float)))
            else:
                holds.append(_hold_row(c, idx, move, t))
    first = _first_failure(edges, holds, nodes)
    return VerifyReport(first is None, tuple(edges), tuple(holds), first, {"verify": time.perf_counter() - t0})
