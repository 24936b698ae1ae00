"""Tests for kpdyn.dynamic.collocation: closed-form and LP oracles, an independent re-simulation."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.optimize import linprog

import kpdyn
from kpdyn.dynamic import collocation
from kpdyn.dynamic.collocation import RESIMULATION_TOLERANCE as TOL, plan_collocation, planner_builds
from kpdyn.dynamic.limits import Limits
from kpdyn.dynamic.profiles import rest_to_rest_time
from kpdyn.dynamic.trajectory import Trajectory
from kpdyn.errors import InvalidInputError

LAYOUT = kpdyn.regular_polygon(5)
V, A = 1.0, 2.0  # v^2 / a = 0.5: moves longer than that reach full speed
LIMITS = Limits(A)


def game(m, speed=V):
    return kpdyn.Game(LAYOUT, m, speed)


def replay(tr, x0, w=None, samples=40):
    """Integrate the returned accelerations from the start, interval by interval (independent of
    the module): node positions and velocities `(N+1, m, 2)` and fine positions `(N*(samples+1), m, 2)`."""
    x = np.array(x0, float)
    v = np.zeros_like(x) if w is None else np.array(w, float)
    xs, vs, fine = [x], [v], []
    for k in range(len(tr.times) - 1):
        h, u = tr.times[k + 1] - tr.times[k], tr.accelerations[k]
        for s in np.linspace(0.0, h, samples + 1):
            fine.append(x + s * v + 0.5 * s * s * u)
        x, v = x + h * v + 0.5 * h * h * u, v + h * u
        xs.append(x)
        vs.append(v)
    return np.array(xs), np.array(vs), np.array(fine)


def assert_verified(tr, x0, y, w=None, speed=V, limits=LIMITS):
    """The trajectory is well formed and its accelerations, re-simulated here, respect every bound."""
    assert tr.success, tr.message
    n = len(tr.times)
    assert tr.method == "collocation" and n >= 3
    assert tr.positions.shape == tr.velocities.shape == tr.accelerations.shape == (n, len(x0), 2)
    assert tr.times[0] == 0 and tr.times[-1] == pytest.approx(tr.duration, abs=1e-12)
    xs, vs, _ = replay(tr, x0, w)
    box = limits.norm == "box"
    size = (lambda z: np.abs(z).max(axis=-1)) if box else (lambda z: np.linalg.norm(z, axis=-1))
    # velocity is linear on each interval, so the (convex) speed bound at the nodes covers all times
    assert size(vs).max() <= speed + TOL
    assert size(tr.accelerations).max() <= limits.max_acceleration + TOL
    assert np.linalg.norm(xs[-1] - y, axis=-1).max() <= TOL
    assert np.linalg.norm(vs[-1], axis=-1).max() <= TOL
    assert np.abs(xs - tr.positions).max() <= 1e-9 * max(1.0, np.abs(xs).max())
    assert np.abs(vs - tr.velocities).max() <= 1e-9 * max(1.0, speed)


def lp_discrete_time(d, N, v=V, a=A):
    """Least T of the discrete 1-D rest-to-rest problem (N piecewise-constant accelerations), by
    bisection over LPs: the largest distance in time T is `max h^2 sum_i (N - i - 1/2) u_i` with
    `|u_i| <= a`, `|h sum_{i<k} u_i| <= v`, `sum u = 0`; it grows with T (time scaling)."""
    tri = np.tril(np.ones((N, N)))

    def reach(T):
        h = T / N
        c = -(h * h) * (N - np.arange(N) - 0.5)
        res = linprog(c, A_ub=np.vstack([h * tri, -h * tri]), b_ub=np.full(2 * N, v),
                      A_eq=np.ones((1, N)), b_eq=[0.0], bounds=[(-a, a)] * N, method="highs")
        return -res.fun

    t = float(rest_to_rest_time(d, v, Limits(a)))
    lo, hi = t, t * N / (N - 1)
    while hi - lo > 1e-10 * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if reach(mid) >= d else (mid, hi)
    return hi


# ------------------------------------------------------------------ free time, straight moves

# Discretisation tolerance. Piecewise-constant acceleration is a special continuous control, so the
# collocation time T is never below the continuous optimum T* = max_j t(d_j) (t the rest-to-rest time).
# Above it: in time T' with h = T'/N, "accelerate at alpha for p intervals, coast N - 2p, brake p"
# covers alpha p (N - p) h^2 at peak speed alpha p h. Let t1 = v/a.
#  - If p = ceil(t1/h) <= N/2, alpha = v/(p h) <= a covers v (T' - p h) >= v (T'(1 - 1/N) - t1).
#  - Else p = floor(N/2) < t1/h, alpha = a, covering a p (N - p) h^2 >= a T'^2 (1 - 1/N^2) / 4.
# With T' = T* N/(N-1): the first is >= v (T* - t1) = d in the bang-coast-bang case; in the triangular
# case (d = a T*^2/4, T* <= 2 t1) take p = floor(N/2) and alpha = min(a, v/(p h)), covering at least
# min(a T'^2 (1 - 1/N^2)/4, v T'/2) >= d. The second is >= a T*^2/4 >= d. Feasibility grows with T
# (scale time), so T* <= T <= T* N/(N-1): relative 1/(N-1), 2.6 % for N = 40.
# Sharper, derived and matched by the LP oracle below: with k + f = t1/h (0 <= f < 1), accelerate k
# intervals at a and one at f a, coast, brake symmetrically. That covers v (T' - t1) - v h f(1-f)/(k+f),
# so the time excess is at most h f(1-f)/(k+f) <= a h^2/(4v) = a T'^2/(4 v N^2) whenever the coast fits
# (t1 + h <= T'/2); and it is zero for a triangle with N even (bang-bang switching exactly at T/2).
@pytest.mark.parametrize("m, seed", [(1, 0), (1, 1), (1, 2), (2, 3), (2, 4), (2, 5)])
def test_free_time_within_the_discretisation_bound(m, seed):
    rng = np.random.default_rng(seed)
    x0, y = rng.uniform(-2, 2, (m, 2)), rng.uniform(-2, 2, (m, 2))
    N = 40
    tr = plan_collocation(x0, y, game(m), LIMITS, intervals=N)
    assert_verified(tr, x0, y)
    d = np.linalg.norm(y - x0, axis=1)
    times = rest_to_rest_time(d, V, LIMITS)
    t_star = float(times.max())
    assert t_star - TOL <= tr.duration <= t_star * N / (N - 1) + TOL
    # the sharper bound's premise: every move is bang-coast-bang with room for a whole coast interval
    assert np.all(V / A <= times * (0.5 - 1 / N))
    assert tr.duration - t_star <= A * (t_star * N / (N - 1)) ** 2 / (4 * V * N * N) + TOL
    exact = max(lp_discrete_time(float(dj), N) for dj in d)  # the discrete optimum, by LP
    assert tr.duration == pytest.approx(exact, rel=1e-7)


@pytest.mark.parametrize("N", [2, 8, 40])
def test_triangular_move_with_even_intervals_is_exact(N):
    x0, y = np.array([[0.1, -0.2]]), np.array([[0.4, 0.1]])  # d < v^2/a: never reaches full speed
    tr = plan_collocation(x0, y, game(1), LIMITS, intervals=N)
    assert_verified(tr, x0, y)
    assert tr.duration == pytest.approx(2 * math.sqrt(np.linalg.norm(y - x0) / A), rel=1e-7)


def test_box_norm_matches_the_per_axis_optimum():
    x0, y = np.array([[0.0, 0.0], [1.0, 0.0]]), np.array([[1.0, 1.0], [-1.0, 0.5]])
    box = Limits(A, norm="box")
    tr = plan_collocation(x0, y, game(2), box)
    assert_verified(tr, x0, y, limits=box)
    t_star = float(rest_to_rest_time(np.abs(y - x0), V, box).max())  # axes are independent
    assert t_star - TOL <= tr.duration <= t_star * 40 / 39 + TOL
    euclid = plan_collocation(x0, y, game(2), LIMITS)
    assert tr.duration <= euclid.duration + TOL  # the box contains the disc


def test_moving_start_respects_the_bounds_and_the_braking_time():
    x0, y = np.array([[0.0, 0.0], [1.0, 0.0]]), np.array([[1.0, 1.0], [-1.0, 0.5]])
    w = np.array([[0.0, -0.9], [0.6, 0.6]])
    tr = plan_collocation(x0, y, game(2), LIMITS, start_velocities=w)
    assert_verified(tr, x0, y, w)
    assert tr.duration >= np.linalg.norm(w, axis=1).max() / A - TOL
    back = plan_collocation(x0[:1], x0[:1], game(1), LIMITS, start_velocities=w[:1])  # return to the start
    assert_verified(back, x0[:1], x0[:1], w[:1])
    assert back.duration >= 0.9 / A


@settings(max_examples=8)
@given(st.floats(0, 2 * math.pi), st.floats(-5, 5), st.floats(-5, 5))
def test_duration_is_invariant_under_rotation_and_translation(angle, dx, dy):
    x0, y = np.array([[0.0, 0.0], [1.0, 0.0]]), np.array([[1.0, 1.0], [-1.0, 0.5]])
    c, s = math.cos(angle), math.sin(angle)
    move = lambda p: p @ np.array([[c, s], [-s, c]]) + [dx, dy]  # noqa: E731
    base = plan_collocation(x0, y, game(2), LIMITS)
    turned = plan_collocation(move(x0), move(y), game(2), LIMITS)
    assert turned.success and turned.duration == pytest.approx(base.duration, rel=1e-7)


def test_more_acceleration_is_never_slower():
    x0, y = np.array([[0.0, 0.0], [1.0, 0.0]]), np.array([[1.0, 1.0], [-1.0, 0.5]])
    times = [plan_collocation(x0, y, game(2), Limits(a)).duration for a in (0.5, 1.0, 2.0, 8.0)]
    assert all(t1 <= t0 + TOL for t0, t1 in zip(times, times[1:]))


# ------------------------------------------------------------------ path constraints

def pair_distance(fine):
    return np.linalg.norm(fine[:, 0] - fine[:, 1], axis=-1).min()


def test_separation_when_swapping_places():
    x0, y = np.array([[-1.0, 0.0], [1.0, 0.0]]), np.array([[1.0, 0.0], [-1.0, 0.0]])
    free = plan_collocation(x0, y, game(2), LIMITS)
    assert_verified(free, x0, y)
    assert pair_distance(replay(free, x0)[2]) < 1e-6  # unconstrained, they meet in the middle
    for s in (0.5, 1.5):
        tr = plan_collocation(x0, y, game(2), LIMITS, separation=s)
        assert_verified(tr, x0, y)
        assert tr.duration >= free.duration - TOL
        assert pair_distance(replay(tr, x0)[2]) >= s - TOL


def test_separation_of_three_pursuers():
    x0, y = np.array([[-1.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, -1.0]])
    tr = plan_collocation(x0, y, game(3), LIMITS, separation=0.4)
    assert_verified(tr, x0, y)
    fine = replay(tr, x0)[2]
    gaps = [np.linalg.norm(fine[:, i] - fine[:, j], axis=-1).min() for i, j in [(0, 1), (0, 2), (1, 2)]]
    assert min(gaps) >= 0.4 - TOL


def test_keep_inside_a_strip_while_braking_a_sideways_start():
    # braking from 0.9 across the strip takes 0.9^2 / (2a) = 0.2025 <= 0.25; the unconstrained move
    # swings out to |y| ~ 0.4. Clockwise vertices: the planner normalises the orientation.
    x0, y, w = np.array([[0.0, 0.0]]), np.array([[2.0, 0.0]]), np.array([[0.0, 0.9]])
    strip = lambda half: np.array([[-0.5, half], [2.5, half], [2.5, -half], [-0.5, -half]])  # noqa: E731
    outside = lambda fine: (np.abs(fine[:, 0, 1]) - 0.25).max()  # noqa: E731
    loose = plan_collocation(x0, y, game(1), LIMITS, start_velocities=w)
    assert outside(replay(loose, x0, w)[2]) > 0.1
    tr = plan_collocation(x0, y, game(1), LIMITS, start_velocities=w, keep_inside=[strip(0.25)])
    assert_verified(tr, x0, y, w)
    assert outside(replay(tr, x0, w)[2]) <= TOL
    assert tr.duration >= loose.duration - TOL
    # a strip narrower than the braking distance admits no move, and the planner says so
    tight = plan_collocation(x0, y, game(1), LIMITS, start_velocities=w, keep_inside=[strip(0.2)])
    assert not tight.success and "cannot brake" in tight.message


def test_keep_inside_for_some_pursuers_only():
    x0, y = np.array([[0.1, 0.1], [1.0, 1.0]]), np.array([[1.8, 0.1], [-1.0, 0.5]])
    triangle = np.array([[0.0, 0.0], [2.0, 0.0], [0.0, 2.0]])
    tr = plan_collocation(x0, y, game(2), LIMITS, keep_inside=[triangle, None])
    assert_verified(tr, x0, y)
    fine = replay(tr, x0)[2][:, 0]
    assert fine.min() >= -TOL and (fine.sum(axis=1) - 2.0).max() <= TOL


def test_ends_that_break_a_path_constraint_fail_without_solving():
    x0, y = np.array([[0.0, 0.0], [0.3, 0.0]]), np.array([[1.0, 0.0], [2.0, 0.0]])
    tr = plan_collocation(x0, y, game(2), LIMITS, separation=0.5)
    assert not tr.success and "starts" in tr.message and "separation" in tr.message
    square = np.array([[0.5, -1.0], [3.0, -1.0], [3.0, 1.0], [0.5, 1.0]])
    tr = plan_collocation(x0, y, game(2), LIMITS, keep_inside=[square, None])
    assert not tr.success and "starts[0]" in tr.message and "keep_inside[0]" in tr.message


# ------------------------------------------------------------------ fixed duration

def test_fixed_duration():
    x0, y = np.array([[0.0, 0.0], [1.0, 0.0]]), np.array([[1.0, 1.0], [-1.0, 0.5]])
    best = plan_collocation(x0, y, game(2), LIMITS)
    t_star = float(rest_to_rest_time(np.linalg.norm(y - x0, axis=1), V, LIMITS).max())
    slow = plan_collocation(x0, y, game(2), LIMITS, duration=1.5 * best.duration)
    assert_verified(slow, x0, y)
    assert slow.duration == 1.5 * best.duration
    # below the continuous optimum (caught by the bound), and between it and the discrete optimum
    # (only the solver can tell): both fail with a message, neither raises
    for T in (0.8 * t_star, 0.5 * (t_star + best.duration)):
        tr = plan_collocation(x0, y, game(2), LIMITS, duration=T)
        assert not tr.success and str(T) in tr.message


def test_fixed_duration_too_short_for_the_separation():
    x0, y = np.array([[-1.0, 0.0], [1.0, 0.0]]), np.array([[1.0, 0.0], [-1.0, 0.0]])
    tr = plan_collocation(x0, y, game(2), LIMITS, separation=1.5, duration=2.6)  # free optimum ~3.10
    assert not tr.success and "2.6" in tr.message and "least time" in tr.message
    slow = plan_collocation(x0, y, game(2), LIMITS, separation=1.5, duration=3.5)
    assert_verified(slow, x0, y)
    assert slow.duration == 3.5 and pair_distance(replay(slow, x0)[2]) >= 1.5 - TOL


def test_fixed_duration_too_short_for_a_moving_start():
    # braking from 1.0 takes 0.5 and 0.25 of room; coming back to the start takes 0.71 more
    x0, w = np.array([[0.0, 0.0]]), np.array([[1.0, 0.0]])
    tr = plan_collocation(x0, x0, game(1), LIMITS, start_velocities=w, duration=0.6)
    assert not tr.success and "violated" in tr.message
    ok = plan_collocation(x0, x0, game(1), LIMITS, start_velocities=w, duration=1.5)
    assert_verified(ok, x0, x0, w)


def test_zero_moves():
    x0 = np.array([[0.0, 0.0], [1.0, 0.0]])
    tr = plan_collocation(x0, x0, game(2), LIMITS)
    assert tr.success and tr.duration == 0 and np.all(tr.positions == x0)
    held = plan_collocation(x0, x0, game(2), LIMITS, duration=1.0, separation=0.5)
    assert_verified(held, x0, x0)


# ------------------------------------------------------------------ build once, warm start

def test_second_call_reuses_the_built_problem():
    rng = np.random.default_rng(7)
    N = 29  # a shape no other test uses
    before = planner_builds()
    first = plan_collocation(rng.uniform(-1, 1, (2, 2)), rng.uniform(-1, 1, (2, 2)), game(2), LIMITS, intervals=N)
    assert first.success and planner_builds() == before + 1
    x0, y = rng.uniform(-1, 1, (2, 2)), rng.uniform(-1, 1, (2, 2))
    second = plan_collocation(x0, y, game(2, 1.5), Limits(3.0), intervals=N)
    assert_verified(second, x0, y, speed=1.5, limits=Limits(3.0))
    assert planner_builds() == before + 1  # no second build (what it saves: benchmarks/bench_collocation.py)


def test_warm_start_from_ruckig_and_from_another_grid():
    moves = pytest.importorskip("kpdyn.dynamic.moves")
    x0, y = np.array([[0.0, 0.0], [1.0, 0.0]]), np.array([[1.0, 1.0], [-1.0, 0.5]])
    cold = plan_collocation(x0, y, game(2), LIMITS)
    ruckig = moves.plan_transition(x0, y, game(2), LIMITS)
    assert ruckig.success, ruckig.message
    warm = plan_collocation(x0, y, game(2), LIMITS, warm_start=ruckig)
    assert_verified(warm, x0, y)
    assert warm.duration == pytest.approx(cold.duration, rel=1e-7)
    fine = plan_collocation(x0, y, game(2), LIMITS, intervals=60, warm_start=cold)
    assert_verified(fine, x0, y)
    assert fine.duration <= cold.duration * 40 / 39 + TOL


def test_a_failed_first_attempt_is_retried_with_the_next_options(monkeypatch):
    monkeypatch.setattr(collocation, "_CACHE", {})
    first, second = dict(collocation.ATTEMPTS[0], **{"ipopt.max_iter": 2}), collocation.ATTEMPTS[1]
    monkeypatch.setattr(collocation, "ATTEMPTS", (first, second))
    x0, y = np.array([[0.0, 0.0], [1.0, 0.0]]), np.array([[1.0, 1.0], [-1.0, 0.5]])
    tr = plan_collocation(x0, y, game(2), LIMITS)
    assert_verified(tr, x0, y)
    assert "Maximum_Iterations_Exceeded after 2 iterations; then" in tr.message
    assert tr.duration == pytest.approx(plan_collocation(x0, y, game(2), LIMITS, intervals=40).duration, rel=1e-7)


def test_solver_errors_become_an_unverified_result(monkeypatch):
    def broken(key, attempt=0):
        raise RuntimeError("no solver here")

    monkeypatch.setattr(collocation, "_build", broken)
    x0, y = np.array([[0.0, 0.0], [1.0, 0.0]]), np.array([[1.0, 1.0], [-1.0, 0.5]])
    tr = plan_collocation(x0, y, game(2), LIMITS, intervals=31)  # a shape not built yet
    assert not tr.success and "no solver here" in tr.message and isinstance(tr, Trajectory)


def test_an_ipopt_run_that_raises_becomes_an_unverified_result(monkeypatch):
    blocks = collocation._solver((2, 32, "euclidean", True, False, (0, 0)), 0)[1]

    def crashing(**kwargs):
        raise RuntimeError("IPOPT crashed")

    monkeypatch.setattr(collocation, "_solver", lambda key, attempt: (crashing, blocks))
    x0, y = np.array([[0.0, 0.0], [1.0, 0.0]]), np.array([[1.0, 1.0], [-1.0, 0.5]])
    tr = plan_collocation(x0, y, game(2), LIMITS, intervals=32)
    assert not tr.success and "raised RuntimeError: IPOPT crashed" in tr.message


def test_the_resimulation_check_names_each_violated_bound():
    """The module's own check, fed accelerations that break one bound at a time by 1e-5."""
    x0, y, w = np.array([[0.0, 0.0], [0.0, 1.0]]), np.array([[1.0, 0.0], [1.0, 1.0]]), np.zeros((2, 2))
    N, T = 4, 2.0
    U = np.zeros((2, N, 2))
    U[:, :2, 0], U[:, 2:, 0] = 1.0, -1.0  # bang-bang over distance 1 in T = 2: a = 1, peak speed 1
    poly = collocation._polygon("p", [[-1, -1], [2, -1], [2, 2], [-1, 2]])
    check = lambda U, v=1.0, a=1.0, s=None, polygons=(None, None): collocation._violations(  # noqa: E731
        x0, w, y, U, T, v, a, "euclidean", s, list(polygons))[2]
    ok = check(U, s=1.0, polygons=(poly, poly))
    assert max(ok.values()) <= 1e-12
    assert check(U, a=1 - 1e-5)["acceleration"] == pytest.approx(1e-5)
    assert check(U, v=1 - 1e-5)["speed"] == pytest.approx(1e-5)
    assert check(U, s=1 + 1e-5)["separation"] == pytest.approx(1e-5)
    off = U.copy()
    off[0, -1, 0] += 1e-5
    assert check(off)["terminal velocity"] == pytest.approx(1e-5 * T / N)
    squeeze = collocation._polygon("p", [[-1, -1], [1 - 1e-5, -1], [1 - 1e-5, 2], [-1, 2]])
    assert check(U, polygons=(squeeze, None))["keep_inside[0]"] == pytest.approx(1e-5)


