"""Strategy caps (monotone verdicts, checks against the reported game) and creeping moves with
close-in walks in the exact region (kpdyn.dynamic.model, kpdyn.dynamic.checker)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import kpdyn
from kpdyn.dynamic import Limits, lane_margin_from_rest
from kpdyn.dynamic.checker import check_strategy as dynamic_check
from kpdyn.dynamic.checker import margin_lower_bounds, walk_holds
from kpdyn.dynamic.model import DynamicModel, walk_points
from kpdyn.dynamic.solve import CREEP, creep_speed, solve
from kpdyn.errors import InvalidInputError
from kpdyn.kinematic.checker import check_strategy as kinematic_check
from kpdyn.kinematic.strategy import Caps, Strategy
from kpdyn.simulate import AdversarialEvader, simulate

SQUARE = kpdyn.regular_polygon(4)


def test_caps_validate_and_resolve():
    caps = Caps(0.8, 5.0, 0.01)
    assert caps.resolve(1.0, 10.0) == (0.8, 5.0, 0.01)
    assert caps.violation(1.0, 10.0) is None
    assert "faster than the pursuer speed" in caps.violation(0.7, 10.0)
    assert "more than the max acceleration" in caps.violation(1.0, 4.0)
    assert Caps().resolve(1.0, 3.0) == (1.0, 3.0, 1.0)
    assert "creeps at" in Caps(0.5, None, 0.6).violation(1.0)
    for bad in (0.0, -1.0, math.nan, "fast", True):
        with pytest.raises(InvalidInputError, match="caps.speed"):
            Caps(speed=bad)
    with pytest.raises(InvalidInputError, match="caps must be a kpdyn Caps"):
        Strategy((), None, caps=(1.0,))


def test_kinematic_strategy_wins_at_every_higher_speed_and_no_lower():
    game = kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.35)
    sol = kpdyn.solve(game)
    assert sol.outcome == "pursuers" and sol.strategy.caps.speed == 0.35
    for k in (0.36, 0.5, 1.0, 3.0):  # the pursuers hold themselves to 0.35
        assert kinematic_check(game.with_speed(k), sol.strategy).ok
    slow = kinematic_check(game.with_speed(0.3), sol.strategy)
    assert not slow.ok and "faster than the pursuer speed 0.3" in slow.violations[0]


@pytest.fixture(scope="module")
def creeping():
    """Square, one pursuer, r = 0.05, a = 5, k = 1: certified only by a creeping close-in whose
    walk leaves the convex inner region (the exact region holds it)."""
    game, limits = kpdyn.Game(SQUARE, 1, 1.0, capture_radius=0.05), Limits(5.0)
    return game, limits, solve(game, limits, evader="none")


def test_creeping_close_in_wins_where_full_speed_moves_do_not(creeping):
    game, limits, sol = creeping
    assert sol.outcome == "pursuers" and sol.check.ok
    caps = sol.strategy.caps
    assert caps.speed == 1.0 and caps.acceleration == 5.0
    assert caps.creep == pytest.approx(creep_speed(game, limits, CREEP)) and caps.creep < 0.01
    # the reported game is the one checked: no hidden cruise game
    assert dynamic_check(sol.game, limits, sol.strategy).ok
    # without creep (and the cruise ladder) nothing is certified here
    assert solve(game, limits, evader="none", creep=None).outcome != "pursuers"
    # the convex inner regions alone do not hold the walk from the centre: the exact region does
    model = DynamicModel(game, limits, caps.creep)
    centre = np.zeros((1, 2))
    q = walk_points(game, 0, centre)
    ls = model.lanes(0)
    from kpdyn.kinematic.regions import margins

    assert not ((margins(ls, centre) >= 0) & (margins(ls, q) >= 0)).all()
    assert model.closes_in(0, centre, 1e-9)


def test_caps_make_the_win_monotone_and_refuse_weaker_pursuers(creeping):
    game, limits, sol = creeping
    for k, a in ((1.0, 6.0), (1.3, 5.0), (2.0, 50.0)):
        assert dynamic_check(game.with_speed(k), Limits(a), sol.strategy).ok
    weak = dynamic_check(game, Limits(4.0), sol.strategy)
    assert not weak.ok and "more than the max acceleration 4" in weak.violations[0]
    # a tampered creep speed (full-speed close-ins) is not certified
    fast = Strategy(sol.strategy.nodes, sol.strategy.hub, Caps(1.0, 5.0, None))
    assert not dynamic_check(game, limits, fast).ok


def test_creeping_strategy_captures_every_adversarial_play(creeping):
    game, limits, sol = creeping
    for anchor in range(game.layout.n):
        tl = simulate(game, sol.strategy, AdversarialEvader(depth=2, departure_samples=3), start_anchor=anchor,
                      limits=limits, max_passes=30)
        assert tl.captured and not tl.evader_stats["escape proven"]
        dt = 1e-2  # creeping is slow, never faster than the caps
        _, x = tl.sample(np.arange(0.0, tl.capture_time, dt))
        assert (np.hypot(*np.diff(x, axis=0).transpose(2, 0, 1)) / dt).max() <= game.pursuer_speed * (1 + 1e-6)


@settings(max_examples=40, deadline=None)
@given(st.floats(-1.2, 1.2), st.floats(-1.2, 1.2), st.sampled_from([1, 2, 3]), st.floats(0.0, 0.3),
       st.floats(0.5, 50.0), st.floats(0.3, 2.0))
def test_checker_margin_bounds_agree_with_branch_and_bound(x, y, target, delay, a, k):
    """Two independent computations of the delayed from-rest margin: the checker's witnesses are a
    lower bound within their resolution of the synthesis's branch and bound (itself within 1e-9)."""
    game, limits = kpdyn.Game(SQUARE, 1, k, capture_radius=0.05), Limits(a)
    lane = next(lane for lane in SQUARE.lanes_from(0) if lane.target == target)
    exact = float(lane_margin_from_rest(game, limits, lane, [[x, y]], delay=delay)[0])
    resolution = 1e-3
    bound = float(margin_lower_bounds(game, limits, 0, target, [[x, y]], delay, resolution)[0])
    assert bound <= exact + 1e-8
    assert bound >= exact - resolution / 2 - 1e-8


