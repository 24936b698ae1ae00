"""Attractor synthesis of a ranked pursuer strategy (docs/model.md section 2).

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

A round's searches depend only on nodes of earlier rounds, so each anchor's searches run as one
vectorised batch; which nodes answer a start node is worked out once and extended as the pool of
nodes grows.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np

from ..game import Game
from ._synthesis_kernels import answering_pairs, best_answers
from .regions import exit_steps, lane_set, level_hull, margins, paired_margins
from .symmetry import anchor_rotations, configuration_images, rotation_closure
from .transitions import bottleneck_assignment, bottleneck_batch, bottleneck_kernel, bottleneck_values

__all__ = ["SynthesisNode", "Synthesis", "synthesise", "KinematicModel", "MAX_ROUNDS", "STEADY_ROUNDS"]

# the default bound on rounds (a strategy's highest rank); rounds past STEADY_ROUNDS run only while
# they gain: some target becomes reached at more anchors than any target was before. A hub often
# appears in a cascade after many rounds without gain ((11, 5) at 0.2103: every target at one anchor
# for 12 rounds, then 3, 4, 7, 8 and 11 anchors in rounds 13-17), while a search that stalls stops
# where it always did
MAX_ROUNDS = 32
STEADY_ROUNDS = 16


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
    `target = (w, rows)` if the node stands exactly on target `w`: pursuer `j` at its point `rows[j]`.
    """

    anchor: int
    positions: np.ndarray
    rank: int
    reposition: tuple[int, np.ndarray] | None = None
    responses: dict = field(default_factory=dict)
    held: dict = field(default_factory=dict)
    origin: str = ""
    target: tuple | None = None


@dataclass
class Synthesis:
    """The synthesised nodes, the hub target (index into `targets`) if one was reached, stats."""

    nodes: list
    targets: list
    hub: int | None
    rounds: int
    line_searches: int
    reached: np.ndarray  # (n, len(targets)) bool: target certified at anchor
    labels: list = field(default_factory=list)  # per target
    symmetric: bool = False  # grown at anchor 0 only, the other anchors' nodes its rotations


# unit directions (2, D) of the projections that pre-filter answering nodes
_DIRECTIONS = np.array([[np.cos(a), np.sin(a)] for a in np.pi * np.arange(4) / 4]).T


ENUMERATED = 6  # up to this many pursuers, answering permutations are enumerated (720 at m = 6)


def _permutations(m: int) -> np.ndarray:
    """Every permutation for `m <= ENUMERATED`; else only the identity, a table that grows with the
    permutations the assignments find (`_Synthesiser._matched`)."""
    if m <= ENUMERATED:
        return np.array(list(itertools.permutations(range(m))), dtype=int).reshape(-1, m)
    return np.arange(m)[None, :]


class _Rotations:
    """The rotations of a layout that map anchor 0 onto every anchor (`symmetry.anchor_rotations`),
    with the synthesis targets closed under them (`symmetry.rotation_closure`) and mapped onto
    each other (`symmetry.configuration_images`).

    Rotation `s` sends anchor `t` to `perm[s, t]` and point `i` of target `w` to point
    `rows[s, w, i]` of target `image[s, w]`.
    """

    def __init__(self, rotations, targets, labels, images):
        self.rotations, self.targets, self.labels = rotations, targets, labels
        self.perm = np.array([g.perm for g in rotations])
        self.image, self.rows = images

    @classmethod
    def of(cls, game: Game, targets, labels):
        """None unless the layout has such rotations (and there are targets)."""
        rotations = anchor_rotations(game.layout)
        if rotations is None or not len(targets):
            return None
        scale = game.layout.scale
        # the identity puts points within rounding of an anchor onto it (a capture at r = 0)
        closed, added = rotation_closure(rotations, rotations[0].apply(np.array(targets)), scale)
        labels = list(labels) + [f"{labels[w]} turned to anchor {s}" for w, s in added]
        images = configuration_images(rotations, closed, scale)
        return None if images is None else cls(rotations, list(closed), labels, images)

    def spread(self, reached: np.ndarray) -> np.ndarray:
        """`reached (n, W)` with every row the rotation of row 0."""
        out = reached.copy()
        for s in range(1, len(out)):
            out[s, self.image[s]] = reached[0]
        return out


