"""Ring certificates: the geometry against brute force, the solver against its independent checker
and against simulated double-integrator pursuers, refusals, and the round trip through a file."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import kpdyn
from kpdyn.dynamic import Limits
from kpdyn.dynamic.evader import check_dynamic_evader, dynamic_grid_certificate
from kpdyn.dynamic.ring import FINE_SEARCH, OUTGOING, cell_boxes, lens_distance, ring_certificate, ring_search
from kpdyn.dynamic._ring_kernels import ramps
from kpdyn.dynamic.ring_check import _ramp as checker_ramp
from kpdyn.dynamic.ring_check import check_ring_certificate, discs_meet, min_pass_clearance, ramp_pass_clear
from kpdyn.errors import InvalidInputError
from kpdyn.persistence import read
from kpdyn.recheck import recheck


def _square(k, r=0.05, waits=True):
    return kpdyn.Game(kpdyn.regular_polygon(4), pursuers=1, pursuer_speed=k, capture_radius=r, evader_waits=waits)


@pytest.fixture(scope="module")
def square_a1():
    """The square at k = 0.8, a = 1: a ring certificate (the grid's best there is 0.7)."""
    game = _square(0.8)
    result = ring_certificate(game, Limits(1.0))
    assert result.success, result.message
    return game, result.certificate


@pytest.fixture(scope="module")
def square_a2_lead():
    """The square at k = 0.74, a = 2 needs a positive lead."""
    game = _square(0.74)
    result = ring_certificate(game, Limits(2.0), leads=(0.05,))
    assert result.success, result.message
    assert result.certificate.lead > 0
    return game, result.certificate


@pytest.fixture(scope="module")
def square_a5_lens():
    """The square at k = 0.69, a = 5: certified only with the lens bound (0.653 without it)."""
    game = _square(0.69)
    result = ring_certificate(game, Limits(5.0))
    assert result.success, result.message
    assert result.certificate.lens_directions > 0
    return game, result.certificate


def test_lens_distance_matches_sampled_lens():
    rng = np.random.default_rng(3)
    for _ in range(60):
        c1, c2, q = rng.normal(size=(3, 2))
        r1, r2 = rng.uniform(0.2, 1.5, 2)
        d = lens_distance(q[None], c1[None], np.array([r1]), c2[None], np.array([r2]))[0]
        # the lens sampled on a polar grid about c1 (spacing below 4e-3 radially, 3.2e-3 around)
        rad, ang = np.meshgrid(np.linspace(0, r1, 400), np.linspace(0, 2 * np.pi, 3000), indexing="ij")
        pts = c1 + np.stack([rad * np.cos(ang), rad * np.sin(ang)], -1).reshape(-1, 2)
        pts = pts[np.hypot(*(pts - c2).T) <= r2]
        if not len(pts):
            assert d == np.inf or math.dist(c1, c2) > r1 + r2 - 1e-2
            continue
        brute = np.hypot(*(pts - q).T).min()
        assert d <= brute + 1e-9  # never above a point of the lens
        assert d >= brute - 5e-3  # the grid's resolution (half its diagonal)


def test_discs_meet_agrees_with_lens_distance():
    rng = np.random.default_rng(4)
    centres = 0.6 * rng.normal(size=(4000, 3, 2))
    radii = rng.uniform(0.1, 1.2, (4000, 3))
    meet = discs_meet(centres, radii, 0.0)
    d = lens_distance(centres[:, 0], centres[:, 1], radii[:, 1], centres[:, 2], radii[:, 2])
    clear = np.abs(d - radii[:, 0]) > 1e-6  # away from tangency
    assert clear.mean() > 0.99 and 0.1 < meet.mean() < 0.9
    assert np.array_equal(meet[clear], (d <= radii[:, 0])[clear])


def test_min_pass_clearance_matches_dense_sampling():
    rng = np.random.default_rng(5)
    N, T, a, v = 150, 1.4, 1.3, 0.9
    rel0, wc = rng.normal(size=(N, 2)) * 0.4, rng.normal(size=(N, 2)) * 0.5
    ball_v = np.array([0.8, -0.6])
    dx, dw = rng.uniform(0, 0.05, N), rng.uniform(0, 0.05, N)
    got = min_pass_clearance(rel0, ball_v, wc, dx, dw, T, a, v, 0.05)
    tau = np.linspace(0, T, 50001)
    rel = rel0[:, None, :] + (ball_v[None, None, :] - wc[:, None, :]) * tau[None, :, None]
    q1 = (rel ** 2).sum(-1) - (0.05 + dx[:, None] + dw[:, None] * tau + 0.5 * a * tau ** 2) ** 2
    rel2 = rel0[:, None, :] + ball_v[None, None, :] * tau[None, :, None]
    q2 = (rel2 ** 2).sum(-1) - (0.05 + dx[:, None] + v * tau) ** 2
    brute = np.maximum(q1, q2).min(axis=1)
    assert np.all(got <= brute + 1e-9)  # attained at a candidate time
    assert np.all(got >= brute - 1e-3)  # the sampling's resolution (slopes below 20, times 1.4e-5 / 2)
    assert (got < 0).any() and (got > 0).any()


def test_ramp_bounds_every_simulated_motion_and_is_attained():
    """`ramp(s0, tau)` bounds the gain `e . (x(tau) - x)` along a unit `e` with `e . w = s0`, for
    double integrators with `|u| <= a`, `|w| <= v` (random piecewise-constant thrust, the
    velocity projected onto the speed disc); thrust `a e` from `w = s0 e` attains it."""
    rng = np.random.default_rng(11)
    a, v, T, steps, N = 1.7, 0.8, 2.0, 4000, 300
    dt = T / steps
    e = np.array([1.0, 0.0])
    w = rng.normal(size=(N, 2))
    w *= (v * rng.random(N) / np.hypot(*w.T))[:, None]
    w[:20] = np.stack([np.linspace(-v, v, 20), np.zeros(20)], -1)  # along e, to attain the bound
    s0 = w @ e
    x = np.zeros((N, 2))
    worst = np.zeros(N)
    for i in range(steps):
        if i % 200 == 0:
            d = rng.normal(size=(N, 2))
            d[:20] = e
            d[20:60] = e + 0.3 * rng.normal(size=(40, 2))  # near the bound's own thrust
            u = a * d / np.hypot(*d.T)[:, None]
        w2 = w + u * dt
        w2 *= np.minimum(1.0, v / np.hypot(*w2.T))[:, None]
        x += 0.5 * (w + w2) * dt
        w = w2
        tau = (i + 1) * dt
        for bound in (ramps(s0, tau, a, v), checker_ramp(s0, tau, a, v)):
            worst = np.maximum(worst, x @ e - bound)
        assert np.allclose(ramps(s0, tau, a, v), checker_ramp(s0, tau, a, v))
    assert worst.max() <= 1e-9
    assert np.abs(x[:20] @ e - ramps(s0[:20], T, a, v)).max() < 1e-3  # attained (trapezoid steps)


def test_ramp_pass_clear_agrees_with_dense_sampling():
    """`ramp_pass_clear` clears every row where the pointwise bound `max(q1 > 0, q2 > 0, ramp along
    the exact direction to the ball)` holds with room 1e-3 at 20,001 times, and rows that
    `min_pass_clearance` cannot; simulated pursuers from states of a cleared row never come within
    the radius of the ball, while they catch it from some rows it does not clear."""
    rng = np.random.default_rng(6)
    N, T, a, v, radius = 400, 1.4, 1.3, 0.9, 0.05
    rel0, wc = rng.normal(size=(N, 2)) * 0.6, rng.normal(size=(N, 2)) * 0.4
    wc *= np.minimum(1.0, v / np.hypot(*wc.T))[:, None]
    ball_v = np.array([0.8, -0.6])
    dx, dw = rng.uniform(0, 0.03, N), rng.uniform(0, 0.03, N)
    got = ramp_pass_clear(rel0, ball_v, wc, dx, dw, T, a, v, radius)
    tau = np.linspace(0, T, 20001)
    rel = rel0[:, None, :] + (ball_v[None, None, :] - wc[:, None, :]) * tau[None, :, None]
    c1 = np.hypot(rel[..., 0], rel[..., 1]) - (dx[:, None] + dw[:, None] * tau + 0.5 * a * tau ** 2)
    to_ball = rel0[:, None, :] + ball_v[None, None, :] * tau[None, :, None]
    dist = np.hypot(to_ball[..., 0], to_ball[..., 1])
    c2 = dist - dx[:, None] - v * tau
    s0 = np.minimum(v, (to_ball * wc[:, None, :]).sum(-1) / dist + dw[:, None])
    c3 = dist - dx[:, None] - checker_ramp(s0, tau[None, :], a, v)
    best = np.maximum(np.maximum(c1, c2), c3).min(axis=1) - radius
    assert np.all(got[best > 1e-3])
    old = min_pass_clearance(rel0, ball_v, wc, dx, dw, T, a, v, radius) > 0
    assert np.all(got[old]) and (got & ~old).sum() > 10 and (~got).sum() > 10
    # double integrators from the rows' state discs, thrust at the ball now, at where it will be
    # in 0.3 and 0.8, or random; speed projected onto the disc |w| <= v
    row = np.repeat(np.arange(N), 8)
    policy = np.tile(np.arange(8), N) % 4
    ang, ang2 = rng.uniform(0, 2 * np.pi, (2, len(row)))
    x = -rel0[row] + (dx[row] * np.sqrt(rng.random(len(row))))[:, None] * np.stack([np.cos(ang), np.sin(ang)], -1)
    w = wc[row] + (dw[row] * np.sqrt(rng.random(len(row))))[:, None] * np.stack([np.cos(ang2), np.sin(ang2)], -1)
    w *= np.minimum(1.0, v / np.hypot(*w.T))[:, None]
    steps = 3000
    dt = T / steps
    gap = np.full(len(row), np.inf)
    lead = np.where(policy == 1, 0.3, np.where(policy == 2, 0.8, 0.0))
    for i in range(steps):
        b = ball_v * (i * dt)
        if i % 150 == 0:
            noise = rng.normal(size=(len(row), 2))
        d = np.where((policy == 3)[:, None], noise, b + ball_v * lead[:, None] - x - w * lead[:, None])
        u = a * d / np.maximum(np.hypot(*d.T), 1e-12)[:, None]
        w2 = w + u * dt
        w2 *= np.minimum(1.0, v / np.hypot(*w2.T))[:, None]
        x = x + 0.5 * (w + w2) * dt
        w = w2
        gap = np.minimum(gap, np.hypot(*(x - ball_v * ((i + 1) * dt)).T) - radius)
    caught = np.zeros(N, bool)
    np.logical_or.at(caught, row, gap <= 0)
    assert not (caught & got).any() and (caught & ~got).sum() > 5


def test_solver_certificates_pass_the_checker(square_a1, square_a2_lead, square_a5_lens):
    for game, cert in (square_a1, square_a2_lead, square_a5_lens):
        a = cert.max_acceleration
        report = check_ring_certificate(game, Limits(a), cert)
        assert report.ok, report.violations
        assert report.states_checked == len(cert.cells)
        # monotone: it holds for a slower, weaker pursuer, and never for a faster one
        assert check_ring_certificate(game.with_speed(0.9 * game.pursuer_speed), Limits(0.5 * a), cert).ok
        assert not check_ring_certificate(game.with_speed(1.05 * game.pursuer_speed), Limits(a), cert).ok
        assert check_dynamic_evader(game, Limits(a), cert)


def test_the_lens_bound_is_what_certifies_a_5_and_the_file_keeps_it(square_a5_lens, tmp_path):
    """Without its lens test the checker refuses the a = 5 certificate (the disc and ramp bounds
    alone let the pursuer catch some passes); the count of directions survives a round trip."""
    game, cert = square_a5_lens
    report = check_ring_certificate(game, Limits(5.0), dataclasses.replace(cert, lens_directions=0))
    assert not report.ok and any("intercepted" in v for v in report.violations)
    bad = check_ring_certificate(game, Limits(5.0), dataclasses.replace(cert, lens_directions=-1))
    assert not bad.ok and any("lens_directions" in v for v in bad.violations)
    sol = kpdyn.dynamic.solve(game, Limits(5.0))
    assert sol.outcome == kpdyn.Outcome.EVADER and sol.evader_certificate.kind == "dynamic ring"
    path = tmp_path / "ring.json"
    kpdyn.save(sol, path)
    back = read(path).value.evader_certificate
    assert back.lens_directions == sol.evader_certificate.lens_directions > 0
    assert check_ring_certificate(game, Limits(5.0), back).ok


def test_checker_refuses_tampered_certificates(square_a1):
    game, cert = square_a1
    limits = Limits(1.0)
    missing = dataclasses.replace(cert, cells=cert.cells[1:], targets=cert.targets[1:])
    assert any("do not cover" in v for v in check_ring_certificate(game, limits, missing).violations)
    s = cert.cells[:, 0]
    other = np.where(cert.targets == (s + 1) % 4, (s + 3) % 4, (s + 1) % 4)
    wrong = check_ring_certificate(game, limits, dataclasses.replace(cert, targets=other))
    assert not wrong.ok and any("intercepted" in v or "within" in v for v in wrong.violations)
    small = dataclasses.replace(cert, radii=(0.04,) * 4)
    assert any("not above" in v for v in check_ring_certificate(game, limits, small).violations)
    assert not check_ring_certificate(game, Limits(4.0), cert).ok  # a much stronger pursuer
    assert not check_ring_certificate(_square(0.8, waits=False), limits, cert).ok
    two = kpdyn.Game(kpdyn.regular_polygon(4), pursuers=2, pursuer_speed=0.8, capture_radius=0.05)
    assert not check_ring_certificate(two, limits, cert).ok


def test_outgoing_cells_move_outwards_and_the_checker_holds_them_to_it(square_a1):
    """A cell without a pass (target OUTGOING) is sound only if every state in it has
    `n . w > g a`: sampled states of the solver's outgoing cells do, and marking an inward cell
    outgoing is refused."""
    game, cert = square_a1
    a, v, g = cert.max_acceleration, game.pursuer_speed, cert.lead
    out = np.flatnonzero(cert.targets == OUTGOING)
    assert len(out) > 100  # the square at k = 0.8, a = 1 has 300-1000 of them
    rng = np.random.default_rng(3)
    lo, hi, w_lo, hw = cell_boxes(cert.cells[out], cert.theta_offset, cert.speed_ratio * game.evader_speed)
    c = rng.integers(0, len(out), 40_000)
    th = lo[c] + (hi[c] - lo[c]) * rng.random(len(c))
    w = w_lo[c] + 2 * hw[c, None] * rng.random((len(c), 2))
    keep = np.hypot(*w.T) <= v
    rate = np.cos(th) * w[:, 0] + np.sin(th) * w[:, 1] - g * a  # d|y - p_s|/dt under the worst thrust
    assert keep.sum() > 10_000 and rate[keep].min() > 0
    # an inward cell (its centre velocity points at the anchor) marked outgoing is refused
    lo_all, hi_all, w_lo_all, hw_all = cell_boxes(cert.cells, cert.theta_offset, cert.speed_ratio * game.evader_speed)
    mid_all, wc_all = 0.5 * (lo_all + hi_all), w_lo_all + hw_all[:, None]
    inward = np.flatnonzero((cert.targets != OUTGOING) &
                            (np.cos(mid_all) * wc_all[:, 0] + np.sin(mid_all) * wc_all[:, 1] < -0.1))
    assert len(inward)
    targets = cert.targets.copy()
    targets[inward[0]] = OUTGOING
    report = check_ring_certificate(game, Limits(a), dataclasses.replace(cert, targets=targets))
    assert not report.ok and any("no pass" in v for v in report.violations)


def _simulate(game, cert, a, v, seed, count=400, steps=1200):
    """Closest approach to the ball minus r, and the end's `|x + g w - p_t| - rho_t`, of
    double-integrator pursuers (|u| <= a, |w| <= v, velocity projected onto the speed disc, which
    keeps |w'| <= a) started at random states of random cells and steered by four policies."""
    rng = np.random.default_rng(seed)
    p, ve, g = game.layout.anchors, game.evader_speed, cert.lead
    lo, hi, w_lo, hw = cell_boxes(cert.cells, cert.theta_offset, cert.speed_ratio * ve)
    c = rng.integers(0, len(cert.cells), 4 * count)
    w = w_lo[c] + 2 * hw[c, None] * rng.random((len(c), 2))
    keep = (np.hypot(*w.T) <= v) & (cert.targets[c] != OUTGOING)  # outgoing cells: their own test
    c, w = c[keep][:count], w[keep][:count]
    th = lo[c] + (hi[c] - lo[c]) * rng.random(len(c))
    s, t = cert.cells[c, 0], cert.targets[c]
    rho = np.asarray(cert.radii)
    x = p[s] + rho[s, None] * np.stack([np.cos(th), np.sin(th)], -1) - g * w
    T = np.hypot(*(p[t] - p[s]).T) / ve
    bv = (p[t] - p[s]) / T[:, None]
    policy = np.arange(len(c)) % 4
    noise = rng.normal(size=(len(c), 2))
    gap = np.full(len(c), np.inf)
    for i in range(steps):
        dt, tau = T / steps, T * i / steps
        b = p[s] + bv * tau[:, None]
        if i % 50 == 0:
            noise = rng.normal(size=(len(c), 2))
        d = np.where((policy == 0)[:, None], noise,
                     np.where((policy == 1)[:, None], b - x,
                              np.where((policy == 2)[:, None], p[t] - x - g * w, b + 0.3 * bv - x - 0.3 * w)))
        u = a * d / np.maximum(np.hypot(*d.T), 1e-12)[:, None]
        w2 = w + u * dt[:, None]
        w2 *= np.minimum(1.0, v / np.maximum(np.hypot(*w2.T), 1e-12))[:, None]
        x = x + 0.5 * (w + w2) * dt[:, None]
        w = w2
        gap = np.minimum(gap, np.hypot(*(x - p[s] - bv * (tau + dt)[:, None]).T) - game.capture_radius)
    end = np.hypot(*(x + g * w - p[t]).T) - rho[t]
    return gap, end


@pytest.mark.parametrize("which", ["square_a1", "square_a2_lead", "square_a5_lens"])
def test_simulated_pursuers_never_break_a_certificate(which, request):
    game, cert = request.getfixturevalue(which)
    a, v = cert.max_acceleration, game.pursuer_speed
    gap, end = _simulate(game, cert, a, v, seed=7)
    assert gap.min() > 0 and end.min() > -1e-9
    # the simulation can fail: a pursuer twice as strong and 1.5 times as fast breaks both claims
    gap, end = _simulate(game, cert, 2 * a, 1.5 * v, seed=7)
    assert gap.min() < 0 and end.min() < 0


def test_ring_refuses_bad_input():
    game = _square(0.8)
    with pytest.raises(InvalidInputError, match="pursuers must be 1"):
        ring_certificate(kpdyn.Game(kpdyn.regular_polygon(4), 2, 0.8, capture_radius=0.05), Limits(1.0))
    with pytest.raises(InvalidInputError, match="radii must be 4"):
        ring_certificate(game, Limits(1.0), radii=[0.2, 0.2], lead=0.0)
    with pytest.raises(InvalidInputError, match="radii\\[0\\] = 0.05"):
        ring_certificate(game, Limits(1.0), radii=[0.05] * 4, lead=0.0)
    with pytest.raises(InvalidInputError, match="lead must be"):
        ring_certificate(game, Limits(1.0), radii=[0.2] * 4, lead=-1.0)
    with pytest.raises(InvalidInputError, match="together"):
        ring_certificate(game, Limits(1.0), radii=[0.2] * 4)
    with pytest.raises(InvalidInputError, match="Euclidean"):
        ring_certificate(game, Limits(1.0, norm="box"))
    assert not ring_certificate(_square(0.8, waits=False), Limits(1.0)).success
    assert not ring_certificate(_square(0.8, r=0.0), Limits(1.0), fractions=(0.0,)).success


def test_ring_is_the_first_dynamic_evader_certificate_and_round_trips(tmp_path, square_a1):
    game, _ = square_a1
    cert, message = dynamic_grid_certificate(game, Limits(1.0), "grid")
    assert cert is not None and cert.kind == "dynamic ring", message
    sol = kpdyn.dynamic.solve(game, Limits(1.0))
    assert sol.outcome == kpdyn.Outcome.EVADER and sol.evader_certificate.kind == "dynamic ring"
    path = tmp_path / "ring.json"
    kpdyn.save(sol, path)
    report = recheck(read(path))
    assert report.ok, report
    loaded = read(path).value.evader_certificate
    assert np.array_equal(loaded.cells, sol.evader_certificate.cells)
    assert np.array_equal(loaded.targets, sol.evader_certificate.targets) and (loaded.targets == OUTGOING).any()
    assert loaded.lead == sol.evader_certificate.lead and loaded.radii == sol.evader_certificate.radii


def test_the_finer_search_of_the_docs_certifies_the_square_at_a_2_k_0_908():
    """docs/evader-certificates.md: a second or two."""
    game = _square(0.908)
    result = ring_certificate(game, Limits(2.0), **FINE_SEARCH)
    assert result.success, result.message
    assert check_ring_certificate(game, Limits(2.0), result.certificate).ok
    assert not ring_certificate(game, Limits(2.0)).success  # the defaults stop at 0.905
    # and the dynamic verdicts fall back on it
    cert, message = dynamic_grid_certificate(game, Limits(2.0), "auto")
    assert cert is not None and cert.kind == "dynamic ring" and len(cert.cells) == len(result.certificate.cells)


def test_the_finer_search_reaches_the_dead_ring_at_a_10():
    """At a = 10 the square's dead ring lies about 0.3 from each corner, so the ring needs a radius
    of 0.21-0.3 of the side: the defaults (0.2, 0.25) and the small radii fail at k = 0.63."""
    game, limits = _square(0.63), Limits(10.0)
    result = ring_certificate(game, limits, **FINE_SEARCH)
    assert result.success, result.message
    rho = result.certificate.radii[0] / np.sqrt(2.0)
    assert 0.21 <= rho <= 0.3
    assert check_ring_certificate(game, limits, result.certificate).ok
    assert not ring_certificate(game, limits).success
    small = dict(FINE_SEARCH, fractions=tuple(f for f in FINE_SEARCH["fractions"] if f <= 0.2))
    assert not ring_certificate(game, limits, **small).success


def test_a_state_that_failed_as_a_point_ends_the_later_trials_at_once():
    """At a = 5, k = 0.75 (above the ring's reach) the first trial's refinement finds a state with
    no pass even as a point; the later trials test it first, fail on it, and say so. It does fail
    as a point on the last trial's circle (the ring's own point test)."""
    game, limits = _square(0.75), Limits(5.0)
    result = ring_certificate(game, limits, fractions=(0.16, 0.17, 0.18), leads=(0.0,))
    assert not result.success and "a state that failed before" in result.message
    angle = math.radians(float(result.message.split("angle ")[1].split(" deg")[0]))
    w = np.array([float(x) for x in result.message.split("velocity (")[1].split(")")[0].split(",")])
    from kpdyn.dynamic.ring import _states_pass, _Tester
    rho = tuple([0.18 * math.sqrt(2.0)] * 4)
    tester = _Tester(game, limits, rho, 0.0, (0, 1, 2, 3), 2, 1024, 1e-9 * game.layout.scale)
    assert not _states_pass(tester, 0, np.array([angle]), w[None])[0]
    # and its last trial alone, without the earlier ones, fails as well (the witness only saves time)
    assert not ring_certificate(game, limits, fractions=(0.18,), leads=(0.0,)).success


@pytest.mark.slow
def test_the_verdicts_ring_search_falls_back_on_the_fine_search_at_a_5_k_0_7():
    """`ring_search` at a = 5, k = 0.7: the defaults fail, `FINE_SEARCH` proves it (radius 0.17 of
    the side, level 8; about 35 s), and `kpdyn.dynamic.solve` reports the evader win (a minute)."""
    game, limits = _square(0.7), Limits(5.0)
    assert not ring_certificate(game, limits).success
    result = ring_search(game, limits)
    assert result.success and check_ring_certificate(game, limits, result.certificate).ok
    sol = kpdyn.dynamic.solve(game, limits)
    assert sol.outcome == kpdyn.Outcome.EVADER and sol.evader_certificate.kind == "dynamic ring"
