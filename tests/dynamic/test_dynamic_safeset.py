"""The position-velocity safe set: reach over-approximation, the checker, verdicts, a play-out."""

import dataclasses
import math

import numpy as np
import pytest
from scipy import ndimage

import kpdyn
from kpdyn.dynamic import Limits
from kpdyn.dynamic.safeset import dynamic_safe_set
from kpdyn.dynamic.safeset_check import check_dynamic_safe_set
from kpdyn.errors import InvalidInputError

SQUARE = kpdyn.regular_polygon(4)


def _integrate(x, w, a, v, T, rng, dt=1e-3):
    """A random admissible double-integrator path: piecewise-constant controls, |u| <= a, and
    the control turned against the velocity when the speed would exceed v."""
    xs, ws = [x.copy()], [w.copy()]
    u = np.zeros(2)
    for i in range(int(T / dt)):
        if i % 50 == 0:
            angle = rng.uniform(0, 2 * np.pi)
            u = a * rng.uniform(0.5, 1.0) * np.array([math.cos(angle), math.sin(angle)])
        w_next = w + u * dt
        if np.linalg.norm(w_next) > v:  # brake along the velocity instead (still |u| <= a)
            w_next = w - a * dt * w / max(np.linalg.norm(w), 1e-12)
        x = x + 0.5 * (w + w_next) * dt
        w = w_next
        xs.append(x.copy())
        ws.append(w.copy())
    return np.array(xs), np.array(ws)


@pytest.mark.parametrize("seed", range(5))
def test_reach_over_approximation_holds_along_admissible_paths(seed):
    rng = np.random.default_rng(seed)
    a, v, dt = rng.uniform(0.2, 3.0), rng.uniform(0.3, 2.0), 1e-3
    x0 = rng.uniform(-1, 1, 2)
    w0 = rng.uniform(-1, 1, 2)
    w0 *= min(1.0, 0.99 * v / np.linalg.norm(w0))
    xs, ws = _integrate(x0, w0, a, v, 2.0, rng, dt)
    tau = dt * np.arange(len(xs))
    slack = 1e-9 + 2 * a * dt * dt
    assert (np.linalg.norm(xs - x0 - w0 * tau[:, None], axis=1) <= 0.5 * a * tau ** 2 + slack + a * dt * tau).all()
    assert (np.linalg.norm(xs - x0, axis=1) <= v * tau + slack).all()
    assert (np.linalg.norm(ws - w0, axis=1) <= a * tau + slack).all()


def _thrust_paths(x, w, a, v, T, directions, dt=2e-3):
    """Admissible paths `(D, steps, 2)`: constant thrust `a` along each of `directions` (the
    extreme points of the reach disc), with the speed clipped to `v` (a change of at most
    `a dt` per step up to O(dt^2))."""
    u = a * np.stack([np.cos(directions), np.sin(directions)], -1)
    x = np.broadcast_to(x, u.shape).copy()
    w = np.broadcast_to(w, u.shape).copy()
    xs = [x.copy()]
    for _ in range(int(round(T / dt))):
        w_next = w + u * dt
        speed = np.linalg.norm(w_next, axis=1, keepdims=True)
        w_next = np.where(speed > v, w_next * v / np.maximum(speed, 1e-12), w_next)
        x = x + 0.5 * (w + w_next) * dt
        w = w_next
        xs.append(x.copy())
    return np.stack(xs, 1)


