import numpy as np
import pytest
from hypothesis import example, given, strategies as st

import kpdyn
from kpdyn.dynamic.limits import Limits
from kpdyn.dynamic.moves import plan_transition, transition_time
from kpdyn.dynamic.profiles import rest_to_rest_time

GAME = kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.5)
X0 = np.array([[0.0, 0.0], [0.5, 0.2]])
X1 = np.array([[1.0, 0.3], [-0.4, 0.1]])


def test_rest_to_rest_is_the_slowest_pursuers_closed_form():
    lim = Limits(2.0)
    expected = rest_to_rest_time(np.hypot(*(X1 - X0).T), 0.5, lim).max()
    tr = plan_transition(X0, X1, GAME, lim)
    assert tr.success and tr.duration == pytest.approx(expected, rel=1e-12)
    assert np.allclose(tr.positions[-1], X1, atol=1e-12) and np.allclose(tr.positions[0], X0)
    assert np.hypot(*tr.velocities.reshape(-1, 2).T).max() <= 0.5 * (1 + 1e-9)
    pos, vel = tr.at_time(0.5 * tr.duration)  # exact evaluator: inside the segment, moving
    assert np.all(np.hypot(*vel.T) > 0)


@given(st.lists(st.floats(-0.35, 0.35), min_size=4, max_size=4), st.floats(0.3, 20.0))
@example([0.0, 0.0, 0.0, 0.25], 1.0)  # one pursuer at rest: its straight line, not the box
def test_moving_start_inner_time_is_bracketed_and_feasible(w, a):
    lim = Limits(a)
    w = np.array(w).reshape(2, 2)
    lower = transition_time(X0, X1, GAME, lim, start_velocities=w, bound="lower")
    upper = transition_time(X0, X1, GAME, lim, start_velocities=w)
    assert lower <= upper * (1 + 1e-12)
    tr = plan_transition(X0, X1, GAME, lim, start_velocities=w, samples=101)
    assert tr.success, tr.message
    assert tr.duration == pytest.approx(upper, rel=1e-12)
    # the inner model respects the Euclidean bounds (re-checked here on the samples)
    assert np.hypot(*tr.velocities.reshape(-1, 2).T).max() <= 0.5 * (1 + 1e-9)
    assert np.hypot(*tr.accelerations.reshape(-1, 2).T).max() <= a * (1 + 1e-9)
    # a straight rest-to-rest move is a lower bound for no start state except rest; with the
    # velocity the proven lower bound is the outer (unscaled box) model's time
    assert np.allclose(tr.velocities[0], w)


def test_reused_ruckig_input_keeps_no_bounds_between_calls():
    # transition_time sets the reused input's bounds only when they change: interleaving two
    # limits must give each call its own fresh-plan time
    w = np.array([[0.2, -0.1], [0.0, 0.3]])
    fresh = {a: plan_transition(X0, X1, GAME, Limits(a), start_velocities=w).duration for a in (0.7, 4.0)}
    for a in (0.7, 4.0, 0.7, 4.0):
        assert transition_time(X0, X1, GAME, Limits(a), start_velocities=w) == pytest.approx(fresh[a], rel=1e-12)
    assert fresh[0.7] > fresh[4.0]


def test_fixed_duration():
    lim = Limits(2.0)
    short = plan_transition(X0, X1, GAME, lim, duration=1.0)
    assert not short.success and "shorter" in short.message
    long = plan_transition(X0, X1, GAME, lim, duration=5.0)
    assert long.success and long.duration == 5.0 and np.allclose(long.positions[-1], X1)


def test_box_norm_is_per_axis_and_not_slower_than_euclidean():
    box = transition_time(X0, X1, GAME, Limits(2.0, norm="box"))
    euclid = transition_time(X0, X1, GAME, Limits(2.0))
    assert box <= euclid * (1 + 1e-12)


def test_bad_input_names_the_field():
    lim = Limits(1.0)
    with pytest.raises(ValueError, match="starts"):
        plan_transition(np.zeros((3, 2)), X1, GAME, lim)
    with pytest.raises(ValueError, match="targets"):
        plan_transition(X0, [[0, 0], [np.nan, 1]], GAME, lim)
    with pytest.raises(ValueError, match="start_velocities"):
        plan_transition(X0, X1, GAME, lim, start_velocities=[[1.0, 0.0], [0.0, 0.0]])
    with pytest.raises(ValueError, match="duration"):
        plan_transition(X0, X1, GAME, lim, duration=-1.0)
    with pytest.raises(ValueError, match="method"):
        plan_transition(X0, X1, GAME, lim, method="magic")
    with pytest.raises(ValueError, match="collocation"):
        plan_transition(X0, X1, GAME, lim, separation=0.1)


def test_collocation_lies_between_the_box_models_from_a_moving_start():
    """Euclidean collocation: never faster than the outer (unscaled box) time, a proven lower
    bound; never slower than the inner Ruckig plan by more than the discretisation allowance
    N/(N-1) (40 intervals) that bounds it for rest-to-rest moves (tests/dynamic/test_collocation.py)."""
    rng = np.random.default_rng(1)
    N = 40
    for _ in range(12):
        x0, x1 = rng.uniform(-1, 1, (2, 2)), rng.uniform(-1, 1, (2, 2))
        w, lim = rng.uniform(-0.35, 0.35, (2, 2)), Limits(float(rng.uniform(0.5, 20.0)))
        upper = transition_time(x0, x1, GAME, lim, start_velocities=w)
        lower = transition_time(x0, x1, GAME, lim, start_velocities=w, bound="lower")
        tr = plan_transition(x0, x1, GAME, lim, start_velocities=w, method="collocation")
        assert tr.success, tr.message
        assert lower - 1e-6 <= tr.duration <= upper * N / (N - 1) + 1e-6
        assert transition_time(x0, x1, GAME, lim, start_velocities=w, method="collocation") == pytest.approx(
            tr.duration, rel=1e-6)
