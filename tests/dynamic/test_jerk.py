"""Jerk-limited verdicts: the motion models, the checker's own formulas, Ruckig, and monotonicity."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import kpdyn
from kpdyn.dynamic import Limits, check_strategy, solve
from kpdyn.dynamic.checker import _reach, creep_brake, move_time
from kpdyn.dynamic.motion_models import DoubleIntegrator, JerkLimited, model_for
from kpdyn.dynamic.profiles import reach_distance, rest_to_rest_distance, rest_to_rest_time, stopping_time

SQUARE = kpdyn.Game(kpdyn.regular_polygon(4), 1, 1.3, capture_radius=0.05)


@settings(max_examples=30, deadline=None)
@given(st.floats(0.2, 3.0), st.floats(0.5, 10.0), st.floats(0.3, 300.0))
def test_closed_forms_match_ruckig(v, a, jerk_ratio):
    """Three computations of the jerk-limited profiles: the synthesis's closed forms, the checker's
    own, and Ruckig's exact 1-DoF trajectories (`profiles`). Tolerance: Ruckig's 1e-9 precision."""
    j = jerk_ratio * a
    lim, model = Limits(a, j), JerkLimited(v, a, j)
    d = np.array([1e-4, 0.01, 0.3, 1.0, 4.0])
    t = np.array([0.0, 0.02, 0.4, 1.5, 5.0])
    ruckig_time = rest_to_rest_time(d, v, lim)
    assert np.allclose(model.rest_to_rest_time(d), ruckig_time, rtol=1e-9, atol=1e-9)
    assert np.allclose([move_time(x, v, a, j) for x in d], ruckig_time, rtol=1e-9, atol=1e-9)
    ruckig_reach = reach_distance(t, v, lim)
    assert np.allclose(model.reach(t), ruckig_reach, rtol=1e-9, atol=1e-9)
    assert np.allclose(_reach(t, v, a, j), ruckig_reach, rtol=1e-9, atol=1e-9)
    T = np.array([0.05, 0.8, 3.0])
    assert np.allclose(model.rest_to_rest_distance(T), rest_to_rest_distance(T, v, lim), rtol=1e-9, atol=1e-9)
    # the reach is convex and linear after the ramp, as the inner regions assume
    tt = np.linspace(0, model.ramp_time * 1.5 + 0.1, 400)
    assert np.all(np.diff(model.reach(tt), 2) >= -1e-12)
    assert model.ramp_distance == pytest.approx(float(reach_distance(model.ramp_time, v, lim)), abs=1e-9)


@settings(max_examples=20, deadline=None)
@given(st.floats(0.2, 3.0), st.floats(0.5, 10.0), st.floats(0.3, 300.0), st.floats(1e-3, 4.0))
def test_peak_speeds_match_ruckig_moves(v, a, jerk_ratio, d):
    """The peak speed of each model's rest-to-rest move is the top of Ruckig's time-optimal
    profile (sampled at 4001 times: tolerance the speed change over one sample, plus 1e-9)."""
    from ruckig import InputParameter, Result, Ruckig, Trajectory

    for model, jerk in ((DoubleIntegrator(v, a), math.inf), (JerkLimited(v, a, jerk_ratio * a), jerk_ratio * a)):
        inp = InputParameter(1)
        inp.current_position, inp.target_position = [0.0], [d]
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = [v], [a], [jerk]
        tr = Trajectory(1)
        assert Ruckig(1).calculate(inp, tr) in (Result.Working, Result.Finished)
        times = np.linspace(0.0, tr.duration, 4001)
        top = max(tr.at_time(float(t))[1][0] for t in times)
        step = a * tr.duration / 4000
        assert top - step - 1e-9 <= model.peak_speed(d) <= top + step + 1e-9
    assert JerkLimited(v, a, jerk_ratio * a).peak_speed(d) <= DoubleIntegrator(v, a).peak_speed(d) + 1e-12


def test_double_integrator_model_is_the_closed_form():
    m = DoubleIntegrator(1.0, 2.0)
    assert isinstance(model_for(1.0, Limits(2.0)), DoubleIntegrator)
    assert m.ramp_time == 0.5 and m.ramp_distance == 0.25 and m.brake_time(0.1) == pytest.approx(0.05)
    assert float(m.rest_to_rest_time(1.0)) == pytest.approx(1.5)


@pytest.mark.parametrize("u, a, j", [(0.01, 2.0, 20.0), (0.3, 2.0, 2.0), (1.0, 5.0, 500.0), (0.05, 1.0, 1e4)])
def test_creep_brake_bounds_ruckig_stops_from_every_creep_state(u, a, j):
    """Brute force: Ruckig's time-optimal stop from states of a creep (speed <= u, acceleration <=
    min(a, sqrt(u j)) either way) never takes longer than the bound, nor travels farther."""
    from ruckig import ControlInterface, InputParameter, Result, Ruckig, Trajectory

    bound, offset = creep_brake(u, a, j)
    assert bound == pytest.approx(JerkLimited(5.0, a, j).brake_time(u))
    A = min(a, math.sqrt(u * j))
    worst_t = worst_x = 0.0
    for w in np.linspace(0.0, u, 7):
        for acc in np.linspace(-A, A, 7):
            inp, tr = InputParameter(1), Trajectory(1)
            inp.control_interface = ControlInterface.Velocity
            inp.current_position, inp.current_velocity, inp.current_acceleration = [0.0], [w], [acc]
            inp.target_velocity, inp.target_acceleration = [0.0], [0.0]
            inp.max_velocity, inp.max_acceleration, inp.max_jerk = [10.0], [a], [j]
            assert Ruckig(1).calculate(inp, tr) in (Result.Working, Result.Finished)
            xs = [tr.at_time(s)[0][0] for s in np.linspace(0, tr.duration, 50)]
            worst_t, worst_x = max(worst_t, tr.duration), max(worst_x, max(abs(x) for x in xs))
    assert worst_t <= bound * (1 + 1e-9) and worst_x <= offset * (1 + 1e-9)
    assert stopping_time(u, Limits(a, j)) <= bound


@pytest.fixture(scope="module")
def jerky():
    limits = Limits(5.0, max_jerk=50.0)
    sol = solve(SQUARE, limits, evader="none")
    assert sol.outcome == "pursuers"
    return limits, sol


def test_jerk_limited_win_records_its_jerk_and_is_monotone(jerky):
    limits, sol = jerky
    assert sol.strategy.caps.jerk == 50.0 and sol.check.ok
    for lim in (Limits(5.0, 100.0), Limits(8.0, 50.0), Limits(5.0), Limits(5.0, 50.0, norm="box")):
        assert check_strategy(SQUARE, lim, sol.strategy).ok  # more jerk, acceleration, or none bound
    weak = check_strategy(SQUARE, Limits(5.0, 20.0), sol.strategy)
    assert not weak.ok and "more than the max jerk 20" in weak.violations[0]
    plain = solve(SQUARE, Limits(5.0), evader="none")
    report = check_strategy(SQUARE, limits, plain.strategy)  # no jerk bound was planned for
    assert not report.ok and "needs jerk without bound" in report.violations[0]


@pytest.mark.slow
def test_jerk_high_is_never_below_the_jerk_free_high():
    """About a minute: three dynamic critical speeds."""
    lay = kpdyn.regular_polygon(4)
    free = kpdyn.critical_speed(lay, 1, limits=Limits(5.0), capture_radius=0.05, tol=0.02, evader="angular")
    for j in (10 * 5.0, 100 * 5.0):
        b = kpdyn.critical_speed(lay, 1, limits=Limits(5.0, j), capture_radius=0.05, tol=0.02, evader="angular")
        assert b.high >= free.high - 0.02  # bisection resolution
        assert b.high_solution.strategy.caps.jerk == j
