"""The dynamic strategy checker on its own (kpdyn.dynamic.checker): it accepts what the dynamic
solver certified and names each kind of corruption, cap and tolerance with its own message."""

import dataclasses
import math

import numpy as np
import pytest

import kpdyn
from kpdyn.dynamic import Limits
from kpdyn.dynamic.checker import check_strategy, creep_brake, inside_inner, move_time
from kpdyn.dynamic.solve import solve
from kpdyn.kinematic.checker import intercepts
from kpdyn.kinematic.strategy import Tolerances

from .._strategy_edits import drop_a_response
from .._strategy_edits import first as _first
from .._strategy_edits import replace_node as _replace
from .._strategy_edits import where as _where

PENTAGON = kpdyn.regular_polygon(5)


@pytest.fixture(scope="module")
def ladder():
    """Pentagon, two pursuers, r = 0.02, a = 100, k = 0.35: repositions, responses and close-ins."""
    game, limits = kpdyn.Game(PENTAGON, 2, 0.35, capture_radius=0.02), Limits(100.0)
    sol = solve(game, limits, evader="none")
    assert sol.outcome == "pursuers" and {0, 2} <= {nd.rank for nd in sol.strategy.nodes}
    return sol.game, limits, sol.strategy


@pytest.fixture(scope="module")
def creeping():
    """Square, one pursuer, r = 0.05, a = 5, k = 1: creeping close-ins from the centre."""
    game, limits = kpdyn.Game(kpdyn.regular_polygon(4), 1, 1.0, capture_radius=0.05), Limits(5.0)
    sol = solve(game, limits, evader="none")
    assert sol.outcome == "pursuers"
    return sol.game, limits, sol.strategy


def _violations(game, limits, strategy):
    report = check_strategy(game, limits, strategy)
    assert not report.ok and report.violations
    return report.violations


@pytest.mark.parametrize("case", ["ladder", "creeping"])
def test_accepts_the_solved_strategy(case, request):
    game, limits, strategy = request.getfixturevalue(case)
    report = check_strategy(game, limits, strategy)
    assert report.ok and report.nodes_checked == len(strategy.nodes)
    assert report.edges_checked == sum(len(nd.responses) + (nd.reposition is not None) for nd in strategy.nodes)
    # the kinematic checker accepts it too: a dynamic strategy is a kinematic one at its caps
    assert kpdyn.check_strategy(game, strategy).ok


def test_a_close_in_walk_moved_off_its_lanes_is_rejected(creeping):
    game, limits, strategy = creeping
    s = strategy.nodes[0].anchor
    behind = 3.0 * game.layout.anchors[s]  # outside every region of the lanes out of s
    bad = _violations(game, limits, _replace(strategy, 0, positions=behind[None, :]))
    assert bad == tuple(f"{_where(strategy, 0)}: closes in but lane {s}->{t} is not held on the walk in"
                        for t in range(4) if t != s) + (f"hub is not a node at anchors [{s}]",)


def test_a_response_too_far_for_the_pass_time_is_rejected(ladder):
    game, limits, strategy = ladder
    i = _first(strategy, lambda nd: nd.responses)
    node = strategy.nodes[i]
    t, z = next(iter(node.responses.items()))
    broken = _replace(strategy, z, positions=strategy.nodes[z].positions + np.array([0.0, 3.0]))
    T = game.pass_time(node.anchor, t)
    prefix, suffix = f"{_where(strategy, i)}: response to {t} needs ", f" > pass time {T:.9g}"
    hits = [v for v in _violations(game, limits, broken) if v.startswith(prefix) and v.endswith(suffix)]
    assert len(hits) == 1
    # at least the rest-to-rest time of the 3-unit move at the strategy's caps
    needed = float(hits[0][len(prefix):-len(suffix)])
    assert needed >= move_time(3.0 - 2.0, strategy.caps.speed, strategy.caps.acceleration) > T


def test_ranks_that_do_not_decrease_and_missing_responses_are_rejected(ladder):
    game, limits, strategy = ladder
    i = _first(strategy, lambda nd: nd.reposition is not None)
    y = strategy.nodes[i].reposition
    same = strategy.nodes[y].rank
    broken = _replace(strategy, i, rank=same)
    assert f"{_where(broken, i)}: reposition to node {y} of rank {same}, not lower" in _violations(game, limits, broken)
    broken, i, s, t, responses = drop_a_response(strategy)
    assert f"{_where(strategy, i)}: lane {s}->{t} neither held nor answered" in _violations(game, limits, broken)