@pytest.mark.parametrize("seed", range(3))
def test_free_states_never_meet_the_ball(seed):
    """States the solver's free kernel frees for a lane, next to a state it does not: the
    checker (written apart) frees them too, and no constant-thrust path from points of the cells
    comes within `r` of the ball during the pass (this catches a kernel run for a pursuer 10 %
    slower and weaker; errors below the cells' size, 0.12, it cannot see)."""
    from kpdyn.dynamic.safeset import _free_masks, dynamic_grids
    from kpdyn.dynamic.safeset_check import _free
    from kpdyn.kinematic.regions import lane_set

    rng = np.random.default_rng(500 + seed)
    k, a, r = rng.uniform(0.5, 1.0), rng.uniform(0.3, 2.0), 0.05
    game = kpdyn.Game(SQUARE, 1, k, capture_radius=r)
    hx, hv, dt = 0.12, 0.2, 2e-3
    positions, velocities, valid = dynamic_grids(game, hx, hv)
    eps = 1e-9 * game.layout.scale
    free = _free_masks(game, Limits(a), positions, velocities, valid, 64, eps)
    lanes = lane_set(game)
    cert = type("C", (), {"positions": positions, "velocities": velocities, "samples": 64})
    xc, wc = positions.centres(), velocities.centres()
    directions = np.linspace(0, 2 * np.pi, 48, endpoint=False)
    checked = 0
    for l in rng.choice(len(lanes), 3, replace=False):
        T = lanes.lengths[l]
        edge = free[l] & ~ndimage.minimum_filter(free[l], size=(3, 3, 1, 1), mode="nearest") & valid[None, None]
        states = np.argwhere(edge)
        assert _free(game, a, cert, int(lanes.sources[l]), int(lanes.targets[l]), states, eps).all()
        taus = dt * np.arange(int(round(T / dt)) + 1)
        ball = lanes.starts[l] + lanes.directions[l] * taus[:, None]
        for i, j, p, q in states[rng.choice(len(states), min(60, len(states)), replace=False)]:
            x0 = xc[i, j] + rng.uniform(-hx / 2, hx / 2, 2)
            w0 = wc[p, q] + rng.uniform(-hv / 2, hv / 2, 2)
            while np.linalg.norm(w0) > k:  # a velocity of the cell inside the speed disc
                w0 = wc[p, q] + rng.uniform(-hv / 2, hv / 2, 2)
            xs = _thrust_paths(x0, w0, a, k, T, directions, dt)
            assert np.linalg.norm(xs - ball[None], axis=2).min() > r - 1e-6
            checked += 1
    assert checked > 100


def test_full_acceleration_from_rest_reaches_the_boundary():
    # closed form: constant |u| = a from rest covers exactly a tau^2 / 2 (the bound is tight)
    a, tau = 0.7, 1.3
    assert 0.5 * a * tau ** 2 == pytest.approx(np.linalg.norm(0.5 * np.array([a, 0.0]) * tau ** 2))


@pytest.mark.parametrize("seed", range(5))
def test_midpoint_lemma_holds_along_admissible_paths(seed):
    # |x(T) - x(0) - (w(0) + w(T)) T / 2| <= a T^2 / 4: the end position given both velocities
    rng = np.random.default_rng(100 + seed)
    a, v, dt = rng.uniform(0.2, 3.0), rng.uniform(0.3, 2.0), 1e-3
    x0, w0 = rng.uniform(-1, 1, 2), rng.uniform(-1, 1, 2)
    w0 *= min(1.0, 0.99 * v / np.linalg.norm(w0))
    xs, ws = _integrate(x0, w0, a, v, 2.0, rng, dt)
    tau = dt * np.arange(len(xs))
    gap = np.linalg.norm(xs - x0 - 0.5 * (w0 + ws) * tau[:, None], axis=1)
    assert (gap <= 0.25 * a * tau ** 2 + 1e-9 + 2 * a * dt * tau).all()


def test_midpoint_lemma_is_tight():
    # full thrust for T/2 then full braking ends at rest, a T^2/4 from the start
    a, T = 0.8, 1.7
    d = 0.5 * a * (T / 2) ** 2 + (a * T / 2) * (T / 2) - 0.5 * a * (T / 2) ** 2
    assert d == pytest.approx(0.25 * a * T * T)


@pytest.mark.parametrize("seed", range(6))
def test_end_discs_hold_every_end_of_a_pass(seed):
    """Both end-disc constructions (solver and checker, written apart) hold the end of random
    admissible paths, with the start and end velocities anywhere in their cells."""
    from kpdyn.dynamic.safeset import end_discs
    from kpdyn.dynamic.safeset_check import _end_discs

    rng = np.random.default_rng(200 + seed)
    a, v, T, hv = rng.uniform(0.2, 2.0), rng.uniform(0.5, 2.0), rng.uniform(0.5, 2.0), rng.uniform(0.05, 0.3)
    rho = hv / math.sqrt(2.0)
    for _ in range(4):
        x0 = rng.uniform(-1, 1, 2)
        w0 = rng.uniform(-1, 1, 2)
        w0 *= min(1.0, 0.99 * v / np.linalg.norm(w0))
        xs, ws = _integrate(x0, w0, a, v, T, rng, 1e-3)
        c0 = (np.floor(w0 / hv) + 0.5) * hv  # the velocity cells' centres
        c1 = (np.floor(ws[-1] / hv) + 0.5) * hv
        y = xs[-1] - x0 - c0 * T
        slack = 1e-9 + 2 * a * 1e-3 * T
        centres, radii = end_discs(c1 - c0, T, a, rho)
        for centre, radius in zip(centres, radii):
            assert np.linalg.norm(y - centre) <= radius + slack
        centres, radii, used = _end_discs(c1 - c0, T, a, rho)
        for centre, radius in zip(centres[0][used[0]], radii[0][used[0]]):
            assert np.linalg.norm(y - centre) <= radius + slack


