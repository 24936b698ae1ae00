"""The synthesis's compiled kernels against brute force: which pool nodes answer a start node,
and which answer keeps answering furthest along a move."""

import itertools

import numpy as np
import pytest

import kpdyn
from kpdyn.kinematic._synthesis_kernels import answering_pairs, best_answers
from kpdyn.kinematic.synthesis import ENUMERATED, SynthesisNode, _Synthesiser


def _synthesiser(m, starts, pool_positions, reach):
    """A synthesiser whose nodes are `starts` then the pool, with a hand-made pool of all the latter."""
    game = kpdyn.Game(kpdyn.regular_polygon(max(m + 2, 5)), m, 0.3)
    syn = _Synthesiser(game, [np.zeros((m, 2))], tol=1e-9, max_rounds=1, assignment=None, fan_out=1)
    for x in list(starts) + list(pool_positions):
        syn.add(SynthesisNode(0, np.asarray(x, float), 1))
    directions = np.array([[np.cos(a), np.sin(a)] for a in np.pi * np.arange(4) / 4]).T
    z = np.asarray(pool_positions, float)
    pool = (z, np.asarray(reach, float), np.arange(len(starts), len(starts) + len(z)),
            np.sort(z @ directions, axis=1), np.zeros(len(z), dtype=int))
    return syn, pool


def _brute(y, z, reach, m):
    """Every (pool index, permutation) with each pursuer within reach of its point."""
    out = set()
    for j in range(len(z)):
        for p in itertools.permutations(range(m)):
            if all(np.hypot(*(y[i] - z[j][p[i]])) <= reach[j] for i in range(m)):
                out.add((j, p))
    return out


@pytest.mark.parametrize("m", [1, 3, 4])
def test_answering_nodes_are_exactly_the_brute_force_ones(m):
    rng = np.random.default_rng(m)
    starts = rng.uniform(-1, 1, (6, m, 2))
    pool = starts[rng.integers(0, 6, 300)] + rng.normal(0, 0.25, (300, m, 2))  # many near a start
    reach = rng.uniform(0.2, 0.6, 300)
    syn, pool_data = _synthesiser(m, starts, pool, reach)
    found = syn._answerers([0, 1, 2, 3, 4, 5, 3], pool_data)
    assert len(found) == 7 and np.array_equal(found[3][0], found[6][0])  # a repeated start: the same
    total = 0
    for b, (ni, pi) in enumerate(found[:6]):
        got = {(int(j), tuple(int(k) for k in syn.perms[p])) for j, p in zip(ni, pi)}
        assert got == _brute(starts[b], pool, reach, m)
        assert list(ni) == sorted(ni)  # in pool order
        total += len(got)
    assert 0 < total < 6 * 300 * len(syn.perms)  # the test can tell


def test_a_grown_pool_is_searched_in_its_new_part_only_and_gives_the_fresh_answer():
    m, rng = 2, np.random.default_rng(7)
    starts = rng.uniform(-1, 1, (3, m, 2))
    pool = starts[rng.integers(0, 3, 200)] + rng.normal(0, 0.3, (200, m, 2))
    reach = np.full(200, 0.4)
    syn, full = _synthesiser(m, starts, pool, reach)
    prefix = tuple(part[:120] for part in full)
    syn._answerers([0, 1], prefix)
    grown = syn._answerers([0, 1, 2], full)
    fresh, _ = _synthesiser(m, starts, pool, reach)
    again = fresh._answerers([0, 1, 2], full)
    for (a, p), (b, q) in zip(grown, again):
        assert np.array_equal(a, b) and np.array_equal(p, q)


def test_many_pursuers_get_the_bottleneck_permutation_of_each_answering_node():
    m = ENUMERATED + 1
    rng = np.random.default_rng(11)
    starts = rng.uniform(-1, 1, (2, m, 2))
    pool = starts[rng.integers(0, 2, 40)][:, rng.permutation(m)] + rng.normal(0, 0.08, (40, m, 2))
    reach = np.full(40, 0.22)
    syn, pool_data = _synthesiser(m, starts, pool, reach)
    perms = np.array(list(itertools.permutations(range(m))))
    for b, (ni, pi) in enumerate(syn._answerers([0, 1], pool_data)):
        cost = np.hypot(*np.moveaxis(starts[b][None, :, None, :] - pool[:, None, :, :], -1, 0))  # (N, m, m)
        best = cost[:, np.arange(m), perms].max(axis=2).min(axis=1)
        assert set(ni.tolist()) == set(np.flatnonzero(best <= reach).tolist())
        for j, p in zip(ni, pi):
            assert cost[j, np.arange(m), syn.perms[p]].max() == best[j]
    assert 0 < sum(len(ni) for ni, _ in syn._answerers([0, 1], pool_data))


