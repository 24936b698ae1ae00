import math

import numpy as np
import pytest
from hypothesis import given, strategies as st

import kpdyn
from kpdyn.dynamic.limits import Limits
from kpdyn.dynamic.moves import plan_transition, transition_time
from kpdyn.dynamic.profiles import (reach_distance, rest_to_rest_distance, rest_to_rest_time, stopping_distance,
                                    stopping_time)


def test_hand_derived_values():
    lim = Limits(2.0)  # v = 1: switch to coasting at d = v^2/a = 0.5, tau = v/a = 0.5
    assert rest_to_rest_time(0.1, 1.0, lim) == pytest.approx(2 * math.sqrt(0.05), rel=1e-15)
    assert rest_to_rest_time(3.0, 1.0, lim) == pytest.approx(3.5, rel=1e-15)
    assert rest_to_rest_time(0.5, 1.0, lim) == pytest.approx(1.0, rel=1e-15)  # both branches meet
    assert reach_distance(0.2, 1.0, lim) == pytest.approx(0.04, rel=1e-15)
    assert reach_distance(2.0, 1.0, lim) == pytest.approx(1.75, rel=1e-15)
    assert rest_to_rest_distance(3.5, 1.0, lim) == pytest.approx(3.0, rel=1e-15)
    assert stopping_time(1.0, lim) == 0.5 and stopping_distance(1.0, lim) == 0.25


@given(st.floats(1e-6, 50.0), st.floats(0.05, 3.0), st.floats(0.05, 100.0))
def test_rest_to_rest_distance_inverts_the_time(d, v, a):
    lim = Limits(a)
    t = rest_to_rest_time(d, v, lim)
    assert rest_to_rest_distance(t, v, lim) == pytest.approx(d, rel=1e-12)
    # from rest one gets at least as far with a free final velocity as with a stop
    assert reach_distance(t, v, lim) >= d * (1 - 1e-12)


def test_vectorised_over_arrays():
    d = np.linspace(0.0, 5.0, 11).reshape(11, 1)
    t = rest_to_rest_time(d, 1.0, Limits(3.0))
    assert t.shape == (11, 1) and np.all(np.diff(t[:, 0]) > 0)


@given(st.floats(1e-3, 20.0), st.floats(0.1, 2.0), st.floats(0.2, 50.0))
def test_ruckig_straight_rest_to_rest_equals_closed_form(d, v, a):
    game = kpdyn.Game(kpdyn.regular_polygon(4), 1, v)
    lim = Limits(a)
    start, target = np.array([[0.3, -0.2]]), np.array([[0.3 + 0.6 * d, -0.2 + 0.8 * d]])
    closed = float(rest_to_rest_time(d, v, lim))
    assert transition_time(start, target, game, lim) == pytest.approx(closed, rel=1e-9)
    tr = plan_transition(start, target, game, lim, samples=11)
    assert tr.success and tr.duration == pytest.approx(closed, rel=1e-9)


@given(st.floats(1e-3, 20.0), st.floats(0.1, 2.0), st.floats(0.2, 50.0), st.floats(0.5, 500.0))
def test_a_jerk_bound_never_makes_a_move_shorter(d, v, a, j):
    free, jerk = Limits(a), Limits(a, max_jerk=j)
    assert rest_to_rest_time(d, v, jerk) >= rest_to_rest_time(d, v, free) * (1 - 1e-12)
    assert reach_distance(1.0, v, jerk) <= reach_distance(1.0, v, free) * (1 + 1e-12)
    assert stopping_time(v, jerk) >= stopping_time(v, free) * (1 - 1e-12)


@pytest.mark.parametrize("kwargs, field", [
    ({"max_acceleration": 0.0}, "max_acceleration"), ({"max_acceleration": -1.0}, "max_acceleration"),
    ({"max_acceleration": float("nan")}, "max_acceleration"), ({"max_acceleration": float("inf")}, "max_acceleration"),
    ({"max_acceleration": 1.0, "max_jerk": 0.0}, "max_jerk"), ({"max_acceleration": 1.0, "max_jerk": -2.0}, "max_jerk"),
    ({"max_acceleration": 1.0, "norm": "l1"}, "norm"), ({"max_acceleration": "fast"}, "max_acceleration")])
def test_bad_limits_name_the_field(kwargs, field):
    with pytest.raises(ValueError, match=field):
        Limits(**kwargs)


def test_bad_profile_input_names_the_field():
    with pytest.raises(ValueError, match="distance"):
        rest_to_rest_time(-1.0, 1.0, Limits(1.0))
    with pytest.raises(ValueError, match="speed"):
        rest_to_rest_time(1.0, 0.0, Limits(1.0))
    with pytest.raises(ValueError, match="time"):
        reach_distance([1.0, float("nan")], 1.0, Limits(1.0))
    with pytest.raises(ValueError, match="limits"):
        rest_to_rest_time(1.0, 1.0, 2.0)
