"""Close-in walks with thin margins: the square at a = 5 sits just above the acceleration at which
a pursuer at rest can walk in through the dead ring, so its walk holds the side lanes by about
4e-5 only. The synthesis and the checker halve the walk's pieces where the bound is short
(`model.WALK_SPACING`, `checker.walk_holds(finest=...)`) instead of sampling it at a fixed r/32."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import kpdyn
from kpdyn.dynamic import Limits, lane_margin_from_rest
from kpdyn.dynamic.checker import check_strategy, walk_holds
from kpdyn.dynamic.model import DynamicModel, walk_points
from kpdyn.dynamic.solve import CREEP, creep_speed, solve
from kpdyn.simulate import simulate
from kpdyn.simulate.evaders import Departure, Evader

SQUARE = kpdyn.regular_polygon(4)
R = 0.05


def _side_lane(s=0, t=1):
    return next(lane for lane in SQUARE.lanes_from(s) if lane.target == t)


def _dense_margins(game, limits, lane, start, end, delay, count=20001):
    pts = np.asarray(start) + (np.asarray(end) - np.asarray(start)) * np.linspace(0, 1, count)[:, None]
    return lane_margin_from_rest(game, limits, lane, pts, delay=delay)


def test_the_thin_walk_needs_the_halving():
    """From the centre to anchor 0 at k = 0.8, a = 5 the side lane's margin dips to about 4e-5 near
    d = 0.1: below what samples r/32 apart can prove (r/64 = 7.8e-4), above what r/4096 can."""
    game, limits = kpdyn.Game(SQUARE, 1, 0.8, capture_radius=R), Limits(5.0)
    start = np.zeros(2)
    end = walk_points(game, 0, start[None])[0]
    delay = creep_speed(game, limits, CREEP) / 5.0
    dense = _dense_margins(game, limits, _side_lane(), start, end, delay)
    assert 1e-5 < dense.min() < 1e-4
    assert not walk_holds(game, limits, 0, 1, start, end, delay, 1e-12, R / 32)
    assert walk_holds(game, limits, 0, 1, start, end, delay, 1e-12, R / 32, finest=R / 4096)
    # the synthesis proves it too, and a much longer braking delay (the old creep, 1e-3) breaks it
    assert DynamicModel(game, limits, creep_speed(game, limits, CREEP)).closes_in(0, start[None], 1e-9)
    assert not DynamicModel(game, limits, creep_speed(game, limits, 1e-3)).closes_in(0, start[None], 1e-9)


def test_below_the_critical_acceleration_no_walk_holds():
    """At a = 4.9 the same walk's margin is negative (-1e-3): neither side proves it."""
    game, limits = kpdyn.Game(SQUARE, 1, 0.8, capture_radius=R), Limits(4.9)
    start = np.zeros(2)
    end = walk_points(game, 0, start[None])[0]
    assert _dense_margins(game, limits, _side_lane(), start, end, 0.0).min() < -5e-4
    assert not walk_holds(game, limits, 0, 1, start, end, 0.0, 1e-12, R / 32, finest=R / 4096)
    assert not DynamicModel(game, limits, creep_speed(game, limits, CREEP)).closes_in(0, start[None], 1e-9)


@settings(max_examples=60, deadline=None)
@given(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0), st.floats(0.0, 1.0), st.sampled_from([1, 2, 3]),
       st.floats(3.0, 20.0), st.floats(0.6, 1.3), st.floats(1e-6, 2e-3))
def test_a_proven_walk_holds_at_every_dense_sample(x, y, frac, target, a, k, brake):
    """Soundness of the halving, both copies: if the checker's `walk_holds` or the synthesis's
    `_walk_holds` proves a walk, the exact margin (branch and bound, within 1e-9) at each of 20,001
    points on it is at least the slack asked for."""
    game, limits = kpdyn.Game(SQUARE, 1, k, capture_radius=R), Limits(a)
    model = DynamicModel(game, limits, creep=brake * a)  # braking from the creep takes `brake`
    delay = model.delay
    p = SQUARE.anchors[0]
    start = np.array([x, y])
    end = p + (walk_points(game, 0, start[None])[0] - p) * (1 + frac * 8)  # ends near the anchor
    lane = _side_lane(0, target)
    dense = _dense_margins(game, limits, lane, start, end, delay)
    slack = 1e-7
    if walk_holds(game, limits, 0, target, start, end, delay, slack, R / 32, finest=R / 4096):
        assert dense.min() >= slack - 1e-9
    if model._walk_holds(lane, start, end, slack):
        assert dense.min() >= slack - 1e-9


class _AtRadius(Evader):
    """Waits at the first anchor until the pursuer is `radius` from it, then passes to `target`."""

    def __init__(self, radius: float, target: int):
        self.radius, self.target, self.left = radius, target, None

    def choose(self, view):
        p = view.game.layout.anchors[view.anchor]
        if self.left is not None:  # later rests: leave at once, the play is about the first one
            return Departure(view.time, view.targets[0])

        def dist(t):
            return float(np.hypot(*(view.positions_at(t)[0] - p)))

        lo, hi = view.time, view.capture_time
        if dist(lo) <= self.radius:
            self.left = lo
            return Departure(lo, self.target)
        for _ in range(80):  # the walk comes straight in: distance falls with time
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if dist(mid) > self.radius else (lo, mid)
        self.left = hi
        return Departure(hi, self.target)


@pytest.fixture(scope="module")
def thin():
    game, limits = kpdyn.Game(SQUARE, 1, 0.8, capture_radius=R), Limits(5.0)
    return game, limits, solve(game, limits, evader="none")


def test_square_at_a5_is_a_pursuer_win_at_k_08(thin):
    game, limits, sol = thin
    assert sol.outcome == "pursuers" and sol.check.ok and sol.strategy.caps.speed == 0.8
    # one node per anchor, the centre, closing in by the thin walk; it is refused at a = 4.9
    assert all(np.allclose(node.positions, 0.0, atol=1e-5) for node in sol.strategy.nodes)
    assert not check_strategy(game, Limits(4.9), sol.strategy).ok


@pytest.mark.parametrize("radius", [0.0992, 0.09, 0.11, 0.3])
@pytest.mark.parametrize("target", [1, 2, 3])
def test_double_integrators_catch_a_pass_made_at_the_dead_ring(thin, radius, target):
    """The simulator's double-integrator mover plays the strategy; the evader passes when the
    walker is `radius` from the anchor (0.0992: where the margin is least) on each lane."""
    game, limits, sol = thin
    evader = _AtRadius(radius, target)
    tl = simulate(game, sol.strategy, evader, start_anchor=0, limits=limits, max_passes=4)
    assert evader.left is not None and tl.captured
