"""Two-pursuer strategies from an attractor over (mover, guard) pairs: the guard moves too.

`grid_strategy` lets one pursuer move on a grid while the others stand still at fixed posts all
game long. Here the second pursuer, the *guard*, stands at one of a finite set of posts (a
lattice over the anchors' box, and the anchors themselves) and may change post in every response
to a pass, so both pursuers can herd the ball, anchor by anchor, to where they can trap it. The
states at anchor `s` are pairs `(q, x)`: guard at post `q`, mover at grid point `x` (or at the
anchor, in capture). Ranks grow in rounds, as in `grid_strategy`:

- rank 0: either pursuer captures (within `r`), or the pair blocks every lane out of `s`;
- in round `R` a state `(q, x)` joins by a move of the mover to a grid neighbour `y` (or straight
  in to capture) while the guard stands still, every lane out of `s` held at both ends by the
  mover or all along by the guard, or answered: a state `(q', z)` of an earlier round at the
  lane's target with `|q - q'|` and `|x - z|` within the pass's reach, with the move's length to
  spare on the mover's side so that the same state answers from both ends.

With a `model` (the dynamic layer's inner regions and rest-to-rest reaches,
`grid_strategy.lanes_and_reach`) rank 0 is a capture or a pair whose walks in hold every lane at
both ends (`grid_strategy.walk_bits`), and no other move ends in capture.

Answers come from a Euclidean distance transform of the ranked mover points of each (anchor, post)
per round, minimised over the posts within reach. A state ranked at every anchor is a hub. The
exported strategy is certified by the independent `checker.check_strategy` (`solve` checks it).
Cost per round: `n Q` distance transforms of `N` grid points plus `n Q L` minima over the posts
within reach (`Q` posts, `L = n - 1` lanes per anchor).
"""

from __future__ import annotations

import heapq
import math
import time

import numpy as np
from scipy import ndimage, sparse

from ..errors import InvalidInputError
from ..game import Game
from ..numerics import MARGIN_TOL
from ._grid_strategy_kernels import grow_round
from ._pair_grid_kernels import answer_slack
from .evader_verdict import MEMORY_LIMIT
from .grid_strategy import (DEFAULT_RELATIVE_H, GridStrategyResult, capture_radius, compact_ranks, grid_points,
                            lanes_and_reach, longest_move, walk_bits)
from .regions import margins
from .strategy import Caps, Responses, Strategy, StrategyNode

__all__ = ["pair_grid_strategy", "guard_posts", "estimate_pair_bytes", "PAIR_RELATIVE_H", "PAIR_POSTS", "PAIR_LATTICES"]

PAIR_RELATIVE_H = 4 * DEFAULT_RELATIVE_H  # the mover's cell side / layout diameter
PAIR_POSTS = 12  # guard posts: a PAIR_POSTS x PAIR_POSTS lattice over the anchors' box, and the anchors
PAIR_LATTICES = (12, 20, 28, 36)  # the lattices `search_grid_strategies` tries in turn (memory grows as lattice^2)


def guard_posts(game: Game, lattice: int = PAIR_POSTS) -> np.ndarray:
    """Posts `(lattice^2 + n, 2)`: a lattice over the anchors' bounding box, then the anchors."""
    p = game.layout.anchors
    lo, hi = p.min(axis=0), p.max(axis=0)
    grid = np.stack(np.meshgrid(np.linspace(lo[0], hi[0], lattice), np.linspace(lo[1], hi[1], lattice)),
                    -1).reshape(-1, 2)
    return np.vstack([grid, p])


# bytes per state (anchor, post, mover point): rank and parent (int64), round (int16), the answer
# distances (float64), the held lanes (int64), and 6 for the exporter's per-round distance cache
STATE_BYTES = 40
REACH_BYTES = 13  # per (anchor, lane, post, reached post): int8 data, int32 index, int64 kernel index