def test_a_collinear_vertex_is_allowed():
    normals, offsets = collocation._polygon("p", [[0, 2], [2, 2], [2, 0], [1, 0], [0, 0]])  # clockwise
    signed = lambda x: (normals @ x - offsets).max()  # noqa: E731  (signed distance, convex polygon)
    assert signed([1.0, 1.0]) == pytest.approx(-1.0) and signed([1.0, -0.1]) == pytest.approx(0.1)


# ------------------------------------------------------------------ invalid input

GOOD = dict(starts=np.zeros((2, 2)), targets=np.ones((2, 2)))
BAD = [
    ("starts", dict(starts=np.zeros((3, 2)))),
    ("targets", dict(targets=[[0.0, np.nan], [1.0, 1.0]])),
    ("start_velocities", dict(start_velocities=[[2.0, 0.0], [0.0, 0.0]])),
    ("start_velocities", dict(start_velocities=np.zeros(2))),
    ("separation", dict(separation=-0.1)),
    ("separation", dict(separation="far")),
    ("duration", dict(duration=0.0)),
    ("duration", dict(duration=float("nan"))),
    ("intervals", dict(intervals=1)),
    ("intervals", dict(intervals=2.5)),
    ("intervals", dict(intervals=True)),
    ("keep_inside", dict(keep_inside=[None])),
    ("keep_inside[0]", dict(keep_inside=[[[0, 0], [1, 0]], None])),
    ("keep_inside[1]", dict(keep_inside=[None, [[0, 0], [2, 0], [1, 0.2], [1, 2]]])),  # not convex
    ("keep_inside[0]", dict(keep_inside=[[[0, 0], [1, 0], [1, 0], [0, 1]], None])),  # repeated vertex
    ("keep_inside[0]", dict(keep_inside=[[[0, 1], [0.59, -0.81], [-0.95, 0.31], [0.95, 0.31], [-0.59, -0.81]], None])),
    ("keep_inside[0]", dict(keep_inside=[[[0, 0], [1, 0], [2, 0]], None])),  # zero area
    ("warm_start", dict(warm_start="ruckig")),
    ("game", dict(game="pentagon")),
    ("limits", dict(limits=2.0)),
]


@pytest.mark.parametrize("field, change", BAD, ids=[f"{f}-{i}" for i, (f, _) in enumerate(BAD)])
def test_bad_input_names_the_field_before_building(field, change, monkeypatch):
    monkeypatch.setattr(collocation, "_build", lambda key, attempt=0: pytest.fail("built before validating"))
    args = dict(GOOD, game=game(2), limits=LIMITS)
    args.update(change)
    positional = [args.pop(k) for k in ("starts", "targets", "game", "limits")]
    with pytest.raises(InvalidInputError, match=field.replace("[", r"\[").replace("]", r"\]")) as err:
        plan_collocation(*positional, **args)
    assert isinstance(err.value, ValueError)
