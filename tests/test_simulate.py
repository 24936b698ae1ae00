"""kpdyn.simulate: certified strategies capture every evader policy; exact capture times."""

import math

import numpy as np
import pytest

import kpdyn
from kpdyn.dynamic import Limits
from kpdyn.kinematic.checker import intercepts
from kpdyn.simulate import AdversarialEvader, EventKind, GreedyEvader, RandomEvader, simulate
from kpdyn.simulate.motion import first_entry
from kpdyn.simulate.movers import KinematicMover


@pytest.fixture(scope="module")
def pentagon():
    game = kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.35)
    return game, kpdyn.solve(game).strategy


@pytest.fixture(scope="module")
def square():
    game = kpdyn.Game(kpdyn.regular_polygon(4), 1, 0.75)
    return game, kpdyn.solve(game).strategy


@pytest.fixture(scope="module")
def dynamic_pentagon():
    game = kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.35, capture_radius=0.05)
    limits = Limits(50.0)
    sol = kpdyn.solve(game, limits=limits)
    assert sol.outcome == "pursuers"
    return game, sol.strategy, limits


def assert_exact_capture(game, tl, samples=4000):
    """Captured at a finite time, a pursuer within r (+1e-9) of the ball then, and (brute force
    over a time grid) no pursuer within r of the ball at any earlier time."""
    assert tl.captured and math.isfinite(tl.capture_time)
    ball, x = tl.state_at(tl.capture_time)
    assert np.hypot(*(x - ball).T).min() <= game.capture_radius + 1e-9
    assert np.allclose(tl.capture_point, ball, atol=1e-12)
    times = np.linspace(0.0, tl.capture_time * (1 - 1e-7), samples)
    b, xs = tl.sample(times)
    gaps = np.hypot(*(xs - b[:, None, :]).transpose(2, 0, 1)).min(axis=1)
    assert gaps.min() > game.capture_radius


EVADERS = [lambda: RandomEvader(seed=0), lambda: RandomEvader(seed=1), lambda: RandomEvader(seed=7),
           GreedyEvader, lambda: AdversarialEvader(depth=2, departure_samples=3)]


@pytest.mark.parametrize("make", EVADERS, ids=["random0", "random1", "random7", "greedy", "adversarial"])
@pytest.mark.parametrize("case", ["pentagon", "square"])
def test_certified_strategy_captures(case, make, request):
    game, strategy = request.getfixturevalue(case)
    for anchor in range(game.layout.n):
        tl = simulate(game, strategy, make(), start_anchor=anchor, max_passes=50)
        assert_exact_capture(game, tl)
        assert tl.passes <= 50 and tl.events[-1].kind is EventKind.CAPTURE
        assert EventKind.LOST.value not in {e.kind.value for e in tl.events}  # certified: never lost


def test_adversary_escapes_only_below_certified_speed(pentagon):
    game, strategy = pentagon
    slow = simulate(game.with_speed(0.25), strategy, AdversarialEvader(3, 4), start_anchor=0, max_passes=60)
    assert not slow.captured and slow.passes == 60
    assert slow.evader_stats["escape proven"] and slow.evader_stats["plays searched"] > 0
    fair = simulate(game, strategy, AdversarialEvader(3, 4), start_anchor=0, max_passes=60)
    assert fair.captured and not fair.evader_stats["escape proven"]
    assert_exact_capture(game, fair)


def test_state_at_is_continuous(pentagon):
    game, strategy = pentagon
    tl = simulate(game.with_speed(0.25), strategy, GreedyEvader(), start_anchor=2, max_passes=12)
    times = np.linspace(0.0, tl.end_time, 20001)
    ball, x = tl.sample(times)
    dt = times[1] - times[0]
    steps = np.hypot(*np.diff(x, axis=0).transpose(2, 0, 1))
    assert steps.max() <= 0.25 * dt * (1 + 1e-9) + 1e-12
    assert np.hypot(*np.diff(ball, axis=0).T).max() <= game.evader_speed * dt * (1 + 1e-9) + 1e-12
    assert np.allclose(tl.state_at(-1.0)[1], tl.state_at(0.0)[1]) and np.allclose(tl.state_at(1e9)[0], ball[-1])


