"""Pursuer strategies for any layout from an attractor on a grid of positions: one pursuer moves,
any others stand guard.

The hub strategies of `synthesis` grow from formations, so an anchor where no formation blocks
every lane (an interior anchor, or a wide corner for one slow pursuer) never gets a node. Here
every point of a square grid (cell side `h`) is a candidate node at every anchor, and the anchor
itself is one too (the pursuer there captures). Ranks grow in rounds:

- rank 0: the pursuer captures (within `r`), or blocks every lane out of the anchor;
- in round `R` a point `x` joins by a move to a grid neighbour `y`, or straight in to the anchor,
  ranked earlier: each lane out of the anchor is held at both ends of the move (convex region;
  a move into capture holds what its start holds), or answered from one end with the move's
  length to spare by a node of an earlier round at its target (so the same node lies within
  `v_p T` of both ends).

With more pursuers, the others stand still at guard posts (at an anchor a guard holds every lane
into it, and catches the ball resting there), which is the same computation with the lanes they
hold added (`pair_grid_strategy` lets a second pursuer change post in its answers). Responses
come from a Euclidean distance transform of each anchor's ranked points per round. A grid point
ranked at every anchor is a hub. The strategy exported from it replaces chains of neighbour moves
by the longest straight moves that stay valid, and is certified by the independent
`checker.check_strategy` like every other pursuer verdict.
"""

from __future__ import annotations

import itertools
import math
import time
from dataclasses import dataclass, field

import numpy as np
from scipy import ndimage

from ..errors import InvalidInputError
from ..game import Game
from ..numerics import MARGIN_TOL
from ._grid_strategy_kernels import grow_round
from .evader_verdict import MEMORY_LIMIT
from .regions import lane_set, margins
from .strategy import Caps, Responses, Strategy, StrategyNode

__all__ = ["GridStrategyResult", "grid_strategy", "with_idle_pursuers", "search_grid_strategies", "DEFAULT_RELATIVE_H",
           "MAX_GUARD_SETS", "grid_points", "compact_ranks",
           "longest_move"]

DEFAULT_RELATIVE_H = 0.004  # cell side / layout diameter
MARGIN = 0.1  # the grid covers the anchors' bounding box grown by this fraction of the diameter
MAX_GUARD_SETS = 24  # anchor sets tried as guard posts with m > 1 (on a grid twice as coarse)


@dataclass(frozen=True)
class GridStrategyResult:
    """`strategy` (with a hub) iff `success`; `stats`: grid size, rounds, ranked points, nodes."""

    success: bool
    message: str
    strategy: Strategy | None
    stats: dict = field(default_factory=dict)


def grid_points(layout, h: float) -> tuple[np.ndarray, int, int]:
    """Points `(ny * nx, 2)` of a square grid of side `h` over the anchors' box grown by `MARGIN` of
    the diameter, row-major (id `iy * nx + ix`), and `ny`, `nx`."""
    p = layout.anchors
    pad = MARGIN * layout.scale
    lo, hi = p.min(axis=0) - pad, p.max(axis=0) + pad
    nx, ny = (int(math.ceil((hi - lo)[i] / h)) + 1 for i in (0, 1))
    gx, gy = lo[0] + h * np.arange(nx), lo[1] + h * np.arange(ny)
    return np.stack(np.meshgrid(gx, gy), -1).reshape(-1, 2), ny, nx


def lanes_and_reach(game: Game, tol: float, model=None) -> tuple[list, list[np.ndarray]]:
    """Per anchor: the lanes' regions and how far a pursuer moves during each pass, less the slack
    `tol` (relative to the diameter). Kinematic (`v T`) unless `model` gives them (`model.lanes(s)`,
    `model.reach(s)`, e.g. the dynamic layer's inner regions and rest-to-rest reaches)."""
    n, delta = game.layout.n, tol * game.layout.scale
    if model is None:
        lanes = [lane_set(game, game.layout.lanes_from(s)) for s in range(n)]
        return lanes, [game.pursuer_speed * ls.lengths / game.evader_speed - delta for ls in lanes]
    return [model.lanes(s) for s in range(n)], [np.asarray(model.reach(s), float) - delta for s in range(n)]