def test_the_chord_disc_holds_the_lens():
    from kpdyn.dynamic.safeset import end_discs

    rng = np.random.default_rng(7)
    a, T, rho = 1.0, 1.5, 0.02
    r1, r2 = a * T * T / 2 + rho * T, a * T * T / 4 + rho * T
    used = 0
    for e in rng.uniform(-2 * a * T, 2 * a * T, (40, 2)):
        centres, radii = end_discs(e, T, a, rho)
        c = 0.5 * T * e
        pts = rng.uniform(-r1, r1, (4000, 2))
        lens = pts[(np.linalg.norm(pts, axis=1) <= r1) & (np.linalg.norm(pts - c, axis=1) <= r2)]
        assert (np.linalg.norm(lens - centres[2], axis=1) <= radii[2] + 1e-12).all()
        used += radii[2] < min(r1, r2) - 1e-9
    assert used > 5  # the chord disc is smaller than both discs for many velocity changes


@pytest.mark.parametrize("seed", range(8))
def test_checker_set_distances_equal_brute_force(seed):
    """The checker's linear-time set distances (row gaps, then a lower envelope of parabolas per
    column) equal the minimum over every pair of closed cells enumerated, bit for bit: both
    are the square root of the same integer."""
    from kpdyn.dynamic._check_kernels import set_distances

    rng = np.random.default_rng(300 + seed)
    nx, ny = rng.integers(1, 30, 2)
    unsafe = rng.random((nx, ny)) < rng.uniform(0.0, 0.12)
    if seed % 2:
        unsafe[rng.integers(nx), rng.integers(ny)] = True
    got = set_distances(unsafe)
    cells = np.argwhere(unsafe)
    for i in range(nx):
        for j in range(ny):
            if len(cells) == 0:
                assert got[i, j] == np.inf
                continue
            gap = np.maximum(np.abs(cells - (i, j)) - 1, 0)
            assert got[i, j] == float(np.hypot(gap[:, 0], gap[:, 1]).min())


def test_checker_blocks_hold_the_moved_cell_whatever_the_rounding():
    """A moved cell is held by the 2x2 block at the floor of its shift; within rounding of an
    integer the checker also tries the neighbouring block, so two roundings of one centre
    (solver and checker compute it apart) cannot disagree."""
    from kpdyn.dynamic.safeset_check import _covering_corners

    for x in (3.0, 3.0 - 1e-15, 3.0 + 1e-15, -2.0 - 1e-14, 0.5, 7.25):
        found, held = _covering_corners(np.array([x, 0.5]))
        corners = found[0][held[0]]
        for corner in corners:  # the moved cell [x, x + 1] lies in [c, c + 2], up to 1e-9
            assert corner[0] - 1e-9 <= x and x + 1 <= corner[0] + 2 + 1e-9
        assert any(corner[0] == math.floor(x) for corner in corners)
        assert len(corners) == (2 if abs(x - round(x)) < 1e-9 else 1)


def test_far_state_band_counts_the_cell_at_exactly_v_T_from_the_outside():
    """k = 0.7 on the square: the diagonal's v T / hx = 1.4 / 0.1 rounds to 13.999999999999998,
    so without the eps every other reach gets the solver left out the row of cells exactly
    v T inside the grid's edge when the far state arrives, which the checker (counting depths
    in whole cells) caught: the certificate now passes."""
    game = kpdyn.Game(SQUARE, 1, 0.7, capture_radius=0.05)
    assert 0.7 * 2.0 / 0.1 < 14
    result = dynamic_safe_set(game, Limits(0.25), hx=0.1, hv=0.2)
    assert result.success
    report = check_dynamic_safe_set(game, Limits(0.25), result.certificate)
    assert report.ok, report.violations


@pytest.mark.slow
def test_solver_certificate_passes_the_checker_where_a_shift_rounds_to_an_integer():
    # k found by a trace: a velocity-cell centre shift lands within rounding of a cell boundary
    game = kpdyn.Game(SQUARE, 1, 0.7815625000000002, capture_radius=0.05)
    result = dynamic_safe_set(game, Limits(0.25), hx=0.07, hv=0.15 * 0.7815625000000002)
    assert result.success and check_dynamic_safe_set(game, Limits(0.25), result.certificate).ok