def estimate_pair_bytes(game: Game, posts, *, h: float | None = None, tol: float = MARGIN_TOL, model=None) -> int:
    """Bytes the (mover, guard) attractor of `pair_grid_strategy` holds for `posts (Q, 2)`: `STATE_BYTES`
    per state, `n Q N` states (`N` mover grid points of side `h`, distance), and `REACH_BYTES` per pair of
    posts within a pass's reach. The peak growth of resident memory measured on six and seven anchors
    (lattices 20-36) was 9-21 % below it."""
    posts = np.asarray(posts, dtype=float)
    h = PAIR_RELATIVE_H * game.layout.scale if h is None else h
    N = len(grid_points(game.layout, h)[0])
    gap = np.hypot(*(posts[:, None, :] - posts[None, :, :]).transpose(2, 0, 1))
    reached = sum(int(np.count_nonzero(gap <= rho)) for radii in lanes_and_reach(game, tol, model)[1] for rho in radii)
    return STATE_BYTES * game.layout.n * len(posts) * N + REACH_BYTES * reached


class _PairAttractor:
    """Ranks `(n, Q, N)` of (guard post, mover point) per anchor; mover capture at anchor `s` is id `N + s`."""

    def __init__(self, game: Game, h: float, tol: float, posts: np.ndarray, model=None):
        layout = game.layout
        self.game, self.h, self.n, self.model = game, h, layout.n, model
        self.points, self.ny, self.nx = grid_points(layout, h)
        self.N, self.posts, self.Q = len(self.points), posts, len(posts)
        self.delta = tol * layout.scale
        p, r = layout.anchors, capture_radius(game, model)
        self.lanes, self.reach = lanes_and_reach(game, tol, model)
        if max(len(ls) for ls in self.lanes) > 63:
            raise InvalidInputError(f"the pair grid strategy handles at most 64 anchors, got {self.n}")
        post_gap = np.hypot(*(posts[:, None, :] - posts[None, :, :]).transpose(2, 0, 1))
        # per anchor and lane: which posts a guard at each post reaches in the pass, as sparse rows
        # (row q lists them); the kernel reads the same rows, stacked, as pointers (L, Q + 1) into one index array
        self.reaches = [[sparse.csr_matrix((post_gap <= rho).astype(np.int8)) for rho in self.reach[s]]
                        for s in range(self.n)]
        self.csr = []
        for lanes in self.reaches:
            offsets = np.cumsum([0] + [A.nnz for A in lanes[:-1]])
            ptr = np.stack([A.indptr.astype(np.int64) + o for A, o in zip(lanes, offsets)])
            self.csr.append((ptr, np.concatenate([A.indices for A in lanes]).astype(np.int64)))
        shape = (self.n, self.Q, self.N)
        self.rank = np.full(shape, -1, dtype=np.int64)
        self.parent = np.full(shape, -1, dtype=np.int64)
        self.round = np.full(shape, -1, dtype=np.int16)  # the round a state was ranked in
        self.held, self.full = [], []
        for s in range(self.n):
            bits = np.int64(1) << np.arange(len(self.lanes[s]), dtype=np.int64)
            mover = ((margins(self.lanes[s], self.points) >= self.delta) * bits).sum(axis=1).astype(np.int64)
            guard = ((margins(self.lanes[s], posts) >= self.delta) * bits).sum(axis=1).astype(np.int64)
            held = mover[None, :] | guard[:, None]  # (Q, N)
            self.held.append(held)
            self.full.append(np.int64(bits.sum()))
            caught = np.hypot(*(self.points - p[s]).T) <= r * (1 - 1e-9)
            guard_caught = np.hypot(*(posts - p[s]).T) <= r
            walk = walk_bits(s, self.points, self.lanes[s], self.delta, model)[None, :] \
                | walk_bits(s, posts, self.lanes[s], self.delta, model)[:, None]  # (Q, N)
            zero = (walk == bits.sum()) | caught[None, :] | guard_caught[:, None]
            self.rank[s][zero] = 0
            self.round[s][zero] = 0
        self.base = 1

    def neighbours(self, s: int, l: int, q: int) -> np.ndarray:
        """The posts a guard at post `q` reaches during the pass along lane `l` out of `s`."""
        A = self.reaches[s][l]
        return A.indices[A.indptr[q]:A.indptr[q + 1]]

    def nearest(self, t: int, q: int, before: int):
        """Distance from every mover point to the nearest state `(q, z)` at `t` ranked in a round
        before `before` (or the capture point), and that point's id (`N + t`: the capture point)."""
        ranked = ((self.round[t, q] >= 0) & (self.round[t, q] < before)).reshape(self.ny, self.nx)
        cap = np.hypot(*(self.points - self.game.layout.anchors[t]).T)
        if not ranked.any():
            return cap, np.full(self.N, self.N + t)
        d, (iy, ix) = ndimage.distance_transform_edt(~ranked, sampling=self.h, return_indices=True)
        d, ids = d.ravel(), (iy * self.nx + ix).ravel()
        use_cap = cap < d
        return np.where(use_cap, cap, d), np.where(use_cap, self.N + t, ids)

    def _update_distances(self, before: int, changed: np.ndarray) -> None:
        """Refresh `self.dist (n, Q, N)`, the `nearest(t, q, before)` distances, on the rows `changed (n, Q)`,
        and `self.occupied (n, Q)`: the rows with a ranked grid point (the others are the capture distance)."""
        self.occupied |= (self.round >= 0).any(axis=2) & changed
        for t, q in zip(*np.nonzero(changed & self.occupied)):
            self.dist[t, q] = self.nearest(int(t), int(q), before)[0]

    def grow(self, rounds: int) -> int:
        """Up to `rounds` rounds; stops at a hub or when a round adds nothing. Returns rounds run."""
        p = self.game.layout.anchors
        done = 0
        self.dist = np.empty((self.n, self.Q, self.N))
        self.occupied = np.zeros((self.n, self.Q), dtype=bool)
        cap = np.stack([np.hypot(*(self.points - p[t]).T) for t in range(self.n)])
        changed = np.ones((self.n, self.Q), dtype=bool)  # rows ranked anew in the last round
        no_seeds = np.zeros(0, np.int64)
        for R in range(1, rounds + 1):
            if self.hub() is not None or R > np.iinfo(np.int16).max:
                break
            self._update_distances(R, changed)
            dist, was = self.dist, changed
            changed = np.zeros_like(was)
            added, top = 0, self.base
            for s in range(self.n):
                ls = self.lanes[s]
                cap_d = cap[s]
                targets, reach = ls.targets.astype(np.int64), np.asarray(self.reach[s], float)
                slack = np.empty((len(ls), self.N))
                # the last round exhausted each row's moves: only rows whose answers changed can grow
                stale = ~(sum(A @ was[t].astype(np.int32) for A, t in zip(self.reaches[s], targets)) > 0)
                for q in np.flatnonzero(~stale & (self.rank[s] < 0).any(axis=1)):
                    rank = self.rank[s, q]
                    seeds = np.flatnonzero(rank < 0) if self.model is None else no_seeds  # walks in: kinematic only
                    answer_slack(dist, self.occupied, cap, targets, reach, *self.csr[s], q, slack)
                    before = rank < 0
                    added += grow_round(rank, self.parent[s, q], self.held[s][q], slack, self.base, self.ny, self.nx,
                                        self.h, self.delta, len(ls), seeds, cap_d[seeds], self.full[s], self.N + s)
                    new = before & (rank >= 0)
                    if new.any():
                        top = max(top, int(rank[new].max()))
                        self.round[s, q, new] = R
                        changed[s, q] = True
            self.base = top + 1
            done = R
            if not added:
                break
        return done

    def hub(self):
        """`(q, x)` ranked at every anchor with the least largest rank, or None."""
        ok = (self.rank >= 0).all(axis=0)
        if not ok.any():
            return None
        worst = np.where(ok, self.rank.max(axis=0), np.iinfo(np.int64).max)
        q, x = np.unravel_index(int(np.argmin(worst)), worst.shape)
        return int(q), int(x)


