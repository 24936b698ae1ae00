"""The grid strategies in the dynamic game: the attractors ranked in the dynamic model's inner
regions and rest-to-rest reaches, certified by the dynamic checker alone."""

import dataclasses

import numpy as np
import pytest

import kpdyn
from kpdyn.dynamic.checker import check_strategy as dynamic_check
from kpdyn.dynamic.limits import Limits
from kpdyn.dynamic.model import PAIR_LATTICES, DynamicModel
from kpdyn.dynamic.solve import CREEP, _solve_at, creep_speed, solve
from kpdyn.kinematic.checker import check_strategy as kinematic_check
from kpdyn.kinematic.grid_strategy import lanes_and_reach
from kpdyn.kinematic.strategy import Caps
from kpdyn.numerics import MARGIN_TOL
from kpdyn.simulate import AdversarialEvader, simulate

# below the 0.2818 that formation strategies certify at every a (docs/win-regions.md)
PENTAGON = kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.27, capture_radius=0.05)


def _model(game, a, **options):
    plan = Limits(a)
    return DynamicModel(game, plan, creep_speed(game, plan, CREEP), **options)


def test_the_attractors_take_the_models_regions_and_rest_to_rest_reaches():
    a, v = 100.0, PENTAGON.pursuer_speed
    model = _model(PENTAGON, a)
    lanes, reach = lanes_and_reach(PENTAGON, MARGIN_TOL, model)
    u, delta = model.caps.creep, MARGIN_TOL * PENTAGON.layout.scale
    for s in range(5):
        assert lanes[s] is model.lanes(s)
        # an answer starts after braking from the creep speed u (u / a), then moves rest to rest:
        # in time tau >= 2 v / a that covers v tau - v^2 / a
        p = PENTAGON.layout.anchors
        T = np.hypot(*(p[lanes[s].targets] - p[s]).T) / PENTAGON.evader_speed  # the pass times
        np.testing.assert_allclose(reach[s], v * (T - u / a) - v * v / a - delta, rtol=1e-12)
    kinematic = lanes_and_reach(PENTAGON, MARGIN_TOL)[1]
    assert all(np.all(d < k) for d, k in zip(reach, kinematic))


@pytest.fixture(scope="module")
def at_a_10():
    limits = Limits(10.0)
    return limits, solve(PENTAGON, limits, evader="none")


def test_the_pair_grid_strategy_wins_the_dynamic_game_and_is_checked_there(at_a_10):
    limits, sol = at_a_10
    assert sol.outcome == "pursuers" and "pair grid hub" in sol.message
    caps = sol.strategy.caps
    assert (caps.speed, caps.acceleration) == (0.27, 10.0) and caps.creep < 0.27  # it records what it plays
    assert dynamic_check(sol.game, limits, sol.strategy).ok
    assert dynamic_check(sol.game, Limits(1000.0), sol.strategy).ok  # more acceleration keeps it valid
    assert kinematic_check(PENTAGON, sol.strategy).ok  # and so does no bound at all
    # the check is not vacuous: played with a fifth of the acceleration it fails
    weak = Limits(2.0)
    slower = dataclasses.replace(sol.strategy, caps=Caps(0.27, 2.0, creep_speed(PENTAGON, weak, CREEP)))
    assert not dynamic_check(sol.game, weak, slower).ok


def test_the_kinematic_regions_would_not_do():
    # the kinematic pair strategy at the same speed fails the dynamic check at a = 10
    kin = kpdyn.solve(PENTAGON, evader="none")
    assert kin.outcome == "pursuers" and "pair grid hub" in kin.message
    played = dataclasses.replace(kin.strategy, caps=_model(PENTAGON, 10.0).caps)
    assert not dynamic_check(PENTAGON, Limits(10.0), played).ok


def test_slower_cruise_rungs_do_not_search_the_grids():
    game, limits = kpdyn.Game(kpdyn.regular_polygon(4), 1, 0.9, capture_radius=0.05), Limits(1.0)
    on = _solve_at(game, limits, "general", MARGIN_TOL, 8, "none", None)
    off = _solve_at(game, limits, "general", MARGIN_TOL, 8, "none", None, grid_strategies=False)
    assert on.outcome == off.outcome == "undecided"
    assert "grid rounds" in on.stats and not any(key.startswith("grid") for key in off.stats)
    assert not _model(game, 1.0, grid_strategies=False).grid_strategies


def test_double_integrators_playing_it_catch_the_adversarial_evader_from_every_anchor(at_a_10):
    limits, sol = at_a_10
    for anchor in range(5):
        tl = simulate(PENTAGON, sol.strategy, AdversarialEvader(depth=2, departure_samples=3), start_anchor=anchor,
                      limits=limits, max_passes=40)
        assert tl.captured and not tl.evader_stats["escape proven"]


def test_a_failing_dynamic_probe_tries_the_coarser_guard_lattices_only():
    sol = solve(PENTAGON.with_speed(0.236), Limits(100.0), evader="none")
    assert sol.outcome == "undecided"
    last = 20 * 20 + 5  # posts of the last lattice tried, PAIR_LATTICES[-1] = 20, and the anchors
    assert PAIR_LATTICES == (12, 20) and f"{last} posts" in sol.message and "1301 posts" not in sol.message