@pytest.fixture(scope="module")
def certificate():
    game = kpdyn.Game(SQUARE, 1, 0.65, capture_radius=0.05)
    limits = Limits(0.25)
    result = dynamic_safe_set(game, limits, hx=0.1, hv=0.2)
    assert result.success
    return game, limits, result.certificate


def test_inertia_saves_the_evader_above_the_kinematic_critical_speed(certificate):
    game, limits, cert = certificate
    assert kpdyn.solve(game, evader="none").outcome == "pursuers"  # kinematically the pursuers win
    assert check_dynamic_safe_set(game, limits, cert).ok
    sol = kpdyn.solve(game, limits=limits, cruise_ladder=(1.0,))
    # the ring certificate, tried first, proves it too (where it does not, the grid: the next test)
    assert sol.outcome == "evader" and sol.evader_certificate.kind == "dynamic ring"


def test_solve_takes_the_grid_cells_it_is_given(certificate, capsys):
    from kpdyn.cli import main

    game, limits, _ = certificate
    fast = game.with_speed(1.05)  # above what the ring proves at a = 0.25 (1.0), so the grid decides
    sol = kpdyn.solve(fast, limits=limits, cruise_ladder=(1.0,), dynamic_cells=(0.1, 0.2))
    assert sol.outcome == "evader" and sol.evader_certificate.kind == "dynamic safe set"
    assert sol.evader_certificate.positions.h == 0.1
    assert sol.evader_certificate.velocities.h == 0.2
    for bad in ((0.1,), (0.1, -0.2), (0.1, float("nan")), "0.1"):
        with pytest.raises(InvalidInputError, match="dynamic_cells"):
            kpdyn.solve(game, limits=limits, dynamic_cells=bad)
    with pytest.raises(InvalidInputError, match="dynamic game only"):
        kpdyn.solve(game, dynamic_cells=(0.1, 0.2))
    args = ["solve", "--layout", "regular:4", "--pursuers", "1", "--capture-radius", "0.05", "--speed", "0.65",
            "--max-acceleration", "0.25"]
    assert main(args + ["--dynamic-cells", "0.1,0"]) == 2
    assert "--dynamic-cells hv must be" in capsys.readouterr().err
    with pytest.raises(SystemExit):  # argparse: not two numbers
        main(args + ["--dynamic-cells", "0.1"])


def test_checker_holds_for_weaker_pursuers_only(certificate):
    game, limits, cert = certificate
    assert check_dynamic_safe_set(game.with_speed(0.5), Limits(0.1), cert).ok
    assert not check_dynamic_safe_set(game, Limits(25.0), cert, max_reports=1).ok