def walk_bits(s: int, points: np.ndarray, lanes, delta: float, model=None) -> np.ndarray:
    """Per point, the bit mask of the lanes out of `s` a pursuer there holds all along a close-in
    walk: kinematically those it holds where it stands (the margins are concave up to the anchor);
    with a `model`, those its `walk_held` proves (both ends of the walk in its convex regions)."""
    bits = np.int64(1) << np.arange(len(lanes), dtype=np.int64)
    held = margins(lanes, points) >= delta if model is None else model.walk_held(s, points, delta)
    return (held * bits).sum(axis=1).astype(np.int64)


def capture_radius(game: Game, model=None) -> float:
    """Within this distance of the anchor a pursuer captures the resting ball (less the model's
    position error)."""
    return game.capture_radius - (0.0 if model is None else model.offset)


class _Attractor:
    """Ranked grid points per anchor; the capture point of anchor `s` has id `N + s`. With a
    `model`, a point closes in (rank 0) only if `walk_bits` holds every lane, and no other move
    ends in capture (the dynamic checker lets no lane be answered on a close-in walk)."""

    def __init__(self, game: Game, h: float, tol: float, guards: np.ndarray, model=None):
        layout = game.layout
        self.game, self.h, self.n = game, h, layout.n
        p = layout.anchors
        self.points, self.ny, self.nx = grid_points(layout, h)
        self.N = len(self.points)
        self.guards, self.model = guards, model
        self.delta = tol * layout.scale
        self.lanes, self.reach = lanes_and_reach(game, tol, model)
        self.held, self.capture_held, self.guarded = [], [], []
        self.rank = np.full((self.n, self.N), -1, dtype=np.int64)
        self.parent = np.full((self.n, self.N), -1, dtype=np.int64)
        self.round = np.full((self.n, self.N), -1, dtype=np.int64)
        r = capture_radius(game, model)
        for s in range(self.n):
            L = len(self.lanes[s])
            if L > 63:
                raise InvalidInputError(f"the grid strategy handles at most 64 anchors, got {self.n}")
            bits = (np.int64(1) << np.arange(L, dtype=np.int64))
            # the guards stand still, so a lane a guard blocks is held throughout, wherever the mover is
            guarded = ((margins(self.lanes[s], guards) >= self.delta).any(axis=0) * bits).sum()
            held = ((margins(self.lanes[s], self.points) >= self.delta) * bits).sum(axis=1).astype(np.int64) | guarded
            self.held.append(held)
            self.guarded.append(np.int64(guarded))
            self.capture_held.append(np.int64(bits.sum()))  # a move ending in capture holds what its start holds
            dist = np.hypot(*(self.points - p[s]).T)
            caught = bool(len(guards)) and np.hypot(*(guards - p[s]).T).min() <= r
            walk = walk_bits(s, self.points, self.lanes[s], self.delta, model)
            if len(guards):
                walk = walk | np.bitwise_or.reduce(walk_bits(s, guards, self.lanes[s], self.delta, model))
            zero = (walk == bits.sum()) | (dist <= r * (1 - 1e-9)) | caught
            self.rank[s, zero] = 0
            self.round[s, zero] = 0
        self.nearest = []  # per round: (n, N) id of the nearest earlier node at each anchor
        self.base = 1

    def _distances(self):
        """Per anchor: distance from every point to its nearest ranked node and that node's id."""
        dist, near = np.empty((self.n, self.N)), np.empty((self.n, self.N), dtype=np.int64)
        p = self.game.layout.anchors
        for t in range(self.n):
            cap = np.hypot(*(self.points - p[t]).T)
            ranked = (self.rank[t] >= 0).reshape(self.ny, self.nx)
            if ranked.any():
                d, (iy, ix) = ndimage.distance_transform_edt(~ranked, sampling=self.h, return_indices=True)
                d, ids = d.ravel(), (iy * self.nx + ix).ravel()
                use_cap = cap < d
                dist[t], near[t] = np.where(use_cap, cap, d), np.where(use_cap, self.N + t, ids)
            else:
                dist[t], near[t] = cap, self.N + t
        return dist, near

    def grow(self, rounds: int) -> int:
        """Up to `rounds` rounds; stops once a grid point is ranked at every anchor. Returns rounds run."""
        p = self.game.layout.anchors
        done = 0
        for R in range(1, rounds + 1):
            if self.hub() is not None:
                break
            dist, near = self._distances()
            self.nearest.append(near)
            added = 0
            base = self.base
            top = base
            for s in range(self.n):
                ls = self.lanes[s]
                slack = np.ascontiguousarray(self.reach[s][:, None] - dist[ls.targets])
                cap_d = np.hypot(*(self.points - p[s]).T)
                # any point may walk straight in to capture (kinematic model only)
                seeds = np.flatnonzero(self.rank[s] < 0) if self.model is None else np.zeros(0, np.int64)
                before = self.rank[s].copy()
                added += grow_round(self.rank[s], self.parent[s], self.held[s], slack, base, self.ny, self.nx, self.h,
                                    self.delta, len(ls), seeds, cap_d[seeds], self.capture_held[s], self.N + s)
                new = (before < 0) & (self.rank[s] >= 0)
                self.round[s, new] = R
                if new.any():
                    top = max(top, int(self.rank[s, new].max()))
            self.base = top + 1
            done = R
            if not added:
                break
        return done

    def hub(self):
        """The grid point ranked at every anchor with the least largest rank, or None."""
        ok = (self.rank >= 0).all(axis=0)
        if not ok.any():
            return None
        ids = np.flatnonzero(ok)
        return int(ids[np.argmin(self.rank[:, ids].max(axis=0))])