def _reference_steps(bi, ni, pi, y, d, z, perms, reach, lane_of, need, B, L):
    """The exit step of every answer, the best per (search, lane), written the plain way."""
    steps, best = np.full((B, L), -np.inf), np.full((B, L), -1)
    for f in range(len(bi)):
        b, j = bi[f], ni[f]
        if not need[b, lane_of[j]]:
            continue
        exits = []
        for i in range(y.shape[1]):
            e, v = y[b, i] - z[j, perms[pi[f], i]], d[b, i]
            a, b2, c = v @ v, 2 * e @ v, e @ e - reach[j] ** 2
            if a > 0:
                exits.append((-b2 + np.sqrt(max(b2 * b2 - 4 * a * c, 0.0))) / (2 * a))
        value = min(exits, default=np.inf)
        if best[b, lane_of[j]] < 0 or value > steps[b, lane_of[j]]:
            steps[b, lane_of[j]], best[b, lane_of[j]] = value, f
    return steps, best


def test_best_answers_match_the_plain_computation_and_stay_in_reach_up_to_the_step():
    rng = np.random.default_rng(5)
    m, B, N, L, F = 3, 8, 50, 4, 600
    y, d = rng.uniform(-1, 1, (B, m, 2)), rng.normal(0, 0.5, (B, m, 2))
    d[0, 1] = 0.0  # a pursuer that holds still never leaves its reach
    z = rng.uniform(-1, 1, (N, m, 2))
    perms = np.array(list(itertools.permutations(range(m))))
    bi, ni, pi = np.sort(rng.integers(0, B, F)), rng.integers(0, N, F), rng.integers(0, len(perms), F)
    # answers start within reach, as `_answerers` guarantees
    start = np.hypot(*np.moveaxis(y[bi] - z[ni[:, None], perms[pi]], -1, 0)).max(axis=1)
    reach = np.zeros(N)
    np.maximum.at(reach, ni, start + 0.05)
    lane_of, need = rng.integers(0, L, N), rng.random((B, L)) < 0.8
    steps, best = np.full((B, L), -np.inf), np.full((B, L), -1, dtype=np.int64)
    best_answers(bi, ni, pi, y, d, z, perms, reach, lane_of, need, steps, best)
    ref_steps, ref_best = _reference_steps(bi, ni, pi, y, d, z, perms, reach, lane_of, need, B, L)
    assert np.array_equal(best, ref_best)
    np.testing.assert_allclose(steps, ref_steps, rtol=1e-12)  # the same formula; only rounding may differ
    for b, lane in zip(*np.nonzero(best >= 0)):
        f, lam = best[b, lane], min(steps[b, lane], 10.0)
        moved = y[b] + lam * d[b] - z[ni[f], perms[pi[f]]]
        assert np.hypot(*moved.T).max() <= reach[ni[f]] * (1 + 1e-9)  # still answered at the step
        beyond = y[b] + (lam + 1e-3) * d[b] - z[ni[f], perms[pi[f]]]
        assert steps[b, lane] > 10.0 or np.hypot(*beyond.T).max() > reach[ni[f]]  # and not beyond it
    assert (best >= 0).sum() > B  # the test can tell


def test_an_empty_pool_answers_nothing():
    syn, pool = _synthesiser(2, np.zeros((1, 2, 2)), np.zeros((0, 2, 2)), np.zeros(0))
    ((ni, pi),) = syn._answerers([0], pool)
    assert len(ni) == len(pi) == 0


@pytest.mark.parametrize("exact", [True, False])
def test_small_output_chunks_resume_where_they_stopped(exact):
    rng = np.random.default_rng(2)
    m = 3
    y, z = rng.uniform(-1, 1, (5, m, 2)), rng.uniform(-1, 1, (80, m, 2))
    directions = np.array([[np.cos(a), np.sin(a)] for a in np.pi * np.arange(4) / 4]).T
    ys = np.sort(y @ directions, axis=1).reshape(5, -1)
    zs = np.ascontiguousarray(np.sort(z @ directions, axis=1).reshape(80, -1))
    upto, reach = np.array([0, 10, 79, 80, 3]), np.full(80, 1.2)
    whole = answering_pairs(ys, upto, zs, reach, y, z, exact)
    pieces = answering_pairs(ys, upto, zs, reach, y, z, exact, chunk=1)  # room for one pair at a time
    assert all(np.array_equal(a, b) for a, b in zip(whole, pieces))
    assert len(whole[0]) > 20 and set(np.unique(whole[0])) <= {0, 1, 2, 4}  # upto 80: nothing new
