"""Ring certificates: evader wins against one acceleration-bounded pursuer, from a circle per anchor.

The evader rests at anchor `s` while the pursuer is farther than `rho_s > r` from `p_s` (it
cannot capture from there). The first time the pursuer reaches the circle `|x - p_s| = rho_s`,
whatever its velocity, the evader passes to the target its cell names. A cell is a box of
states on the circle (an arc of angles times a square of velocities); it names a target `t`
only if, from every state of the cell and for every pursuer motion,

- the pass is never intercepted: at every `tau` in `[0, T]` the ball `b(tau)` is farther than
  `r` from the outer reach `Disc(x + w tau, a tau^2/2)`, or beyond the ramp half-plane
  `e . (z - x) <= ramp(e . w, tau)` (`e` towards the ball; along `e` the speed is at most
  `min(v, e . w + a t)`, `_ring_kernels.ramp`), which is never weaker than `Disc(x, v tau)`, or
  beyond the lens half-plane `e . (z - x) <= H_e(tau)` for some unit `e` of `LENS_DIRECTIONS`
  (`H_e` integrates the support of the velocity's lens `Disc(w, a t) & Disc(0, v)`);
- the pursuer ends the pass outside the circle of `t`: the outer reach of `x + g w` at `T` (a
  lens of two discs, or the ramp half-plane towards `p_t`) misses the open disc
  `Disc(p_t, rho_t)`.

A cell names no pass (`OUTGOING`) if every state in it moves outwards faster than the thrust
can turn it, `n . w > g a` (`n` the circle's outward normal): no pursuer reaches the circle
there for the first time.

Then the evader is never caught (docs/evader-certificates.md, "the ring certificate"). Every test
favours the pursuer: the arc lies in a disc of radius `2 rho sin(dtheta / 4)` about its midpoint,
the velocity square in one of radius `hw sqrt 2` about its centre, both added to every reach, and
the interception test holds on each of `samples` time intervals from its midpoint value and the
exact speed of its terms, with `eps` to spare. The cells are the leaves of an octree per anchor
(angle and both velocity axes halved together); cells outside the speed disc need no target.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidInputError
from ..game import Game
from ..numerics import SAFE_SET_TOL
from ..validation import count
from .limits import Limits, require_one_pursuer

__all__ = ["RingCertificate", "RingResult", "ring_certificate", "ring_search", "cell_boxes", "lens_distance",
           "OUTGOING", "FINE_SEARCH"]

# rho / nearest-anchor distance, and lead / shortest pass time: every pair is tried in turn
DEFAULT_FRACTIONS = (0.07, 0.08, 0.09, 0.1, 0.11, 0.12, 0.13, 0.14, 0.16, 0.18, 0.2, 0.25, 0.3, 0.35, 0.4)
DEFAULT_LEADS = (0.0, 0.025, 0.05, 0.1, 0.2)
# the finer search the dynamic verdicts try where the defaults fail (docs/evader-certificates.md):
# small radii in fine steps, small leads, twice the time intervals, one more level; the radii
# 0.21..0.3 are for high accelerations, where the dead ring lies farther out (0.22..0.24 prove the
# square at a = 10, k = 0.62 and a = 20, k = 0.605, which nothing else here does)
FINE_SEARCH = {"fractions": tuple(round(0.06 + 0.005 * i, 4) for i in range(29))
               + tuple(round(0.21 + 0.01 * i, 4) for i in range(10)),
               "leads": (0.0, 0.01, 0.02, 0.03, 0.04, 0.06), "samples": 2048, "max_level": 8}
# the lens bound's directions (`_ring_kernels.never_intercepted`): 256 evenly spaced angles, those
# within 3 steps of the two bearings of the ball tried (any direction is sound; on the square at
# a = 5 this certifies k = 0.69, 64 directions 0.66, against 0.653 without the lens)
LENS_DIRECTIONS = 256
LENS_WINDOW = 3
# how many states that failed as points, and cells that failed at the finest level, a search
# keeps to try first in its later trials
WITNESSES = 32
# `targets` of a cell whose states all move outwards, so that no pursuer first reaches the circle there
OUTGOING = -1
NO_TARGET = -2  # the solver's mark for a cell still without one


@dataclass(frozen=True, eq=False)
class RingCertificate:
    """The evader wins from every state with the ball resting at an anchor `s` of `anchors` and
    one pursuer farther than `radii[s]` from `p_s`, at any velocity, against acceleration
    `<= max_acceleration` and speed `<= speed_ratio * v_e` (Euclidean; a jerk bound only weakens
    the pursuer). `cells (C, 5)`: `(anchor, level, i, j, k)`, the angle interval
    `2 pi [i, i + 1) / 2^(level + theta_offset)` and velocity square `[-V, V]^2` cut into
    `2^level` per axis at `(j, k)`, `V = speed_ratio * v_e`; `targets (C,)`: where the evader passes,
    or `OUTGOING` (-1) where every state moves outwards and no pursuer first reaches the circle;
    `lens_directions`: the angles the solver's lens bound used (0: none), for the checker."""

    speed_ratio: float
    capture_radius: float
    max_acceleration: float
    radii: tuple[float, ...]
    lead: float
    anchors: tuple[int, ...]
    theta_offset: int
    cells: np.ndarray
    targets: np.ndarray
    samples: int
    tol: float
    pursuers: int = 1
    evader_waits: bool = True
    lens_directions: int = 0
    kind: str = "dynamic ring"

    @property
    def speed_bound(self) -> float:
        return self.speed_ratio

    @property
    def reason(self) -> str:
        rho = sorted({round(self.radii[s], 6) for s in self.anchors})
        return (f"ring certificate (a = {self.max_acceleration:g}): the evader waits while the pursuer is farther "
                f"than {', '.join(f'{x:g}' for x in rho)} from its anchor and passes when it reaches that circle "
                f"({len(self.cells):,} cells), at anchors {list(self.anchors)}, for every k <= "
                f"{self.speed_ratio:.6g} and acceleration <= {self.max_acceleration:g}")


