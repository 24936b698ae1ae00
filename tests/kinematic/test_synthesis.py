"""The attractor synthesis on its own (kpdyn.kinematic.synthesis), without solve.

Its nodes are checked edge by edge against the independent time-domain interception test of the
checker, and its exports are re-verified by `check_strategy`.
"""

import math

import numpy as np
import pytest

import kpdyn
from kpdyn.kinematic.catalog import centre, formation_catalog
from kpdyn.kinematic.checker import check_strategy, intercepts
from kpdyn.kinematic.formations import GroupCache
from kpdyn.kinematic.solve import _hub_roots
from kpdyn.kinematic.strategy import Caps, export_strategy
from kpdyn.kinematic.synthesis import KinematicModel, synthesise

PENTAGON = kpdyn.regular_polygon(5)


def _synthesis(game, **options):
    catalog = formation_catalog(game, cache=GroupCache(game, tol=1e-9))
    targets = [f.positions for f in catalog] + [centre(game)]
    return synthesise(game, targets, [f.label for f in catalog] + ["centre"], **options)


@pytest.fixture(scope="module")
def one_pursuer():
    game = kpdyn.Game(PENTAGON, 1, 0.815)
    return game, _synthesis(game)


@pytest.fixture(scope="module")
def two_pursuers():
    game = kpdyn.Game(PENTAGON, 2, 0.35)
    return game, _synthesis(game)


def _same_configuration(x, y):
    return sorted(map(tuple, np.asarray(x).tolist())) == sorted(map(tuple, np.asarray(y).tolist()))


def _assert_ranked(game, syn):
    """Every edge goes to a lower rank at the right anchor, every lane is held or answered within
    the pass time (pursuer labels followed through each edge's permutation)."""
    model, n, m = KinematicModel(game), game.layout.n, game.pursuers
    slack = 1e-9 * game.layout.scale
    for i, node in enumerate(syn.nodes):
        s, x = node.anchor, node.positions
        if node.rank == 0:
            assert node.reposition is None and model.closes_in(s, x, slack), i
            continue
        j, perm = node.reposition
        assert syn.nodes[j].anchor == s and syn.nodes[j].rank < node.rank, i
        assert sorted(perm.tolist()) == list(range(m))
        y = syn.nodes[j].positions[perm]  # pursuer q walks from x[q] to y[q]
        assert set(node.held) | set(node.responses) == set(range(n)) - {s}, i
        for t, q in node.held.items():
            assert intercepts(game, s, t, x[q], 0.0) and intercepts(game, s, t, y[q], 0.0), (i, t)
        for t, (z_id, perm_z) in node.responses.items():
            z = syn.nodes[z_id]
            assert z.anchor == t and z.rank < node.rank, (i, t)
            reach = game.pursuer_speed * game.pass_time(s, t)
            longest = max(np.hypot(*(x - z.positions[perm_z]).T).max(), np.hypot(*(y - z.positions[perm_z]).T).max())
            assert longest <= reach, (i, t, longest, reach)


def test_one_pursuer_just_above_cos_pi_over_5_reaches_a_hub(one_pursuer):
    game, syn = one_pursuer
    assert 0.815 > math.cos(math.pi / 5)
    assert syn.hub is not None and syn.reached[:, syn.hub].all()
    hub = syn.targets[syn.hub]
    for s in range(game.layout.n):
        assert any(nd.anchor == s and _same_configuration(nd.positions, hub) for nd in syn.nodes), s
    assert {nd.rank for nd in syn.nodes} >= {0, 1}


@pytest.mark.parametrize("case", ["one_pursuer", "two_pursuers"])
def test_every_synthesised_edge_lowers_the_rank_and_is_feasible(case, request):
    _assert_ranked(*request.getfixturevalue(case))


@pytest.mark.parametrize("case", ["one_pursuer", "two_pursuers"])
def test_exported_hub_strategy_passes_the_independent_checker(case, request):
    game, syn = request.getfixturevalue(case)
    hub, roots = _hub_roots(syn, syn.hub)
    assert sorted(syn.nodes[i].anchor for i, _ in roots) == list(range(game.layout.n))
    strategy = export_strategy(syn, roots, hub, Caps(game.pursuer_speed))
    report = check_strategy(game, strategy)
    assert report.ok, report.violations[:3]
    assert report.nodes_checked == len(strategy.nodes) and report.edges_checked > 0
    # exported with every node as a root (no hub): still a valid strategy from its own nodes
    everything = export_strategy(syn, [(i, range(game.pursuers)) for i in range(len(syn.nodes))])
    assert len(everything.nodes) >= len(syn.nodes) and check_strategy(game, everything).ok


