"""Playing a certified `Strategy` in continuous time, one phase at a time (docs/model.md section 2).

A *rest phase* starts when the ball comes to rest at an anchor (or at the start). The pursuers
first finish the leg they are on (a late response, a walk to the hub), then follow the node they
settle at: a reposition leg to its reposition node, the next one, ..., and finally the rank-0
node's close-in walk to the anchor, which captures a ball that is still there. Each leg moves
every pursuer straight to its target, each at its own best pace (kinematic: full speed); early
arrivals wait for the rest before the next leg begins.

A *flight* starts when the evader passes `s -> t` at some instant of a rest phase:

1. if some pursuer can intercept the ball (exactly, from where it is now), every pursuer that
   can goes for its earliest interception point (the others stop): `INTERCEPT`;
2. else, on a leg of node `i` (its reposition or close-in walk, or a late walk to it), the
   pursuers walk straight to node `responses[t]` of `i`: `RESPOND`;
3. else, on a leg that belongs to no node (the walk to the hub), they keep going: `CONTINUE`;
4. else the lane was supposed to be held but nobody can intercept (the strategy is played
   below the speed it was certified for): the pursuers walk to the hub: `LOST`.

A certified strategy played at its own speed never reaches case 4, and every play ends in a
capture: responses arrive within the pass time (convexity of the distance along a straight
move), held lanes are interceptable from every point of the move (convexity of the regions).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidInputError, KpdynError
from ..game import Game
from .motion import HUB, Ball, Leg, LegKind, hold

__all__ = ["RestState", "RestPhase", "Flight", "Engine", "Action"]

_INF = math.inf


class Action:
    """What the pursuers do when a pass starts (see module doc)."""

    INTERCEPT, RESPOND, CONTINUE, LOST = "intercept", "respond", "continue", "lost"


@dataclass(frozen=True, eq=False)
class RestState:
    """The ball comes to rest at `anchor` at `time`; the pursuers are on `leg` (maybe finished)."""

    time: float
    anchor: int
    leg: Leg

    @property
    def settled(self) -> bool:
        """True when every pursuer stands still at the leg's targets."""
        return self.leg.t1 <= self.time and self.leg.kind is not LegKind.INTERCEPT

    def key(self):
        """What determines the rest of the game from here (settled states only, else None)."""
        if not self.settled:
            return None
        return self.anchor, self.leg.goal, self.leg.targets.tobytes()


@dataclass(frozen=True, eq=False)
class RestPhase:
    """The pursuers' plan while the ball rests: `legs` in time order, and when it ends in capture."""

    state: RestState
    legs: tuple
    capture_time: float
    capture_pursuer: int | None

    def leg_at(self, t: float) -> Leg:
        for leg in reversed(self.legs):
            if leg.t0 <= t:
                return leg
        return self.legs[0]

    def positions_at(self, t: float) -> np.ndarray:
        return self.leg_at(t).state(t)[0]


@dataclass(frozen=True, eq=False)
class Flight:
    """A pass `source -> target` from `departure`: the pursuers' `action` and `leg`, and either a
    capture (`capture_time`, `capture_pursuer`) or the `landing` state at the target."""

    departure: float
    source: int
    target: int
    action: str
    leg: Leg
    node: int | None
    captured: bool
    capture_time: float
    capture_pursuer: int | None
    landing: RestState | None