@dataclass(frozen=True)
class RingResult:
    """Outcome of `ring_certificate`: `certificate` is set iff `success`."""

    success: bool
    message: str
    certificate: RingCertificate | None
    timings: dict = field(default_factory=dict)


def cell_boxes(cells: np.ndarray, theta_offset: int, V: float):
    """`(theta_lo, theta_hi, w_lo (C, 2), hw)` of octree cells: angles (rad), the velocity square's
    lower corner and half side (distance / time)."""
    cells = np.asarray(cells, np.int64).reshape(-1, 5)
    level = cells[:, 1]
    dtheta = 2 * np.pi / 2.0 ** (level + theta_offset)
    side = 2 * V / 2.0 ** level
    w_lo = -V + side[:, None] * cells[:, 3:5]
    return dtheta * cells[:, 2], dtheta * (cells[:, 2] + 1), w_lo, side / 2


def _norm(z):
    return np.hypot(z[..., 0], z[..., 1])


def lens_distance(q, c1, r1, c2, r2) -> np.ndarray:
    """Distance (vectorised over a leading axis) from points `q` to `Disc(c1, r1) & Disc(c2, r2)`,
    `inf` where that lens is empty: the projection onto one disc if it lies in the other, else the
    nearer crossing point of the two circles."""
    q, c1, c2 = (np.broadcast_to(np.asarray(z, float), np.broadcast_shapes(np.shape(q), np.shape(c1), np.shape(c2)))
                 for z in (q, c1, c2))
    r1, r2 = np.asarray(r1, float), np.asarray(r2, float)
    gap = c2 - c1
    d12 = np.hypot(gap[..., 0], gap[..., 1])
    safe_d = np.where(d12 > 0, d12, 1.0)

    def project(c, rad):
        d = q - c
        n = np.hypot(d[..., 0], d[..., 1])
        scale = np.where(n > rad, rad / np.where(n > 0, n, 1.0), 1.0)
        return c + d * scale[..., None]

    p1, p2 = project(c1, r1), project(c2, r2)
    slack = 1e-12 * (1.0 + np.maximum(r1, r2))
    in2 = _norm(p1 - c2) <= r2 + slack
    in1 = _norm(p2 - c1) <= r1 + slack
    along = (d12 ** 2 + r1 ** 2 - r2 ** 2) / (2 * safe_d)
    height = np.sqrt(np.maximum(r1 ** 2 - along ** 2, 0.0))
    u = gap / safe_d[..., None]
    mid = c1 + u * along[..., None]
    perp = np.stack([-u[..., 1], u[..., 0]], -1) * height[..., None]
    crossing = np.minimum(_norm(q - mid - perp),
                          _norm(q - mid + perp))
    out = np.where(in2, _norm(q - p1),
                   np.where(in1, _norm(q - p2), crossing))
    return np.where(d12 > r1 + r2, np.inf, out)


