"""The grid pursuer strategy (kpdyn.kinematic.grid_strategy): one pursuer on layouts whose anchors
have no formation, certified by the independent checker and played by the simulator."""

import dataclasses
import math

import numpy as np
import pytest

import kpdyn
from kpdyn.errors import InvalidInputError
from kpdyn.kinematic.checker import check_strategy, intercepts
from kpdyn.kinematic.grid_strategy import grid_strategy
from kpdyn.kinematic.regions import lane_set, margins
from kpdyn.kinematic.strategy import Caps, Strategy, StrategyNode
from kpdyn.kinematic.synthesis import KinematicModel
from kpdyn.simulate import AdversarialEvader, simulate

from .._strategy_edits import drop_a_response

# seed 101 of issue 13's random layouts (six points in the unit square, pairwise >= 0.25 apart),
# rounded: anchors 3 and 4 are inside the hull; its grid evader certificate holds up to k = 0.5939
SEED_101 = kpdyn.Layout(np.array([[0.6752, 0.0253], [0.0615, 0.1347], [0.9013, 0.7829], [0.6618, 0.6495],
                                  [0.2938, 0.5281], [0.4819, 0.9511]]))
K = 0.62


@pytest.fixture(scope="module")
def won():
    game = kpdyn.Game(SEED_101, 1, K)
    result = grid_strategy(game)
    assert result.success, result.message
    return game, result


def test_interior_anchors_have_no_formation_so_the_formation_synthesis_finds_no_hub():
    game = kpdyn.Game(SEED_101, 1, K)
    model = KinematicModel(game)
    from kpdyn.kinematic.catalog import formation_catalog
    closing = [sum(model.closes_in(s, f.positions, 1e-9) for f in formation_catalog(game)) for s in range(6)]
    assert closing[3] == closing[4] == 0
    from kpdyn.kinematic.synthesis import synthesise
    syn = synthesise(game, [f.positions for f in formation_catalog(game)])
    assert syn.hub is None


def test_the_grid_strategy_has_a_hub_and_passes_the_independent_checker(won):
    game, result = won
    strategy = result.strategy
    report = check_strategy(game, strategy)
    assert report.ok, report.violations[:3]
    assert {node.anchor for node in strategy.nodes} == set(range(6))
    assert result.stats["nodes"] == len(strategy.nodes)
    # the capture points: rank-0 nodes at the anchors themselves (r = 0)
    p = game.layout.anchors
    assert any(node.rank == 0 and np.allclose(node.positions[0], p[node.anchor]) for node in strategy.nodes)


def test_solve_reports_the_grid_win_and_its_stats():
    sol = kpdyn.solve(kpdyn.Game(SEED_101, 1, K), evader="none")
    assert sol.outcome == kpdyn.Outcome.PURSUERS
    assert "grid hub" in sol.message and sol.stats["grid nodes"] > 0
    assert "grid strategy" in sol.timings


def test_a_slower_pursuer_cannot_play_the_strategy(won):
    """At 0.9 k, with the caps lowered to match, some move is out of reach: the check can fail."""
    game, result = won
    slow = game.with_speed(0.9 * K)
    capped = dataclasses.replace(result.strategy, caps=Caps(0.9 * K))
    report = check_strategy(slow, capped)
    assert not report.ok


def test_a_dropped_response_is_refused(won):
    game, result = won
    broken, *_ = drop_a_response(result.strategy)
    assert not check_strategy(game, broken).ok


def test_the_adversarial_evader_is_caught_from_every_anchor_and_escapes_a_slower_pursuer(won):
    game, result = won
    for start in range(game.layout.n):
        tl = simulate(game, result.strategy, AdversarialEvader(2, 2), start_anchor=start, max_passes=100)
        assert tl.captured, start
    slow = simulate(game.with_speed(0.55), result.strategy, AdversarialEvader(2, 2), start_anchor=0, max_passes=100)
    assert not slow.captured and slow.evader_stats["escape proven"]


def test_below_the_evader_certificate_there_is_no_grid_hub():
    """At 0.55 the grid evader certificate holds (the evader wins): no pursuer strategy may exist."""
    result = grid_strategy(kpdyn.Game(SEED_101, 1, 0.55))
    assert not result.success and "no grid point" in result.message


