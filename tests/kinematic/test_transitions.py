"""Tests for kpdyn.kinematic.transitions (exact bottleneck vs. brute force, greedy baseline)."""
import itertools

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from hypothesis.extra.numpy import arrays
from scipy.spatial.distance import cdist

from kpdyn.kinematic.transitions import (
    bottleneck_assignment,
    bottleneck_transition,
    distance_matrix,
    greedy_assignment,
    greedy_bottleneck,
)

SETTINGS = settings(derandomize=True, max_examples=200, deadline=None)


def _square(elements):
    return st.integers(1, 6).flatmap(lambda m: arrays(float, (m, m), elements=elements))


float_costs = _square(st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False))
int_costs = _square(st.integers(0, 3).map(float))            # many ties
inf_costs = _square(st.sampled_from([0.0, 1.0, 2.0, np.inf]))  # ties and +inf
any_costs = st.one_of(float_costs, int_costs, inf_costs)


def brute(cost):
    """(min over permutations of max cost, min sum among those optimal perms)."""
    m = cost.shape[0]
    perms = np.array(list(itertools.permutations(range(m))))
    picked = cost[np.arange(m), perms]
    mx = picked.max(axis=1)
    best = mx.min()
    return best, picked[mx == best].sum(axis=1).min()


def achieved(cost, perm):
    assert perm.dtype.kind == "i" and perm.shape == (cost.shape[0],)
    assert sorted(perm.tolist()) == list(range(cost.shape[0]))
    return cost[np.arange(cost.shape[0]), perm].max()


@SETTINGS
@given(any_costs)
def test_bottleneck_matches_brute_force(cost):
    perm, value = bottleneck_assignment(cost)
    assert isinstance(value, float)
    assert value == brute(cost)[0]
    assert achieved(cost, perm) == value


@SETTINGS
@given(st.one_of(int_costs, inf_costs))
def test_tie_break_minimises_sum(cost):
    perm, value = bottleneck_assignment(cost)
    if np.isfinite(value):
        assert cost[np.arange(cost.shape[0]), perm].sum() == brute(cost)[1]


@SETTINGS
@given(any_costs)
def test_greedy_never_better_than_exact(cost):
    perm, value = greedy_bottleneck(cost)
    assert achieved(cost, perm) == value
    assert value >= bottleneck_assignment(cost)[1]


@SETTINGS
@given(any_costs, st.sampled_from([0.0, 1.0, 2.0, 1e3, np.inf]))
def test_greedy_assignment_respects_threshold(cost, threshold):
    perm = greedy_assignment(cost, threshold)
    if perm is not None:
        assert achieved(cost, perm) <= threshold


def test_greedy_strictly_worse_instance():
    # At threshold 1 every row has two candidates; greedy gives row 0 its
    # nearest column 1, after which rows 1 and 2 both only have column 2.
    cost = np.array([[1.0, 0.0, 3.0], [2.0, 1.0, 1.0], [4.0, 0.0, 1.0]])
    perm, value = bottleneck_assignment(cost)
    assert value == 1.0 and perm.tolist() == [0, 2, 1]
    assert greedy_assignment(cost, 1.0) is None
    gperm, gvalue = greedy_bottleneck(cost)
    assert gvalue == 2.0 > value
    assert achieved(cost, gperm) == 2.0


def test_greedy_strictly_worse_seeded_search():
    rng = np.random.default_rng(0)
    for _ in range(2000):
        pts = rng.random((4, 2)), rng.random((4, 2))
        d = distance_matrix(*pts)
        if greedy_bottleneck(d)[1] > bottleneck_transition(*pts)[1] + 1e-12:
            return
    pytest.fail("no geometric instance with greedy strictly worse found")


@SETTINGS
@given(st.integers(1, 6).flatmap(lambda m: st.permutations(range(m))), st.integers(0, 2**32 - 1))
def test_transition_to_permuted_self(p, seed):
    p = np.array(p)
    x = np.random.default_rng(seed).uniform(-10.0, 10.0, (p.size, 2))
    perm, value = bottleneck_transition(x, x[p])
    assert value == 0.0
    assert np.array_equal(perm, np.argsort(p))   # pursuer i goes to target j with p[j] == i


def test_distance_matrix_matches_cdist():
    rng = np.random.default_rng(1)
    x, y = rng.normal(size=(5, 2)), rng.normal(size=(5, 2))
    np.testing.assert_allclose(distance_matrix(x, y), cdist(x, y), rtol=1e-12, atol=0)


def test_empty():
    for fn in (bottleneck_assignment, greedy_bottleneck):
        perm, value = fn(np.zeros((0, 0)))
        assert perm.shape == (0,) and perm.dtype.kind == "i" and value == 0.0
    assert greedy_assignment(np.zeros((0, 0)), 1.0).shape == (0,)
    assert distance_matrix(np.zeros((0, 2)), np.zeros((0, 2))).shape == (0, 0)
    perm, value = bottleneck_transition(np.zeros((0, 2)), np.zeros((0, 2)))
    assert perm.shape == (0,) and value == 0.0


