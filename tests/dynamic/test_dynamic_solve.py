import math

import numpy as np
import pytest

import kpdyn
from kpdyn.dynamic.checker import check_strategy as dynamic_check
from kpdyn.dynamic.limits import Limits
from kpdyn.dynamic.profiles import rest_to_rest_time, stopping_time
from kpdyn.dynamic.solve import critical_speed, solve
from kpdyn.dynamic.verify import verify
from kpdyn.kinematic.checker import check_strategy as kinematic_check
from kpdyn.kinematic.critical import critical_speed as kinematic_critical_speed
from kpdyn.kinematic.solve import solve as kinematic_solve

SQUARE = kpdyn.Game(kpdyn.regular_polygon(4), 1, 0.75, capture_radius=0.02)


def test_square_high_acceleration_win_is_certified_twice():
    sol = solve(SQUARE, Limits(1e4))
    assert sol.outcome == "pursuers" and sol.check.ok and sol.limits.max_acceleration == 1e4
    # a dynamic strategy is also a kinematic one: inner regions and reaches are smaller
    assert kinematic_check(SQUARE, sol.strategy).ok


def test_low_acceleration_is_not_a_pursuer_win():
    assert solve(SQUARE, Limits(1.0)).outcome != "pursuers"


def test_zero_capture_radius_is_undecided_with_the_reason():
    game = kpdyn.Game(kpdyn.regular_polygon(4), 1, 0.75)
    sol = solve(game, Limits(1e4))
    assert sol.outcome == "undecided" and "capture radius" in sol.message
    slow = kpdyn.Game(kpdyn.regular_polygon(4), 1, 0.5)  # below cos(pi/4): evader certificate
    assert solve(slow, Limits(1e4)).outcome == "evader"


def test_checker_is_monotone_in_acceleration_and_can_fail():
    sol = solve(SQUARE, Limits(200.0))
    assert sol.outcome == "pursuers"
    for a in (400.0, 1e3, 1e5):  # more acceleration keeps every certificate valid
        assert dynamic_check(SQUARE, Limits(a), sol.strategy).ok
    report = dynamic_check(SQUARE, Limits(2.0), sol.strategy)
    assert not report.ok and report.violations


def test_square_dynamic_high_converges_to_kinematic():
    tol = 1e-3
    kin = kinematic_critical_speed(kpdyn.regular_polygon(4), 1, capture_radius=0.02, tol=tol)
    dyn = critical_speed(kpdyn.regular_polygon(4), 1, Limits(1e4), capture_radius=0.02, tol=tol)
    assert dyn.high_solution.check.ok
    assert abs(dyn.high - kin.high) <= 0.005
    slow = critical_speed(kpdyn.regular_polygon(4), 1, Limits(50.0), capture_radius=0.02, tol=tol)
    assert slow.high >= kin.low


def test_dynamic_solve_rejects_bad_limits():
    with pytest.raises(ValueError, match="limits"):
        solve(SQUARE, 10.0)


@pytest.fixture(scope="module")
def pentagon_strategy():
    game = kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.35, capture_radius=0.02)
    sol = kinematic_solve(game, tol=1e-3)  # 1e-3 of the diameter as kinematic slack
    assert sol.outcome == "pursuers"
    return game, sol.strategy


def test_verify_passes_at_high_and_names_the_failure_at_low_acceleration(pentagon_strategy):
    game, strategy = pentagon_strategy
    high = verify(game, Limits(1e4), strategy)
    assert high.ok and high.first_failure is None and high.edges and high.holds
    low = verify(game, Limits(10.0), strategy)
    assert not low.ok and "short by" in low.first_failure
    worst = min(low.edges, key=lambda e: e.slack)
    assert worst.slack < 0


