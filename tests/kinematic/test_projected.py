"""Blocking sets as polygons (`kinematic.blocking`) and the targets projected onto them
(`kinematic.projected`, `solve(..., projected=True)`)."""

import itertools

import numpy as np
import pytest

import kpdyn
from kpdyn.kinematic._blocking_kernels import closest_points, polygon_distances
from kpdyn.kinematic.blocking import BlockingSets, _covers, level_samples
from kpdyn.kinematic.checker import check_strategy
from kpdyn.kinematic.projected import projected_targets
from kpdyn.kinematic.regions import lane_set, margins


def _blocks(game, s, x):
    """Whether each configuration `x (N, m, 2)` has a pursuer with margin >= 0 in every lane out of `s`."""
    ls = lane_set(game)
    out = [i for i, lane in enumerate(game.layout.lanes) if lane.source == s]
    return (margins(ls, x).max(axis=1)[:, out] >= 0.0).all(axis=1)


def _closest_by_sampling(x, p, samples=20001):
    """Nearest points of polygon `p`'s boundary, sampled evenly along every edge, and whether each
    point of `x` is inside (a point sees every vertex-to-vertex edge turning left)."""
    e = np.roll(p, -1, axis=0) - p
    t = np.linspace(0.0, 1.0, samples // len(p))
    boundary = (p[:, None] + t[None, :, None] * e[:, None]).reshape(-1, 2)
    near = boundary[np.hypot(*(x[:, None] - boundary[None]).transpose(2, 0, 1)).argmin(axis=1)]
    cross = e[None, :, 0] * (x[:, None, 1] - p[None, :, 1]) - e[None, :, 1] * (x[:, None, 0] - p[None, :, 0])
    return near, (cross >= 0).all(axis=1)


@pytest.mark.parametrize("seed", range(6))
def test_polygon_kernels_match_sampled_boundaries(seed):
    """The compiled nearest points and distances equal a sampled boundary's to its spacing, inside
    points are their own nearest points at distance 0, and a one-point set is its point."""
    rng = np.random.default_rng(seed)
    polygons = []
    for _ in range(3):
        angles = np.sort(rng.uniform(0, 2 * np.pi, rng.integers(3, 40)))
        polygons.append(rng.uniform(-1, 1, 2) + rng.uniform(0.1, 1.0) * np.c_[np.cos(angles), np.sin(angles)])
    polygons.append(rng.uniform(-1, 1, (1, 2)))
    x = rng.uniform(-2.5, 2.5, (400, 2))
    offsets = np.cumsum([0] + [len(p) for p in polygons])
    distances = polygon_distances(x, np.concatenate(polygons), offsets)
    for i, p in enumerate(polygons):
        found = closest_points(x, p)
        assert np.allclose(np.hypot(*(x - found).T), distances[:, i], rtol=0, atol=1e-15)
        if len(p) == 1:
            assert np.array_equal(found, np.broadcast_to(p[0], x.shape))
            continue
        near, inside = _closest_by_sampling(x, p)
        assert inside.any() and not inside.all()
        assert np.array_equal(found[inside], x[inside]) and (distances[inside, i] == 0).all()
        # the sampled boundary point is at most half a spacing from the true nearest one
        spacing = np.hypot(*(np.roll(p, -1, axis=0) - p).T).max() / (20001 // len(p) - 1)
        gap = np.hypot(*(x - near).T)[~inside]
        assert (distances[~inside, i] <= gap + 1e-12).all()
        assert (distances[~inside, i] >= gap - spacing / 2 - 1e-12).all()


@pytest.mark.parametrize("lanes, m, groups", [
    (4, 2, [(0,), (1,), (2,), (3,), (0, 1), (1, 2), (2, 3)]),
    (6, 3, [(i,) for i in range(6)] + [(i, i + 1) for i in range(5)] + [(0, 2)]),
    (5, 2, [(i,) for i in range(5)] + [(0, 1), (0, 2), (1, 2), (0, 1, 2), (3, 4)]),
])
def test_covers_match_brute_force(lanes, m, groups):
    """The pruned recursion finds exactly the labelled partitions into allowed groups that an
    enumeration of every lane-to-pursuer map keeps (groups closed under subsets, as regions that
    meet have subsets that meet)."""
    index = {g: i for i, g in enumerate(groups)}
    brute = set()
    for owner in itertools.product(range(m), repeat=lanes):
        blocks = [tuple(i for i in range(lanes) if owner[i] == j) for j in range(m)]
        if all(not b or b in index for b in blocks):
            brute.add(tuple(index[b] if b else -1 for b in blocks))
    found = list(_covers(lanes, m, index))
    assert len(found) == len(set(found)) and set(found) == brute and brute


@pytest.mark.parametrize("n, m, k, r", [(5, 2, 0.31, 0.0), (7, 3, 0.235, 0.0), (5, 2, 0.24, 0.05)])
def test_inscribed_blocking_sets_block_and_distances_are_one_lipschitz(n, m, k, r):
    game = kpdyn.Game(kpdyn.regular_polygon(n), m, k, capture_radius=r)
    rng = np.random.default_rng(7)
    low, high = game.layout.anchors.min(axis=0), game.layout.anchors.max(axis=0)
    for s in (0, 1):
        sets = BlockingSets(game, s, inner=True, segments=128)
        y = sets.sample_blocking(rng, 300, low, high)
        # inscribed polygons: every sampled member blocks every lane out of s (exact margins, up to
        # rounding of the polygon's vertices on the circles, 1e-12)
        assert np.allclose(sets(y), 0.0)
        out = [i for i, lane in enumerate(game.layout.lanes) if lane.source == s]
        assert (margins(lane_set(game), y).max(axis=1)[:, out] >= -1e-12).all()
        x = rng.uniform(low, high, (400, m, 2))
        z = x + rng.normal(scale=0.05, size=x.shape)
        moved = np.hypot(*(x - z).transpose(2, 0, 1)).max(axis=1)
        assert (np.abs(sets(x) - sets(z)) <= moved + 1e-12).all()
        # the nearest configuration is in the set, at the distance phi
        near = sets.nearest(x, inward=0.0)
        assert np.allclose(sets(near), 0.0, atol=1e-9)
        assert np.allclose(np.hypot(*(x - near).transpose(2, 0, 1)).max(axis=1), sets(x), atol=1e-9)


def test_level_samples_lie_on_the_level_set():
    game = kpdyn.Game(kpdyn.regular_polygon(7), 3, 0.235)
    sets = BlockingSets(game, 0)
    low, high = game.layout.anchors.min(axis=0), game.layout.anchors.max(axis=0)
    x = level_samples(sets, 0.01, 200, np.random.default_rng(3), low, high)
    assert len(x) > 50 and np.allclose(sets(x), 0.01, atol=1e-7)
    assert ((x >= low) & (x <= high)).all()


def test_projected_targets_block_every_lane_at_some_anchor():
    game = kpdyn.Game(kpdyn.regular_polygon(7), 3, 0.242)
    y = np.array(projected_targets(game, [0]))
    assert len(y) > 0
    blocking = np.array([_blocks(game, s, y) for s in range(game.layout.n)])
    assert blocking.any(axis=0).all()
    assert (margins(lane_set(game), y).max(axis=1).max(axis=1) > 0).all()


def test_projected_synthesis_wins_where_the_catalogue_alone_does_not_and_is_checked():
    """Heptagon, three pursuers, k = 0.245: below every speed the catalogue-only synthesis
    certifies on this code (its bracket's high is 0.2507). The win is re-checked independently."""
    game = kpdyn.Game(kpdyn.regular_polygon(7), 3, 0.245)
    sol = kpdyn.solve(game, projected=True)
    assert sol.outcome == "pursuers" and sol.stats["projected targets"] > 0
    assert check_strategy(game, sol.strategy).ok
    assert "projected" in sol.message


def test_projected_option_is_a_flag_and_kinematic_only():
    game = kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.32)
    won = kpdyn.solve(game, projected=True)  # a hub at once: no second synthesis
    assert won.outcome == "pursuers" and "projected targets" not in won.stats
    with pytest.raises(kpdyn.InvalidInputError, match="projected must be True or False"):
        kpdyn.solve(game, projected="yes")
    with pytest.raises(kpdyn.InvalidInputError, match="kinematic game only"):
        kpdyn.solve(game, limits=kpdyn.Limits(50.0), projected=True)
    with pytest.raises(kpdyn.InvalidInputError, match="projected must be True or False"):
        kpdyn.critical_speed(kpdyn.regular_polygon(5), 2, projected=2)