def test_a_move_ending_in_capture_holds_the_lanes_its_start_holds():
    """The checker's rule for r = 0: the margin is concave along the move and 0 at the anchor, so a
    lane blocked at the start is blocked at every point before the capture (sampled here)."""
    game = kpdyn.Game(SEED_101, 1, K)
    p = game.layout.anchors
    s = 3
    ls = lane_set(game, game.layout.lanes_from(s))
    rng = np.random.default_rng(0)
    x = p[s] + rng.uniform(-0.3, 0.3, (400, 2))
    m0 = margins(ls, x) > 1e-9
    lam = np.linspace(0, 1, 101)[:-1]
    path = x[:, None, :] * (1 - lam)[None, :, None] + p[s] * lam[None, :, None]
    along = margins(ls, path)  # (400, 100, L)
    assert np.all(along[m0[:, None, :].repeat(100, 1)] > 0)
    # and the checker applies it only to the pursuer that captures
    i = int(np.flatnonzero(m0.any(axis=1))[0])
    t = int(ls.targets[np.flatnonzero(m0[i])[0]])
    assert intercepts(game, s, t, x[i], 1e-12) and not intercepts(game, s, t, p[s], 1e-12)
    cap = StrategyNode(s, p[s][None, :], 0, None, {})
    walk = StrategyNode(s, x[i][None, :], 1, 0, {u: 0 for u in range(6) if u not in (s, t)})
    report = check_strategy(game, Strategy((cap, walk), None, Caps(K)))
    assert not any(f"lane {s}->{t} neither held" in v for v in report.violations)
    # for two pursuers the rule is per pursuer: pursuer 1 walks into capture from outside the
    # lane's region, pursuer 0 holds it at its start only, so the lane is not held
    two = kpdyn.Game(SEED_101, 2, K)
    behind = p[s] - (x[i] - p[s])
    out = x[i] + 2.0 * (p[s] - x[i]) + np.array([0.0, 3.0])
    assert not intercepts(two, s, t, behind, 1e-12) and not intercepts(two, s, t, out, 1e-12)
    cap2 = StrategyNode(s, np.array([out, p[s]]), 0, None, {})
    walk2 = StrategyNode(s, np.array([x[i], behind]), 1, 0, {})
    report = check_strategy(two, Strategy((cap2, walk2), None, Caps(K)))
    assert any(f"lane {s}->{t} neither held" in v for v in report.violations)


def test_bad_input_is_named():
    with pytest.raises(InvalidInputError, match="h must be"):
        grid_strategy(kpdyn.Game(SEED_101, 1, K), h=-1.0)
    with pytest.raises(InvalidInputError, match="h must be"):
        grid_strategy(kpdyn.Game(SEED_101, 1, K), h=math.nan)


def test_two_pursuers_win_where_one_does_one_playing_the_grid_strategy_the_other_waiting(won):
    game, result = won
    sol = kpdyn.solve(kpdyn.Game(SEED_101, 2, K), evader="none")
    assert sol.outcome == kpdyn.Outcome.PURSUERS and "1 wait there" in sol.message
    strategy = sol.strategy
    assert strategy.hub.shape == (2, 2) and np.allclose(strategy.hub, result.strategy.hub[0])
    assert all(np.allclose(node.positions[1], strategy.hub[1]) for node in strategy.nodes)
    assert check_strategy(sol.game, strategy).ok
    tl = simulate(sol.game, strategy, AdversarialEvader(2, 2), start_anchor=4, max_passes=100)
    assert tl.captured
    with pytest.raises(InvalidInputError, match="one-pursuer strategy with a hub"):
        from kpdyn.kinematic.grid_strategy import with_idle_pursuers
        with_idle_pursuers(strategy, 3)


def test_a_saved_grid_win_loads_and_rechecks(tmp_path):
    from kpdyn.persistence import load, read, save
    from kpdyn.recheck import recheck
    sol = kpdyn.solve(kpdyn.Game(SEED_101, 1, K), evader="none")
    path = save(sol, tmp_path / "grid.json")
    again = load(path)
    assert again.outcome == kpdyn.Outcome.PURSUERS and len(again.strategy.nodes) == len(sol.strategy.nodes)
    assert recheck(read(path)).ok


def test_a_guard_lets_two_pursuers_win_far_below_one():
    """At k = 0.45 one pursuer loses (the grid evader certificate holds up to 0.59), but with the
    second standing still where it holds lanes (here at an anchor: every lane into it), the mover wins."""
    game = kpdyn.Game(SEED_101, 2, 0.45)
    sol = kpdyn.solve(game, evader="none")
    assert sol.outcome == kpdyn.Outcome.PURSUERS and "with guards at" in sol.message
    strategy = sol.strategy
    post = strategy.hub[1]
    assert all(np.allclose(node.positions[1], post) for node in strategy.nodes)
    assert check_strategy(game, strategy).ok
    for start in range(6):
        assert simulate(game, strategy, AdversarialEvader(2, 2), start_anchor=start, max_passes=100).captured
    capped = dataclasses.replace(strategy, caps=Caps(0.3))
    assert not check_strategy(game.with_speed(0.3), capped).ok


def test_guards_must_match_the_other_pursuers():
    with pytest.raises(InvalidInputError, match="guards must be 1 finite points"):
        grid_strategy(kpdyn.Game(SEED_101, 2, K))
    with pytest.raises(InvalidInputError, match="guards must be 0 finite points"):
        grid_strategy(kpdyn.Game(SEED_101, 1, K), guards=[[0.0, 0.0]])


def test_a_guard_off_the_anchors_wins_where_guards_at_anchors_do_not():
    game = kpdyn.Game(SEED_101, 2, 0.34)
    p = SEED_101.anchors
    assert not any(grid_strategy(game, guards=p[[s]], h=0.008 * SEED_101.scale).success for s in range(6))
    sol = kpdyn.solve(game, evader="none")
    assert sol.outcome == kpdyn.Outcome.PURSUERS
    assert not any(np.allclose(sol.strategy.hub[1], a) for a in p)
    assert check_strategy(game, sol.strategy).ok
