import dataclasses
import math
from types import MappingProxyType

import numpy as np
import pytest

import kpdyn
from kpdyn.kinematic.bounds import corollary_evader_bound
from kpdyn.kinematic.strategy import Strategy, StrategyNode


def assert_certified(sol):
    assert sol.outcome == "pursuers", sol.summary()
    assert sol.strategy.hub is not None
    report = kpdyn.check_strategy(sol.game, sol.strategy)
    assert report.ok, report.violations[:3]
    return sol


@pytest.mark.parametrize("n", [4, 5, 6])
def test_guards_win_at_any_speed(n):
    assert_certified(kpdyn.solve(kpdyn.Game(kpdyn.regular_polygon(n), n - 1, 0.05)))


@pytest.mark.parametrize("n", [3, 4, 5, 6])
def test_one_pursuer_wins_just_above_cos_pi_over_n(n):
    k = math.cos(math.pi / n) + 0.004
    sol = assert_certified(kpdyn.solve(kpdyn.Game(kpdyn.regular_polygon(n), 1, k)))
    assert all(node.rank >= 0 for node in sol.strategy.nodes)


@pytest.mark.parametrize("n, m", [(5, 1), (5, 2), (7, 3)])
def test_evader_wins_below_the_corollary(n, m):
    k = corollary_evader_bound(n, m) * 0.99
    sol = kpdyn.solve(kpdyn.Game(kpdyn.regular_polygon(n), m, k))
    assert sol.outcome == "evader" and sol.evader_certificate is not None


@pytest.mark.parametrize("angle, shift, scale", [(0.7, (3.0, -2.0), 1.0), (2.1, (0.0, 0.0), 3.5),
                                                 (0.0, (-10.0, 4.0), 0.25)])
def test_verdict_invariant_under_similarity(angle, shift, scale):
    base = kpdyn.regular_polygon(5)
    for m, k in [(1, 0.815), (1, 0.80), (4, 0.05)]:
        a = kpdyn.solve(kpdyn.Game(base, m, k))
        moved = base.transformed(angle, shift, scale)
        b = kpdyn.solve(kpdyn.Game(moved, m, k * scale, evader_speed=scale))
        assert a.outcome == b.outcome
        if b.outcome == "pursuers":
            assert kpdyn.check_strategy(b.game, b.strategy).ok


@pytest.fixture(scope="module")
def square_solution():
    return assert_certified(kpdyn.solve(kpdyn.Game(kpdyn.regular_polygon(5), 1, 0.815)))


def _replace_node(strategy, index, **changes):
    nodes = list(strategy.nodes)
    nodes[index] = dataclasses.replace(nodes[index], **changes)
    return Strategy(tuple(nodes), strategy.hub)


def _first(strategy, pred):
    return next(i for i, nd in enumerate(strategy.nodes) if pred(nd))


def test_checker_rejects_a_move_made_too_long(square_solution):
    st = square_solution.strategy
    i = _first(st, lambda nd: nd.responses)
    t, z = next(iter(st.nodes[i].responses.items()))
    far = st.nodes[z].positions + 10.0
    broken = _replace_node(st, z, positions=far)
    report = kpdyn.check_strategy(square_solution.game, broken)
    assert not report.ok and any("needs a move" in v or "not blocked" in v for v in report.violations)


def test_checker_rejects_a_rank_that_does_not_decrease(square_solution):
    st = square_solution.strategy
    i = _first(st, lambda nd: nd.reposition is not None)
    broken = _replace_node(st, i, rank=st.nodes[st.nodes[i].reposition].rank)
    report = kpdyn.check_strategy(square_solution.game, broken)
    assert not report.ok and any("not lower" in v for v in report.violations)


def test_checker_rejects_a_missing_response(square_solution):
    st = square_solution.strategy
    i = _first(st, lambda nd: nd.responses)
    responses = dict(st.nodes[i].responses)
    responses.pop(next(iter(responses)))
    broken = _replace_node(st, i, responses=MappingProxyType(responses))
    report = kpdyn.check_strategy(square_solution.game, broken)
    assert not report.ok and any("neither held nor answered" in v for v in report.violations)


def test_checker_rejects_a_false_close_in():
    game = kpdyn.Game(kpdyn.regular_polygon(5), 1, 0.5)
    node = StrategyNode(0, np.array([[0.0, 0.0]]), 0, None, MappingProxyType({}))
    report = kpdyn.check_strategy(game, Strategy((node,), None))
    assert not report.ok


def test_bad_method():
    with pytest.raises(ValueError, match="method"):
        kpdyn.solve(kpdyn.Game(kpdyn.regular_polygon(4), 1, 0.8), method="fast")


def test_pentagon_two_pursuers_bracket():
    """Paper, section 5: two pursuers win on the pentagon just above sin(pi/10)."""
    b = kpdyn.critical_speed(kpdyn.regular_polygon(5), 2, tol=1e-3)
    assert b.low == pytest.approx(math.sin(math.pi / 10), abs=1e-12)
    assert 0.3090 <= b.high <= 0.315
    assert_certified(b.high_solution)


def test_without_partial_strategies_the_verdict_is_the_same_and_nothing_is_checked():
    game = kpdyn.Game(kpdyn.regular_polygon(6), 2, 0.52)
    kept = kpdyn.solve(game, max_rounds=1, method="formations")
    bare = kpdyn.solve(game, max_rounds=1, method="formations", keep_partial=False)
    assert kept.outcome == bare.outcome == "undecided"
    assert kept.strategy is not None and kept.check.ok and kept.strategy.hub is None
    assert bare.strategy is None and bare.check is None and "check" not in bare.timings
    assert bare.stats["synthesis nodes"] == kept.stats["synthesis nodes"] > 0
    assert "not kept" in bare.message
    win = kpdyn.solve(kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.35), keep_partial=False)
    assert win.outcome == "pursuers" and win.check.ok  # a hub strategy is always exported and checked


def test_dynamic_solve_checks_only_the_partial_strategy_it_reports():
    """The cruise rungs below full speed are tried for a win only; an undecided result reports
    the full-speed rung's partial strategy, so only that one is checked."""
    from kpdyn.dynamic import Limits

    game = kpdyn.Game(kpdyn.regular_polygon(4), 1, 0.7, capture_radius=0.05)
    sol = kpdyn.solve(game, limits=Limits(5.0), evader="none")
    assert sol.outcome == "undecided" and sol.strategy is not None and sol.check.ok
    assert "check" in sol.timings and not any(p.startswith("cruise") and p.endswith(": check") for p in sol.timings)
    assert any(p.startswith("cruise 0.9") for p in sol.timings)
    bare = kpdyn.solve(game, limits=Limits(5.0), evader="none", keep_partial=False)
    assert bare.outcome == "undecided" and bare.strategy is None and "check" not in bare.timings


def test_symmetric_option_is_a_flag_and_kinematic_only():
    game = kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.32)
    assert kpdyn.solve(game).stats["symmetric synthesis"]
    full = kpdyn.solve(game, symmetric=False)
    assert full.outcome == "pursuers" and not full.stats["symmetric synthesis"]
    with pytest.raises(kpdyn.InvalidInputError, match="symmetric must be True or False"):
        kpdyn.solve(game, symmetric="no")
    with pytest.raises(kpdyn.InvalidInputError, match="kinematic game only"):
        kpdyn.solve(game, limits=kpdyn.Limits(50.0), symmetric=False)
