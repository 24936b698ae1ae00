import itertools
import math

import numpy as np
import pytest

import kpdyn
from kpdyn.kinematic.bounds import corollary_evader_bound
from kpdyn.kinematic.formations import (GroupCache, cut_lanes, formation_for_lanes, leaving_lanes,
                                        single_anchor_lanes)
from kpdyn.kinematic.regions import lane_set, margins


@pytest.mark.parametrize("n, m", [(5, 2), (6, 2), (6, 3), (7, 3), (8, 3)])
def test_single_anchor_formation_appears_at_the_corollary_speed(n, m):
    k0 = corollary_evader_bound(n, m)
    below = kpdyn.Game(kpdyn.regular_polygon(n), m, k0 * (1 - 1e-3))
    above = kpdyn.Game(kpdyn.regular_polygon(n), m, k0 * (1 + 1e-3))
    assert formation_for_lanes(below, single_anchor_lanes(below, 0)) is None
    f = formation_for_lanes(above, single_anchor_lanes(above, 0))
    assert f is not None and f.margin > 0


def test_formation_blocks_every_lane_with_its_margin():
    game = kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.33)
    for lanes in (single_anchor_lanes(game, 2), cut_lanes(game, [2, 3]), leaving_lanes(game, [0, 1])):
        f = formation_for_lanes(game, lanes)
        ls = lane_set(game, lanes)
        best = margins(ls, f.positions).max(axis=0)
        assert np.all(best >= f.margin - 1e-12)
        assert f.positions.shape == (2, 2)


def test_group_margin_is_the_grid_maximum():
    """The cone program's margin is at least the best margin on a fine grid, and close to it."""
    game = kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.32)
    cache = GroupCache(game)
    group = frozenset([cache.index[(0, 1)], cache.index[(0, 2)]])
    x, margin = cache.best(group)
    xs = np.linspace(-1.2, 1.2, 1201)
    grid = np.stack(np.meshgrid(xs, xs), -1).reshape(-1, 2)
    m = margins(cache.lanes, grid)[:, sorted(group)].min(axis=1)
    step = xs[1] - xs[0]
    assert margin >= m.max() - 1e-12
    assert margin - m.max() <= step  # margins are 1-Lipschitz, so the grid is within one step


def test_helly_margin_matches_direct_solve():
    game = kpdyn.Game(kpdyn.regular_polygon(5), 1, 0.85)
    cache = GroupCache(game)
    group = frozenset(cache.index[(0, t)] for t in range(1, 5))
    direct = cache.best(group)[1]
    assert cache.margin(group) == pytest.approx(direct, abs=1e-7)


def test_sliver_is_found_exactly():
    """One pursuer just above cos(pi/5): the common region is a sliver a grid would miss."""
    k = math.cos(math.pi / 5) + 1e-4
    game = kpdyn.Game(kpdyn.regular_polygon(5), 1, k)
    f = formation_for_lanes(game, single_anchor_lanes(game, 0))
    assert f is not None and 0 < f.margin < 1e-3
    assert np.all(margins(lane_set(game, single_anchor_lanes(game, 0)), f.positions) > 0)


def _set_partitions(items, m):
    """Every split of `items` into at most `m` non-empty blocks."""
    if not items:
        yield []
        return
    first, rest = items[0], items[1:]
    for split in _set_partitions(rest, m):
        for i in range(len(split)):
            yield split[:i] + [[first] + split[i]] + split[i + 1:]
        if len(split) < m:
            yield [[first]] + split


@pytest.mark.parametrize("n, m, k, side", [(5, 2, 0.33, (0,)), (5, 2, 0.4, (1, 2)), (6, 3, 0.3, (0, 1)),
                                           (6, 2, 0.52, (0,)), (7, 3, 0.3, (2,))])