def test_start_off_the_strategy_walks_to_the_hub(pentagon):
    game, strategy = pentagon
    tl = simulate(game, strategy, RandomEvader(seed=4), start_anchor=1, start_positions=[[1.5, 1.5], [-1.5, -1.0]])
    assert tl.events[1].kind is EventKind.HUB
    assert_exact_capture(game, tl)
    assert np.allclose(tl.state_at(0.0)[1], [[1.5, 1.5], [-1.5, -1.0]])


def test_dynamic_play_captures_and_respects_bounds(dynamic_pentagon):
    game, strategy, limits = dynamic_pentagon
    for make in (lambda: RandomEvader(seed=2), GreedyEvader, lambda: AdversarialEvader(2, 2)):
        tl = simulate(game, strategy, make(), start_anchor=1, limits=limits, max_passes=30)
        assert_exact_capture(game, tl)
        dt = 2e-3
        times = np.arange(0.0, tl.capture_time, dt)
        _, x = tl.sample(times)
        speed = np.hypot(*np.diff(x, axis=0).transpose(2, 0, 1)) / dt
        accel = np.hypot(*(x[2:] - 2 * x[1:-1] + x[:-2]).transpose(2, 0, 1)) / dt ** 2
        assert speed.max() <= game.pursuer_speed * (1 + 1e-6)
        assert accel.max() <= limits.max_acceleration * (1 + 1e-6)


def test_kinematic_interception_matches_the_checker():
    """The simulator's interception time exists exactly when the checker's quadratic says so."""
    game = kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.4)
    mover = KinematicMover(game, 0.0)
    rng = np.random.default_rng(5)
    points = rng.uniform(-1.3, 1.3, size=(400, 2))
    for s, t in [(0, 2), (1, 4), (3, 2)]:
        for pt in points:
            tau = mover.intercept_time(pt, s, t)
            assert (tau is not None) == intercepts(game, s, t, pt, 0.0)
            if tau is not None:
                p = game.layout.anchors
                ball = p[s] + (p[t] - p[s]) * tau / game.pass_time(s, t)
                assert np.hypot(*(pt - ball)) <= game.pursuer_speed * tau + 1e-9


def test_first_entry_against_brute_force():
    rng = np.random.default_rng(11)
    grid = np.linspace(0.0, 1.0, 20001)
    for _ in range(300):
        c0, c1 = rng.normal(size=2), rng.normal(size=2) * 2
        c2 = rng.normal(size=2) * rng.choice([0.0, 2.0])
        radius = rng.uniform(0.05, 0.5)
        hit = first_entry(c0, c1, c2, radius, 1.0)
        d = np.hypot(*(c0[:, None] + c1[:, None] * grid + c2[:, None] * grid ** 2))
        inside = np.flatnonzero(d <= radius)
        if hit is None:
            assert d.min() > radius - 1e-6
        else:
            w = c0 + c1 * hit + c2 * hit * hit
            assert abs(np.hypot(*w) - radius) <= 1e-9 or hit == 0.0
            assert inside.size == 0 or grid[inside[0]] >= hit - 1e-4


def test_invalid_input_is_rejected(pentagon):
    game, strategy = pentagon
    with pytest.raises(kpdyn.InvalidInputError, match="start_anchor"):
        simulate(game, strategy, GreedyEvader(), start_anchor=5)
    with pytest.raises(kpdyn.InvalidInputError, match="start_positions"):
        simulate(game, strategy, GreedyEvader(), start_anchor=0, start_positions=[[0, 0]])
    with pytest.raises(kpdyn.InvalidInputError, match="limits.norm"):
        simulate(game, strategy, GreedyEvader(), start_anchor=0, limits=Limits(10.0, norm="box"))
    with pytest.raises(kpdyn.InvalidInputError, match="pursuer"):
        simulate(kpdyn.Game(game.layout, 3, 0.35), strategy, GreedyEvader(), start_anchor=0)
    with pytest.raises(kpdyn.InvalidInputError, match="depth"):
        AdversarialEvader(depth=0)


def test_no_passes_allowed_ends_at_once(pentagon):
    game, strategy = pentagon
    tl = simulate(game, strategy, GreedyEvader(), start_anchor=0, max_passes=0)
    assert not tl.captured and tl.passes == 0 and math.isnan(tl.capture_time) and tl.end_time == 0.0
