"""Attractor synthesis of a ranked pursuer strategy (MODEL.md section 2).

Nodes are `(anchor, configuration)` pairs. Rank-0 nodes *close in*: every lane out of the anchor is
blocked (or a pursuer already captures). A node of rank `r > 0` has a *reposition* to a node of
lower rank at the same anchor (straight moves), and for every lane out of its anchor either the
same pursuer blocks it at both ends of the move (held, by convexity) or a *response* node of lower
rank at the lane's target lies within `v_p * T` of both ends (then of every point of the move).

Candidate configurations are grown backwards from the formations: in round `r`, from the few
nodes nearest each *target* configuration `W` (the formations and a centre), the pursuers move
along straight lines towards `W` (all of them, or one alone while the others hold still) as far as
every lane stays held or answered by nodes of rank `< r`. That largest step `lambda*` is exact per
lane (roots of a quadratic for responses, a ray leaving a convex region for holds). Round `r`
adds at most one node per (anchor, target, movers): the one closest to `W`, if it gains at least
`1e-4` of the layout's diameter. A target reached at every anchor is a
*hub*: the pursuers walk there first, wherever they start.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np

from ..game import Game
from .regions import exit_steps, lane_set, level_hull, margins, paired_margins
from .transitions import bottleneck_kernel, bottleneck_values

__all__ = ["SynthesisNode", "Synthesis", "synthesise", "KinematicModel"]


class KinematicModel:
    """What the synthesis needs to know about the pursuers' motion, for the kinematic game.

    `lanes(s)`: convex regions of the lanes out of `s`, held by a pursuer whose move starts and
    ends inside one; `reach(s)`: per lane, how far each pursuer may be from a response node
    (distance units); `closes_in(s, x, delta)`: whether node `(s, x)` captures (rank 0).
    """

    def __init__(self, game: Game):
        self.game = game
        self._lanes = [lane_set(game, game.layout.lanes_from(s)) for s in range(game.layout.n)]

    def lanes(self, s: int):
        return self._lanes[s]

    def reach(self, s: int) -> np.ndarray:
        return self.game.pursuer_speed * self.lanes(s).lengths / self.game.evader_speed

    def closes_in(self, s: int, x: np.ndarray, delta: float) -> bool:
        """Captured already, or every lane blocked: the pursuers walk straight to the anchor."""
        if np.min(np.hypot(*(x - self.game.layout.anchors[s]).T)) <= self.game.capture_radius:
            return True
        return bool(np.all(margins(self.lanes(s), x).max(axis=0) >= delta))


@dataclass
class SynthesisNode:
    """A node of the synthesis, with pursuer labels of its own.

    `reposition` and `responses[t]` are `(node id, perm)`: pursuer `j` moves to pursuer `perm[j]`
    of that node. `held[t] = j`: pursuer `j` blocks the lane to `t` throughout the reposition.
    """

    anchor: int
    positions: np.ndarray
    rank: int
    reposition: tuple[int, np.ndarray] | None = None
    responses: dict = field(default_factory=dict)
    held: dict = field(default_factory=dict)
    origin: str = ""


@dataclass
class Synthesis:
    """The synthesised nodes, the hub target (index into `targets`) if one was reached, stats."""

    nodes: list
    targets: list
    hub: int | None
    rounds: int
    line_searches: int
    reached: np.ndarray  # (n, len(targets)) bool: target certified at anchor


def _permutations(m: int, limit: int = 6) -> np.ndarray:
    if m <= limit:
        return np.array(list(itertools.permutations(range(m))), dtype=int).reshape(-1, m)
    return np.arange(m)[None, :]


class _Synthesiser:
    def __init__(self, game: Game, targets, *, tol: float, max_rounds: int, assignment, fan_out: int,
                 model=None):
        self.game, self.targets, self.max_rounds = game, targets, max_rounds
        self.model = model or KinematicModel(game)
        self.assignment = assignment
        layout = game.layout
        scale = layout.scale
        self.delta = tol * scale  # least margin that counts as blocking, and reach slack
        self.min_step = 1e-4 * scale  # least progress a new node must make: stops Zeno ladders
        self.n, self.m = layout.n, game.pursuers
        self.lanes = [self.model.lanes(s) for s in range(self.n)]
        self.reach = [self.model.reach(s) - self.delta for s in range(self.n)]
        self.hulls = [level_hull(ls, 2 * self.delta) for ls in self.lanes]  # 2x: rounding room
        self.perms = _permutations(self.m)
        self.nodes: list[SynthesisNode] = []
        self.by_anchor = [[] for _ in range(self.n)]
        self.born: list[int] = []  # round each node was made in
        self._distances: dict[tuple[int, int], float] = {}
        self._rows: dict[int, np.ndarray] = {}
        self._target_array = np.array(targets, dtype=float).reshape(len(targets), self.m, 2)
        self.fan_out = fan_out  # new nodes tried as starting points per (anchor, target, movers)
        # who moves in a line search: everybody, or one pursuer alone (the others hold still)
        eye = np.eye(self.m, dtype=bool)
        self.movers = [np.ones(self.m, dtype=bool)] + ([row for row in eye] if self.m > 1 else [])
        self.searches = 0

    # -- nodes -------------------------------------------------------------------------------
    def closes_in(self, s: int, x: np.ndarray) -> bool:
        return self.model.closes_in(s, x, self.delta)

    def add(self, node: SynthesisNode, born: int = 0) -> int:
        self.nodes.append(node)
        self.born.append(born)
        self.by_anchor[node.anchor].append(len(self.nodes) - 1)
        return len(self.nodes) - 1

    # -- one exact line search ---------------------------------------------------------------
    def _hold_steps(self, s, y, d, floor):
        """Largest step along `d` keeping each pursuer's margin >= delta, per (pursuer, lane).

        Only steps above `floor[l]` (what responses already give) are resolved exactly; below it
        the value is a valid lower bound.
        """
        ls = self.lanes[s]
        m0 = margins(ls, y) >= self.delta  # (m, L)
        m1 = margins(ls, y + d) >= self.delta
        lam = np.where(m0, np.where(m1, 1.0, 0.0), -np.inf)
        j, l = np.nonzero(m0 & ~m1)
        if len(j):
            lo = np.clip(floor[l], 0.0, 1.0)
            keep = paired_margins(ls, l, y[j] + lo[:, None] * d[j]) >= self.delta
            j, l, lo = j[keep], l[keep], lo[keep]
            step = np.maximum(exit_steps(self.hulls[s], l, y[j], d[j]), lo)
            ok = paired_margins(ls, l, y[j] + step[:, None] * d[j]) >= self.delta
            bad = ~ok  # rounding at the boundary: fall back to bisection from the floor
            if bad.any():
                b_lo, b_hi = lo[bad], np.ones(int(bad.sum()))
                for _ in range(40):  # margin is concave along the line: [0, root]
                    mid = 0.5 * (b_lo + b_hi)
                    good = paired_margins(ls, l[bad], y[j[bad]] + mid[:, None] * d[j[bad]]) >= self.delta
                    b_lo, b_hi = np.where(good, mid, b_lo), np.where(good, b_hi, mid)
                step[bad] = b_lo
            lo = step
            lam[j, l] = lo
        return lam

    def _response_steps(self, s, y, d, pool):
        """Largest step along `d` answered by some node, per lane out of `s`, and that node.

        `pool` holds every node at the lanes' targets: positions `(N, m, 2)`, reach `(N,)`,
        node ids, centroids `(N, 2)` and the lane each node answers.
        Returns `(steps (L,), answers)`.
        """
        z, reach, ids, centroids, lane_of = pool
        L = len(self.lanes[s])
        steps, answers = np.full(L, -np.inf), [None] * L
        # a node can answer from y only if its centroid is within reach of y's centroid (the
        # centroid moves by at most the longest single move): a cheap, exact pre-filter
        near = np.flatnonzero(np.hypot(*(centroids - y.mean(axis=0)).T) <= reach)
        if not len(near):
            return steps, answers
        zp = z[near][:, self.perms]  # (N, P, m, 2)
        e = y - zp
        c = np.einsum("npjk,npjk->npj", e, e) - (reach[near] * reach[near])[:, None, None]
        a = np.einsum("jk,jk->j", d, d)
        b = 2.0 * np.einsum("npjk,jk->npj", e, d)
        with np.errstate(invalid="ignore", divide="ignore"):
            root = (-b + np.sqrt(np.maximum(b * b - 4.0 * a * c, 0.0))) / (2.0 * a)
        root = np.where(a > 0, root, np.inf)
        root = np.where(c <= 0, root, -np.inf).min(axis=-1)  # (N, P)
        best_perm = root.argmax(axis=1)
        value = root[np.arange(len(near)), best_perm]
        lanes = lane_of[near]
        order = np.lexsort((-value, lanes))  # by lane, best value first
        first = order[np.r_[True, lanes[order][1:] != lanes[order][:-1]]]
        steps[lanes[first]] = value[first]
        for k in first:
            answers[lanes[k]] = (int(ids[near[k]]), self.perms[best_perm[k]])
        return steps, answers

    def line_search(self, s, y_id, w, movers, pools):
        """Largest step from node `y_id` towards target `w`, moving only pursuers `movers`."""
        y = self.nodes[y_id].positions
        target = self.targets[w]
        perm, _ = self.assignment(y, target)
        d = (target[perm] - y) * movers[:, None]
        length = float(np.max(np.hypot(d[:, 0], d[:, 1])))
        if length < self.min_step:
            return None
        self.searches += 1
        resp, answer = self._response_steps(s, y, d, pools[s])
        hold = self._hold_steps(s, y, d, resp)  # (m, L)
        lam = np.maximum(hold.max(axis=0), resp)
        step = min(1.0, float(lam.min()))
        if step * length < self.min_step:
            return None
        hit = step >= 1.0 and bool(movers.all())
        x = target[perm].copy() if hit else y + step * d
        held, responses = {}, {}
        for li, t in enumerate(self.lanes[s].targets):
            j = int(np.argmax(hold[:, li]))
            if hold[j, li] >= step:
                held[int(t)] = j
            else:
                responses[int(t)] = answer[li]
        node = SynthesisNode(s, x, -1, (y_id, np.arange(self.m)), responses, held, f"towards target {w}")
        remaining = 0.0 if hit else self._distance_of(x, w)
        return node, remaining, hit

    def _pools(self):
        """Per anchor `s`: every node at the targets of lanes out of `s`, grouped by lane."""
        pools = []
        for s in range(self.n):
            z, reach, ids, starts = [], [], [], [0]
            for li, t in enumerate(self.lanes[s].targets):
                members = self.by_anchor[t]
                ids += members
                z += [self.nodes[i].positions for i in members]
                reach += [self.reach[s][li]] * len(members)
                starts.append(len(ids))
            z = np.array(z).reshape(len(ids), self.m, 2)
            lane_of = np.repeat(np.arange(len(starts) - 1), np.diff(starts))
            pools.append((z, np.array(reach), np.array(ids, dtype=int), z.mean(axis=1), lane_of))
        return pools

    # -- rounds ------------------------------------------------------------------------------
    def run(self, labels) -> Synthesis:
        n, nt = self.n, len(self.targets)
        reached = np.zeros((n, nt), dtype=bool)
        best = [dict() for _ in range(n)]  # (target, movers) -> (node id, remaining distance)
        for s in range(n):
            for w, x in enumerate(self.targets):
                if self.closes_in(s, x):
                    self.add(SynthesisNode(s, x.copy(), 0, origin=labels[w]))
                    reached[s, w] = True
        rounds = 0
        hub = self._hub(reached)
        while hub is None and rounds < self.max_rounds:
            rounds += 1
            snapshot = self._pools()
            added = 0
            fresh = [[i for i in self.by_anchor[s] if self.born[i] == rounds - 1] for s in range(n)]
            # targets nearest to being a hub first, so the round can stop as soon as one is
            for w in sorted(range(nt), key=lambda w: -int(reached[:, w].sum())):
                for s in range(n):
                    if reached[s, w]:
                        continue
                    for g, movers in enumerate(self.movers):
                        added += self._advance(s, w, g, movers, fresh[s], best, reached, snapshot, rounds)
                        if reached[s, w]:
                            break
                if reached[:, w].all():
                    break
            hub = self._hub(reached)
            if not added:
                break
        return Synthesis(self.nodes, self.targets, hub, rounds, self.searches, reached)

    def _advance(self, s, w, g, movers, fresh, best, reached, snapshot, rounds) -> int:
        """Best new node at `s` towards target `w` moving pursuers `movers`; 1 if one was added."""
        old = best[s].get((w, g))
        others = [v[0] for (w2, g2), v in best[s].items() if w2 == w and g2 != g and self.born[v[0]] < rounds]
        near = sorted(fresh, key=lambda i: self._distance(i, w))[:self.fan_out]
        sources = [i for i in near + others if old is None or self._distance(i, w) < old[1]]
        if old is not None and self.born[old[0]] < rounds:
            sources.append(old[0])
        found = None
        for y_id in dict.fromkeys(sources):
            out = self.line_search(s, y_id, w, movers, snapshot)
            if out and (found is None or out[1] < found[1]):
                found = out
        if found is None:
            return 0
        node, remaining, hit = found
        if old is not None and remaining > old[1] - self.min_step and not hit:
            return 0
        if self.closes_in(s, node.positions):
            node.rank, node.reposition, node.responses, node.held = 0, None, {}, {}
        else:
            node.rank = rounds
        best[s][(w, g)] = (self.add(node, rounds), remaining)
        reached[s, w] |= hit
        return 1

    def _distance(self, i: int, w: int) -> float:
        """Bottleneck distance from node `i` to target `w` (distance units), memoised."""
        if self.assignment is bottleneck_kernel:  # one vectorised row per node, to every target
            row = self._rows.get(i)
            if row is None:
                row = self._rows[i] = bottleneck_values(self.nodes[i].positions, self._target_array)
            return float(row[w])
        key = (i, w)
        if key not in self._distances:
            self._distances[key] = self._distance_of(self.nodes[i].positions, w)
        return self._distances[key]

    def _distance_of(self, x: np.ndarray, w: int) -> float:
        return float(self.assignment(x, self.targets[w])[1])

    @staticmethod
    def _hub(reached):
        full = np.flatnonzero(reached.all(axis=0))
        return int(full[0]) if len(full) else None


def synthesise(game: Game, targets, labels=None, *, tol: float = 1e-9, max_rounds: int = 16,
               assignment=bottleneck_kernel, fan_out: int = 3, model=None) -> Synthesis:
    """Grow ranked nodes from the close-in `targets` (list of `(m, 2)`) towards all of them.

    `tol` (relative to the layout diameter) is the least blocking margin and the reach slack;
    `assignment(starts, targets) -> (perm, cost)` pairs pursuers with target points; `fan_out`
    new nodes nearest to a target are tried as starting points towards it each round; `model`
    (default `KinematicModel(game)`) gives the regions, reaches and close-in test.
    """
    return _Synthesiser(game, [np.asarray(t, float) for t in targets], tol=tol, max_rounds=max_rounds,
                        assignment=assignment, fan_out=fan_out,
                        model=model).run(labels or [str(i) for i in range(len(targets))])
