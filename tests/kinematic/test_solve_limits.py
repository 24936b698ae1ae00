"""Work `solve` cannot finish is refused up front; the hub's pursuer labels; every phase timed."""

import numpy as np
import pytest

import kpdyn
from kpdyn import InvalidInputError
from kpdyn.kinematic.solve import _hub_roots, solve
from kpdyn.kinematic.synthesis import synthesise
from kpdyn.kinematic.catalog import centre, formation_catalog
from kpdyn.kinematic.formations import GroupCache
from kpdyn.kinematic.transitions import bottleneck_kernel


def _hub_roots_quadratic(syn, hub_index):
    """The former implementation, the oracle: every node scanned per anchor, rows by array_equal."""
    hub = syn.targets[hub_index]
    roots = []
    for s in range(len(syn.reached)):
        for i, node in enumerate(syn.nodes):
            if node.anchor != s:
                continue
            labels = []
            for row in hub:
                hits = [j for j in range(len(hub)) if j not in labels and np.array_equal(node.positions[j], row)]
                if not hits:
                    break
                labels.append(hits[0])
            if len(labels) == len(hub):
                roots.append((i, labels))
                break
    return hub, roots


@pytest.mark.parametrize("n, m, k", [(5, 2, 0.5), (5, 3, 0.6), (4, 3, 0.05), (6, 2, 0.6), (3, 1, 0.8)])
def test_hub_roots_match_the_quadratic_scan(n, m, k):
    game = kpdyn.Game(kpdyn.regular_polygon(n), m, k)
    cache = GroupCache(game)
    catalog = formation_catalog(game, cache=cache)
    targets = [f.positions for f in catalog] + [centre(game)]
    syn = synthesise(game, targets, [f.label for f in catalog] + ["centre"], assignment=bottleneck_kernel)
    assert syn.nodes
    for w in range(len(targets)):  # every target, including the centre: all its rows are equal
        hub, roots = _hub_roots(syn, w)
        _, expected = _hub_roots_quadratic(syn, w)
        assert [(i, list(labels)) for i, labels in roots] == [(i, list(labels)) for i, labels in expected]


def test_too_many_pursuers_are_refused_at_once():
    game = kpdyn.Game(kpdyn.regular_polygon(5), 1_000_000_000, 0.1)
    with pytest.raises(InvalidInputError, match=r"^pursuers must be at most n\(n-1\) = 20 for 5 anchors.*got 1000000000$"):
        kpdyn.solve(game)
    with pytest.raises(InvalidInputError, match=r"^pursuers must be at most"):
        kpdyn.solve(game, limits=kpdyn.Limits(10.0))
    with pytest.raises(InvalidInputError, match=r"^pursuers must be at most"):
        kpdyn.critical_speed(game.layout, 21)


def test_one_pursuer_per_lane_is_still_solved():
    sol = solve(kpdyn.Game(kpdyn.regular_polygon(3), 6, 0.2))
    assert sol.outcome == "pursuers"


@pytest.mark.parametrize("n, m, needle", [(33, 2, "GiB for its widest cut"), (65, 1, "at most 64")])
def test_a_search_that_cannot_finish_is_refused(n, m, needle):
    game = kpdyn.Game(kpdyn.regular_polygon(n), m, 0.999)  # above every angular bound: no evader certificate
    with pytest.raises(InvalidInputError, match=rf"^layout has {n} anchors.*{needle}"):
        solve(game)
    with pytest.raises(InvalidInputError, match=rf"^layout has {n} anchors"):
        kpdyn.critical_speed(game.layout, m)


def test_a_large_layout_the_angular_certificate_settles_is_answered():
    sol = solve(kpdyn.Game(kpdyn.regular_polygon(70), 1, 0.5))
    assert sol.outcome == "evader"


def test_every_phase_is_timed_and_printed(pentagon):
    calls = []
    sol = solve(kpdyn.Game(pentagon, 2, 0.5), progress=lambda phase, seconds: calls.append((phase, seconds)))
    assert list(sol.timings) == ["evader certificate", "formations", "synthesis", "hub", "check"]
    phases = [p for p, _ in calls]
    assert [p for p in phases if not p.startswith("synthesis round")] == list(sol.timings)
    assert any(p.startswith("synthesis round 1 (") for p in phases)
    assert all(s >= 0 for _, s in calls)
    line = sol.summary().splitlines()[-1]
    assert all(f"{phase} " in line for phase in sol.timings)


def test_dynamic_solve_times_its_phases(pentagon):
    sol = kpdyn.solve(kpdyn.Game(pentagon, 2, 0.5, capture_radius=0.05), limits=kpdyn.Limits(50.0))
    assert {"inner regions", "formations", "synthesis", "hub", "check"} <= set(sol.timings)
    sol = kpdyn.solve(kpdyn.Game(pentagon, 2, 0.2), limits=kpdyn.Limits(50.0))  # r = 0: certificates only
    assert sol.outcome == "evader" and "evader certificate" in sol.timings