def test_walk_holds_is_lipschitz_sound_and_can_fail():
    game, limits = kpdyn.Game(SQUARE, 1, 1.0, capture_radius=0.05), Limits(5.0)
    p = SQUARE.anchors[0]
    delay = 1e-3
    # the walk from the centre towards anchor 0 holds lane 0->2 (the diagonal it lies on) ...
    assert walk_holds(game, limits, 0, 2, [0.0, 0.0], p * 0.975, delay, 1e-12, 0.05 / 32)
    # ... and a walk on the far side of lane 0->3 (over 1.4 from it, reach 1.36) does not; brute
    # force agrees
    start, end = np.array([-0.9, -0.3]), np.array([-0.2, -0.9])
    assert not walk_holds(game, limits, 0, 3, start, end, delay, 1e-12, 0.05 / 32)
    lane = next(lane for lane in SQUARE.lanes_from(0) if lane.target == 3)
    pts = start + (end - start) * np.linspace(0, 1, 400)[:, None]
    assert lane_margin_from_rest(game, limits, lane, pts, delay=delay).min() < 0


def test_creep_option_is_validated():
    game = kpdyn.Game(SQUARE, 1, 1.0, capture_radius=0.05)
    for bad in (0.0, 1.5, "slow"):
        with pytest.raises(InvalidInputError, match="creep"):
            solve(game, Limits(5.0), creep=bad)
    with pytest.raises(InvalidInputError, match="creep applies to the dynamic game only"):
        kpdyn.solve(game, creep=0.01)
