"""Robust dynamic strategies: position error and reaction delay (kpdyn.kinematic.strategy.Tolerances)."""

import hashlib
from dataclasses import replace

import numpy as np
import pytest

import kpdyn
from kpdyn.dynamic import Limits, achieved_tolerances, check_strategy, solve
from kpdyn.errors import InvalidInputError
from kpdyn.kinematic.strategy import StrategyNode, Tolerances

PENTAGON = kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.7, capture_radius=0.05)
LIMITS = Limits(5.0)


@pytest.fixture(scope="module")
def robust():
    """Pentagon, two pursuers, a = 5, certified against a position error of 1 % of the diameter."""
    eps = 0.01 * PENTAGON.layout.scale
    sol = solve(PENTAGON, LIMITS, position_error=eps)
    assert sol.outcome == "pursuers"
    return eps, sol


def test_tolerances_validate():
    assert not Tolerances().any and Tolerances(0.0, 0.1).any
    for bad in (-1e-3, float("nan"), "x", True):
        with pytest.raises(InvalidInputError, match="position_error"):
            Tolerances(position_error=bad)
    with pytest.raises(InvalidInputError, match="reaction_delay"):
        solve(PENTAGON, LIMITS, reaction_delay=-0.1)
    with pytest.raises(InvalidInputError, match="position_error applies to the dynamic game only"):
        kpdyn.solve(PENTAGON, position_error=0.01)


def test_robust_strategy_records_and_checks_its_tolerances(robust):
    eps, sol = robust
    assert sol.strategy.tolerates == Tolerances(eps, 0.0)
    assert check_strategy(PENTAGON, LIMITS, sol.strategy).ok
    # a claim of more than the capture radius allows is refused by the checker
    too_much = replace(sol.strategy, tolerates=Tolerances(0.026, 0.0))
    report = check_strategy(PENTAGON, LIMITS, too_much)
    assert not report.ok


def _nudge(point, size):
    """A deterministic displacement of length `size` for each distinct point."""
    seed = int.from_bytes(hashlib.sha256(np.asarray(point, float).tobytes()).digest()[:4], "little")
    angle = np.random.default_rng(seed).uniform(0, 2 * np.pi)
    return np.asarray(point, float) + size * np.array([np.cos(angle), np.sin(angle)])


def test_robust_strategy_survives_moving_every_node(robust):
    """Independent of the checker's tolerance arithmetic: every node (and the hub) moved by just
    under eps/2 (so every distance changes by under eps) still checks with no tolerances."""
    eps, sol = robust
    st = sol.strategy
    size = 0.49 * eps
    nodes = [StrategyNode(nd.anchor, np.array([_nudge(x, size) for x in nd.positions]), nd.rank, nd.reposition,
                          nd.responses) for nd in st.nodes]
    hub = None if st.hub is None else np.array([_nudge(x, size) for x in st.hub])
    moved = replace(st, nodes=tuple(nodes), hub=hub, tolerates=Tolerances())
    assert check_strategy(PENTAGON, LIMITS, moved).ok


def test_achieved_tolerances_are_the_largest_the_checker_accepts(robust):
    eps, sol = robust
    got = achieved_tolerances(PENTAGON, LIMITS, sol.strategy)
    assert got.position_error >= eps
    assert check_strategy(PENTAGON, LIMITS, replace(sol.strategy, tolerates=Tolerances(got.position_error, 0))).ok
    assert check_strategy(PENTAGON, LIMITS, replace(sol.strategy, tolerates=Tolerances(0, got.reaction_delay))).ok
    step = 2e-3 * PENTAGON.layout.shortest_lane  # twice the bisection resolution
    assert not check_strategy(PENTAGON, LIMITS,
                              replace(sol.strategy, tolerates=Tolerances(0, got.reaction_delay + step))).ok


def test_a_long_reaction_delay_loses_a_plain_win():
    game = PENTAGON.with_speed(0.5)
    assert solve(game, LIMITS, evader="none").outcome == "pursuers"
    late = solve(game, LIMITS, evader="none", reaction_delay=0.5 * game.layout.shortest_lane, cruise_ladder=(1.0,))
    assert late.outcome != "pursuers"


@pytest.mark.slow
def test_reaction_delay_costs_speed():
    """A late answer needs faster pursuers: the robust high is never below the plain one (minutes)."""
    lay, r = kpdyn.regular_polygon(5), 0.05
    plain = kpdyn.critical_speed(lay, 2, limits=LIMITS, capture_radius=r, tol=0.02, evader="angular")
    late = kpdyn.critical_speed(lay, 2, limits=LIMITS, capture_radius=r, tol=0.02, evader="angular",
                                reaction_delay=0.05 * lay.shortest_lane)
    assert late.high >= plain.high - 0.02
    assert late.high_solution.strategy.tolerates.reaction_delay == pytest.approx(0.05 * lay.shortest_lane)