class Engine:
    """Executes `strategy` in `game` with `mover`; `radius` is the capture radius of detection."""

    def __init__(self, game: Game, strategy, mover, radius: float):
        self.game, self.strategy, self.mover, self.radius = game, strategy, mover, radius
        self.nodes = strategy.nodes
        self.hub = None if strategy.hub is None else np.array(strategy.hub, float)
        self._index: dict = {}
        for i, node in enumerate(self.nodes):
            key = (node.anchor, np.asarray(node.positions, float).tobytes())
            if key not in self._index or node.rank < self.nodes[self._index[key]].rank:
                self._index[key] = i
        self.flights = 0

    def node_at(self, anchor: int, positions) -> int | None:
        """The lowest-rank node with exactly these positions at `anchor`, or None."""
        return self._index.get((anchor, np.asarray(positions, float).tobytes()))

    def start(self, anchor: int, positions=None) -> RestState:
        """The state at time 0: at a node if `positions` is one at `anchor` (default: the hub),
        else walking to the hub."""
        if positions is None:
            if self.hub is not None:
                positions = self.hub
            else:
                ids = [i for i, nd in enumerate(self.nodes) if nd.anchor == anchor]
                if not ids:
                    raise InvalidInputError(f"start_anchor {anchor}: the strategy has no hub and no node there")
                positions = self.nodes[min(ids, key=lambda i: self.nodes[i].rank)].positions
        x = np.array(positions, float)
        j = self.node_at(anchor, x)
        if j is not None:
            return RestState(0.0, anchor, Leg(0.0, 0.0, tuple((hold(0.0, p),) for p in x), x, LegKind.START, j, j))
        if self.hub is None:
            raise InvalidInputError("start_positions are not a node at start_anchor and the strategy has no hub")
        leg = self.mover.go(0.0, x, np.zeros_like(x), self.hub, LegKind.HUB, None, HUB)
        return RestState(0.0, anchor, leg)

    def _chain(self, j: int, t0: float, anchor: int) -> list[Leg]:
        legs, x = [], np.asarray(self.nodes[j].positions, float)
        zero = np.zeros_like(x)
        for _ in range(len(self.nodes) + 1):
            node = self.nodes[j]
            if node.reposition is None:
                legs.append(self.mover.go(t0, x, zero, self.mover.close_in_targets(anchor, x), LegKind.CLOSE_IN, j, None))
                return legs
            y = np.asarray(self.nodes[node.reposition].positions, float)
            leg = self.mover.go(t0, x, zero, y, LegKind.REPOSITION, j, node.reposition)
            legs.append(leg)
            t0, x, j = leg.t1, y, node.reposition
        raise KpdynError(f"node {j}: the reposition edges form a cycle (ranks must decrease)")

    def _settle(self, leg: Leg, anchor: int):
        """The node the pursuers follow once `leg` ends with the ball at `anchor` (None: idle)."""
        if leg.goal == HUB:
            return self.node_at(anchor, self.hub)
        if leg.goal is not None and self.nodes[leg.goal].anchor == anchor:
            return leg.goal
        return self.node_at(anchor, leg.targets)

    def rest(self, state: RestState) -> RestPhase:
        """The plan while the ball rests at `state.anchor` from `state.time`, with its capture."""
        s, leg = state.anchor, state.leg
        legs = [leg] if (leg.t1 > state.time or not state.settled) else []
        t0 = max(leg.t1, state.time)
        j = self._settle(leg, s)
        if j is None and self.hub is not None and leg.goal != HUB:
            walk = self.mover.go(t0, leg.targets, np.zeros_like(leg.targets), self.hub, LegKind.HUB, None, HUB)
            legs.append(walk)
            t0, j = walk.t1, self.node_at(s, self.hub)
        if j is not None:
            legs += self._chain(j, t0, s)
        if not legs:
            legs = [leg]
        p = self.game.layout.anchors[s]
        ball = Ball(state.time, p, np.zeros(2), _INF)
        for k, lg in enumerate(legs):
            end = lg.t1 if k + 1 < len(legs) else _INF
            hit = lg.first_contact(ball, max(lg.t0, state.time), end, self.radius)
            if hit is not None:
                return RestPhase(state, tuple(legs[:k + 1]), hit[0], hit[1])
        return RestPhase(state, tuple(legs), _INF, None)

    def flight(self, phase: RestPhase, time: float, target: int) -> Flight:
        """The pass `phase.state.anchor -> target` leaving at `time` (before the rest capture)."""
        self.flights += 1
        s = phase.state.anchor
        leg = phase.leg_at(time)
        x, w, acc = leg.motion(time)
        p = self.game.layout.anchors
        T = self.game.pass_time(s, target)
        ball = Ball(time, p[s], (p[target] - p[s]) / T, time + T)
        node = None
        plan = self.mover.intercept(time, x, w, s, target, acc)
        if plan is not None:
            action = Action.INTERCEPT
        elif leg.node is None:
            plan, action = leg, Action.CONTINUE
        else:
            node = self.nodes[leg.node].responses.get(target)
            if node is not None:
                y = np.asarray(self.nodes[node].positions, float)
                plan, action = self.mover.go(time, x, w, y, LegKind.RESPONSE, node, node, acc), Action.RESPOND
            else:
                goal = HUB if self.hub is not None else None
                y = self.hub if self.hub is not None else x
                plan, action = self.mover.go(time, x, w, y, LegKind.RECOVER, None, goal, acc), Action.LOST
        hit = plan.first_contact(ball, time, time + T, self.radius)
        if hit is not None:
            return Flight(time, s, target, action, plan, node, True, hit[0], hit[1], None)
        return Flight(time, s, target, action, plan, node, False, math.nan, None,
                      RestState(time + T, target, plan))