class _Exporter:
    """Strategy nodes reachable from the hub, with chains of neighbour moves cut short."""

    def __init__(self, att: _Attractor):
        self.att = att
        self.index: dict[tuple[int, int], int] = {}
        self.nodes: list = []
        self.todo: list[tuple[int, int]] = []

    def position(self, s: int, q: int) -> np.ndarray:
        att = self.att
        return att.game.layout.anchors[q - att.N] if q >= att.N else att.points[q]

    def where(self, s: int, q: int) -> np.ndarray:
        """The configuration of point `q`: the mover there, the guards where they stand."""
        return np.vstack([self.position(s, q)[None, :], self.att.guards])

    def rank(self, s: int, q: int) -> int:
        return 0 if q >= self.att.N else int(self.att.rank[s, q])

    def visit(self, s: int, q: int) -> int:
        key = (s, q)
        if key not in self.index:
            self.index[key] = len(self.nodes)
            self.nodes.append(None)
            self.todo.append(key)
        return self.index[key]

    def held(self, s: int, q: int) -> np.ndarray:
        """Lanes out of `s` held at point `q`: all of them at the capture point (the move ends in capture)."""
        att = self.att
        if q >= att.N:
            return np.ones(len(att.lanes[s]), dtype=bool)
        guarded = (att.guarded[s] >> np.arange(len(att.lanes[s]))) & 1
        return (margins(att.lanes[s], att.points[q][None, :])[0] >= att.delta) | guarded.astype(bool)

    def edges(self, s: int, q: int, y: int):
        """Responses `{target: point id}` for the move `q -> y` at `s`, or None if some lane has none."""
        att = self.att
        x, yp = self.position(s, q), self.position(s, y)
        held = self.held(s, q) & self.held(s, y)
        near = att.nearest[att.round[s, q] - 1]
        ls = att.lanes[s]
        out = {}
        for l, t in enumerate(ls.targets):
            if held[l]:
                continue
            for end in (q, y) if y < att.N else (q,):  # the node nearest either end
                z = int(near[t, end])
                zp = self.position(t, z)
                if max(math.dist(x, zp), math.dist(yp, zp)) <= att.reach[s][l]:
                    out[int(t)] = z
                    break
            else:
                return None
        return out

    def build(self, hub: int) -> list[StrategyNode]:
        att = self.att
        for s in range(att.n):
            self.visit(s, hub)
        done = 0
        while done < len(self.todo):
            s, q = self.todo[done]
            done += 1
            rank = self.rank(s, q)
            if rank == 0:
                self.nodes[self.index[(s, q)]] = StrategyNode(s, self.where(s, q), 0, None, Responses())
                continue
            y, responses = longest_move(int(att.parent[s, q]), lambda z: int(att.parent[s, z]),
                                        lambda z: z < att.N and self.rank(s, z) > 0, lambda z: self.edges(s, q, z))
            if responses is None:  # cannot happen: the neighbour move was valid when it was ranked
                raise RuntimeError(f"grid strategy: point {q} at anchor {s} lost its move")
            self.nodes[self.index[(s, q)]] = StrategyNode(
                s, self.where(s, q), rank, self.visit(s, y),
                Responses({t: self.visit(t, z) for t, z in responses.items()}))
        return compact_ranks(self.nodes)


