"""The kinematic strategy checker on its own (kpdyn.kinematic.checker): it accepts what the solver
certified and names each kind of corruption with its own message."""

import dataclasses
import math

import numpy as np
import pytest

import kpdyn
from kpdyn.kinematic.checker import check_strategy, intercepts
from kpdyn.kinematic.strategy import Caps, Strategy, StrategyNode

from .._strategy_edits import drop_a_response
from .._strategy_edits import first as _first
from .._strategy_edits import replace_node as _replace
from .._strategy_edits import where as _where

PENTAGON = kpdyn.regular_polygon(5)


@pytest.fixture(scope="module", params=[(1, 0.815), (2, 0.35)], ids=["m1", "m2"])
def solved(request):
    m, k = request.param
    sol = kpdyn.solve(kpdyn.Game(PENTAGON, m, k))
    assert sol.outcome == "pursuers"
    return sol.game, sol.strategy


def _violations(game, strategy):
    report = check_strategy(game, strategy)
    assert not report.ok and len(report.violations) > 0
    return report.violations


def _behind(game, s):
    """A point behind anchor `s` (seen from the centre): in no region of a lane out of `s` (r = 0)."""
    p = game.layout.anchors[s]
    return 3.0 * p - 2.0 * game.layout.anchors.mean(axis=0)


def test_accepts_the_solved_strategy_and_counts_what_it_checked(solved):
    game, strategy = solved
    report = check_strategy(game, strategy)
    assert report.ok and report.violations == ()
    assert report.nodes_checked == len(strategy.nodes)
    answered = sum(len(nd.responses) for nd in strategy.nodes)
    moves = sum(nd.reposition is not None for nd in strategy.nodes)
    assert report.edges_checked == answered + moves > 0


def test_a_close_in_moved_off_its_lanes_is_rejected(solved):
    game, strategy = solved
    i = _first(strategy, lambda nd: nd.rank == 0)
    s = strategy.nodes[i].anchor
    moved = np.repeat(_behind(game, s)[None, :], game.pursuers, axis=0)
    bad = _violations(game, _replace(strategy, i, positions=moved))
    for t in set(range(5)) - {s}:
        assert f"{_where(strategy, i)}: closes in but lane {s}->{t} is not blocked" in bad


def test_a_reposition_that_no_longer_holds_its_lane_is_rejected(solved):
    game, strategy = solved
    n = game.layout.n
    i = _first(strategy, lambda nd: nd.reposition is not None and len(nd.responses) < n - 1)
    s = strategy.nodes[i].anchor
    held = sorted(set(range(n)) - {s} - set(strategy.nodes[i].responses))
    moved = np.repeat(_behind(game, s)[None, :], game.pursuers, axis=0)
    bad = _violations(game, _replace(strategy, i, positions=moved))
    for t in held:
        assert f"{_where(strategy, i)}: lane {s}->{t} neither held nor answered" in bad


def test_a_response_too_far_for_the_pass_time_is_rejected(solved):
    game, strategy = solved
    i = _first(strategy, lambda nd: nd.responses)
    node = strategy.nodes[i]
    t, z = next(iter(node.responses.items()))
    far = strategy.nodes[z].positions + np.array([0.0, 5.0])
    broken = _replace(strategy, z, positions=far)
    x = node.positions
    y = strategy.nodes[node.reposition].positions if node.reposition is not None else x
    longest = max(max(math.dist(x[j], far[j]), math.dist(y[j], far[j])) for j in range(game.pursuers))
    reach = game.pursuer_speed * game.pass_time(node.anchor, t)
    assert longest > reach
    assert f"{_where(strategy, i)}: response to {t} needs a move of {longest:.9g} > {reach:.9g}" \
        in _violations(game, broken)


def test_ranks_that_do_not_decrease_are_rejected(solved):
    game, strategy = solved
    i = _first(strategy, lambda nd: nd.reposition is not None)
    y = strategy.nodes[i].reposition
    same = strategy.nodes[y].rank
    broken = _replace(strategy, i, rank=same)
    assert f"{_where(broken, i)}: reposition to node {y} of rank {same}, not lower" in _violations(game, broken)
    i = _first(strategy, lambda nd: nd.responses)
    t, z = next(iter(strategy.nodes[i].responses.items()))
    low = strategy.nodes[z].rank
    broken = _replace(strategy, i, rank=low)
    assert f"{_where(broken, i)}: response to {t} is node {z} of rank {low}, not lower" in _violations(game, broken)


def test_a_missing_response_is_rejected(solved):
    game, strategy = solved
    broken, i, s, t, responses = drop_a_response(strategy)
    assert f"{_where(strategy, i)}: lane {s}->{t} neither held nor answered" in _violations(game, broken)
    responses[t] = len(strategy.nodes) + 7  # a node that does not exist
    broken = _replace(strategy, i, responses=responses)
    assert f"{_where(strategy, i)}: lane {s}->{t} neither held nor answered" in _violations(game, broken)


