"""The (mover, guard) attractor (kpdyn.kinematic.pair_grid_strategy): two pursuers on an irregular
layout, the guard changing post in its answers; certified by the independent checker and played
by the simulator."""

import dataclasses

import numpy as np
import pytest

import kpdyn
from kpdyn.errors import InvalidInputError
from kpdyn.kinematic.checker import check_strategy
from kpdyn.kinematic.grid_strategy import _Attractor, search_grid_strategies
from kpdyn.kinematic.pair_grid_strategy import (PAIR_LATTICES, PAIR_RELATIVE_H, _PairAttractor, estimate_pair_bytes,
                                               guard_posts, pair_grid_strategy)
from kpdyn.kinematic.strategy import Caps
from kpdyn.numerics import MARGIN_TOL
from kpdyn.simulate import AdversarialEvader, simulate

from .._strategy_edits import drop_a_response
from .test_grid_strategy import SEED_101

K = 0.30  # below the 0.3288 of guards that never move (session 19), above the angular bound 0.2198


@pytest.fixture(scope="module")
def won():
    game = kpdyn.Game(SEED_101, 2, K)
    result = pair_grid_strategy(game)
    assert result.success, result.message
    return game, result


def test_the_pair_strategy_passes_the_independent_checker_and_its_guard_moves(won):
    game, result = won
    strategy = result.strategy
    assert check_strategy(game, strategy).ok
    assert {node.anchor for node in strategy.nodes} == set(range(6))
    moves = [np.linalg.norm(strategy.nodes[z].positions[1] - node.positions[1])
             for node in strategy.nodes for z in node.responses.values()]
    assert max(moves) > 0.05 * SEED_101.scale  # some answer moves the guard to another post
    # and the guard never moves while the ball rests
    assert all(np.array_equal(strategy.nodes[node.reposition].positions[1], node.positions[1])
               for node in strategy.nodes if node.reposition is not None)


def test_search_grid_strategies_falls_back_to_the_moving_guard():
    sol = kpdyn.solve(kpdyn.Game(SEED_101, 2, K), evader="none")
    assert sol.outcome == kpdyn.Outcome.PURSUERS and "pair grid hub" in sol.message
    assert check_strategy(sol.game, sol.strategy).ok


def test_the_checker_refuses_a_dropped_answer_and_a_slower_pair(won):
    game, result = won
    broken, *_ = drop_a_response(result.strategy)
    assert not check_strategy(game, broken).ok
    capped = dataclasses.replace(result.strategy, caps=Caps(0.9 * K))
    assert not check_strategy(game.with_speed(0.9 * K), capped).ok


def test_the_adversarial_evader_is_caught_from_every_anchor(won):
    game, result = won
    for start in range(game.layout.n):
        tl = simulate(game, result.strategy, AdversarialEvader(2, 2), start_anchor=start, max_passes=200)
        assert tl.captured, start


def test_below_the_angular_evader_certificate_there_is_no_pair_hub():
    """At 0.21 the angular bound proves the evader wins: no pursuer strategy may exist."""
    game = kpdyn.Game(SEED_101, 2, 0.21)
    assert kpdyn.solve(game, evader="angular").outcome == kpdyn.Outcome.EVADER
    assert not pair_grid_strategy(game).success


@pytest.mark.parametrize("post", [[0.3, 0.4], [0.6618, 0.6495], [0.2, 0.3], [0.45, 0.75]])
def test_one_post_ranks_exactly_as_a_guard_that_never_moves(post):
    """With a single post the guard cannot move, and the pair attractor is the guarded grid
    attractor of `grid_strategy`, computed another way: the same ranks point by point."""
    game = kpdyn.Game(SEED_101, 2, 0.4)
    h = 0.016 * SEED_101.scale
    pair = _PairAttractor(game, h, MARGIN_TOL, np.array([post]))
    fixed = _Attractor(game, h, MARGIN_TOL, np.array([post]))
    pair.grow(40)
    fixed.grow(40)
    assert (fixed.rank >= 0).sum() > 0
    np.testing.assert_array_equal(pair.rank[:, 0, :] >= 0, fixed.rank >= 0)


