"""The simulator's jerk-limited movers: Ruckig's phases read off exactly, cubic first contact,
and certified jerk-limited strategies played against the adversarial evader."""

import math

import numpy as np
import pytest
from ruckig import ControlInterface, InputParameter, Ruckig, Trajectory

import kpdyn
from kpdyn.dynamic import Limits, check_strategy, solve
from kpdyn.dynamic.motion_models import JerkLimited
from kpdyn.simulate import AdversarialEvader, EventKind, simulate
from kpdyn.simulate.line_moves import position_at, rest_to_rest, velocity_change
from kpdyn.simulate.motion import LegKind, first_entry
from kpdyn.simulate.movers import DynamicMover

from .test_simulate import assert_exact_capture


def _ruckig(p1=None, v0=0.0, a0=0.0, v1=None, v=1.0, a=2.0, j=10.0):
    inp, tr = InputParameter(1), Trajectory(1)
    inp.current_position, inp.current_velocity, inp.current_acceleration = [0.0], [v0], [a0]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [v], [a], [j]
    if v1 is None:
        inp.target_position, inp.target_velocity = [p1], [0.0]
    else:
        inp.control_interface = ControlInterface.Velocity
        inp.target_velocity = [v1]
    Ruckig(1).calculate(inp, tr)
    return tr


@pytest.mark.parametrize("d, v, a, j", [(2.0, 1.0, 1.0, 5.0), (0.05, 1.0, 1.0, 5.0), (3.0, 0.7, 2.0, 1e9),
                                        (0.4, 2.0, 1.0, math.inf), (1.0, 1.0, 1.0, 0.5)])
def test_rest_to_rest_phases_are_ruckigs_trajectory(d, v, a, j):
    """Sampled at 400 times, the phases equal Ruckig's own evaluator (to 1e-9) and end at rest at d."""
    phases = rest_to_rest(d, v, a, None if math.isinf(j) else j)
    tr = _ruckig(p1=d, v=v, a=a, j=j)
    assert sum(ph.duration for ph in phases) == pytest.approx(tr.duration, rel=1e-12)
    for s in np.linspace(0.0, tr.duration, 400):
        p, w = position_at(phases, float(s))
        (q,), (u,), _ = tr.at_time(float(s))
        assert abs(p - q) <= 1e-9 and abs(w - u) <= 1e-9
    end, speed = position_at(phases, tr.duration)
    assert end == pytest.approx(d, abs=1e-12) and abs(speed) <= 1e-12


@pytest.mark.parametrize("v0, a0", [(0.3, 0.2), (0.3, -0.4), (0.01, 0.3), (0.9, 0.0)])
def test_a_stop_from_a_creep_state_matches_ruckig_and_the_models_bound(v0, a0):
    v, a, j = 1.0, 2.0, 10.0
    phases = velocity_change(v0, a0, 0.0, v, a, j)
    tr = _ruckig(v0=v0, a0=a0, v1=0.0, v=v, a=a, j=j)
    for s in np.linspace(0.0, tr.duration, 200):
        p, w = position_at(phases, float(s))
        (q,), (u,), _ = tr.at_time(float(s))
        assert abs(p - q) <= 1e-9 and abs(w - u) <= 1e-9
    model = JerkLimited(v, a, j)
    if abs(a0) <= model.creep_acceleration(v0) and v0 <= 0.5:  # a creep state: the bound holds
        assert tr.duration <= model.brake_time(v0) * (1 + 1e-12)


def test_first_entry_with_jerk_against_brute_force():
    rng = np.random.default_rng(12)
    grid = np.linspace(0.0, 1.0, 20001)
    for _ in range(300):
        c0, c1 = rng.normal(size=2), rng.normal(size=2) * 2
        c2, c3 = rng.normal(size=2), rng.normal(size=2) * rng.choice([0.0, 3.0])
        radius = rng.uniform(0.05, 0.5)
        hit = first_entry(c0, c1, c2, radius, 1.0, c3)
        d = np.hypot(*(c0[:, None] + c1[:, None] * grid + c2[:, None] * grid ** 2 + c3[:, None] * grid ** 3))
        inside = np.flatnonzero(d <= radius)
        if hit is None:
            assert d.min() > radius - 1e-6
        else:
            w = c0 + c1 * hit + c2 * hit ** 2 + c3 * hit ** 3
            assert abs(np.hypot(*w) - radius) <= 1e-9 or hit == 0.0
            assert inside.size == 0 or grid[inside[0]] >= hit - 1e-4