class _Synthesiser:
    def __init__(self, game: Game, targets, *, tol: float, max_rounds: int, assignment, fan_out: int,
                 model=None, steady_rounds: int = STEADY_ROUNDS, rotations=None):
        self.game, self.targets, self.max_rounds, self.steady_rounds = game, targets, max_rounds, steady_rounds
        # with rotations, only anchor 0 is searched and every other anchor gets the images of its nodes
        self.rotations: _Rotations | None = rotations
        self._copies: dict[int, list[int]] = {}  # anchor-0 node -> its images, per anchor
        self._base_of: dict[int, int] = {}  # image -> the anchor-0 node it is an image of
        self.progress = None  # progress(rounds, nodes) after each round, set by synthesise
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
        self._perm_rows = {tuple(int(k) for k in p): i for i, p in enumerate(self.perms)}
        self.nodes: list[SynthesisNode] = []
        self.by_anchor = [[] for _ in range(self.n)]
        self.born: list[int] = []  # round each node was made in
        self._rows: dict[int, np.ndarray] = {}
        self._answer_memo: dict[int, tuple] = {}  # node id -> answerers in a pool prefix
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

    def _spread(self, reached: np.ndarray, first: int) -> np.ndarray:
        """With rotations: add the images at every other anchor of the anchor-0 nodes from id
        `first` on, and return `reached` with the other anchors' rows filled in by rotation."""
        if self.rotations is None:
            return reached
        base = range(first, len(self.nodes))
        for b in base:
            self._copies[b] = [b] + [-1] * (self.n - 1)
        for s in range(1, self.n):
            for b in base:
                self._copies[b][s] = self.add(self._image(b, s), self.born[b])
                self._base_of[self._copies[b][s]] = b
        return self.rotations.spread(reached)

    def _image(self, b: int, s: int) -> SynthesisNode:
        """Rotation `s` of anchor-0 node `b`: its edges go to the images of its edges' nodes, and a
        node on a target stands exactly on the target's image (so that hubs match exactly)."""
        node, rot = self.nodes[b], self.rotations
        perm = rot.perm[s]
        if node.target is not None:
            w, rows = node.target
            image, rows = int(rot.image[s, w]), rot.rows[s, w][rows]
            positions, target = self.targets[image][rows].copy(), (image, rows)
        else:
            positions, target = rot.rotations[s].apply(node.positions), None

        def of(edge):
            j, labels = edge
            return self._copies[self._base_of.get(j, j)][int(perm[self.nodes[j].anchor])], labels

        return SynthesisNode(s, positions, node.rank, None if node.reposition is None else of(node.reposition),
                             {int(perm[t]): of(edge) for t, edge in node.responses.items()},
                             {int(perm[t]): j for t, j in node.held.items()}, node.origin, target)

    # -- exact line searches, a batch at a time ------------------------------------------------
    def _hold_steps(self, s, y, d, floor, m0, m1):
        """Largest step along `d` keeping each pursuer's margin >= delta: `(B, m, L)`.

        `y, d (B, m, 2)`: starts and moves of a batch of line searches from anchor `s`; `m0`, `m1`
        `(B, m, L)`: whether each pursuer blocks each lane at the start and at the end. Only steps
        above `floor[b, l]` (what responses already give) are resolved exactly; below it the value
        is a valid lower bound.
        """
        ls = self.lanes[s]
        lam = np.where(m0, np.where(m1, 1.0, 0.0), -np.inf)
        b, j, l = np.nonzero(m0 & ~m1)
        if len(b):
            q, v = y[b, j], d[b, j]
            lo = np.clip(floor[b, l], 0.0, 1.0)
            keep = paired_margins(ls, l, q + lo[:, None] * v) >= self.delta
            b, j, l, lo, q, v = b[keep], j[keep], l[keep], lo[keep], q[keep], v[keep]
            step = np.maximum(exit_steps(self.hulls[s], l, q, v), lo)
            bad = paired_margins(ls, l, q + step[:, None] * v) < self.delta
            if bad.any():  # rounding at the boundary: bisect from the floor (margin is concave)
                b_lo, b_hi = lo[bad], np.ones(int(bad.sum()))
                for _ in range(40):
                    mid = 0.5 * (b_lo + b_hi)
                    good = paired_margins(ls, l[bad], q[bad] + mid[:, None] * v[bad]) >= self.delta
                    b_lo, b_hi = np.where(good, mid, b_lo), np.where(good, b_hi, mid)
                step[bad] = b_lo
            lam[b, j, l] = step
        return lam

    def _answerers(self, y_ids, pool):
        """Pool nodes that answer each node of `y_ids` at the start of a move: per node, pool
        indices and perms `(F,)`.

        A pool node `z` answers under permutation `p` iff every pursuer starts within reach:
        `|y_j - z_p(j)| <= reach`. Memoised per node; a grown pool is searched only in its new part,
        and all nodes of one call at once.
        """
        z = pool[0]
        empty = (np.zeros(0, dtype=int), np.zeros(0, dtype=int), 0)
        stale = [y for y in dict.fromkeys(y_ids) if self._answer_memo.get(y, empty)[2] < len(z)]
        if stale:
            for y_id, (ni, pi) in zip(stale, self._new_answerers(stale, pool)):
                old_ni, old_pi, _ = self._answer_memo.get(y_id, empty)
                self._answer_memo[y_id] = (np.concatenate([old_ni, ni]), np.concatenate([old_pi, pi]), len(z))
        return [self._answer_memo.get(y, empty)[:2] for y in y_ids]

    def _new_answerers(self, y_ids, pool):
        """`_answerers` of distinct nodes `y_ids`, each in the part of the pool it has not searched.

        Cheap, exact pre-filter: projected on a line, an assignment moves no point by less than the
        sorted (1-D bottleneck) matching does, so answering nodes have sorted projections within
        reach of y's on every one of `_DIRECTIONS`. Then every permutation (`m <= ENUMERATED`), or
        the bottleneck assignment (`_matched`).
        """
        z, reach, _, shadows, _ = pool
        y = np.array([self.nodes[i].positions for i in y_ids])  # (B, m, 2)
        upto = np.array([self._answer_memo[i][2] if i in self._answer_memo else 0 for i in y_ids], dtype=np.int64)
        ys = np.sort(y @ _DIRECTIONS, axis=1).reshape(len(y), -1)  # (B, m D)
        exact = self.m <= ENUMERATED
        bi, ji, pi = answering_pairs(ys, upto, np.ascontiguousarray(shadows.reshape(len(z), -1)), reach, y,
                                     np.ascontiguousarray(z), exact)
        if not exact:
            gap = y[bi][:, :, None, :] - z[ji][:, None, :, :]  # (Q, m, m, 2)
            q, pi = self._matched(np.hypot(gap[..., 0], gap[..., 1]), reach[ji])
            bi, ji = bi[q], ji[q]
        cuts = np.searchsorted(bi, np.arange(1, len(y)))
        return list(zip(np.split(ji, cuts), np.split(pi, cuts)))

    def _matched(self, cost, reach):
        """For many pursuers: the candidates `q` of `cost (Q, m, m)` (pursuer j to point k) that some
        permutation puts within `reach[q]` for every pursuer, each with the bottleneck-optimal one
        (threshold and matching, exact: `bottleneck_assignment`). Returns candidate indices and rows of
        `self.perms`, which grows by the permutations found."""
        qi, rows = [], []
        for q in range(len(cost)):
            perm, value = bottleneck_assignment(cost[q])
            if value <= reach[q]:
                key = tuple(int(k) for k in perm)
                row = self._perm_rows.get(key)
                if row is None:
                    row = self._perm_rows[key] = len(self.perms)
                    self.perms = np.vstack([self.perms, perm[None, :]])
                qi.append(q)
                rows.append(row)
        return np.asarray(qi, dtype=int), np.asarray(rows, dtype=int)

    def _response_steps(self, s, y, y_ids, d, pool, need):
        """Largest step along `d` answered by some node, per (search, lane): `(B, L)`, and answers.

        `y (B, m, 2)` are the start nodes `y_ids`, `d (B, m, 2)` the moves; only lanes where
        `need (B, L)` are worked out (the others are held throughout: -inf there). `pool` holds
        every node at the lanes' targets: positions `(N, m, 2)`, reach `(N,)`, node ids, sorted
        projections `(N, m, D)` on `_DIRECTIONS` and the lane each node answers. `answers[b][l]` is `(node id, perm)`
        for the best answering node, or None.
        """
        z, reach, ids, _, lane_of = pool
        B, L = len(y_ids), len(self.lanes[s])
        steps, answers = np.full((B, L), -np.inf), [[None] * L for _ in range(B)]
        parts = self._answerers(y_ids, pool)
        sizes = [len(part[0]) for part in parts]
        if not sum(sizes):
            return steps, answers
        ni, pi = np.concatenate([part[0] for part in parts]), np.concatenate([part[1] for part in parts])
        bi = np.repeat(np.arange(B), sizes)
        best = np.full((B, L), -1, dtype=np.int64)
        best_answers(bi, ni, pi, np.ascontiguousarray(y, dtype=float), np.ascontiguousarray(d, dtype=float), z,
                     self.perms, reach, lane_of, need, steps, best)
        for b, lane in zip(*np.nonzero(best >= 0)):
            f = best[b, lane]
            answers[b][lane] = (int(ids[ni[f]]), self.perms[pi[f]])
        return steps, answers

    def _assign(self, y, targets):
        """Assignment of every start `y (B, m, 2)` to its target `(B, m, 2)`: perms and costs."""
        if self.assignment is bottleneck_kernel:
            return bottleneck_batch(y, targets)
        out = [self.assignment(a, b) for a, b in zip(y, targets)]
        return np.array([p for p, _ in out], dtype=int).reshape(len(y), self.m), np.array([c for _, c in out])

    def line_searches(self, s, jobs, pools):
        """Largest steps from nodes towards targets, for jobs `(node id, target, movers)` at `s`.

        Returns one `(node, remaining distance, hit)` per job, or None where no step of at least
        `min_step` exists.
        """
        out = [None] * len(jobs)
        if not jobs:
            return out
        y = np.array([self.nodes[i].positions for i, _, _ in jobs])  # (B, m, 2)
        target = self._target_array[[w for _, w, _ in jobs]]
        movers = np.array([mv for _, _, mv in jobs])
        perm, _ = self._assign(y, target)
        goal = np.take_along_axis(target, perm[:, :, None], axis=1)
        d = (goal - y) * movers[:, :, None]
        length = np.hypot(d[..., 0], d[..., 1]).max(axis=1)
        live = np.flatnonzero(length >= self.min_step)
        if not len(live):
            return out
        self.searches += len(live)
        y, d, goal, length = y[live], d[live], goal[live], length[live]
        ls = self.lanes[s]
        m0 = margins(ls, y) >= self.delta  # (B, m, L)
        m1 = margins(ls, y + d) >= self.delta
        # a pursuer in a lane's convex region at both ends holds it throughout: no answer needed
        need = ~(m0 & m1).any(axis=1)
        resp, answer = self._response_steps(s, y, [jobs[b][0] for b in live], d, pools[s], need)
        hold = self._hold_steps(s, y, d, resp, m0, m1)  # (B, m, L)
        held_by = hold.argmax(axis=1)  # (B, L)
        hold_best = np.take_along_axis(hold, held_by[:, None, :], axis=1)[:, 0, :]
        step = np.minimum(1.0, np.maximum(hold_best, resp).min(axis=1))
        hit = (step >= 1.0) & movers[live].all(axis=1)
        x = np.where(hit[:, None, None], goal, y + np.maximum(step, 0.0)[:, None, None] * d)
        moved = np.flatnonzero(step * length >= self.min_step)
        if not len(moved):
            return out
        remaining = np.zeros(len(live))
        far = moved[~hit[moved]]
        if len(far):
            remaining[far] = self._assign(x[far], target[live[far]])[1]
        lane_targets = [int(t) for t in self.lanes[s].targets]
        for b in moved:
            y_id, w, _ = jobs[live[b]]
            held, responses = {}, {}
            for li, t in enumerate(lane_targets):
                if hold_best[b, li] >= step[b]:
                    held[t] = int(held_by[b, li])
                else:
                    responses[t] = answer[b][li]
            node = SynthesisNode(s, x[b].copy(), -1, (y_id, np.arange(self.m)), responses, held,
                                 f"towards target {w}", (w, perm[live[b]].copy()) if hit[b] else None)
            out[live[b]] = (node, float(remaining[b]), bool(hit[b]))
        return out

    def _pools(self, anchors):
        """Per anchor `s` of `anchors` (None for the others): every node at the targets of lanes
        out of `s`, in order of node id.

        Nodes are only ever added, so a later round's pool extends an earlier one's: what was
        worked out against a prefix of a pool (`_answerers`) stays valid.
        """
        positions = np.array([node.positions for node in self.nodes]).reshape(-1, self.m, 2)
        shadows = np.sort(positions @ _DIRECTIONS, axis=1)  # (N, m, D): sorted projections
        anchor = np.array([node.anchor for node in self.nodes], dtype=int)
        pools = [None] * self.n
        for s in anchors:
            lane_at = np.full(self.n, -1)
            lane_at[self.lanes[s].targets] = np.arange(len(self.lanes[s]))
            ids = np.flatnonzero(lane_at[anchor] >= 0)
            lane_of = lane_at[anchor[ids]]
            pools[s] = (positions[ids], self.reach[s][lane_of], ids, shadows[ids], lane_of)
        return pools

    # -- rounds ------------------------------------------------------------------------------
    def run(self, labels) -> Synthesis:
        n, nt = self.n, len(self.targets)
        reached = np.zeros((n, nt), dtype=bool)
        best = [{} for _ in range(n)]  # per anchor: target -> movers -> (node id, remaining distance)
        anchors = [0] if self.rotations is not None else range(n)
        for s in anchors:
            for w, x in enumerate(self.targets):
                if self.closes_in(s, x):
                    self.add(SynthesisNode(s, x.copy(), 0, origin=labels[w], target=(w, np.arange(self.m))))
                    reached[s, w] = True
        reached = self._spread(reached, 0)
        rounds = 0
        hub = self._hub(reached)
        most = int(reached.sum(axis=0).max(initial=0))  # the most anchors any target is reached at
        while hub is None and rounds < self.max_rounds:
            rounds += 1
            snapshot = self._pools(anchors)
            first, added = len(self.nodes), 0
            # if several targets become hubs in this round, take the one nearest to being a hub
            # when the round began (the paper's figure 1: the cut formation, not anchor 0's)
            priority = sorted(range(nt), key=lambda w: -int(reached[:, w].sum()))
            for s in anchors:
                fresh = [i for i in self.by_anchor[s] if self.born[i] == rounds - 1]
                # everybody moves first; one pursuer alone only towards targets that did not
                # reach (a lone mover never reaches: the others stay where they are)
                for phase in (range(1), range(1, len(self.movers))):
                    open_targets = np.flatnonzero(~reached[s])
                    if len(open_targets) and len(phase):
                        added += self._advance(s, open_targets, phase, fresh, best[s], reached, snapshot, rounds)
                if reached.all(axis=0).any():  # a hub: the rest of the round is not needed
                    break
            reached = self._spread(reached, first)
            hub = self._hub(reached, priority)
            if self.progress is not None:
                self.progress(rounds, len(self.nodes))
            now = int(reached.sum(axis=0).max(initial=0))
            gained, most = now > most, max(most, now)
            if not added or (rounds >= self.steady_rounds and not gained):
                break
        return Synthesis(self.nodes, self.targets, hub, rounds, self.searches, reached, labels,
                         self.rotations is not None)

    def _advance(self, s, targets, groups, fresh, best, reached, snapshot, rounds) -> int:
        """Best new node at `s` towards each of `targets` for each mover group; nodes added.

        Sources depend only on nodes of earlier rounds (`best` is this anchor's record of the
        nodes nearest each target), so all these line searches are one batch.
        """
        near = np.zeros((0, len(self.targets)), dtype=int)
        if fresh:
            rows = np.array([self._row(i) for i in fresh])  # (F, W)
            near = np.asarray(fresh)[np.argsort(rows, axis=0, kind="stable")[:self.fan_out]]
        jobs, keys = [], []
        for w in targets:
            record = best.setdefault(int(w), {})
            for g in groups:
                old = record.get(g)
                others = [v[0] for g2, v in record.items() if g2 != g and self.born[v[0]] < rounds]
                sources = [int(i) for i in list(near[:, w]) + others
                           if old is None or self._row(int(i))[w] < old[1]]
                if old is not None and self.born[old[0]] < rounds:
                    sources.append(old[0])
                sources = list(dict.fromkeys(sources))  # each once, in order
                jobs += [(y_id, int(w), self.movers[g]) for y_id in sources]
                keys += [(int(w), g)] * len(sources)
        found = {}
        for key, out in zip(keys, self.line_searches(s, jobs, snapshot)):
            if out and (key not in found or out[1] < found[key][1]):
                found[key] = out
        added = 0
        for (w, g), (node, remaining, hit) in found.items():
            old = best[w].get(g)
            if old is not None and remaining > old[1] - self.min_step and not hit:
                continue
            if self.closes_in(s, node.positions):
                node.rank, node.reposition, node.responses, node.held = 0, None, {}, {}
            else:
                node.rank = rounds
            best[w][g] = (self.add(node, rounds), remaining)
            reached[s, w] |= hit
            added += 1
        return added

    def _row(self, i: int) -> np.ndarray:
        """Transition distances from node `i` to every target `(W,)` (distance units), memoised."""
        row = self._rows.get(i)
        if row is None:
            x = self.nodes[i].positions
            if self.assignment is bottleneck_kernel:
                row = bottleneck_values(x, self._target_array)
            else:
                row = np.array([self.assignment(x, t)[1] for t in self.targets])
            self._rows[i] = row
        return row

    @staticmethod
    def _hub(reached, priority=None):
        """The first target (in `priority` order, default by index) reached at every anchor."""
        full = reached.all(axis=0)
        return next((int(w) for w in (priority if priority is not None else range(len(full))) if full[w]), None)