class _PairExporter:
    """Strategy nodes reachable from the hub; chains of neighbour moves are cut short."""

    def __init__(self, att: _PairAttractor):
        self.att = att
        self.index: dict[tuple[int, int, int], int] = {}
        self.nodes: list = []
        self.todo: list = []  # heap of (-round, state): every edge leads to a state of the same or an earlier round
        self.cache: dict = {}  # (anchor, post, round) -> nearest(...), for the round being exported

    def mover(self, x: int) -> np.ndarray:
        att = self.att
        return att.game.layout.anchors[x - att.N] if x >= att.N else att.points[x]

    def rank(self, s: int, q: int, x: int) -> int:
        return 0 if x >= self.att.N else int(self.att.rank[s, q, x])

    def visit(self, s: int, q: int, x: int) -> int:
        key = (s, q, x)
        if key not in self.index:
            self.index[key] = len(self.nodes)
            self.nodes.append(None)
            heapq.heappush(self.todo, (-self.round_of(s, q, x), key))
        return self.index[key]

    def round_of(self, s: int, q: int, x: int) -> int:
        return 0 if x >= self.att.N else int(self.att.round[s, q, x])

    def held(self, s: int, q: int, x: int) -> np.ndarray:
        att = self.att
        L = len(att.lanes[s])
        if x >= att.N:  # the move ends in capture: it holds what its start holds
            return np.ones(L, dtype=bool)
        return ((att.held[s][q, x] >> np.arange(L)) & 1).astype(bool)

    def answer(self, s: int, l: int, q: int, x: int, y: int):
        """For the move `x -> y` at `s` with the guard at `q`: the state `(q', z)` at the lane's
        target, ranked before the round of `(s, q, x)`, nearest either end of the move among the
        posts the guard reaches, if it is within reach of both ends; else None."""
        att = self.att
        t, rho = int(att.lanes[s].targets[l]), att.reach[s][l]
        before = self.round_of(s, q, x)
        ends = [self.mover(x), self.mover(y)]  # the checker measures a response from both ends of the move
        for end in (x, y) if y < att.N else (x,):
            best = None
            for q2 in att.neighbours(s, l, q):
                key = (t, int(q2), before)
                if key not in self.cache:
                    self.cache[key] = att.nearest(t, int(q2), before)
                d, ids = self.cache[key]
                if best is None or d[end] < best[0]:
                    best = (d[end], int(q2), int(ids[end]))
            if best is not None:
                z = self.mover(best[2])
                if max(math.dist(e, z) for e in ends) <= rho:
                    return best[1], best[2]
        return None

    def edges(self, s: int, q: int, x: int, y: int):
        """Responses `{target: (post, point)}` for the move `x -> y` at `s` (guard at `q`), or None."""
        att = self.att
        held = self.held(s, q, x) & self.held(s, q, y)
        out = {}
        for l, t in enumerate(att.lanes[s].targets):
            if held[l]:
                continue
            got = self.answer(s, l, q, x, y)
            if got is None:
                return None
            out[int(t)] = got
        return out

    def build(self, hub: tuple[int, int]) -> list[StrategyNode]:
        att = self.att
        for s in range(att.n):
            self.visit(s, *hub)
        current = None
        while self.todo:
            minus_round, (s, q, x) = heapq.heappop(self.todo)
            if minus_round != current:
                current, self.cache = minus_round, {}
            here = np.vstack([self.mover(x), att.posts[q]])
            rank = self.rank(s, q, x)
            if rank == 0:
                self.nodes[self.index[(s, q, x)]] = StrategyNode(s, here, 0, None, Responses())
                continue
            y, responses = longest_move(int(att.parent[s, q, x]), lambda z: int(att.parent[s, q, z]),
                                        lambda z: z < att.N and self.rank(s, q, z) > 0,
                                        lambda z: self.edges(s, q, x, z))
            if responses is None:  # cannot happen: the neighbour move was valid when it was ranked
                raise RuntimeError(f"pair grid strategy: state {(q, x)} at anchor {s} lost its move")
            self.nodes[self.index[(s, q, x)]] = StrategyNode(
                s, here, rank, self.visit(s, q, y),
                Responses({t: self.visit(t, q2, z) for t, (q2, z) in responses.items()}))
        return compact_ranks(self.nodes)


