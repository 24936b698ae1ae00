import pytest
import numpy as np
from hypothesis import given, strategies as st

import kpdyn
from kpdyn.kinematic.regions import lane_set, margins, region_polygon


def brute_margin(game, points, samples=4001):
    """max over sampled ball times of (r + v_p tau - |x - b(tau)|), an independent oracle."""
    ls = lane_set(game)
    u = np.linspace(0.0, 1.0, samples)
    out = np.empty((len(points), len(ls)))
    for i in range(len(ls)):
        c = ls.starts[i] + (u * ls.lengths[i])[:, None] * ls.directions[i]
        rho = game.capture_radius + game.speed_ratio * u * ls.lengths[i]
        out[:, i] = (rho[None, :] - np.linalg.norm(points[:, None, :] - c[None], axis=-1)).max(axis=1)
    return out


@given(st.floats(0.05, 1.6), st.floats(0.0, 0.3), st.integers(3, 6))
def test_margin_matches_sampled_maximum(k, r, n):
    game = kpdyn.Game(kpdyn.regular_polygon(n), 1, k, capture_radius=r)
    pts = np.random.default_rng(n).uniform(-1.5, 1.5, (60, 2))
    exact = margins(lane_set(game), pts)
    sampled = brute_margin(game, pts)
    # sampling can only miss the maximum; the miss is at most (1 + k) * length / samples
    assert np.all(exact >= sampled - 1e-12)
    assert np.all(exact - sampled <= (1 + k) * 2.0 / 4000 + 1e-12)



def test_margin_sign_agrees_with_polygons():
    game = kpdyn.Game(kpdyn.regular_polygon(4), 1, 0.4)
    for lane in game.layout.lanes[:3]:
        inner = region_polygon(game, lane, inner=True, segments=512)
        outer = region_polygon(game, lane, inner=False, segments=512)
        # vertices of the inner polygon are inside (margin >= 0); of the outer, outside
        assert np.all(kpdyn.kinematic.lane_margin(game, lane, inner) >= -1e-12)
        assert np.all(kpdyn.kinematic.lane_margin(game, lane, outer) <= 1e-12)


@given(st.floats(0, 2 * np.pi), st.floats(-5, 5), st.floats(-5, 5), st.floats(0.2, 5))
def test_margin_invariant_under_similarity(angle, dx, dy, scale):
    game = kpdyn.Game(kpdyn.regular_polygon(5), 1, 0.37)
    moved = kpdyn.Game(game.layout.transformed(angle, (dx, dy), scale), 1, 0.37)
    pts = np.random.default_rng(0).uniform(-1, 1, (40, 2))
    c, s = np.cos(angle), np.sin(angle)
    pts2 = scale * pts @ np.array([[c, -s], [s, c]]).T + [dx, dy]
    np.testing.assert_allclose(margins(lane_set(moved), pts2), scale * margins(lane_set(game), pts),
                               atol=1e-9 * scale)


def test_blocked_lanes_uses_margin():
    game = kpdyn.Game(kpdyn.regular_polygon(4), 1, 0.5)
    p = game.layout.anchors
    # a pursuer on anchor 1 blocks every pass into 1 (margin k * length > 0), and only those
    blocked = kpdyn.kinematic.blocked_lanes(game, p[[1]])
    assert {(l.source, l.target) for l in blocked} >= {(0, 1), (2, 1), (3, 1)}
    assert all(l.source != 1 for l in blocked)  # margin 0 at the apex is not blocking


@pytest.mark.parametrize("k, r", [(0.3, 0.0), (0.8, 0.1), (1.3, 0.0), (0.05, 0.0)])
def test_exit_steps_match_a_sampled_ray(k, r):
    from kpdyn.kinematic.regions import exit_steps, level_hull, paired_margins

    game = kpdyn.Game(kpdyn.regular_polygon(5), 1, k, capture_radius=r)
    ls = lane_set(game)
    rng = np.random.default_rng(7)
    idx = rng.integers(0, len(ls), 3000)
    q, v = rng.uniform(-1.2, 1.2, (3000, 2)), rng.uniform(-1.5, 1.5, (3000, 2))
    inside = paired_margins(ls, idx, q) >= 1e-9
    idx, q, v = idx[inside], q[inside], v[inside]
    exact = exit_steps(level_hull(ls, 1e-9), idx, q, v)
    lam = np.linspace(0, 1, 2001)
    pts = (q[:, None] + lam[None, :, None] * v[:, None]).reshape(-1, 2)
    ok = (paired_margins(ls, np.repeat(idx, len(lam)), pts) >= 1e-9).reshape(-1, len(lam))
    sampled = np.where(ok.all(axis=1), 1.0, lam[np.argmin(ok, axis=1) - 1])
    # the superlevel set along a ray is an interval [0, exit]: sampling is within one step below
    assert np.all(exact >= sampled - 1e-12)
    assert np.all(exact - sampled <= lam[1] + 1e-12)