def synthesise(game: Game, targets, labels=None, *, tol: float = 1e-9, max_rounds: int = MAX_ROUNDS,
               assignment=bottleneck_kernel, fan_out: int = 3, model=None, progress=None,
               steady_rounds: int = STEADY_ROUNDS, symmetric: bool = True) -> Synthesis:
    """Grow ranked nodes from the close-in `targets` (list of `(m, 2)`) towards all of them.

    At most `max_rounds` rounds (the strategy's highest rank); after `steady_rounds`, a round runs
    only if the one before it gained (some target reached at more anchors than ever before).

    `tol` (relative to the layout diameter) is the least blocking margin and the reach slack;
    `assignment(starts, targets) -> (perm, cost)` pairs pursuers with target points; `fan_out`
    new nodes nearest to a target are tried as starting points towards it each round; `model`
    (default `KinematicModel(game)`) gives the regions, reaches and close-in test;
    `progress(rounds, nodes)` is called after each round.

    `symmetric`: on a layout whose rotations map anchor 0 onto every anchor (a regular polygon),
    close the targets under the rotations (images not among them are added, labelled "... turned
    to anchor s"), search anchor 0 alone and give every other anchor the rotated images of its
    nodes: n times fewer line searches. Only for the kinematic model with
    the bottleneck assignment (rotations map its regions, reaches and assignments onto each other);
    the result says whether it was used (`Synthesis.symmetric`). Every strategy is checked after
    export as before; the images only change rounding.
    """
    targets = [np.asarray(t, float) for t in targets]
    labels = list(labels or [str(i) for i in range(len(targets))])
    rotations = None
    if symmetric and model is None and assignment is bottleneck_kernel:
        rotations = _Rotations.of(game, targets, labels)
        if rotations is not None:
            targets, labels = rotations.targets, rotations.labels
    syn = _Synthesiser(game, targets, tol=tol, max_rounds=max_rounds, assignment=assignment, fan_out=fan_out,
                       model=model, steady_rounds=steady_rounds, rotations=rotations)
    syn.progress = progress
    return syn.run(labels)
