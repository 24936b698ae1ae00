import numpy as np
import pytest
from hypothesis import given, strategies as st

import kpdyn
from kpdyn.dynamic.checker import inside_inner
from kpdyn.dynamic.interception import inner_lanes, lane_margin_from_rest, moving_lane_margins
from kpdyn.dynamic.limits import Limits
from kpdyn.kinematic.regions import lane_margin, margins


def brute_from_rest(game, a, lane, points, samples=20001):
    """max over sampled ball times of r + D(tau) - |x - b(tau)|: an independent oracle."""
    p = game.layout.anchors
    T = game.pass_time(lane.source, lane.target)
    tau = np.linspace(0.0, T, samples)
    e = (p[lane.target] - p[lane.source]) / (T * game.evader_speed)
    b = p[lane.source] + (game.evader_speed * tau)[:, None] * e
    v = game.pursuer_speed
    D = np.where(tau <= v / a, 0.5 * a * tau ** 2, v * tau - 0.5 * v * v / a)
    dist = np.linalg.norm(points[:, None, :] - b[None], axis=-1)
    return (game.capture_radius + D[None] - dist).max(axis=1), T / (samples - 1)


@given(st.floats(0.1, 0.95), st.floats(0.0, 0.1), st.floats(0.2, 50.0), st.integers(3, 6))
def test_margin_from_rest_matches_sampled_maximum(k, r, a, n):
    game = kpdyn.Game(kpdyn.regular_polygon(n), 1, k, capture_radius=r)
    lane = game.layout.lanes[1]
    pts = np.random.default_rng(n).uniform(-1.3, 1.3, (80, 2))
    tol = 1e-9
    exact = lane_margin_from_rest(game, Limits(a), lane, pts, tol=tol)
    sampled, h = brute_from_rest(game, a, lane, pts)
    # the result is attained (>= nothing it should not be) and within tol of the maximum; the
    # sampled maximum misses by at most (v + v_e) h / 2 (Lipschitz constant in tau)
    assert np.all(exact >= sampled - tol - 1e-12)
    assert np.all(exact <= sampled + (k + 1.0) * h / 2 + 1e-12)


@given(st.floats(0.1, 0.95), st.floats(0.0, 0.1), st.floats(0.5, 1e4))
def test_kinematic_region_sandwiches_the_dynamic_one(k, r, a):
    """D(tau) <= v tau <= D(tau) + v^2/(2a), so the margins differ by at most v^2/(2a)."""
    game = kpdyn.Game(kpdyn.regular_polygon(5), 1, k, capture_radius=r)
    lane = game.layout.lanes[3]
    pts = np.random.default_rng(7).uniform(-1.3, 1.3, (80, 2))
    dyn = lane_margin_from_rest(game, Limits(a), lane, pts)
    kin = lane_margin(game, lane, pts)
    assert np.all(kin >= dyn - 1e-9)
    assert np.all(kin - dyn <= k * k / (2 * a) + 1e-9)


@given(st.floats(0.1, 0.95), st.floats(0.0, 0.1), st.floats(0.5, 200.0), st.floats(0.0, 0.5))
def test_inner_lanes_are_inside_the_exact_region(k, r, a, delay):
    game = kpdyn.Game(kpdyn.regular_polygon(5), 1, k, capture_radius=r)
    lim = Limits(a)
    inner = inner_lanes(game, lim, delay=delay)
    pts = np.random.default_rng(3).uniform(-1.3, 1.3, (60, 2))
    got = margins(inner, pts)  # (P, L)
    for i, lane in enumerate(game.layout.lanes[:4]):
        exact = lane_margin_from_rest(game, lim, lane, pts)
        assert np.all(got[:, i] <= exact + 1e-9)
        # the checker's time-domain test is an independent path to the same region
        for q, g in zip(pts, got[:, i]):
            if abs(g) > 1e-7:
                assert inside_inner(game, lim, lane.source, lane.target, q, delay, 0.0) == (g > 0)


def test_moving_margins_bracket_and_reduce_to_rest():
    game = kpdyn.Game(kpdyn.regular_polygon(5), 1, 0.4, capture_radius=0.02)
    lim, lane = Limits(3.0), game.layout.lanes[0]
    rng = np.random.default_rng(0)
    pts = rng.uniform(-1.2, 1.2, (300, 2))
    rest = lane_margin_from_rest(game, lim, lane, pts)
    inner, outer = moving_lane_margins(game, lim, lane, pts, np.zeros_like(pts))
    assert np.allclose(inner, rest, atol=1e-12) and np.all(outer >= rest - 1e-9)
    w = rng.uniform(-0.28, 0.28, pts.shape)
    inner, outer = moving_lane_margins(game, lim, lane, pts, w)
    assert np.all(inner <= outer + 1e-9)
    assert np.any(inner > 0) and np.any(outer < 0)


def test_a_jerk_bound_only_shrinks_the_margin():
    game = kpdyn.Game(kpdyn.regular_polygon(5), 1, 0.4, capture_radius=0.05)
    lane = game.layout.lanes[0]
    pts = np.random.default_rng(3).uniform(-1, 1, (200, 2))
    free = lane_margin_from_rest(game, Limits(1.0), lane, pts)
    for j in (3.0, 30.0, 3e4):
        jerk = lane_margin_from_rest(game, Limits(1.0, max_jerk=j), lane, pts)
        assert np.all(jerk <= free + 1e-9)
    assert np.allclose(lane_margin_from_rest(game, Limits(1.0, max_jerk=1e7), lane, pts), free, atol=1e-5)


def test_bad_input():
    game = kpdyn.Game(kpdyn.regular_polygon(5), 1, 0.4)
    lane = game.layout.lanes[0]
    with pytest.raises(ValueError, match="max_jerk"):  # its brake-then-go model has no jerk
        moving_lane_margins(game, Limits(1.0, max_jerk=3.0), lane, [[0, 0]], [[0.1, 0.0]])
    with pytest.raises(ValueError, match="points"):
        lane_margin_from_rest(game, Limits(1.0), lane, [0, 0, 0])
    with pytest.raises(ValueError, match="velocities"):
        moving_lane_margins(game, Limits(1.0), lane, [[0, 0]], [[1.0, 0.0]])