def test_verify_edge_times_match_a_hand_computation(pentagon_strategy):
    game, strategy = pentagon_strategy
    lim = Limits(7.0)
    report = verify(game, lim, strategy)
    v, nodes = game.pursuer_speed, strategy.nodes
    for e in report.edges:
        x = np.asarray(nodes[e.node].positions)
        y = np.asarray(nodes[nodes[e.node].reposition].positions)
        z = np.asarray(nodes[e.to].positions)
        worst = 0.0
        for j in range(game.pursuers):
            d = math.dist(x[j], y[j])
            peak = min(v, math.sqrt(7.0 * d))
            far = max(math.dist(x[j], z[j]), math.dist(y[j], z[j]))
            worst = max(worst, (peak / 7.0 if d > 0 else 0.0) + float(rest_to_rest_time(far, v, lim)))
        assert e.dynamic_time == pytest.approx(worst, rel=1e-12)
        assert e.slack == pytest.approx(e.pass_time - worst, abs=1e-12)
        assert e.kinematic_time <= e.pass_time + 1e-12
    jerk = verify(game, Limits(7.0, max_jerk=50.0), strategy)  # a jerk bound only slows moves
    assert all(j.dynamic_time >= e.dynamic_time - 1e-12 for j, e in zip(jerk.edges, report.edges))
    assert stopping_time(v, Limits(7.0, max_jerk=50.0)) > stopping_time(v, lim)


def test_top_level_dispatch():
    assert kpdyn.solve(SQUARE).limits is None
    sol = kpdyn.solve(SQUARE, limits=Limits(1e4))
    assert sol.limits is not None and sol.outcome == "pursuers"
    b = kpdyn.critical_speed(kpdyn.regular_polygon(4), 1, limits=Limits(1e4), capture_radius=0.02, tol=0.01)
    assert b.high_solution.limits.max_acceleration == 1e4


def test_curve_is_monotone_and_carries_only_rechecked_strategies():
    from kpdyn.dynamic import critical_speed_curve

    curve = critical_speed_curve(kpdyn.regular_polygon(4), 1, [1e4, 3.0, 200.0], tol=0.02, evader="angular")
    assert list(curve.accelerations) == [3.0, 200.0, 1e4]
    assert np.all(curve.high[1:] <= curve.high[:-1])  # never increases with a (inf <= inf: none certified)
    assert curve.high[0] > curve.high[-1] + 0.05  # at a = 3 the pursuers need a much higher speed
    for a, hi, b, carried in zip(curve.accelerations, curve.high, curve.brackets, curve.carried):
        assert hi <= b.high and (carried or hi == b.high)
    assert curve.kinematic_high <= curve.kinematic.high
    # evader="angular" at every acceleration too: no position-velocity certificate raises a low
    assert all(b.low == curve.kinematic.low and b.low_certificate is curve.kinematic.low_certificate
               for b in curve.brackets)
    assert curve.dimensionless[0] == pytest.approx(3.0 * math.sqrt(2))
    with pytest.raises(ValueError, match="accelerations"):
        critical_speed_curve(kpdyn.regular_polygon(4), 1, [])


@pytest.mark.slow
def test_pentagon_curve_is_monotone_and_converges_to_kinematic():
    """Issue 3: two pursuers on the pentagon, six accelerations; about a minute.

    Formation strategies only (`method="formations"`), so the curve converges to the kinematic
    bracket of the same class; with `method="general"` both layers also play the grid attractors,
    which may do better (at r = 0.02 a moving guard and a grid walker win at 0.2953 kinematically,
    where formations need 0.3091; tests/dynamic/test_dynamic_grid_strategies.py).
    """
    from kpdyn.dynamic import critical_speed_curve

    curve = critical_speed_curve(kpdyn.regular_polygon(5), 2, [10.0, 20.0, 50.0, 100.0, 1e3, 1e4], tol=1e-3,
                                 method="formations")
    assert np.all(curve.high[1:] <= curve.high[:-1])  # never increases with a (inf <= inf: none certified)
    assert abs(curve.high[-1] - curve.kinematic_high) <= 0.005
    assert abs(curve.brackets[-1].high - curve.kinematic.high) <= 0.005  # before any carrying, too
    assert curve.kinematic_high >= curve.kinematic.low
