import math

import numpy as np
import pytest

import kpdyn


def test_regular_polygon_orientation():
    p = kpdyn.regular_polygon(5).anchors
    assert p.shape == (5, 2)
    np.testing.assert_allclose(p[0], [0.0, 1.0], atol=1e-15)
    # counter-clockwise: anchor 1 is to the left of anchor 0
    assert p[1][0] < 0
    np.testing.assert_allclose(np.hypot(p[:, 0], p[:, 1]), 1.0)


def test_lanes_and_pass_times():
    layout = kpdyn.regular_polygon(4, radius=2.0)
    assert len(layout.lanes) == 12
    game = kpdyn.Game(layout, 1, 0.5, evader_speed=2.0)
    assert game.pass_time(0, 1) == pytest.approx(2 * math.sqrt(2) / 2.0)
    assert game.speed_ratio == 0.25


@pytest.mark.parametrize("anchors, field", [
    ([[0, 0]], "at least 2"),
    ([[0, 0], [0, 0]], "coincide"),
    ([[0, 0], [np.nan, 1]], "not finite"),
    ([[0, 0, 0], [1, 1, 1]], "shape"),
    ("abc", "anchors"),
])
def test_bad_layouts(anchors, field):
    with pytest.raises(kpdyn.InvalidInputError, match=field):
        kpdyn.Layout(anchors)


@pytest.mark.parametrize("kwargs, field", [
    ({"pursuers": 0}, "pursuers"),
    ({"pursuers": 1.5}, "pursuers"),
    ({"pursuer_speed": 0.0}, "pursuer_speed"),
    ({"pursuer_speed": math.inf}, "pursuer_speed"),
    ({"evader_speed": -1.0}, "evader_speed"),
    ({"capture_radius": -0.1}, "capture_radius"),
    ({"capture_radius": math.nan}, "capture_radius"),
])
def test_bad_games(kwargs, field):
    base = {"layout": kpdyn.regular_polygon(4), "pursuers": 1, "pursuer_speed": 0.5}
    base.update(kwargs)
    with pytest.raises(ValueError, match=field):
        kpdyn.Game(**base)