@pytest.mark.parametrize("how", ["wait", "pass"])
def test_checker_rejects_an_unsafe_state_marked_safe(certificate, how):
    game, limits, cert = certificate
    valid = cert.valid_velocity[None, None]
    rejected = 0
    for s in (0, 2):
        border = np.argwhere(ndimage.maximum_filter(cert.safe[s], size=3) & ~cert.safe[s] & valid)
        for idx in border[:: max(1, len(border) // 2)][:2]:
            safe, action = cert.safe.copy(), cert.action.copy()
            safe[(s, *idx)] = True
            action[(s, *idx)] = -1 if how == "wait" else (s + 1) % 4
            bad = dataclasses.replace(cert, safe=safe, action=action)
            assert not check_dynamic_safe_set(game, limits, bad, max_reports=1).ok
            rejected += 1
    assert rejected > 0


def test_evader_strategy_survives_a_double_integrator_chaser(certificate):
    """Continuous-time play (small steps): the pursuer steers at full acceleration towards the
    ball (resting or flying) under its speed cap; the evader follows the certificate."""
    game, limits, cert = certificate
    p = game.layout.anchors
    P, V = cert.positions, cert.velocities
    a, v, r, dt = limits.max_acceleration, game.pursuer_speed, game.capture_radius, 4e-3

    ox, oy, hx, nx, ny = P.origin[0], P.origin[1], P.h, P.shape[0], P.shape[1]
    vx0, hv, nv = V.origin[0], V.h, V.shape[0]

    def state(x, y, wx, wy):
        i, j = int(math.floor((x - ox) / hx)), int(math.floor((y - oy) / hx))
        if not (0 <= i < nx and 0 <= j < ny):
            return None
        p_, q_ = (min(max(int(math.floor((c - vx0) / hv)), 0), nv - 1) for c in (wx, wy))
        return i, j, p_, q_

    def step(x, y, wx, wy, gx, gy):
        dx, dy = gx - x - 0.5 * wx, gy - y - 0.5 * wy  # lead the target a little
        d = max(math.hypot(dx, dy), 1e-12)
        wx, wy = wx + a * dx / d * dt, wy + a * dy / d * dt
        speed = math.hypot(wx, wy)
        if speed > v:
            wx, wy = wx * v / speed, wy * v / speed
        return x + wx * dt, y + wy * dt, wx, wy

    pts = p.tolist()
    s, (x, y, wx, wy), passes = 0, (0.2, -0.9, 0.0, 0.3), 0
    for _ in range(12000):
        cell = state(x, y, wx, wy)
        assert cert.far_safe[s] if cell is None else cert.safe[(s, *cell)]
        t = int(cert.far_action[s] if cell is None else cert.action[(s, *cell)])
        if t < 0:
            x, y, wx, wy = step(x, y, wx, wy, *pts[s])
            assert math.hypot(x - pts[s][0], y - pts[s][1]) > r
            continue
        T = game.pass_time(s, t)
        for i in range(1, int(T / dt) + 1):
            f = i * dt / T
            bx, by = pts[s][0] + f * (pts[t][0] - pts[s][0]), pts[s][1] + f * (pts[t][1] - pts[s][1])
            x, y, wx, wy = step(x, y, wx, wy, bx, by)
            assert math.hypot(x - bx, y - by) > r
        s, passes = t, passes + 1
    assert passes >= 3


def test_bad_inputs_are_one_line_errors():
    game = kpdyn.Game(SQUARE, 1, 0.6, capture_radius=0.05)
    with pytest.raises(InvalidInputError, match="hx must be"):
        dynamic_safe_set(game, Limits(1.0), hx=0.0)
    with pytest.raises(InvalidInputError, match="pursuers must be 1"):
        dynamic_safe_set(kpdyn.Game(SQUARE, 2, 0.6, capture_radius=0.05), Limits(1.0))
    with pytest.raises(InvalidInputError, match="Euclidean"):
        dynamic_safe_set(game, Limits(1.0, norm="box"))
    with pytest.raises(InvalidInputError, match="GiB"):
        dynamic_safe_set(game, Limits(1.0), hx=0.005, hv=0.01)


@pytest.mark.parametrize("k, a, cells", [(0.6, 1.0, (0.07, 0.09)), (0.7, 0.25, (0.1, 0.2))])
def test_memory_estimate_bounds_the_solve_and_its_check(k, a, cells):
    """The estimate the memory cap is tested against is above the traced peak (numpy buffers
    included) of the solve and of the independent check, the estimate's fixed 64 MiB aside."""
    import tracemalloc

    from kpdyn.dynamic.safeset import estimate_dynamic_bytes

    game = kpdyn.Game(SQUARE, 1, k, capture_radius=0.05)
    need = estimate_dynamic_bytes(game, *cells) - 64 * 2**20
    tracemalloc.start()
    try:
        result = dynamic_safe_set(game, Limits(a), hx=cells[0], hv=cells[1])
        solve_peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.reset_peak()
        assert result.success and check_dynamic_safe_set(game, Limits(a), result.certificate).ok
        check_peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert solve_peak <= need and check_peak <= need, (solve_peak / need, check_peak / need)


def test_dynamic_certificate_round_trips_through_a_file(certificate, tmp_path):
    from kpdyn.persistence import read, save
    from kpdyn.recheck import recheck

    game, limits, cert = certificate
    path = save(cert, tmp_path / "dyn.json", game=game, limits=limits)
    loaded = kpdyn.load(path)
    assert np.array_equal(loaded.safe, cert.safe) and np.array_equal(loaded.action, np.where(cert.safe, cert.action, -1))
    assert recheck(read(path)).ok
    tampered = dataclasses.replace(loaded, max_acceleration=limits.max_acceleration)
    safe = tampered.safe.copy()
    safe[0][~safe[0] & cert.valid_velocity[None, None]] = True
    save(dataclasses.replace(tampered, safe=safe), path, game=game, limits=limits)
    assert not recheck(read(path)).ok