def test_below_the_angular_bound_one_pursuer_gets_no_node():
    """k = 0.7 < cos(pi/5) = 0.809: one pursuer's arc 2 arcsin(0.7) cannot cover the 108 degrees of
    lanes out of a pentagon anchor, so nothing blocks and nothing can be grown: the only nodes are
    the pursuer standing on the ball's anchor (a capture; the formation against the lanes leaving
    the other four anchors)."""
    game = kpdyn.Game(PENTAGON, 1, 0.7)
    assert 2 * math.asin(0.7) < 3 * math.pi / 5
    syn = _synthesis(game)
    assert syn.hub is None and syn.rounds <= 1
    for node in syn.nodes:
        assert node.rank == 0 and np.array_equal(node.positions[0], PENTAGON.anchors[node.anchor])
    assert sorted(node.anchor for node in syn.nodes) == list(range(5))


def test_no_rounds_means_close_ins_only(one_pursuer):
    game, full = one_pursuer
    syn = _synthesis(game, max_rounds=0)
    assert syn.rounds == 0 and syn.nodes and all(nd.rank == 0 for nd in syn.nodes)
    assert syn.hub is None and len(syn.nodes) < len(full.nodes)


def test_rounds_past_the_steady_ones_run_only_while_they_gain():
    """(6, 3) at k = 0.3, searched at every anchor: the most anchors any target is reached at goes
    2, 5, 5, 5 and the hub comes in round 4. Past `steady_rounds`, a round runs only after a round
    that gained, so with 2 steady rounds the search stops after round 2 (no gain), with 4 it finds
    the hub, and `max_rounds` stays a hard bound. (The rotation-symmetric search, below, takes
    another path: it finds this hub in round 1.)"""
    game = kpdyn.Game(kpdyn.regular_polygon(6), 3, 0.3)
    full = _synthesis(game, symmetric=False)
    assert full.hub is not None and full.rounds == 4
    stalled = _synthesis(game, symmetric=False, steady_rounds=2)
    assert stalled.hub is None and stalled.rounds == 2
    # round 1 gained (2 -> 5 anchors), round 2 did not
    assert _synthesis(game, symmetric=False, steady_rounds=1).rounds == 2
    assert _synthesis(game, symmetric=False, steady_rounds=4).hub == full.hub
    capped = _synthesis(game, symmetric=False, max_rounds=3)
    assert capped.hub is None and capped.rounds == 3


def test_progress_reports_every_round(two_pursuers):
    game, full = two_pursuers
    calls = []
    syn = _synthesis(game, progress=lambda rounds, nodes: calls.append((rounds, nodes)))
    assert [r for r, _ in calls] == list(range(1, syn.rounds + 1))
    assert [c for _, c in calls] == sorted(c for _, c in calls) and calls[-1][1] == len(syn.nodes)
    assert len(syn.nodes) == len(full.nodes) and syn.hub == full.hub  # deterministic


def test_guards_close_in_at_once():
    """n - 1 pursuers win at any speed (theorem 2): a hub of rank-0 nodes, no round needed."""
    game = kpdyn.Game(kpdyn.regular_polygon(4), 3, 0.05)
    syn = _synthesis(game)
    assert syn.hub is not None and syn.rounds == 0
    assert all(nd.rank == 0 for nd in syn.nodes)
    hub, roots = _hub_roots(syn, syn.hub)
    assert check_strategy(game, export_strategy(syn, roots, hub, Caps(0.05))).ok


@pytest.mark.parametrize("n, m, k", [(5, 1, 0.82), (6, 2, 0.36), (5, 2, 0.3095), (7, 3, 0.3), (7, 3, 0.2)])
def test_rotation_symmetric_search_agrees_with_the_full_one(n, m, k):
    """Searching anchor 0 alone and rotating its nodes to the other anchors gives the same
    verdict as searching every anchor, every anchor gets the images of anchor 0's nodes, and the
    hub strategy passes the checker. (Same verdict on all 225 cases of n = 5..8, m = 1..3,
    k = 0.15..0.87 in steps of 0.03, measured once; these are a few of them.)"""
    game = kpdyn.Game(kpdyn.regular_polygon(n), m, k)
    full, syn = _synthesis(game, symmetric=False), _synthesis(game)
    assert syn.symmetric and not full.symmetric
    assert (syn.hub is None) == (full.hub is None)
    per_anchor = np.bincount([node.anchor for node in syn.nodes], minlength=n)
    assert len(set(per_anchor.tolist())) == 1
    assert all(syn.reached[s].sum() == syn.reached[0].sum() for s in range(n))
    if syn.hub is not None:
        hub, roots = _hub_roots(syn, syn.hub)
        assert sorted(syn.nodes[i].anchor for i, _ in roots) == list(range(n))
        report = check_strategy(game, export_strategy(syn, roots, hub, Caps(game.pursuer_speed)))
        assert report.ok, report.violations[:3]


def test_symmetric_search_needs_rotations_and_the_kinematic_model():
    rng = np.random.default_rng(5)
    irregular = kpdyn.Game(kpdyn.Layout(rng.uniform(size=(5, 2))), 2, 0.4)
    assert not _synthesis(irregular).symmetric
    game = kpdyn.Game(PENTAGON, 1, 0.82)
    assert not _synthesis(game, model=KinematicModel(game)).symmetric  # a model of the caller's