def longest_move(first: int, parent, walks_on, edges):
    """`(y, edges(y))` for the farthest ancestor `y` a straight move reaches along a chain of
    neighbour moves: `first` the parent of the moving point, `parent(z)` the next link, `walks_on(z)`
    whether the chain goes on past `z`, `edges(z)` the responses of the move to `z` or None.
    Ancestors are tried at doubling steps; the first link is the move that ranked the point."""
    chain = [first]
    while walks_on(chain[-1]):
        chain.append(parent(chain[-1]))
    y, responses = chain[0], edges(chain[0])
    step = 1
    while step < len(chain):
        far = chain[min(2 * step, len(chain)) - 1]
        got = edges(far)
        if got is None:
            break
        y, responses = far, got
        step *= 2
    return y, responses


def compact_ranks(nodes: list[StrategyNode]) -> list[StrategyNode]:
    """The same nodes ranked by their longest path to a rank-0 node: still strictly decreasing along
    every edge, and no larger than the number of nodes (the grid ranks count neighbour moves)."""
    rank = [0] * len(nodes)
    for i in sorted(range(len(nodes)), key=lambda i: nodes[i].rank):
        nd = nodes[i]
        if nd.rank > 0:
            below = [nd.reposition, *nd.responses.values()]
            rank[i] = 1 + max(rank[j] for j in below)
    return [StrategyNode(nd.anchor, nd.positions, rank[i], nd.reposition, nd.responses) for i, nd in enumerate(nodes)]


def grid_strategy(game: Game, *, h: float | None = None, tol: float = MARGIN_TOL, max_rounds: int = 64,
                  caps: Caps | None = None, guards=None, model=None) -> GridStrategyResult:
    """A hub strategy from the grid attractor (see the module docstring), or why not.

    One pursuer moves; with `m > 1` the other `m - 1` stand still at `guards` (`(m - 1, 2)`,
    distance units) all game long, holding every lane whose region holds them (a guard at an
    anchor holds every lane into it). `h`: cell side (distance units; default
    `DEFAULT_RELATIVE_H` of the layout diameter); `tol` (relative to the diameter): the least
    blocking margin and the reach slack; `max_rounds`: rounds of passes; `model`: regions and
    reaches other than the kinematic ones (`lanes_and_reach`). The strategy is not checked here
    (`solve` checks it).
    """
    m = game.pursuers
    guards = np.zeros((0, 2)) if guards is None else np.asarray(guards, dtype=float)
    if guards.shape != (m - 1, 2) or not np.all(np.isfinite(guards)):
        raise InvalidInputError(f"guards must be {m - 1} finite points (one per pursuer but the mover), "
                                f"got shape {guards.shape}")
    h = DEFAULT_RELATIVE_H * game.layout.scale if h is None else h
    if not (isinstance(h, (int, float)) and math.isfinite(h) and h > 0):
        raise InvalidInputError(f"h must be a finite number > 0 (distance), got {h!r}")
    start = time.perf_counter()
    att = _Attractor(game, float(h), tol, guards, model)
    rounds = att.grow(max_rounds)
    stats = {"grid points": att.N, "rounds": rounds, "ranked": int((att.rank >= 0).sum()),
             "grow seconds": time.perf_counter() - start}
    hub = att.hub()
    where = f" with guards at {np.round(guards, 4).tolist()}" if m > 1 else ""
    if hub is None:
        return GridStrategyResult(False, f"no grid point (h = {h:.3g}) wins at every anchor after {rounds} "
                                  f"rounds{where}", None, stats)
    nodes = _Exporter(att).build(hub)
    stats.update(nodes=len(nodes), seconds=time.perf_counter() - start)
    strategy = Strategy(tuple(nodes), np.vstack([att.points[hub][None, :], guards]), caps or Caps(game.pursuer_speed))
    return GridStrategyResult(True, f"grid hub at {np.round(att.points[hub], 4).tolist()} (h = {h:.3g}){where}",
                              strategy, stats)