def test_caps_above_the_game_or_its_limits_are_rejected(ladder):
    game, limits, strategy = ladder
    v, a = strategy.caps.speed, strategy.caps.acceleration
    assert (v, a) == (0.35, 100.0)
    assert check_strategy(game, Limits(50.0), strategy).violations == (
        "the strategy accelerates at 100, more than the max acceleration 50",)
    assert check_strategy(game.with_speed(0.3), limits, strategy).violations == (
        "the strategy moves at 0.35, faster than the pursuer speed 0.3",)
    assert check_strategy(game, Limits(100.0, max_jerk=1e4), strategy).violations == (
        "the strategy needs jerk without bound, more than the max jerk 10000",)
    # at its caps it wins in every faster, more agile game
    for k, acc in ((0.35, 1e3), (0.5, 100.0), (1.0, 1e4)):
        assert check_strategy(game.with_speed(k), Limits(acc), strategy).ok


def test_tolerances_the_strategy_claims_are_checked(creeping):
    game, limits, strategy = creeping
    eps = 0.03  # 2 eps > r = 0.05: the close-in cannot end r/2 from the anchor
    bad = _violations(game, limits, dataclasses.replace(strategy, tolerates=Tolerances(position_error=eps)))
    message = f"closes in, but the capture radius 0.05 is not above twice the position error {eps:g}"
    assert bad == tuple(f"{_where(strategy, i)}: {message}" for i in range(len(strategy.nodes)))
    small = dataclasses.replace(strategy, tolerates=Tolerances(position_error=1e-6))
    assert check_strategy(game, limits, small).ok


def test_a_late_answer_misses_its_pass(ladder):
    game, limits, strategy = ladder
    shortest = min(game.pass_time(s, t) for s in range(5) for t in range(5) if s != t)
    late = dataclasses.replace(strategy, tolerates=Tolerances(reaction_delay=shortest))
    bad = _violations(game, limits, late)
    assert any(" needs " in v and " > pass time " in v for v in bad)


def test_move_time_and_creep_brake_closed_forms():
    v, a = 2.0, 8.0  # full speed after v/a = 0.25, over v^2/a = 0.5
    assert move_time(0.5, v, a) == pytest.approx(2 * math.sqrt(0.5 / a))
    assert move_time(0.5, v, a) == pytest.approx(0.5 / v + v / a)  # the two branches meet
    assert move_time(3.0, v, a) == pytest.approx(3.0 / v + v / a)
    assert move_time(0.1, v, a) == pytest.approx(2 * math.sqrt(0.1 / a))
    assert creep_brake(0.01, a, None) == (0.01 / a, 0.0)
    time, offset = creep_brake(0.01, a, 100.0)
    assert time > 0.01 / a and 0 < offset <= 1.5 * 0.01 * time * (1 + 1e-12)
    # with a jerk bound the rest-to-rest time is never shorter
    assert all(move_time(d, v, a, 50.0) >= move_time(d, v, a) for d in (0.01, 0.5, 3.0))


def test_inside_inner_tends_to_the_kinematic_region():
    """Huge acceleration and no braking delay: the inner region is the kinematic region."""
    game = kpdyn.Game(PENTAGON, 1, 0.6, capture_radius=0.05)
    limits = Limits(1e9)
    rng = np.random.default_rng(3)
    agree = 0
    for x in rng.uniform(-1.2, 1.2, (300, 2)):
        kinematic_in, kinematic_deep = intercepts(game, 0, 2, x, -1e-6), intercepts(game, 0, 2, x, 1e-6)
        if kinematic_in == kinematic_deep:  # not on the boundary
            assert inside_inner(game, limits, 0, 2, x, 0.0, 0.0) == kinematic_in, x
            agree += 1
    assert agree > 290
    # a braking delay only shrinks it
    p = game.layout.anchors
    near = p[0] + 0.3 * (p[2] - p[0]) + [0.0, 0.05]
    assert inside_inner(game, limits, 0, 2, near, 0.0, 0.0)
    assert not inside_inner(game, limits, 0, 2, near, game.pass_time(0, 2), 0.0)