class _Tester:
    """The cell test of one game and set of radii, vectorised over cells of one anchor."""

    def __init__(self, game: Game, limits: Limits, radii, lead: float, anchors, theta_offset: int, samples: int,
                 eps: float):
        self.p, self.lead = game.layout.anchors, lead
        self.ve, self.v, self.r = game.evader_speed, game.pursuer_speed, game.capture_radius
        self.a = limits.max_acceleration
        self.radii, self.anchors = radii, anchors
        self.theta_offset, self.samples, self.eps = theta_offset, samples, eps
        self.eps_speed = eps / (game.layout.shortest_lane / game.evader_speed)

    def geometry(self, s: int, cells: np.ndarray):
        """Arc midpoints `x_c`, their blur `dx`, velocity centres `w_c` and blur `dw`; and which
        cells meet the speed disc."""
        lo, hi, w_lo, hw = cell_boxes(cells, self.theta_offset, self.v)
        mid = 0.5 * (lo + hi)
        rho, g = self.radii[s], self.lead
        wc = w_lo + hw[:, None]
        dw = hw * math.sqrt(2.0)
        # x + g w lies on the arc, so x lies on the arc moved by -g w
        xc = self.p[s] + rho * np.stack([np.cos(mid), np.sin(mid)], -1) - g * wc
        dx = 2 * rho * np.sin(np.minimum((hi - lo) / 4, np.pi / 2)) + g * dw
        gap = np.maximum(np.abs(wc) - hw[:, None], 0.0)
        meets = np.hypot(gap[:, 0], gap[:, 1]) <= self.v
        return xc, dx, wc, dw, meets

    def lane_ok(self, s: int, t: int, xc, dx, wc, dw) -> np.ndarray:
        """Which cells may pass `s -> t`: free at every time interval and outside `rho_t` on arrival."""
        from ._ring_kernels import never_intercepted, ramps

        p, ve, v, a, r, eps = self.p, self.ve, self.v, self.a, self.r, self.eps
        length = float(np.linalg.norm(p[t] - p[s]))
        T = length / ve
        ball_v = (p[t] - p[s]) / length * ve
        # arrival first (cheap): x(T) + g w(T) lies in the lens of Disc(x + (T + g) w, a (T^2 / 2 + g T))
        # and Disc(x, v (T + g)); it must miss Disc(p_t, rho_t)
        g = self.lead
        ok = lens_distance(p[t], xc + wc * (T + g), dx + dw * (T + g) + a * T * (0.5 * T + g), xc,
                           dx + v * (T + g)) > self.radii[t] + eps
        # or the ramp along u = unit(p_t - x_c): u . (y(T) - x) <= ramp(u . w, T) + g min(v, u . w + a T)
        gap = p[t] - xc
        dist = _norm(gap)
        s0 = np.minimum(v, (gap * wc).sum(1) / np.where(dist > 0, dist, 1.0) + dw)
        ok |= dist - dx - ramps(s0, T, a, v) - g * np.minimum(v, s0 + a * T) > self.radii[t] + eps
        rel0 = p[s] - xc  # ball minus the cell's position centre at tau = 0
        never_intercepted(np.ascontiguousarray(rel0[:, 0]), np.ascontiguousarray(rel0[:, 1]),
                          np.ascontiguousarray(wc[:, 0]), np.ascontiguousarray(wc[:, 1]),
                          np.ascontiguousarray(dx, float), np.ascontiguousarray(dw, float), float(ball_v[0]),
                          float(ball_v[1]), T, int(self.samples), a, v, ve, r + eps, LENS_DIRECTIONS, LENS_WINDOW, ok)
        return ok

    def outgoing(self, s: int, cells: np.ndarray, points: bool = False) -> np.ndarray:
        """Cells where every state moves `y = x + g w` outwards faster than `g a`: `n . w > g a`
        with `n` the outward normal of the arc. No pursuer first reaches the circle there (its
        distance to `p_s` would have been below `rho_s` just before). With `points`, the centre
        state alone (no blur). The arc's normals lie within `2 sin(dtheta / 4)` of the middle one
        and the velocities within `hw sqrt 2` of the centre."""
        lo, hi, w_lo, hw = cell_boxes(cells, self.theta_offset, self.v)
        mid = 0.5 * (lo + hi)
        wc = w_lo + hw[:, None]
        radial = np.cos(mid) * wc[:, 0] + np.sin(mid) * wc[:, 1]
        if not points:
            radial = radial - _norm(wc) * 2 * np.sin(np.minimum((hi - lo) / 4, np.pi / 2)) - hw * math.sqrt(2.0)
        return radial > self.lead * self.a + self.eps_speed

    def targets(self, s: int, cells: np.ndarray):
        """`(targets, meets)` per cell: the target anchor, `OUTGOING` or `NO_TARGET`, and whether
        the cell meets the speed disc."""
        xc, dx, wc, dw, meets = self.geometry(s, cells)
        out = np.where(self.outgoing(s, cells), OUTGOING, NO_TARGET).astype(np.int64)
        for t in self.anchors:
            if t == s:
                continue
            todo = np.flatnonzero(meets & (out == NO_TARGET))
            if not len(todo):
                break
            ok = self.lane_ok(s, t, xc[todo], dx[todo], wc[todo], dw[todo])
            out[todo[ok]] = t
        return out, meets


