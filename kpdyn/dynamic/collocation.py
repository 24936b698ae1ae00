"""Direct collocation (CasADi + IPOPT) of simultaneous double-integrator moves of m pursuers.

Each pursuer `j` obeys `x_j'' = u_j` with `|x_j'| <= v` (`v = game.pursuer_speed`) and
`|u_j| <= a` (`a = limits.max_acceleration`), `|.|` the Euclidean norm, or per-axis bounds if
`limits.norm == "box"`. The jerk bound `limits.max_jerk` is ignored: collocation has no jerk.

Transcription: the acceleration is constant on `N` equal intervals of length `h = T/N` and the
states are integrated exactly, `x_{k+1} = x_k + h v_k + h^2/2 u_k`, `v_{k+1} = v_k + h u_k`. So
the velocity is linear on each interval and the (convex) speed bound at the nodes implies it at
every time. The position is a quadratic Bezier curve on each interval, with control points
`x_k, x_k + h v_k / 2, x_{k+1}`; it lies in their convex hull. Keeping all three inside a convex
polygon keeps the whole curve inside, and a separation is imposed through a half-plane per pair and
interval (`n . (x_i - x_j) >= s`, `|n| <= 1`) holding at the three control points of the
difference curve. Every constraint therefore holds at all times, up to the solver's tolerance;
both cost `O(h^2)` of optimality.

A result counts only after re-simulation: the returned accelerations are integrated exactly from
the start state (in float64), speed and acceleration are checked at the nodes (exact), polygons
and separation on `SUBSAMPLES` points per interval, and the terminal state against the targets.
`success` is True only if IPOPT reported success and every violation is at most
`RESIMULATION_TOLERANCE` (absolute, in distance, velocity, acceleration or time units); otherwise
`message` names the worst bound and its violation. CasADi errors never escape; they give
`success=False`.

Discretisation: a piecewise-constant control is a continuous one, so the free-time optimum is
never below the continuous optimum `T*`; for straight rest-to-rest moves it is at most
`T* N / (N - 1)`, exactly `T*` for triangular profiles with `N` even, and in the bang-coast-bang
regime at most `a T^2 / (4 v N^2)` above it (the derivation is in the tests).

The NLP (time-normalised, so that it is convex from rest without separation; see `_build`) is built
once per shape (pursuers, intervals, norm, free or fixed duration, separation or not, polygon
vertex counts) and cached; later calls only pass new bounds and parameters. IPOPT runs with its
adaptive barrier update first and, if that fails, once more with the monotone one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..numerics import ROUND_OFF
from .limits import Limits
from .profiles import rest_to_rest_time
from .collocation_input import _polygon, _validate  # noqa: F401 (_polygon: used by the tests)
from .trajectory import Trajectory

__all__ = ["plan_collocation", "planner_builds", "clear_planner_cache", "RESIMULATION_TOLERANCE", "SUBSAMPLES"]

RESIMULATION_TOLERANCE = 1e-6  # absolute, in distance / velocity / acceleration / time units
SUBSAMPLES = 10  # re-simulation samples per interval for polygons and separation
METHOD = "collocation"
INTERIOR = 0.999  # a default guess faster than this fraction of the speed bound is slowed down
IPOPT_OPTIONS = {
    "ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes", "error_on_fail": False,
    "ipopt.tol": 1e-10, "ipopt.constr_viol_tol": 1e-10, "ipopt.least_square_init_duals": "yes",
}
# tried in turn until IPOPT reports success: the adaptive barrier update is the fastest on most
# moves; the monotone one rescues most of the rest (moving starts make the problem nonconvex)
ATTEMPTS = ({"ipopt.mu_strategy": "adaptive", "ipopt.max_iter": 80},
            {"ipopt.mu_strategy": "monotone", "ipopt.max_iter": 200})

_CACHE: dict = {}
_BUILDS = [0]


def clear_planner_cache() -> None:
    """Forget every built NLP (e.g. after changing `IPOPT_OPTIONS`); the next calls rebuild."""
    _CACHE.clear()


def planner_builds() -> int:
    """How many collocation NLPs this process has built: one per shape (and per fallback option set
    the first time a solve of that shape needs it)."""
    return _BUILDS[0]


# ---------------------------------------------------------------- the NLP, built once per shape

def _build(key, attempt=0):
    """IPOPT solver and its constraint blocks `[(name, size)]` for shape `key` (scaled units).

    In time-normalised variables the problem is convex whenever the start velocities are zero (or
    the duration is fixed) and there is no separation: with `theta = T^2`, `nu = T x'` and
    `alpha = T^2 x''` the dynamics `x_{k+1} = x_k + nu_k/N + alpha_k/(2N^2)`,
    `nu_{k+1} = nu_k + alpha_k/N` are linear, the speed bound is `|nu / v|^2 <= theta`, the
    acceleration bound `|alpha / a|^2 / theta <= theta` (per axis `+-alpha / a <= theta` for the
    box norm), and minimising `theta` minimises `T`. Only `nu_0 = sqrt(theta) w` is nonconvex.
    Dividing the rows by the bounds matters: it halves IPOPT's iterations and removes most stalls.

    Decision variables: `[theta if free, interior positions, interior nu (m, N-1, 2), alpha
    (m, N, 2), half-plane normals (pairs, N, 2)]`; parameters: `[theta if fixed, starts, start
    velocities, targets (m, 2), polygon normals]`. End states are parameters, not fixed variables.
    """
    import casadi as ca

    m, N, norm, free, separated, sides = key
    th = ca.SX.sym("theta")
    Xi = [ca.SX.sym(f"x{j}", 2, N - 1) for j in range(m)]
    Vi = [ca.SX.sym(f"nu{j}", 2, N - 1) for j in range(m)]
    A = [ca.SX.sym(f"alpha{j}", 2, N) for j in range(m)]
    pairs = [(i, j) for i in range(m) for j in range(i + 1, m)] if separated else []
    H = [ca.SX.sym(f"n{i}_{j}", 2, N) for i, j in pairs]  # separating half-plane normals
    x0, w, y = ca.SX.sym("x0", 2, m), ca.SX.sym("w", 2, m), ca.SX.sym("y", 2, m)
    vmax, amax = ca.SX.sym("vmax"), ca.SX.sym("amax")
    E = [ca.SX.sym(f"e{j}", K, 2) for j, K in enumerate(sides) if K]  # polygon normals
    X = [ca.horzcat(x0[:, j], Xi[j], y[:, j]) for j in range(m)]
    V = [ca.horzcat(ca.sqrt(th) * w[:, j], Vi[j], ca.SX.zeros(2, 1)) for j in range(m)]
    blocks, g = [], []

    def add(name, expr):
        blocks.append((name, expr.numel()))
        g.append(ca.vec(expr))

    for j in range(m):
        add("dynamics", ca.vertcat(X[j][:, 1:] - X[j][:, :-1] - V[j][:, :-1] / N - A[j] / (2 * N * N),
                                   V[j][:, 1:] - V[j][:, :-1] - A[j] / N))
        if norm == "euclidean":
            add("speed", ca.sum1((Vi[j] / vmax) ** 2) - th)
            add("acceleration", ca.sum1((A[j] / amax) ** 2) / th - th)
        else:
            add("speed", (Vi[j] / vmax) ** 2 - th)
            add("acceleration", ca.vertcat(A[j] / amax - th, -A[j] / amax - th))
    for (i, j), n in zip(pairs, H):
        d, dv = X[i] - X[j], V[i] - V[j]
        ends = [d[:, :N], d[:, :N] + dv[:, :N] / (2 * N), d[:, 1:]]
        add("separation", ca.vertcat(*[ca.sum1(n * q) for q in ends]))
        add("separation normal", ca.sum1(n ** 2))
    for e, j in zip(E, [j for j, K in enumerate(sides) if K]):
        add(f"keep_inside[{j}]", ca.mtimes(e, ca.horzcat(Xi[j], X[j][:, :N] + V[j][:, :N] / (2 * N))))
    f = th if free else sum(ca.sumsqr(q) for q in A) / N
    z = ca.vertcat(*([th] if free else []), *[ca.vec(q) for q in Xi + Vi + A + H])
    p = ca.vertcat(*([] if free else [th]), vmax, amax, ca.vec(x0), ca.vec(w), ca.vec(y),
                   *[ca.vec(e) for e in E])
    _BUILDS[0] += 1
    options = {**IPOPT_OPTIONS, **ATTEMPTS[attempt]}
    return ca.nlpsol("collocation", "ipopt", {"x": z, "p": p, "f": f, "g": ca.vertcat(*g)}, options), blocks


def _solver(key, attempt):
    """The cached `(solver, blocks)` of shape `key` with the options of `ATTEMPTS[attempt]`."""
    if (key, attempt) not in _CACHE:
        _CACHE[key, attempt] = _build(key, attempt)
    return _CACHE[key, attempt]


def _pack(*arrays):
    return np.concatenate([np.zeros(0)] + [np.asarray(a, dtype=float).ravel() for a in arrays])


def _accelerations(z, m, N, free):
    """`theta = T^2` (None if fixed) and `alpha = T^2 x''` `(m, N, 2)` from the solution vector."""
    z = np.asarray(z, dtype=float).ravel()
    start = int(free) + 4 * m * (N - 1)
    return (z[0] if free else None), z[start:start + 2 * m * N].reshape(m, N, 2)


def _line_profile(d, T, N, v, a):
    """Accelerations `(N,)` of an exact discrete rest-to-rest move over `d` in `T` along a line, or None.

    Accelerate at `alpha` for `p` intervals, coast `N - 2p`, brake `p`: distance
    `alpha p (N - p) h^2`, peak speed `alpha p h`. It takes the largest `p <= N/2` within the speed
    bound; it exists whenever `T >= t(d) N / (N - 1)` (see the tests for the argument).
    """
    h = T / N
    if d == 0:
        return np.zeros(N)
    p = min(N // 2, math.floor(N - d / (v * h) + ROUND_OFF))
    if p < 1 or d / (p * (N - p) * h * h) > a * (1 + ROUND_OFF):
        return None
    return d / (p * (N - p) * h * h) * np.concatenate([np.ones(p), np.zeros(N - 2 * p), -np.ones(p)])


def _guess(x0, y, w, T, N, warm, v, a):
    """Initial X, V `(m, N+1, 2)`, U `(m, N, 2)` in physical units: the warm start resampled, else per
    pursuer at rest the exact discrete straight-line profile if it fits in `T` (kept off the speed
    bound if it can), else a Hermite cubic."""
    h, tk = T / N, np.linspace(0.0, 1.0, N + 1)
    if warm is not None:
        Tw = warm.duration
        states = [warm.at_time(t * Tw) for t in tk]
        X = np.stack([q[0] for q in states], axis=1)
        V = np.stack([q[1] for q in states], axis=1) * (Tw / T)
        return X, V, np.diff(V, axis=1) / h
    s = tk[None, :, None]
    h00, h10, h01 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, 3 * s**2 - 2 * s**3
    d00, d10, d01 = (6 * s**2 - 6 * s) / T, 3 * s**2 - 4 * s + 1, (6 * s - 6 * s**2) / T
    X = h00 * x0[:, None] + h10 * (T * w)[:, None] + h01 * y[:, None]
    V = d00 * x0[:, None] + d10 * w[:, None] + d01 * y[:, None]
    U = np.diff(V, axis=1) / h
    for j in range(len(x0)):
        d = float(np.linalg.norm(y[j] - x0[j]))
        prof = _line_profile(d, T, N, v, a) if not w[j].any() else None
        if prof is not None and h * np.abs(np.cumsum(prof)).max() > INTERIOR * v:  # a guess on the
            slower = _line_profile(d, T, N, INTERIOR * v, INTERIOR * a)  # bound slows IPOPT down
            prof = prof if slower is None else slower
        if prof is not None:
            e = (y[j] - x0[j]) / d if d > 0 else np.zeros(2)
            U[j] = prof[:, None] * e
            V[j] = np.concatenate([[0.0], h * np.cumsum(prof)])[:, None] * e
            X[j] = x0[j] + np.concatenate([[0.0], np.cumsum(h * V[j, :-1] @ e + h * h / 2 * prof)])[:, None] * e
    return X, V, U


def _separate(X, pairs, s):
    """Guess of the half-plane normals `(pairs, N, 2)`, and `X` pushed apart along them to separation `s`.

    The normal of a pair turns steadily from the direction of `x_i - x_j` at the start to the one at
    the end, by the angle the unwrapped guess turns (so two pursuers swapping places pass side by side).
    """
    X = X.copy()
    k = np.linspace(0.0, 1.0, X.shape[1])
    normals = []
    for _ in range(3 if len(pairs) > 1 else 1):
        normals = []
        for i, j in pairs:
            d = X[i] - X[j]
            ang = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
            ang = ang[0] + (ang[-1] - ang[0]) * k
            n = np.column_stack([np.cos(ang), np.sin(ang)])
            gap = np.maximum(s - np.einsum("ij,ij->i", n, d), 0.0)[:, None]
            X[i] += gap / 2 * n
            X[j] -= gap / 2 * n
            mid = 0.5 * (ang[:-1] + ang[1:])
            normals.append(np.column_stack([np.cos(mid), np.sin(mid)]))
    return X, np.array(normals).reshape(len(pairs), X.shape[1] - 1, 2)


# ---------------------------------------------------------------- re-simulation and verdict

def _violations(x0, w, y, U, T, v, a, norm, s, polygons):
    """Exact re-simulation of accelerations `U (m, N, 2)`; nodes `X, V (m, N+1, 2)` and violations."""
    m, N = U.shape[:2]
    h = T / N
    V = np.concatenate([w[:, None], w[:, None] + h * np.cumsum(U, axis=1)], axis=1)
    steps = h * V[:, :-1] + h * h / 2 * U
    X = np.concatenate([x0[:, None], x0[:, None] + np.cumsum(steps, axis=1)], axis=1)
    norm_of = (lambda z: np.abs(z).max(axis=-1)) if norm == "box" else (lambda z: np.linalg.norm(z, axis=-1))
    bad = {"acceleration": norm_of(U).max() - a, "speed": norm_of(V).max() - v,
           "terminal position": np.linalg.norm(X[:, -1] - y, axis=-1).max(),
           "terminal velocity": np.linalg.norm(V[:, -1], axis=-1).max()}
    tau = np.linspace(0.0, h, SUBSAMPLES + 1)[None, None, :, None]
    fine = X[:, :-1, None] + tau * V[:, :-1, None] + tau * tau / 2 * U[:, :, None]  # (m, N, S+1, 2)
    for j, poly in enumerate(polygons):
        if poly is not None:
            bad[f"keep_inside[{j}]"] = (fine[j] @ poly[0].T - poly[1]).max()
    if s is not None and m > 1:
        i, j = np.triu_indices(m, 1)
        bad["separation"] = s - np.linalg.norm(fine[i] - fine[j], axis=-1).min()
    return X, V, bad


def _worst(bad):
    name = max(bad, key=bad.get)
    return name, float(bad[name])


def _lower_bound(x0, y, w, v, limits):
    """A proven lower bound on the duration (time units); exact for rest starts and no path constraints."""
    a, box = limits.max_acceleration, limits.norm == "box"
    d = np.abs(y - x0) if box else np.linalg.norm(y - x0, axis=1)[:, None]
    ws = np.abs(w) if box else np.linalg.norm(w, axis=1)[:, None]
    rest = np.where(ws.max(axis=1) == 0, rest_to_rest_time(d, v, Limits(a)).max(axis=1), 0.0)
    return float(np.max([rest, ws.max(axis=1) / a, d.max(axis=1) / v]))


def _trajectory(X, V, U, T, success, message):
    m, N = U.shape[:2]
    acc = np.concatenate([U, U[:, -1:]], axis=1)
    return Trajectory(np.linspace(0.0, T, N + 1), X.transpose(1, 0, 2).copy(), V.transpose(1, 0, 2).copy(),
                      acc.transpose(1, 0, 2).copy(), float(T), bool(success), message, METHOD)


@dataclass(frozen=True)
class _Move:
    """A validated request (physical units); `lower` is a proven lower bound on its duration."""

    x0: np.ndarray
    y: np.ndarray
    w: np.ndarray
    s: float | None
    polygons: list
    N: int
    v: float
    a: float
    norm: str
    lower: float

    def verdict(self, U, T, status, ok):
        """Re-simulate `U (m, N, 2)` over `T` and say whether the result counts."""
        X, V, bad = _violations(self.x0, self.w, self.y, U, T, self.v, self.a, self.norm, self.s, self.polygons)
        name, worst = _worst(bad)
        if ok and worst <= RESIMULATION_TOLERANCE:
            return _trajectory(X, V, U, T, True, f"{status}; re-simulated bounds hold (worst: {name}, {worst:.1e})")
        if worst <= RESIMULATION_TOLERANCE:
            return _trajectory(X, V, U, T, False, f"{status}; unverified although re-simulated bounds hold")
        return _trajectory(X, V, U, T, False, f"{status}; worst violated bound: {name} by {worst:.3g}")


def _unreachable(x0, y, w, s, polygons, limits):
    """Why the path constraints cannot hold at all (ends, braking room), or ""."""
    tol, a = RESIMULATION_TOLERANCE, limits.max_acceleration
    for j, poly in enumerate(polygons):
        if poly is None:
            continue
        for name, p in (("starts", x0), ("targets", y)):
            out = (poly[0] @ p[j] - poly[1]).max()
            if out > tol:
                return f"{name}[{j}] lies outside keep_inside[{j}] by {out:.3g}"
        # braking across an edge: the normal speed n.w needs (n.w)^2 / (2 a_n) of room, where
        # a_n = a (Euclidean) or a |n|_1 (box) is the most deceleration along n
        approach = np.maximum(poly[0] @ w[j], 0.0)
        a_n = a * (np.abs(poly[0]).sum(axis=1) if limits.norm == "box" else 1.0)
        short = (approach ** 2 / (2 * a_n) - (poly[1] - poly[0] @ x0[j])).max()
        if short > tol:
            return f"pursuer {j} cannot brake before leaving keep_inside[{j}]: it needs {short:.3g} more room"
    if s is not None and len(x0) > 1:
        i, j = np.triu_indices(len(x0), 1)
        for name, p in (("starts", x0), ("targets", y)):
            gap = s - np.linalg.norm(p[i] - p[j], axis=1)
            if gap.max() > tol:
                k = int(np.argmax(gap))
                return f"{name}[{i[k]}] and {name}[{j[k]}] are closer than separation {s!r} by {gap[k]:.3g}"
    return ""


def plan_collocation(starts, targets, game, limits, *, start_velocities=None, duration=None,
                     separation=None, keep_inside=None, intervals=40, warm_start=None) -> Trajectory:
    """Move the `game.pursuers` pursuers from `starts` to rest at `targets` `(m, 2)` together.

    `start_velocities (m, 2)` default to rest. `duration=None` minimises the duration `T` (time
    units). A given `duration` is kept: the acceleration energy is minimised, or, from rest with a
    separation, the free-time solution is slowed down to it (time scaling keeps the path and every
    bound). `separation` (distance units) bounds every pairwise distance from below at all times;
    `keep_inside` holds, per pursuer, None or a convex polygon `(K, 2)` (either orientation) to
    stay inside. `intervals` is `N`; `warm_start` a Trajectory (e.g. from Ruckig) resampled as the
    initial guess, else straight-line moves over the closed-form time. Jerk is ignored.

    `success` means IPOPT converged and the re-simulation holds every bound to
    `RESIMULATION_TOLERANCE` (1e-6, absolute). Otherwise `message` says why: ends outside a polygon
    or too close, no room to brake inside a polygon, a duration below a proven least time (or below
    the free-time optimum on the grid), a solver failure, or the worst violated bound.
    Returns times `(N+1,)` and states `(N+1, m, 2)`; the last acceleration row repeats the last.
    """
    x0, y, w, T_fixed, s, polygons, N = _validate(starts, targets, game, limits, start_velocities, duration,
                                                  separation, keep_inside, intervals, warm_start, RESIMULATION_TOLERANCE)
    m, tol = game.pursuers, RESIMULATION_TOLERANCE
    problem = _unreachable(x0, y, w, s, polygons, limits)
    if problem:
        return Trajectory.failed(m, problem, METHOD)
    move = _Move(x0, y, w, s, polygons, N, game.pursuer_speed, limits.max_acceleration, limits.norm,
                 _lower_bound(x0, y, w, game.pursuer_speed, limits))
    if move.lower == 0:  # all at rest on their targets: nothing to do
        return move.verdict(np.zeros((m, N, 2)), T_fixed or 0.0, "already at rest on the targets", True)
    if T_fixed is None:
        return _solve(move, None, warm_start)
    if T_fixed < move.lower - tol:
        return Trajectory.failed(m, f"duration {T_fixed!r} is below the proven least time {move.lower:.9g}", METHOD)
    if w.any():
        return _solve(move, T_fixed, warm_start)
    # from rest, feasibility grows with the duration (time scaling keeps the path and every bound),
    # so the free-time optimum decides: exactly when the problem is convex (no separation)
    fastest = None
    if s is not None or T_fixed < move.lower * N / (N - 1):
        fastest = _solve(move, None, warm_start)
        if fastest.success and T_fixed < fastest.duration - tol:
            kind = "a local optimum: unverified" if s is not None else "the optimum of a convex problem"
            return Trajectory.failed(m, f"duration {T_fixed!r} is below the least time {fastest.duration:.9g} "
                                        f"found on {N} intervals ({kind})", METHOD)
        if fastest.success and s is not None:
            return _slowed(move, fastest, T_fixed)
    tr = _solve(move, T_fixed, warm_start)
    if tr.success or fastest is None or not fastest.success or fastest.duration > T_fixed:
        return tr
    return _slowed(move, fastest, T_fixed)


def _slowed(move, fastest, T):
    """The free-time solution `fastest` run slower, over `T >= fastest.duration`: same path."""
    U = fastest.accelerations[:-1].transpose(1, 0, 2) * (fastest.duration / T) ** 2
    return move.verdict(U, T, f"free-time solution slowed down from {fastest.duration:.9g}", True)


def _raised(m, exc):
    """The unverified result of a CasADi call that raised."""
    return Trajectory.failed(m, f"collocation solver raised {type(exc).__name__}: {exc}", METHOD)


@dataclass(frozen=True, eq=False)
class _Scaling:
    """The units of one NLP: `Ts` (time units) is its unit of time, `L` (distance units) its unit of
    length, `c (2,)` its origin; `vbar = v Ts / L`, `abar = a Ts^2 / L` the bounds in those units.
    `T_ref` (time units) brakes every pursuer, then moves it straight from rest."""

    T_ref: float
    L: float
    Ts: float
    c: np.ndarray
    vbar: float
    abar: float


def _scaling(move, T_fixed) -> _Scaling:
    """Units of the NLP for `move`: time `T_fixed` if given, else `T_ref`; length the longest move or braking distance."""
    x0, y, w, v, a = move.x0, move.y, move.w, move.v, move.a
    wn = np.linalg.norm(w, axis=1)
    brake = wn * wn / (2 * a)
    reach = np.linalg.norm(y - x0 - w * (brake / np.maximum(wn, 1e-300))[:, None], axis=1)
    T_ref = float(np.max(wn / a + rest_to_rest_time(reach, v, Limits(a))))  # brake, then straight
    L = float(max(np.linalg.norm(y - x0, axis=1).max(), brake.max()))
    L = L if L > 0 else v * v / a
    Ts = T_fixed if T_fixed is not None else T_ref
    return _Scaling(T_ref, L, Ts, x0.mean(axis=0), v * Ts / L, a * Ts * Ts / L)


def _initial_guess(move, T_fixed, warm, sc) -> np.ndarray:
    """The packed, scaled initial guess (variables in `_build`'s order) over `T_fixed`, the warm start's
    duration or `T_ref N / (N - 1)` (time units), pushed apart to the separation."""
    x0, y, w, s, N, v, a = move.x0, move.y, move.w, move.s, move.N, move.v, move.a
    m, Ts, L, c = len(x0), sc.Ts, sc.L, sc.c
    T0 = T_fixed if T_fixed is not None else (warm.duration if warm is not None else sc.T_ref * N / (N - 1))
    Xg, Vg, Ug = _guess(x0, y, w, T0, N, warm, v, a)
    Xg, Hg = _separate(Xg, [(i, j) for i in range(m) for j in range(i + 1, m)] if s is not None else [], s or 0.0)
    t0 = T0 / Ts
    return _pack(*([t0 * t0] if T_fixed is None else []), (Xg[:, 1:-1] - c) / L, Vg[:, 1:-1] * t0 * Ts / L,
                 Ug * (t0 * Ts) ** 2 / L, Hg)


def _bounds(move, free, sc, blocks):
    """`lbx, ubx` of the variables and `lbg, ubg` of the constraint `blocks`, in the units of `sc`.

    Only `theta` (free time) is bounded, by `(lower / 2)^2` (scaled) from below: it keeps `theta` away
    from 0, where the acceleration rows divide by it.
    Per pursuer there are `2 (N-1)` interior positions, `2 (N-1)` interior nu and `2 N` alpha,
    `2 (3N - 2)` in all, and `2 N` normal components per separated pair.
    """
    m, N, inf = len(move.x0), move.N, np.inf
    pairs = m * (m - 1) // 2 if move.s is not None else 0
    lbx = _pack(*([(0.5 * move.lower / sc.Ts) ** 2] if free else []),
                np.full(2 * m * (3 * N - 2) + 2 * pairs * N, -inf))
    ubx = np.full(len(lbx), inf)
    bounds = {"dynamics": (0.0, 0.0), "speed": (-inf, 0.0), "acceleration": (-inf, 0.0),
              "separation": ((move.s or 0.0) / sc.L, inf), "separation normal": (-inf, 1.0)}
    for j, p in enumerate(move.polygons):
        if p is not None:
            bounds[f"keep_inside[{j}]"] = (-inf, np.tile((p[1] - p[0] @ sc.c) / sc.L, 2 * N - 1))
    lbg = _pack(*[np.broadcast_to(bounds[name][0], size) for name, size in blocks])
    ubg = _pack(*[np.broadcast_to(bounds[name][1], size) for name, size in blocks])
    return lbx, ubx, lbg, ubg


def _parameters(move, free, sc) -> np.ndarray:
    """The packed parameter vector of `_build` (`theta = 1` if fixed, bounds, ends, start velocities,
    polygon normals) in the units of `sc`."""
    x0, y, w, c, L = move.x0, move.y, move.w, sc.c, sc.L
    return _pack(*([] if free else [1.0]), sc.vbar, sc.abar, (x0 - c) / L, w * sc.Ts / L, (y - c) / L,
                 *[p[0].ravel(order="F") for p in move.polygons if p is not None])


def _run_ipopt(key, m, guess, lbx, ubx, lbg, ubg, par):
    """IPOPT with each option set of `ATTEMPTS` in turn until one succeeds: `(solution, success, status)`,
    or the unverified Trajectory if CasADi raised."""
    status = ""
    for attempt in range(len(ATTEMPTS)):
        try:  # a later attempt builds its own NLP the first time
            solver = _solver(key, attempt)[0]
            sol = solver(x0=np.clip(guess, lbx, ubx), lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg, p=par)
        except RuntimeError as exc:  # CasADi / IPOPT errors become an unverified result
            return _raised(m, exc)
        stats = solver.stats()
        status += f"{'; then ' if attempt else ''}IPOPT {ATTEMPTS[attempt]['ipopt.mu_strategy']} " \
                  f"{stats.get('return_status')} after {stats.get('iter_count')} iterations"
        if stats.get("success"):
            break
    return sol, bool(stats.get("success")), status


def _unscaled(z, move, T_fixed, sc):
    """The duration `T` (time units) and accelerations `U (m, N, 2)` (physical units) of solution vector `z`."""
    theta, alpha = _accelerations(z, len(move.x0), move.N, T_fixed is None)
    T = T_fixed if T_fixed is not None else float(math.sqrt(max(theta, 0.0)) * sc.Ts)
    return T, alpha * (sc.L / (T * T))


def _solve(move, T_fixed, warm):
    """One IPOPT solve (free time if `T_fixed` is None) of `move`, re-simulated."""
    m, free = len(move.x0), T_fixed is None
    sc = _scaling(move, T_fixed)
    sides = tuple(0 if p is None else len(p[1]) for p in move.polygons)
    key = (m, move.N, move.norm, free, move.s is not None, sides)
    try:
        blocks = _solver(key, 0)[1]
    except RuntimeError as exc:  # CasADi raises RuntimeError when it cannot build the NLP
        return _raised(m, exc)
    guess = _initial_guess(move, T_fixed, warm, sc)
    run = _run_ipopt(key, m, guess, *_bounds(move, free, sc, blocks), _parameters(move, free, sc))
    if isinstance(run, Trajectory):
        return run
    sol, success, status = run
    T, U = _unscaled(sol["x"], move, T_fixed, sc)
    if not (np.isfinite(T) and T > 0 and np.all(np.isfinite(U))):
        return Trajectory.failed(m, f"{status}: a non-finite solution", METHOD)
    return move.verdict(U, T, status, success)