def with_idle_pursuers(strategy: Strategy, pursuers: int) -> Strategy:
    """A one-pursuer hub strategy for `pursuers >= 1`: pursuer 0 plays it, the others wait at the hub.

    More pursuers can only help: the idle ones never move, so every move, hold and response of
    pursuer 0 stays as it was. The hub is every pursuer at the one-pursuer hub.
    """
    if strategy.hub is None or strategy.hub.shape != (1, 2):
        raise InvalidInputError("with_idle_pursuers needs a one-pursuer strategy with a hub")
    idle = np.repeat(strategy.hub, pursuers - 1, axis=0)
    nodes = tuple(StrategyNode(nd.anchor, np.vstack([nd.positions, idle]), nd.rank, nd.reposition, nd.responses)
                  for nd in strategy.nodes)
    return Strategy(nodes, np.repeat(strategy.hub, pursuers, axis=0), strategy.caps, strategy.tolerates)


def search_grid_strategies(game: Game, *, tol: float = MARGIN_TOL, max_rounds: int = 64,
                           memory_limit: float = MEMORY_LIMIT, model=None, lattices=None) -> GridStrategyResult:
    """The first grid strategy found for `game`: one pursuer alone (the others, if any, wait at its
    hub), then with `m > 1` the others as guards at each set of `m - 1` anchors (at most
    `MAX_GUARD_SETS` sets, on a grid of twice the default cell side), then with `m = 2` the
    (mover, guard) attractor of `pair_grid_strategy`, whose guard changes post in its answers, on
    each lattice of `PAIR_LATTICES` in turn (a few seconds for six anchors on the first, 10-20 on
    the second). `max_rounds`: rounds of passes of each attractor. A lattice whose attractor would
    hold more than `memory_limit` bytes (default `MEMORY_LIMIT`, 4 GiB; `estimate_pair_bytes`) is
    skipped, and the message says so. `model`: regions and reaches other than the kinematic
    ones, for every attractor (`lanes_and_reach`); `lattices`: posts a side of the moving guard's
    lattices, in turn (default `PAIR_LATTICES`)."""
    from .pair_grid_strategy import (PAIR_LATTICES, estimate_pair_bytes, guard_posts,  # it builds on this module
                                     pair_grid_strategy)

    one = Game(game.layout, 1, game.pursuer_speed, game.evader_speed, game.capture_radius, game.evader_waits)
    result = grid_strategy(one, tol=tol, max_rounds=max_rounds, model=model)
    m = game.pursuers
    if result.success or m == 1:
        strategy = with_idle_pursuers(result.strategy, m) if result.success and m > 1 else result.strategy
        note = f" (one pursuer plays it, {m - 1} wait there)" if m > 1 else ""
        return GridStrategyResult(result.success, result.message + note, strategy, result.stats)
    p, scale, tried = game.layout.anchors, game.layout.scale, 0
    for c in itertools.islice(itertools.combinations(range(game.layout.n), m - 1), MAX_GUARD_SETS):
        tried += 1
        guarded = grid_strategy(game, tol=tol, guards=p[list(c)], h=2 * DEFAULT_RELATIVE_H * scale,
                                max_rounds=max_rounds, model=model)
        if guarded.success:
            return GridStrategyResult(True, guarded.message, guarded.strategy,
                                      {**guarded.stats, "guard sets tried": tried})
    message = result.message + f"; nor with guards at {tried} anchor set(s)"
    if m == 2:
        pair, skipped = None, []
        for lattice in PAIR_LATTICES if lattices is None else lattices:
            posts = guard_posts(game, lattice)
            need = estimate_pair_bytes(game, posts, tol=tol, model=model)
            if need > memory_limit:
                skipped.append(f"{lattice} x {lattice} posts skipped: about {need / 2**30:.2f} GiB over the "
                               f"memory_limit of {memory_limit / 2**30:.2f} GiB")
                continue
            pair = pair_grid_strategy(game, tol=tol, max_rounds=max_rounds, posts=posts, memory_limit=memory_limit,
                                      model=model)
            if pair.success:
                return GridStrategyResult(True, pair.message, pair.strategy, {**pair.stats, "guard sets tried": tried})
        tried_pair = f"nor with a moving guard ({pair.message})" if pair is not None else "no moving guard tried"
        message += "; " + "; ".join([tried_pair] + skipped)
    return GridStrategyResult(False, message, None, {**result.stats, "guard sets tried": tried})