@pytest.fixture(scope="module")
def jerky_square():
    game = kpdyn.Game(kpdyn.regular_polygon(4), 1, 1.3, capture_radius=0.05)
    limits = Limits(5.0, max_jerk=50.0)
    sol = solve(game, limits, evader="none")
    assert sol.outcome == "pursuers" and sol.strategy.caps.jerk == 50.0
    assert check_strategy(game, limits, sol.strategy).ok
    return game, sol.strategy, limits


def _bounds(tl, dt=1e-3):
    """Largest speed, acceleration and jerk of the played motion, by finite differences."""
    times = np.arange(0.0, tl.capture_time, dt)
    _, x = tl.sample(times)
    d1 = np.diff(x, axis=0) / dt
    d2 = np.diff(x, n=2, axis=0) / dt ** 2
    d3 = np.diff(x, n=3, axis=0) / dt ** 3
    return (np.hypot(*d1.transpose(2, 0, 1)).max(), np.hypot(*d2.transpose(2, 0, 1)).max(),
            np.hypot(*d3.transpose(2, 0, 1)).max() if len(d3) else 0.0)


def test_a_certified_jerk_limited_strategy_captures_from_every_anchor(jerky_square):
    game, strategy, limits = jerky_square
    for start in range(game.layout.n):
        tl = simulate(game, strategy, AdversarialEvader(3, 4), start_anchor=start, limits=limits, max_passes=40)
        assert_exact_capture(game, tl)
        assert EventKind.LOST.value not in {e.kind.value for e in tl.events}
        assert not tl.evader_stats["escape proven"] and tl.evader_stats["plays searched"] > 0


def test_jerk_limited_play_keeps_its_bounds_and_starts_off_the_hub(jerky_square):
    """From far off the strategy the pursuer walks to the hub (full jerk-limited moves), then plays;
    its speed, acceleration and jerk stay within the limits (finite differences: the jerk's
    switches blur over one step, so the third difference is bounded by the jerk, not equal)."""
    game, strategy, limits = jerky_square
    tl = simulate(game, strategy, AdversarialEvader(2, 3), start_anchor=2, start_positions=[[1.2, -1.1]],
                  limits=limits, max_passes=40)
    assert tl.events[1].kind is EventKind.HUB
    assert_exact_capture(game, tl)
    speed, accel, jerk = _bounds(tl)
    assert speed <= game.pursuer_speed * (1 + 1e-6)
    assert accel <= limits.max_acceleration * (1 + 1e-3)
    assert jerk <= limits.max_jerk * (1 + 1e-3)
    assert jerk > 0.5 * limits.max_jerk  # it does use the jerk it has


@pytest.mark.parametrize("creeping", [False, True])
def test_mover_moves_take_the_motion_models_time(creeping):
    """A leg's duration is the model's closed-form rest-to-rest time (creeps at the creep speed and
    the creep acceleration), and less jerk makes it longer."""
    game = kpdyn.Game(kpdyn.regular_polygon(4), 1, 1.3, capture_radius=0.05)
    p, q = np.array([[0.2, -0.1]]), np.array([[-0.9, 0.7]])
    d = float(np.hypot(*(q - p)[0]))
    kind = LegKind.REPOSITION if creeping else LegKind.RESPONSE
    durations = []
    for j in (500.0, 50.0, 5.0):
        mover = DynamicMover(game, Limits(5.0, max_jerk=j), 0.05, creep=0.2)
        leg = mover.go(1.0, p, np.zeros((1, 2)), q, kind, None, None)
        model = JerkLimited(0.2, mover.creep_accel, j) if creeping else JerkLimited(1.3, 5.0, j)
        assert leg.t1 - 1.0 == pytest.approx(float(model.rest_to_rest_time(d)), rel=1e-9)
        assert np.allclose(leg.state(leg.t1)[0], q, atol=1e-12)
        durations.append(leg.t1)
    assert durations[0] < durations[1] < durations[2]


@pytest.mark.parametrize("jerk", [None, 50.0, 3.0])
def test_the_interception_ramp_is_the_models_reach(jerk):
    """The simulator's ramp to full speed (Ruckig) covers exactly the synthesis model's `reach`."""
    from kpdyn.dynamic.motion_models import model_for

    game = kpdyn.Game(kpdyn.regular_polygon(4), 1, 1.3, capture_radius=0.05)
    limits = Limits(5.0, max_jerk=jerk)
    mover, model = DynamicMover(game, limits, 0.05), model_for(1.3, limits)
    taus = np.linspace(0.0, 3.0, 301)
    ramp = np.array([position_at(mover._ramp, float(t))[0] for t in taus])
    assert np.max(np.abs(ramp - model.reach(taus))) <= 1e-9