def test_partition_search_agrees_with_brute_force(n, m, k, side):
    """The backtracking split exists at tau exactly when some set partition into <= m blocks has
    every block's (Helly) margin >= tau, at thresholds around every group margin value."""
    from kpdyn.kinematic.formations import _Partitioner

    game = kpdyn.Game(kpdyn.regular_polygon(n), m, k)
    cache = GroupCache(game)
    lanes = cut_lanes(game, side) if len(side) > 1 else single_anchor_lanes(game, side[0])
    members = sorted(cache.index[(lane.source, lane.target)] for lane in lanes)[:8]
    search = _Partitioner(members, cache)
    def block_margin(block):  # Helly: the least margin over the block's singles, pairs, triples
        return min(cache.margin(frozenset(c)) for size in (1, 2, 3) for c in itertools.combinations(block, size))

    splits = list(_set_partitions(members, m))
    values = sorted({block_margin(b) for split in splits for b in split})
    values = [v for v in values if v > 0]
    assert values
    for tau in values[:: max(1, len(values) // 12)] + [values[-1] * 1.01]:
        for eps in (-1e-9, 0.0, 1e-9):
            t = tau + eps
            exists = any(all(block_margin(b) >= t for b in split) for split in splits)
            found = search.split(m, t, budget=10**6)
            assert (found is not None) == exists, (t, exists)
            if found is not None:
                assert sorted(i for g in found for i in g) == members
                assert all(block_margin(sorted(g)) >= t for g in found) and len(found) <= m


def _recursive_place(search, ok, order, m, tau, budget):
    """The plain recursive search the compiled one replaced: the reference for its groups."""
    n = len(order)
    masks = [sum(1 << int(j) for j in np.flatnonzero(row)) for row in ok]
    rest = [sum(1 << i for i in order[t:]) for t in range(n + 1)]
    groups, allowed, steps = [], [], [0]

    def reaches(i, j, k):
        return search.lower[i, j, k] >= tau or search._triple(i, j, k) >= tau

    def fits(x, g):
        members = groups[g]
        return bool((allowed[g] >> x) & 1) and all(reaches(x, members[a], members[b])
                                                    for a in range(len(members)) for b in range(a + 1, len(members)))

    def place(t):
        if t == n:
            return True
        steps[0] += 1
        if steps[0] > budget:
            return False
        if len(groups) == m:
            room = 0
            for mask in allowed:
                room |= mask
            if rest[t] & ~room:
                return False
        x = order[t]
        for g in range(len(groups)):
            if fits(x, g):
                groups[g].append(x)
                saved = allowed[g]
                allowed[g] &= masks[x]
                if place(t + 1):
                    return True
                groups[g].pop()
                allowed[g] = saved
        if len(groups) < m:
            groups.append([x])
            allowed.append(masks[x])
            if place(t + 1):
                return True
            groups.pop()
            allowed.pop()
        return False

    return groups if place(0) else None


@pytest.mark.parametrize("n, m, k, kind", [(7, 3, 0.2240, "anchor"), (7, 3, 0.26, "cut"), (9, 4, 0.3, "cut"),
                                           (9, 4, 0.24, "leaving"), (8, 2, 0.6, "anchor"), (6, 3, 0.27, "leaving")])
def test_compiled_partition_search_takes_the_recursions_steps(n, m, k, kind):
    """Same groups in the same order, and the same verdict under a step budget, as the recursion,
    at thresholds from far below the best split to above it."""
    from kpdyn.kinematic.formations import _Partitioner, leaving_lanes

    game = kpdyn.Game(kpdyn.regular_polygon(n), m, k)
    cache = GroupCache(game)
    side = (0,) if kind == "anchor" else tuple(range(n // 2))
    lanes = {"anchor": single_anchor_lanes(game, 0), "cut": cut_lanes(game, side),
             "leaving": leaving_lanes(game, side)}[kind]
    members = sorted(cache.index[(lane.source, lane.target)] for lane in lanes)
    search = _Partitioner(members, cache)
    top = float(search.pair.diagonal().max())
    decided = 0
    for tau in np.linspace(cache.tol, top, 9):
        ok = search.pair >= tau
        if not ok.diagonal().all():
            continue
        np.fill_diagonal(ok, False)
        order = search._order(ok, m)
        if order is None:
            continue
        for budget in (50, 100_000):
            expected = _recursive_place(search, ok, order, m, tau, budget)
            assert search._place(ok, order, m, tau, budget) == expected
            decided += expected is not None
    assert decided  # some threshold has a split, so the groups were compared
