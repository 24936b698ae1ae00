"""The dead ring: every certified close-in walk crosses each circle where some point holds every lane."""

import math

import numpy as np
import pytest

import kpdyn
from kpdyn.dynamic import Limits, solve
from kpdyn.dynamic.close_in import close_in_ring
from kpdyn.dynamic.model import walk_points

SQUARE = kpdyn.Game(kpdyn.regular_polygon(4), 1, 1.1, capture_radius=0.05)


def test_every_certified_walk_crosses_rings_that_hold():
    """A certified rank-0 walk from x to its stop q holds every lane at rest at each point, so on
    every circle it crosses some point has a positive margin; sampling the circle at `A` angles
    loses at most `pi d / A` (the margin is 1-Lipschitz)."""
    limits = Limits(5.0)
    sol = solve(SQUARE, limits, evader="none")
    assert sol.outcome == "pursuers"
    walks = 0
    for node in sol.strategy.nodes:
        if node.rank != 0:
            continue
        s, x = node.anchor, np.asarray(node.positions, float)
        p = SQUARE.layout.anchors[s]
        far, near = float(np.hypot(*(x[0] - p))), float(np.hypot(*(walk_points(SQUARE, s, x)[0] - p)))
        if far <= SQUARE.capture_radius * 1.05:
            continue  # captured where it stands
        radii = np.linspace(max(near, SQUARE.capture_radius * 1.05), far, 12)
        ring = close_in_ring(SQUARE, limits, s, radii=radii, angles=361)
        assert np.all(ring.margins >= -math.pi * radii / 361), (s, ring.margins)
        walks += 1
    assert walks > 0


@pytest.mark.parametrize("a, k, dead", [(2.0, 1.0, True), (5.0, 0.7, True), (5.0, 0.75, False), (5.0, 1.0, False),
                                         (4.9, 0.8, True), (10.0, 0.64, True), (10.0, 0.7, False)])
def test_the_square_rings_where_the_pursuer_boundary_sits(a, k, dead):
    """The square's pursuer boundary (k_high = 1.17 at a = 2, 0.80 at a = 5, 0.65 at a = 10) lies just
    above where the dead ring opens (1.169, 0.707, 0.647): below it no walk at rest gets within r
    of an anchor. Just under a = 5 it is dead at k = 0.8 (the margin near 0.1 from the corner is
    set by the acceleration more than by the speed)."""
    game = kpdyn.Game(kpdyn.regular_polygon(4), 1, k, capture_radius=0.05)
    _, margin = close_in_ring(game, Limits(a)).worst
    assert (margin < 0) == dead


def test_bad_input_names_the_field():
    with pytest.raises(kpdyn.InvalidInputError, match="anchor"):
        close_in_ring(SQUARE, Limits(5.0), 4)
    with pytest.raises(kpdyn.InvalidInputError, match="radii"):
        close_in_ring(SQUARE, Limits(5.0), radii=[0.01, 0.2])
    with pytest.raises(kpdyn.InvalidInputError, match="angles"):
        close_in_ring(SQUARE, Limits(5.0), angles=3)
