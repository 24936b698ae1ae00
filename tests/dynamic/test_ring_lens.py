"""The ring's lens bound: the support of `Disc(w, dw + a t) & Disc(0, v)` against brute force and
against the checker's dual formula, its concavity in time, and the gains both integrate against
simulated double-integrator motions (they bound every one, and a pursuer steering for the lens's
best point comes close to them)."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from kpdyn.dynamic._ring_check_kernels import _extend, dual_vector
from kpdyn.dynamic._ring_kernels import _extend_gain, lens_support

finite = dict(allow_nan=False, allow_infinity=False)


def _lens_points(c, R, v, n=4001):
    """Points of both circles that lie in the lens, 4001 per circle."""
    th = np.linspace(0, 2 * np.pi, n)
    ring = np.stack([np.cos(th), np.sin(th)], 1)
    pts = np.concatenate([v * ring, c + R * ring])
    return pts[(np.hypot(*(pts - c).T) <= R + 1e-9) & (np.hypot(*pts.T) <= v + 1e-9)]


@settings(max_examples=200, deadline=None)
@given(st.floats(0.3, 1.5), st.floats(0, 1, **finite), st.floats(0, 2 * math.pi), st.floats(0, 2.5),
       st.floats(0, 2 * math.pi))
def test_lens_support_is_the_largest_lens_point_and_the_dual_bound_agrees(v, frac, alpha, radius, beta):
    """The solver's support (crossing points) and the checker's dual bound (angles and normals)
    are equal to 1e-9 and bound every sampled point of the lens; the best sampled point lies
    within the sampling's chord error (arc spacing `2 pi 2.5 v / 4000 < 6e-3`) below them. The
    1e-9: `acos` near 1 loses digits as `1 / sin`, so for a lens `1e-7` wide on the speed circle
    the two differ by 3e-11; the certificates' clearance `eps` is `1e-9` of the layout's scale."""
    c = frac * v * np.array([math.cos(alpha), math.sin(alpha)])
    R = radius * v
    e = np.array([math.cos(beta), math.sin(beta)])
    support = lens_support(e[0], e[1], c[0], c[1], R, v)
    fx, fy, dual = dual_vector(e[0], e[1], c[0], c[1], R, v)
    assert abs(dual - support) <= 1e-9
    # the dual bound is f . c + R |f| + v |e - f| for the f returned
    assert abs(dual - (fx * c[0] + fy * c[1] + R * math.hypot(fx, fy) + v * math.hypot(e[0] - fx, e[1] - fy))) < 1e-12
    pts = _lens_points(c, R, v)
    best = (pts @ e).max()
    assert best <= support + 1e-9
    assert support - best <= 6e-3


@settings(max_examples=200, deadline=None)
@given(st.floats(0.3, 1.5), st.floats(0, 1, **finite), st.floats(0, 2 * math.pi), st.floats(0, 0.3),
       st.floats(0.1, 10), st.floats(0, 2 * math.pi), st.floats(0, 1), st.floats(0, 1))
def test_the_lens_support_is_concave_and_nondecreasing_in_time(v, frac, alpha, dw, a, beta, s, t):
    """`L(t)`, the support of `Disc(w, dw + a t) & Disc(0, v)`, has
    `L((s + t) / 2) >= (L(s) + L(t)) / 2` (the lens at the mean time holds the mean of the lenses)
    and `L(max) >= L(min)`: the two facts the solver's midpoint rule and its interval test rest on."""
    w = frac * v * np.array([math.cos(alpha), math.sin(alpha)])
    e = (math.cos(beta), math.sin(beta))

    def L(time):
        return lens_support(e[0], e[1], w[0], w[1], dw + a * time, v)

    assert L(0.5 * (s + t)) >= 0.5 * (L(s) + L(t)) - 1e-12
    assert L(max(s, t)) >= L(min(s, t)) - 1e-12


def _gains(e, w, dw, a, v, T, pieces):
    """The solver's and the checker's bounds of `e . (x(t) - x(0))` at `t = k T / pieces`."""
    solver, checker = np.zeros((1, pieces + 1)), np.zeros((1, pieces + 1))
    _extend_gain(solver, 0, 0, pieces, e[0], e[1], w[0], w[1], dw, a, v, 0.5 * T / pieces)
    _extend(checker, 0, 0, pieces, e[0], e[1], w[0], w[1], dw, a, v, T / pieces)
    return solver[0], checker[0]


def test_the_gains_bound_every_simulated_motion_and_a_lens_chaser_comes_close():
    """Double integrators with `|u| <= a` and `|w| <= v` (the velocity projected onto the speed
    disc after each step, which moves it by at most `a dt`), started within `dw` of `w_c`: along
    `e` none gains more than either bound. Steering the velocity at the current lens's best point,
    or thrusting along `e`, comes within 2e-3 of the bound at `T` for some start, so it is tight."""
    rng = np.random.default_rng(5)
    a, v, dw, T, steps, pieces, N = 5.0, 0.7, 0.02, 1.2, 6000, 240, 300
    dt = T / steps
    e = np.array([1.0, 0.0])
    wc = rng.normal(size=(N, 2))
    wc *= (0.95 * v * rng.random(N) / np.hypot(*wc.T))[:, None]
    jitter = rng.normal(size=(N, 2))
    w = wc + dw * rng.random(N)[:, None] * jitter / np.hypot(*jitter.T)[:, None]
    w *= np.minimum(1.0, v / np.hypot(*w.T))[:, None]
    bounds = [_gains(e, wc[i], dw, a, v, T, pieces) for i in range(N)]
    solver = np.array([b[0] for b in bounds])
    checker = np.array([b[1] for b in bounds])
    assert np.all(checker <= solver + 1e-12)  # finer pieces, tighter: concavity
    x = np.zeros((N, 2))
    policy = np.arange(N) % 3
    chase = policy == 2
    worst = -np.inf
    for i in range(steps):
        t = i * dt
        if i % 300 == 0:
            noise = rng.normal(size=(N, 2))
        # policy 0: random thrust; 1: thrust along e; 2: at the lens's best point for the true start
        d = np.where((policy == 0)[:, None], noise, e)
        if i % 20 == 0:
            best = np.array([_best_point(e, wc[j], dw + a * (t + 20 * dt), v) for j in np.flatnonzero(chase)])
        d[chase] = best - w[chase]
        u = a * d / np.maximum(np.hypot(*d.T), 1e-12)[:, None]
        w2 = w + u * dt
        w2 *= np.minimum(1.0, v / np.hypot(*w2.T))[:, None]
        x += 0.5 * (w + w2) * dt
        w = w2
        if (i + 1) % (steps // pieces) == 0:
            k = (i + 1) // (steps // pieces)
            worst = max(worst, (x @ e - solver[:, k]).max(), (x @ e - checker[:, k]).max())
    assert worst <= 1e-9
    gap = checker[:, -1] - x @ e  # measured: 4e-4 (chaser) and 3e-4 (thrust along e) at the least
    assert gap[policy == 2].min() < 2e-3 and gap[policy == 1].min() < 2e-3


def _best_point(e, c, R, v):
    """The lens's best point along `e`, by brute force on both circles."""
    pts = _lens_points(c, R, v, 721)
    return pts[np.argmax(pts @ e)] if len(pts) else c