def test_more_posts_never_rank_fewer_states():
    """Posts added to a lattice only add answers: every state ranked with the posts of the
    12 x 12 lattice (and the anchors) is ranked when a guard may also stand at extra posts."""
    game = kpdyn.Game(SEED_101, 2, 0.28)  # no hub on either, so both grow until nothing changes
    h = 0.016 * SEED_101.scale
    posts = guard_posts(game, 12)
    extra = np.vstack([posts, np.random.default_rng(0).uniform(0, 1, (40, 2))])
    few, more = _PairAttractor(game, h, MARGIN_TOL, posts), _PairAttractor(game, h, MARGIN_TOL, extra)
    few.grow(64)
    more.grow(64)
    assert few.hub() is None and more.hub() is None
    assert np.all(more.rank[:, :len(posts)][few.rank >= 0] >= 0)


def test_bad_input_is_named():
    with pytest.raises(InvalidInputError, match="for 2 pursuers, got pursuers=3"):
        pair_grid_strategy(kpdyn.Game(SEED_101, 3, K))
    with pytest.raises(InvalidInputError, match="h must be"):
        pair_grid_strategy(kpdyn.Game(SEED_101, 2, K), h=0.0)
    with pytest.raises(InvalidInputError, match="posts must be finite points"):
        pair_grid_strategy(kpdyn.Game(SEED_101, 2, K), posts=[[0.0, np.nan]])
    with pytest.raises(InvalidInputError, match="posts must be finite points"):
        pair_grid_strategy(kpdyn.Game(SEED_101, 2, K), posts=[1.0, 2.0])


def test_search_reports_why_when_no_pair_wins():
    result = search_grid_strategies(kpdyn.Game(SEED_101, 2, 0.22))
    assert not result.success and "nor with a moving guard" in result.message


def _held_bytes(att) -> int:
    """What the attractor's arrays and reach rows hold, after a round of growth (bytes)."""
    arrays = [att.rank, att.parent, att.round, att.dist, *att.held]
    rows = [x for lanes in att.reaches for A in lanes for x in (A.data, A.indices, A.indptr)]
    kernel = [x for ptr_idx in att.csr for x in ptr_idx]
    return sum(x.nbytes for x in arrays + rows + kernel)


@pytest.mark.parametrize("lattice, k", [(6, 0.25), (12, 0.30)])
def test_the_memory_estimate_bounds_what_the_attractor_holds(lattice, k):
    # the estimate counts every array of the attractor; it may exceed them by the exporter's cache
    # (6 of 40 bytes a state) and the index pointers, never fall short
    game = kpdyn.Game(SEED_101, 2, k)
    posts = guard_posts(game, lattice)
    att = _PairAttractor(game, PAIR_RELATIVE_H * SEED_101.scale, MARGIN_TOL, posts)
    att.grow(1)
    held, estimate = _held_bytes(att), estimate_pair_bytes(game, posts)
    assert held <= estimate <= 1.25 * held
    # and it grows as the posts squared: 4 times the states, at least 4 times the bytes
    assert estimate_pair_bytes(game, guard_posts(game, 2 * lattice)) > 3.5 * estimate


def test_an_attractor_over_the_memory_limit_is_refused_and_search_skips_it():
    game = kpdyn.Game(SEED_101, 2, 0.27)  # 12 posts a side find no hub at 0.27; 28 do (benchmarks)
    need = estimate_pair_bytes(game, guard_posts(game, 12))
    with pytest.raises(InvalidInputError, match=r"needs about .* GiB \(memory_limit"):
        pair_grid_strategy(game, posts=guard_posts(game, 12), memory_limit=need / 2)
    # a limit between the 12 and 20 lattices: only 12 runs, the others are named as skipped
    result = search_grid_strategies(game, memory_limit=1.5 * need)
    assert not result.success
    for lattice in PAIR_LATTICES[1:]:
        assert f"{lattice} x {lattice} posts skipped" in result.message
    assert "nor with a moving guard (no (mover, guard) pair" in result.message
    with pytest.raises(InvalidInputError, match="memory_limit must be"):
        pair_grid_strategy(game, memory_limit=0)