def test_inf_handling():
    inf = np.inf
    for cost in ([[1.0, 2.0], [inf, inf]],            # all-inf row
                 [[1.0, inf, inf], [2.0, inf, inf], [0.0, 1.0, 1.0]],  # Hall violation
                 [[inf]]):
        cost = np.array(cost)
        for fn in (bottleneck_assignment, greedy_bottleneck):
            perm, value = fn(cost)
            assert value == inf
            achieved(cost, perm)
    perm, value = bottleneck_assignment(np.array([[inf, 5.0], [1.0, inf]]))
    assert perm.tolist() == [1, 0] and value == 5.0
    assert greedy_assignment(np.array([[1.0, 2.0], [inf, inf]]), 10.0) is None


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: bottleneck_assignment(np.zeros((2, 3))), r"cost .*shape \(2, 3\)"),
        (lambda: bottleneck_assignment(np.zeros(3)), r"cost .*shape \(3,\)"),
        (lambda: bottleneck_assignment(np.array([[0.0, np.nan], [1.0, 1.0]])), "cost .*NaN"),
        (lambda: bottleneck_assignment(np.array([[-np.inf]])), "cost .*-inf"),
        (lambda: greedy_bottleneck(np.zeros((3, 2))), r"cost .*shape \(3, 2\)"),
        (lambda: greedy_assignment(np.zeros((1, 2)), 1.0), r"cost .*shape \(1, 2\)"),
        (lambda: greedy_assignment(np.zeros((2, 2)), np.nan), "threshold .*NaN"),
        (lambda: distance_matrix(np.zeros((3, 3)), np.zeros((3, 3))), r"starts .*shape \(3, 3\)"),
        (lambda: distance_matrix(np.zeros((3, 2)), np.zeros(2)), r"targets .*shape \(2,\)"),
        (lambda: distance_matrix(np.zeros((3, 2)), np.zeros((2, 2))), r"targets .*shape \(2, 2\)"),
        (lambda: distance_matrix(np.array([[0.0, np.nan]]), np.zeros((1, 2))), "starts .*NaN"),
        (lambda: bottleneck_transition(np.zeros((2, 2)), np.zeros((2, 3))),
         r"targets .*shape \(2, 3\)"),
    ],
)
def test_validation_errors(call, match):
    with pytest.raises(ValueError, match=match):
        call()


@settings(derandomize=True, max_examples=100, deadline=None)
@given(st.integers(1, 7), st.integers(0, 10_000))
def test_kernel_agrees_with_checked_transition(m, seed):
    from kpdyn.kinematic.transitions import bottleneck_kernel

    rng = np.random.default_rng(seed)
    a, b = rng.uniform(-1, 1, (m, 2)), rng.uniform(-1, 1, (m, 2))
    perm, value = bottleneck_kernel(a, b)
    assert value == pytest.approx(bottleneck_transition(a, b)[1], abs=1e-15)
    assert sorted(perm) == list(range(m))


def test_vectorised_bottleneck_values_match_the_kernel():
    from kpdyn.kinematic.transitions import bottleneck_kernel, bottleneck_values

    rng = np.random.default_rng(5)
    for m in (1, 2, 3, 5, 6):
        x = rng.uniform(-1, 1, (m, 2))
        targets = rng.uniform(-1, 1, (7, m, 2))
        expected = [bottleneck_kernel(x, t)[1] for t in targets]
        assert np.array_equal(bottleneck_values(x, targets), expected)  # the same entries compared: bit-equal


def _pairs(seed, grid, count, m):
    """`count` pairs of `(m, 2)` configurations: uniform, or on a 3 x 3 grid (many ties)."""
    rng = np.random.default_rng(seed)
    shape = (count, m, 2)
    draw = (lambda: rng.integers(0, 3, shape).astype(float)) if grid else (lambda: rng.uniform(-1, 1, shape))
    return draw(), draw()


@settings(derandomize=True, max_examples=60, deadline=None)
@given(st.integers(1, 7), st.integers(0, 10_000), st.booleans())
def test_batched_bottleneck_matches_the_kernel_pair_by_pair(m, seed, grid):
    """Same permutation and value as the kernel, ties included (grid points make many ties)."""
    from kpdyn.kinematic.transitions import bottleneck_batch, bottleneck_kernel

    starts, targets = _pairs(seed, grid, 9, m)
    perms, values = bottleneck_batch(starts, targets)
    for a, b, p, v in zip(starts, targets, perms, values):
        kp, kv = bottleneck_kernel(a, b)
        assert v == kv
        if m <= 5:  # the enumeration's tie rule; beyond it any optimal assignment will do
            assert list(p) == list(kp)
        assert np.hypot(*(a - b[p]).T).max() == pytest.approx(kv, abs=1e-15)


@settings(derandomize=True, max_examples=40, deadline=None)
@given(st.integers(6, 8), st.integers(0, 10_000), st.booleans())
def test_subset_programme_equals_every_permutation(m, seed, grid):
    """Past 5 pursuers: the least bottleneck over all m! permutations, and among those the least sum."""
    from kpdyn.kinematic._assignment_kernels import bottleneck_batch_dp, bottleneck_values_dp

    starts, targets = _pairs(seed, grid, 3, m)
    perms, values = bottleneck_batch_dp(starts, targets)
    for a, b, p, v in zip(starts, targets, perms, values):
        c = np.hypot(*(a[:, None, :] - b[None, :, :]).transpose(2, 0, 1))  # as the solver measures
        table = np.array(list(itertools.permutations(range(m))))
        picked = c[np.arange(m), table]
        worst = picked.max(axis=1)
        assert v == worst.min()
        assert sorted(p) == list(range(m))
        assert c[np.arange(m), p].max() == v
        assert c[np.arange(m), p].sum() == pytest.approx(picked[worst == v].sum(axis=1).min(), abs=1e-12)
        assert bottleneck_values_dp(a, b[None])[0] == v