def _level_cells(s: int, level: int, theta_offset: int) -> np.ndarray:
    """Every cell of `level` at anchor `s`."""
    nw = 2 ** level
    grid = np.stack(np.meshgrid(np.arange(nw * 2 ** theta_offset), np.arange(nw), np.arange(nw), indexing="ij"),
                    -1).reshape(-1, 3)
    return np.column_stack([np.full(len(grid), s), np.full(len(grid), level), grid])


def _children(cells: np.ndarray) -> np.ndarray:
    s, level, i, j, k = cells.T
    bits = np.array([(a, b, c) for a in (0, 1) for b in (0, 1) for c in (0, 1)])
    out = np.empty((len(cells), 8, 5), np.int64)
    out[:, :, 0] = s[:, None]
    out[:, :, 1] = level[:, None] + 1
    out[:, :, 2] = 2 * i[:, None] + bits[:, 0]
    out[:, :, 3] = 2 * j[:, None] + bits[:, 1]
    out[:, :, 4] = 2 * k[:, None] + bits[:, 2]
    return out.reshape(-1, 5)


def _refine(tester: _Tester, s: int, start_level: int, max_level: int, max_cells: int, witnesses: list):
    """`(leaves, targets)` covering anchor `s`'s circle, or `(None, message)`. `witnesses`: what
    failed in earlier trials, tried first, a failure among them ending the trial at once (giving
    up is sound): `"states"`, `(s, angle, w)` that failed as points, and `"cells"`, cells of
    `max_level` that failed there. New ones are put first."""
    cells = np.array([c for c in witnesses["cells"] if c[0] == s and c[1] == max_level], np.int64).reshape(-1, 5)
    if len(cells):
        tgt, meets = tester.targets(s, cells)
        if (meets & (tgt == NO_TARGET)).any():
            return None, f"anchor {s}: no pass from a cell that failed at level {max_level} before"
    mine = [(angle, w) for t, angle, w in witnesses["states"] if t == s]
    if mine:
        angles, w = np.array([m[0] for m in mine]), np.array([m[1] for m in mine])
        fails = np.flatnonzero(~_states_pass(tester, s, angles, w))
        if len(fails):
            angle, w = angles[fails[0]], w[fails[0]]
            return None, (f"anchor {s}: no pass from the states at angle {math.degrees(angle):.1f} deg, "
                          f"velocity ({w[0]:.3g}, {w[1]:.3g}) even as a point (a state that failed before)")
    todo = _level_cells(s, start_level, tester.theta_offset)
    leaves, targets, total = [], [], 0
    while len(todo):
        tgt, meets = tester.targets(s, todo)
        keep = meets & (tgt != NO_TARGET)
        leaves.append(todo[keep])
        targets.append(tgt[keep])
        total += int(keep.sum())
        failed = todo[meets & (tgt == NO_TARGET)]
        if not len(failed):
            break
        hopeless = ~_centres_pass(tester, s, failed)
        if hopeless.any():  # its centre fails as a point: finer cells would hardly help; giving up is sound
            failed = failed[hopeless]
        if hopeless.any() or failed[0, 1] >= max_level:
            lo, hi, w_lo, hw = cell_boxes(failed[:1], tester.theta_offset, tester.v)
            w = w_lo[0] + hw[0]
            where = "even as a point" if hopeless.any() else f"at the finest cells (level {max_level})"
            if hopeless.any():
                witnesses["states"].insert(0, (s, 0.5 * (lo[0] + hi[0]), w.copy()))
                del witnesses["states"][WITNESSES:]
            else:
                witnesses["cells"][:0] = [tuple(c) for c in failed[:WITNESSES].tolist()]
                del witnesses["cells"][WITNESSES:]
            angle = math.degrees(0.5 * (lo[0] + hi[0]))
            return None, (f"anchor {s}: no pass from the states at angle {angle:.1f} deg, "
                          f"velocity ({w[0]:.3g}, {w[1]:.3g}) {where}")
        todo = _children(failed)
        if total + len(todo) > max_cells:
            return None, f"anchor {s}: more than max_cells = {max_cells:,} cells"
    return np.concatenate(leaves), np.concatenate(targets)