def test_edges_to_the_wrong_anchor_or_nowhere_are_rejected(solved):
    game, strategy = solved
    i = _first(strategy, lambda nd: nd.reposition is not None and nd.responses)
    node = strategy.nodes[i]
    t, z = next(iter(node.responses.items()))
    other = _first(strategy, lambda nd: nd.anchor not in (t, node.anchor) and nd.rank < node.rank)
    broken = _replace(strategy, i, responses={**node.responses, t: other})
    assert (f"{_where(strategy, i)}: response to {t} is node {other} at anchor {strategy.nodes[other].anchor}"
            in _violations(game, broken))
    broken = _replace(strategy, i, reposition=z)
    assert f"{_where(strategy, i)}: reposition to node {z} at another anchor {t}" in _violations(game, broken)
    missing = len(strategy.nodes)
    broken = _replace(strategy, i, reposition=missing)
    assert f"{_where(strategy, i)}: reposition to missing node {missing}" in _violations(game, broken)
    broken = _replace(strategy, i, reposition=None)  # the evader waits: rank > 0 needs a move
    assert f"{_where(strategy, i)}: no reposition but rank {node.rank} != 0" in _violations(game, broken)


def test_positions_of_the_wrong_shape_are_rejected(solved):
    game, strategy = solved
    m = game.pursuers
    broken = _replace(strategy, 0, positions=np.zeros((m + 1, 2)))
    assert f"{_where(strategy, 0)}: positions must be finite ({m}, 2), got shape ({m + 1}, 2)" \
        in _violations(game, broken)
    broken = _replace(strategy, 0, positions=np.full((m, 2), np.nan))
    assert f"{_where(strategy, 0)}: positions must be finite ({m}, 2), got shape ({m}, 2)" \
        in _violations(game, broken)


def test_a_hub_that_is_not_a_node_everywhere_is_rejected(solved):
    game, strategy = solved
    broken = dataclasses.replace(strategy, hub=strategy.hub + 0.25)
    assert _violations(game, broken)[-1] == "hub is not a node at anchors [0, 1, 2, 3, 4]"
    at_zero = [i for i, nd in enumerate(strategy.nodes) if nd.anchor == 0
               and np.array_equal(nd.positions, strategy.hub)]
    broken = strategy
    for i in at_zero:  # a hair off the hub: every edge still holds, the hub does not
        broken = _replace(broken, i, positions=strategy.nodes[i].positions + 1e-12)
    assert at_zero and check_strategy(game, broken).violations == ("hub is not a node at anchors [0]",)


def test_a_speed_cap_above_the_game_is_rejected_and_every_faster_game_accepts(solved):
    game, strategy = solved
    k = strategy.caps.speed
    assert k == game.pursuer_speed
    slow = check_strategy(game.with_speed(0.9 * k), strategy)
    assert slow.violations == (f"the strategy moves at {k:.9g}, faster than the pursuer speed {0.9 * k:.9g}",)
    assert slow.nodes_checked == 0 and slow.edges_checked == 0
    assert all(check_strategy(game.with_speed(f * k), strategy).ok for f in (1.0, 1.5, 4.0))
    # without caps the strategy is checked at the game's own speed, where its geometry fails
    uncapped = dataclasses.replace(strategy, caps=Caps())
    bad = _violations(game.with_speed(0.9 * k), uncapped)
    assert all(v.startswith("node ") for v in bad)
    creeping = dataclasses.replace(strategy, caps=Caps(k, None, 2 * k))
    assert _violations(game, creeping) == (f"the strategy creeps at {2 * k:.9g}, faster than its top speed {k:.9g}",)


def test_a_false_close_in_far_from_the_anchor():
    game = kpdyn.Game(PENTAGON, 1, 0.5)
    node = StrategyNode(0, np.array([[0.0, 0.0]]), 0, None, {})
    report = check_strategy(game, Strategy((node,), None))
    # the centre lies in the regions of the two diagonals out of anchor 0, not of its sides
    assert report.violations == tuple(f"node 0 (anchor 0, rank 0): closes in but lane 0->{t} is not blocked"
                                      for t in (1, 4))
    near = StrategyNode(0, game.layout.anchors[:1] * 0.999, 0, None, {})  # within r = 0.01 of anchor 0
    assert check_strategy(kpdyn.Game(PENTAGON, 1, 0.5, capture_radius=0.01), Strategy((near,), None)).ok


def test_intercepts_agrees_with_a_fine_time_grid():
    """Brute force: pursuer at x catches the pass s->t iff min_tau |x - b(tau)| - (r + v_p tau) <= 0."""
    rng = np.random.default_rng(12)
    game = kpdyn.Game(PENTAGON, 1, 0.6, capture_radius=0.05)
    p, vp = game.layout.anchors, game.pursuer_speed
    tau = np.linspace(0.0, game.pass_time(0, 2), 20001)
    ball = p[0] + (p[2] - p[0]) / np.linalg.norm(p[2] - p[0]) * tau[:, None]
    decided = 0
    for x in rng.uniform(-1.5, 1.5, (400, 2)):
        gap = np.min(np.hypot(*(x - ball).T) - (0.05 + vp * tau))
        if abs(gap) > 1e-3:
            assert intercepts(game, 0, 2, x, 0.0) == (gap < 0), (x, gap)
            decided += 1
    assert decided > 350
    assert intercepts(game, 0, 2, p[2], 0.0) and not intercepts(game, 0, 2, 3 * p[0], 0.0)
    assert intercepts(game, 0, 2, p[0] + [0.04, 0.0], 0.0) and not intercepts(game, 0, 2, p[0] + [0.04, 0.0], 0.02)
