"""Attractor synthesis of a ranked pursuer strategy (MODEL.md section 2).

Nodes are `(anchor, configuration)` pairs. Rank-0 nodes *close in*: every lane out of the anchor is
blocked (or a pursuer already captures). A node of rank `r > 0` has a *reposition* to a node of
lower rank at the same anchor (straight moves), and for every lane out of its anchor either the
same pursuer blocks it at both ends of the move (held, by convexity) or a *response* node of lower
rank at the lane's target lies within `v_p * T` of both ends (then of every point of the move).

Candidate configurations are grown backwards from the formations: in round `r`, from each node
`y` found so far the pursuers are moved along the straight line towards each *target*
configuration `W` (the formations and a centre), as far as every lane stays held or answered by
nodes of rank `< r`. That largest step `lambda*` has a closed form per lane (roots of a quadratic
for responses, bisection on a concave margin for holds), so each step is exact. Round `r` adds at
most one node per (anchor, target): the one closest to `W`. A target reached at every anchor is a
*hub*: the pursuers walk there first, wherever they start.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np

from ..game import Game
from .regions import lane_set, margins, paired_margins
from .transitions import bottleneck_transition

__all__ = ["SynthesisNode", "Synthesis", "synthesise"]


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
    def __init__(self, game: Game, targets, *, tol: float, max_rounds: int, assignment):
        self.game, self.targets, self.max_rounds = game, targets, max_rounds
        self.assignment = assignment
        layout = game.layout
        scale = layout.scale
        self.delta = tol * scale  # least margin that counts as blocking, and reach slack
        self.min_step = 1e-7 * scale
        self.n, self.m = layout.n, game.pursuers
        self.lanes = [lane_set(game, layout.lanes_from(s)) for s in range(self.n)]
        self.reach = [game.pursuer_speed * ls.lengths / game.evader_speed - self.delta for ls in self.lanes]
        self.perms = _permutations(self.m)
        self.nodes: list[SynthesisNode] = []
        self.by_anchor = [[] for _ in range(self.n)]
        self.searches = 0

    # -- nodes -------------------------------------------------------------------------------
    def closes_in(self, s: int, x: np.ndarray) -> bool:
        if np.min(np.hypot(*(x - self.game.layout.anchors[s]).T)) <= self.game.capture_radius:
            return True
        return bool(np.all(margins(self.lanes[s], x).max(axis=0) >= self.delta))

    def add(self, node: SynthesisNode) -> int:
        self.nodes.append(node)
        self.by_anchor[node.anchor].append(len(self.nodes) - 1)
        return len(self.nodes) - 1

    # -- one exact line search ---------------------------------------------------------------
    def _hold_steps(self, s, y, d):
        """Largest step along `d` keeping each pursuer's margin >= delta, per (pursuer, lane)."""
        ls = self.lanes[s]
        m0 = margins(ls, y)  # (m, L)
        lam = np.where(m0 >= self.delta, 0.0, -np.inf)
        m1 = margins(ls, y + d)
        lam = np.where((m0 >= self.delta) & (m1 >= self.delta), 1.0, lam)
        todo = (m0 >= self.delta) & (m1 < self.delta)
        if todo.any():
            j, l = np.nonzero(todo)
            lo, hi = np.zeros(len(j)), np.ones(len(j))
            for _ in range(40):  # margin is concave along the line: the superlevel set is [0, root]
                mid = 0.5 * (lo + hi)
                ok = paired_margins(ls, l, y[j] + mid[:, None] * d[j]) >= self.delta
                lo, hi = np.where(ok, mid, lo), np.where(ok, hi, mid)
            lam[j, l] = lo
        return lam

    def _response_steps(self, y, d, z, reach):
        """Largest step along `d` for which nodes `z (N, m, 2)` answer, for every pursuer perm."""
        zp = z[:, self.perms]  # (N, P, m, 2)
        e = y - zp
        c = np.einsum("npjk,npjk->npj", e, e) - reach * reach
        a = np.einsum("jk,jk->j", d, d)
        b = 2.0 * np.einsum("npjk,jk->npj", e, d)
        with np.errstate(invalid="ignore", divide="ignore"):
            root = (-b + np.sqrt(np.maximum(b * b - 4.0 * a * c, 0.0))) / (2.0 * a)
        root = np.where(a > 0, root, np.inf)
        root = np.where(c <= 0, root, -np.inf)
        return root.min(axis=-1)  # (N, P)

    def line_search(self, s, y_id, w, snapshot):
        y = self.nodes[y_id].positions
        target = self.targets[w]
        perm, _ = self.assignment(y, target)
        d = target[perm] - y
        length = float(np.max(np.hypot(d[:, 0], d[:, 1])))
        if length < self.min_step:
            return None
        self.searches += 1
        hold = self._hold_steps(s, y, d)  # (m, L)
        ls = self.lanes[s]
        lam = hold.max(axis=0)
        answer = [None] * len(ls)
        for li, t in enumerate(ls.targets):
            ids, z = snapshot[t]
            if not len(ids):
                continue
            steps = self._response_steps(y, d, z, self.reach[s][li])
            flat = int(np.argmax(steps))
            best = steps.flat[flat]
            if best > lam[li]:
                lam[li] = best
                answer[li] = (ids[flat // len(self.perms)], self.perms[flat % len(self.perms)])
        step = min(1.0, float(lam.min()))
        if step * length < self.min_step:
            return None
        x = target[perm].copy() if step >= 1.0 else y + step * d
        held, responses = {}, {}
        for li, t in enumerate(ls.targets):
            j = int(np.argmax(hold[:, li]))
            if hold[j, li] >= step:
                held[int(t)] = j
            else:
                responses[int(t)] = answer[li]
        node = SynthesisNode(s, x, -1, (y_id, np.arange(self.m)), responses, held, f"towards target {w}")
        return node, (1.0 - step) * length, step >= 1.0

    # -- rounds ------------------------------------------------------------------------------
    def run(self, labels) -> Synthesis:
        n, nt = self.n, len(self.targets)
        reached = np.zeros((n, nt), dtype=bool)
        best = [dict() for _ in range(n)]  # target -> (node id, remaining distance)
        for s in range(n):
            for w, x in enumerate(self.targets):
                if self.closes_in(s, x):
                    self.add(SynthesisNode(s, x.copy(), 0, origin=labels[w]))
                    reached[s, w] = True
        rounds = 0
        hub = self._hub(reached)
        while hub is None and rounds < self.max_rounds:
            rounds += 1
            snapshot = []
            for t in range(n):
                ids = np.array(self.by_anchor[t], dtype=int)
                z = np.array([self.nodes[i].positions for i in ids]).reshape(len(ids), self.m, 2)
                snapshot.append((ids, z))
            added = 0
            for s in range(n):
                fresh = [i for i in self.by_anchor[s] if self.nodes[i].rank == rounds - 1 or rounds == 1]
                for w in range(nt):
                    if reached[s, w]:
                        continue
                    old = best[s].get(w)
                    sources = [i for i in fresh if old is None or self._distance(i, w) < old[1]]
                    if old is not None:
                        sources.append(old[0])
                    found = None
                    for y_id in sources:
                        out = self.line_search(s, y_id, w, snapshot)
                        if out and (found is None or out[1] < found[1]):
                            found = out
                    if found is None:
                        continue
                    node, remaining, hit = found
                    if old is not None and remaining > old[1] - self.min_step and not hit:
                        continue
                    if self.closes_in(s, node.positions):
                        node.rank, node.reposition, node.responses, node.held = 0, None, {}, {}
                    else:
                        node.rank = rounds
                    best[s][w] = (self.add(node), remaining)
                    reached[s, w] |= hit
                    added += 1
            hub = self._hub(reached)
            if not added:
                break
        return Synthesis(self.nodes, self.targets, hub, rounds, self.searches, reached)

    def _distance(self, i: int, w: int) -> float:
        """Bottleneck distance from node `i` to target `w` (distance units)."""
        return float(self.assignment(self.nodes[i].positions, self.targets[w])[1])

    @staticmethod
    def _hub(reached):
        full = np.flatnonzero(reached.all(axis=0))
        return int(full[0]) if len(full) else None


def synthesise(game: Game, targets, labels=None, *, tol: float = 1e-9, max_rounds: int = 60,
               assignment=bottleneck_transition) -> Synthesis:
    """Grow ranked nodes from the close-in `targets` (list of `(m, 2)`) towards all of them.

    `tol` (relative to the layout diameter) is the least blocking margin and the reach slack;
    `assignment(starts, targets) -> (perm, cost)` pairs pursuers with target points.
    """
    return _Synthesiser(game, [np.asarray(t, float) for t in targets], tol=tol, max_rounds=max_rounds,
                        assignment=assignment).run(labels or [str(i) for i in range(len(targets))])