def pair_grid_strategy(game: Game, *, h: float | None = None, tol: float = MARGIN_TOL, max_rounds: int = 64,
                       posts=None, caps: Caps | None = None, memory_limit: float = MEMORY_LIMIT,
                       model=None) -> GridStrategyResult:
    """A two-pursuer hub strategy from the (mover, guard) attractor (module docstring), or why not.

    `h`: the mover's cell side (distance units; default `PAIR_RELATIVE_H` of the layout diameter);
    `posts` `(Q, 2)`: where the guard may stand (default `guard_posts(game)`); `tol` (relative to
    the diameter): the least blocking margin and the reach slack; `model`: regions and reaches other
    than the kinematic ones (`grid_strategy.lanes_and_reach`). An attractor whose
    `estimate_pair_bytes` exceeds `memory_limit` (bytes) is refused before any work. Not checked here.
    """
    if game.pursuers != 2:
        raise InvalidInputError(f"the pair grid strategy is for 2 pursuers, got pursuers={game.pursuers}")
    h = PAIR_RELATIVE_H * game.layout.scale if h is None else h
    if not (isinstance(h, (int, float)) and math.isfinite(h) and h > 0):
        raise InvalidInputError(f"h must be a finite number > 0 (distance), got {h!r}")
    posts = guard_posts(game) if posts is None else np.asarray(posts, dtype=float)
    if posts.ndim != 2 or posts.shape[1] != 2 or not len(posts) or not np.all(np.isfinite(posts)):
        raise InvalidInputError(f"posts must be finite points (Q, 2), got shape {posts.shape}")
    if isinstance(memory_limit, bool) or not (isinstance(memory_limit, (int, float)) and memory_limit > 0):
        raise InvalidInputError(f"memory_limit must be a number of bytes > 0, got {memory_limit!r}")
    need = estimate_pair_bytes(game, posts, h=float(h), tol=tol, model=model)
    if need > memory_limit:
        raise InvalidInputError(f"the pair grid strategy with {len(posts)} posts and h = {h:.3g} needs about "
                                f"{need / 2**30:.2f} GiB (memory_limit {memory_limit / 2**30:.2f} GiB); "
                                f"use fewer posts or a larger h")
    start = time.perf_counter()
    att = _PairAttractor(game, float(h), tol, posts, model)
    rounds = att.grow(max_rounds)
    stats = {"pair grid points": att.N, "pair posts": att.Q, "pair rounds": rounds,
             "pair ranked": int((att.rank >= 0).sum()), "pair grow seconds": time.perf_counter() - start}
    hub = att.hub()
    if hub is None:
        return GridStrategyResult(False, f"no (mover, guard) pair (h = {h:.3g}, {att.Q} posts) wins at every anchor "
                                  f"after {rounds} rounds", None, stats)
    nodes = _PairExporter(att).build(hub)
    stats.update({"pair nodes": len(nodes), "pair seconds": time.perf_counter() - start})
    q, x = hub
    strategy = Strategy(tuple(nodes), np.vstack([att.points[x], posts[q]]), caps or Caps(game.pursuer_speed))
    return GridStrategyResult(True, f"pair grid hub: mover at {np.round(att.points[x], 4).tolist()}, guard at "
                              f"{np.round(posts[q], 4).tolist()} (h = {h:.3g}, {att.Q} posts)", strategy, stats)
