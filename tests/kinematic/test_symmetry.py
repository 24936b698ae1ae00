"""Layout symmetries, and the catalogue solving one lane set per orbit."""

import numpy as np
import pytest

import kpdyn
from kpdyn.kinematic.catalog import formation_catalog
from kpdyn.kinematic.formations import GroupCache
from kpdyn.kinematic.regions import margins
from kpdyn.kinematic.symmetry import anchor_rotations, configuration_images, layout_symmetries, rotation_closure


@pytest.mark.parametrize("n", [3, 4, 5, 8, 12])
def test_regular_polygon_has_its_dihedral_group(n):
    layout = kpdyn.regular_polygon(n).transformed(rotation=0.3, shift=(2.0, -1.0), scale=3.0)
    found = layout_symmetries(layout)
    assert len(found) == 2 * n - 1  # every rotation and reflection but the identity
    assert len({g.perm for g in found}) == 2 * n - 1
    for g in found:
        assert np.allclose(g.apply(layout.anchors), layout.anchors[list(g.perm)], atol=1e-12)
        assert np.allclose(g.matrix @ g.matrix.T, np.eye(2), atol=1e-12)


def test_irregular_layouts_have_none_and_a_rectangle_has_three():
    rng = np.random.default_rng(7)
    assert layout_symmetries(kpdyn.Layout(rng.uniform(size=(6, 2)))) == []
    rectangle = kpdyn.Layout([[0, 0], [2, 0], [2, 1], [0, 1]])
    perms = sorted(g.perm for g in layout_symmetries(rectangle))
    assert perms == sorted([(1, 0, 3, 2), (3, 2, 1, 0), (2, 3, 0, 1)])  # two mirrors, a half turn
    nearly = kpdyn.Layout(kpdyn.regular_polygon(5).anchors + np.array([[1e-6, 0]] + [[0, 0]] * 4))
    assert layout_symmetries(nearly) == []  # 1e-6 of the diameter is a real asymmetry


def _catalogue_by_search(game):
    """The catalogue with every lane set searched: symmetries switched off."""
    from kpdyn.kinematic import catalog

    saved = catalog.layout_symmetries
    catalog.layout_symmetries = lambda layout: []
    try:
        return formation_catalog(game)
    finally:
        catalog.layout_symmetries = saved


@pytest.mark.parametrize("n, m, k", [(5, 2, 0.32), (6, 2, 0.45), (7, 3, 0.26), (6, 1, 0.9)])
def test_catalogue_by_symmetry_equals_the_searched_one(n, m, k):
    game = kpdyn.Game(kpdyn.regular_polygon(n), pursuers=m, pursuer_speed=k)
    fast, slow = formation_catalog(game), _catalogue_by_search(game)
    assert [f.label for f in fast] == [f.label for f in slow]
    ls = GroupCache(game).lanes
    index = {(lane.source, lane.target): i for i, lane in enumerate(game.layout.lanes)}
    for f, g in zip(fast, slow):
        assert abs(f.margin - g.margin) <= 1e-9 * game.layout.scale
        # the image is a real formation: each pursuer blocks its group with the stated margin
        for j, group in enumerate(f.groups):
            if group:
                at = margins(ls, f.positions[j])[[index[(l.source, l.target)] for l in group]]
                assert at.min() >= f.margin - 1e-12
        assert {l for group in f.groups for l in group} == set(f.lanes)


def test_one_search_per_orbit(monkeypatch):
    """The regular 8-gon's 8 single-anchor sets are one orbit: one partition search, not eight."""
    from kpdyn.kinematic import catalog

    calls = []
    search = catalog.formation_for_lanes
    monkeypatch.setattr(catalog, "formation_for_lanes", lambda *a, **kw: calls.append(kw["label"]) or search(*a, **kw))
    game = kpdyn.Game(kpdyn.regular_polygon(8), pursuers=3, pursuer_speed=0.45)
    found = catalog.formations_of(game, "anchor", [(s,) for s in range(8)], GroupCache(game))
    assert calls == ["anchor 0"]
    assert [f.label for f in found] == [f"anchor {s}" for s in range(8)]


@pytest.mark.parametrize("n", [3, 5, 8, 13])
def test_anchor_rotations_send_anchor_zero_everywhere_and_compose(n):
    layout = kpdyn.regular_polygon(n).transformed(rotation=0.7, shift=(-1.0, 4.0), scale=2.0)
    rotations = anchor_rotations(layout)
    assert rotations is not None and len(rotations) == n
    perm = np.array([g.perm for g in rotations])
    assert list(perm[:, 0]) == list(range(n)) and list(perm[0]) == list(range(n))
    for s in range(n):
        assert np.linalg.det(rotations[s].matrix) == pytest.approx(1.0, abs=1e-12)
        for u in range(n):  # g[s] after g[u] is g[perm[s, u]]
            assert list(perm[s][perm[u]]) == list(perm[perm[s, u]])
        # an image of an anchor is that anchor exactly (snapped), other points move by the rotation
        assert np.array_equal(rotations[s].apply(layout.anchors), layout.anchors[perm[s]])


def test_no_anchor_rotations_without_a_transitive_rotation_group():
    rng = np.random.default_rng(3)
    assert anchor_rotations(kpdyn.Layout(rng.uniform(size=(5, 2)))) is None
    # a rectangle's half turn sends anchor 0 to anchor 2 only
    assert anchor_rotations(kpdyn.Layout([[0, 0], [2, 0], [2, 1], [0, 1]])) is None


def test_closure_adds_the_missing_images_and_images_match_rows():
    layout = kpdyn.regular_polygon(6)
    rotations = anchor_rotations(layout)
    rng = np.random.default_rng(11)
    a = rng.uniform(-0.5, 0.5, size=(2, 2))
    # a and its half turn, the latter with its rows swapped: the closure adds the other four turns
    configurations = np.array([a, rotations[3].apply(a)[::-1]])
    assert configuration_images(rotations, configurations, layout.scale) is None  # not closed
    closed, added = rotation_closure(rotations, configurations, layout.scale)
    assert len(closed) == 6 and sorted(s for _, s in added) == [1, 2, 4, 5]
    image, rows = configuration_images(rotations, closed, layout.scale)
    for s, g in enumerate(rotations):
        assert sorted(image[s]) == list(range(6))  # each rotation permutes the configurations
        for w in range(6):
            assert np.allclose(g.apply(closed[w]), closed[image[s, w]][rows[s, w]], atol=1e-12)
    assert list(image[3][:2]) == [1, 0] and list(rows[3, 0]) == [1, 0]


def test_near_equal_configurations_each_get_their_own_image():
    """Two configurations 1e-13 apart (a formation found twice, up to rounding) both match both
    images; the maximum matching still gives every one of them an image of its own."""
    layout = kpdyn.regular_polygon(5)
    rotations = anchor_rotations(layout)
    a = np.array([[0.1, 0.2], [-0.3, 0.05]])
    orbit = np.array([g.apply(a) for g in rotations])
    configurations = np.concatenate([orbit, orbit + 1e-13])[[0, 5, 1, 6, 2, 7, 3, 8, 4, 9]]
    closed, added = rotation_closure(rotations, configurations, layout.scale)
    assert added == [] and len(closed) == 10
    image, rows = configuration_images(rotations, closed, layout.scale)
    for s in range(5):
        assert sorted(image[s]) == list(range(10))