def _states_pass(tester: _Tester, s: int, angles: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Per state of anchor `s`'s circle (the angle of `y - p_s`, rad, and the velocity `w (N, 2)`),
    as a point: it has a target, moves outwards (`Tester.outgoing`'s test without blur) or lies
    outside the speed disc."""
    n = np.stack([np.cos(angles), np.sin(angles)], -1)
    xc = tester.p[s] + tester.radii[s] * n - tester.lead * w
    found = (np.hypot(w[:, 0], w[:, 1]) > tester.v) | ((n * w).sum(1) > tester.lead * tester.a + tester.eps_speed)
    zero = np.zeros(len(xc))
    for t in tester.anchors:
        if t != s:
            todo = np.flatnonzero(~found)
            found[todo[tester.lane_ok(s, t, xc[todo], zero[todo], w[todo], zero[todo])]] = True
    return found


def _centres_pass(tester: _Tester, s: int, cells: np.ndarray) -> np.ndarray:
    """Per cell: its centre state passes as a point (`_states_pass`). Necessary for the cell to
    have a target or be outgoing."""
    lo, hi, w_lo, hw = cell_boxes(cells, tester.theta_offset, tester.v)
    return _states_pass(tester, s, 0.5 * (lo + hi), w_lo + hw[:, None])


def _points_pass(tester: _Tester, s: int, level: int) -> bool:
    """A quick necessary test: every cell centre of `level`, as a point, has a target."""
    return bool(_centres_pass(tester, s, _level_cells(s, level, tester.theta_offset)).all())


def ring_certificate(game: Game, limits: Limits, *, radii=None, lead: float | None = None,
                     fractions=DEFAULT_FRACTIONS, leads=DEFAULT_LEADS, samples: int = 1024, theta_offset: int = 2,
                     max_level: int = 7, max_cells: int = 2_000_000, tol: float = SAFE_SET_TOL,
                     progress=None) -> RingResult:
    """A ring certificate for one double-integrator pursuer, or the reason there is none.

    `radii`: one radius per anchor (distance) and `lead` (time), or None to try `rho_s = f d_s`
    for each `f` of `fractions` (`d_s` the distance from `p_s` to its nearest anchor) with each
    lead `g T_min` of `leads` (`T_min` the shortest pass time). Each needs `rho_s > r + lead v`.
    For each, anchors whose circle has a state with no pass are dropped until the rest close.
    `samples` time intervals per pass, cells refined to `max_level` (`2^(max_level + theta_offset)`
    arcs, `2^max_level` velocity cells per axis). `progress(message)` is called per trial.
    """
    require_one_pursuer(game, limits, "the ring certificate")
    count("samples", samples, 8)
    count("max_level", max_level, 1)
    count("theta_offset", theta_offset, 0)
    count("max_cells", max_cells, 1)
    start = time.perf_counter()
    n, p, r, v = game.layout.n, game.layout.anchors, game.capture_radius, game.pursuer_speed
    eps = tol * game.layout.scale
    if not game.evader_waits:
        return RingResult(False, "the ring certificate needs an evader that may wait", None)
    nearest = np.array([min(np.linalg.norm(p[s] - p[t]) for t in range(n) if t != s) for s in range(n)])
    if (radii is None) != (lead is None):
        raise InvalidInputError("give radii and lead together, or neither")
    if radii is not None:
        radii = np.asarray(radii, float)
        if radii.shape != (n,) or not np.all(np.isfinite(radii)):
            raise InvalidInputError(f"radii must be {n} finite numbers, got {radii!r}")
        lead = float(lead)
        if not (math.isfinite(lead) and lead >= 0):
            raise InvalidInputError(f"lead must be a finite number >= 0 (time), got {lead!r}")
        low = r + lead * v + eps
        bad = np.flatnonzero((radii <= low) | (radii >= nearest / 2))
        if len(bad):
            raise InvalidInputError(f"radii[{bad[0]}] = {radii[bad[0]]:g} must lie between r + lead v = {low:g} and "
                                    f"half the distance to the nearest anchor ({nearest[bad[0]] / 2:g})")
        trials = [(radii, lead)]
    else:
        t_min = game.layout.shortest_lane / game.evader_speed
        trials = [(f * nearest, g * t_min) for g in leads for f in fractions
                  if f < 0.5 and np.all(f * nearest > r + g * t_min * v + eps)]
        if not trials:
            return RingResult(False, f"no radius fraction of {fractions} lies above the capture radius {r:g}", None)
    messages, witnesses = [], {"states": [], "cells": []}
    for rho, g in trials:
        anchors = list(range(n))
        while anchors:
            tester = _Tester(game, limits, tuple(float(x) for x in rho), g, tuple(anchors), theta_offset, samples, eps)
            failing = [s for s in anchors if not _points_pass(tester, s, 2)]
            if failing:
                anchors = [s for s in anchors if s not in failing]
                continue
            found, dropped = [], None
            for s in anchors:
                leaves, tgt = _refine(tester, s, 2, max_level, max_cells, witnesses)
                if leaves is None:
                    dropped, messages = s, messages + [tgt]
                    break
                found.append((leaves, tgt))
            if dropped is None:
                break
            anchors.remove(dropped)
        if progress is not None:
            progress(f"rho = {', '.join(f'{x:.4g}' for x in sorted(set(np.round(rho, 6))))}, lead {g:.4g}: "
                     f"{'closed at anchors ' + str(anchors) if anchors else 'no anchor closes'}")
        if anchors:
            cells = np.concatenate([c for c, _ in found])
            targets = np.concatenate([t for _, t in found])
            cert = RingCertificate(game.speed_ratio, r, limits.max_acceleration, tuple(float(x) for x in rho), float(g),
                                   tuple(anchors), theta_offset, cells, targets, int(samples), tol,
                                   evader_waits=game.evader_waits, lens_directions=LENS_DIRECTIONS)
            return RingResult(True, cert.reason, cert, {"total": time.perf_counter() - start})
    why = messages[-1] if messages else "some state on every circle has no pass, even as a point"
    return RingResult(False, f"no ring certificate for the radii tried ({len(trials)}): {why}", None,
                      {"total": time.perf_counter() - start})


def ring_search(game: Game, limits: Limits, *, progress=None) -> RingResult:
    """The ring search of the dynamic verdicts: `ring_certificate` with its defaults, then, if they
    fail, with `FINE_SEARCH`. The result's `timings["total"]` covers both."""
    start = time.perf_counter()
    for search in ({}, FINE_SEARCH):
        result = ring_certificate(game, limits, progress=progress, **search)
        if result.success:
            break
    return dataclasses.replace(result, timings={**result.timings, "total": time.perf_counter() - start})
