"""Independent re-check of a ring certificate (`kpdyn.dynamic.ring`), with its own formulas.

It verifies that the cells of each anchor cover its circle times the speed disc (an octree walk
from the roots), that every radius exceeds the capture radius, and for every cell the two claims
on its named pass, for a state set enclosing the cell (with lead `g`, `x + g w` on the arc: the
arc in the disc of radius `2 rho sin(dtheta / 4)` about its midpoint, the velocity square in the
disc of radius `hw sqrt 2`, so `x` within `dx = 2 rho sin(dtheta / 4) + g hw sqrt 2` of
`x_c = midpoint - g w_c`):

- never intercepted: `F(tau) = max(q1, q2)` stays positive on `[0, T]`, with
  `q1 = |b - x_c - w_c tau|^2 - (r + eps + dx + dw tau + a tau^2/2)^2` and
  `q2 = |b - x_c|^2 - (r + eps + dx + v tau)^2`. Its minimum lies at `0`, `T`, a stationary point
  of `q1` (a cubic) or `q2` (linear), or where `q1 = q2` (a quartic): every real part of those
  roots in `[0, T]` is a candidate (batched companion-matrix eigenvalues), and so are 65 evenly
  spaced times. Where that fails, `ramp_pass_clear` proves it piece by piece with a third bound,
  the ramp: along a unit `e` the pursuer's speed is at most `min(v, e . w + a t)`, so
  `e . (x(tau) - x) <= ramp(e . w, tau)` (`_ramp`, convex in `tau`). Where that fails too,
  `lens_clear` proves it piece by piece with dual bounds of the velocity's lens (any `f` gives
  `e . x'(t) <= f . w_c + (dw + a t) |f| + v |e - f|`, `_ring_check_kernels`), along the angles
  the certificate's `lens_directions` names, the ramp and the outer reach;
- outside the next circle on arrival: the three discs `Disc(p_t, rho_t + eps)`,
  `Disc(x_c + w_c (T + g), dx + dw (T + g) + a (T^2/2 + g T))` and `Disc(x_c, dx + v (T + g))`
  (both hold `x(T) + g w(T)`) have no common point. Three
  discs meet iff one of their centres or one of the crossing points of two of their circles lies
  in all three (the boundary of a non-empty intersection has a vertex, or is one whole circle).
  Or `x(T) + g w(T)` is in a half-plane that misses the disc: with `e` the unit vector from
  `x_c` to `p_t`, `e . (x(T) + g w(T) - x_c) <= dx + ramp(s0, T) + g min(v, s0 + a T)`,
  `s0 = min(v, e . w_c + dw)`.

A cell may name no pass (target -1) if every state in it has `n . w > g a + eps / T_min`, `n` the
outward normal at its point of the arc: there `|x + g w - p_s|` grows (its rate is
`n . (w + g u) >= n . w - g a`), so no pursuer reaches the circle there for the first time. The
checker bounds `n . w` below by the least `n . w_c` over the arc (at an end, or `-|w_c|` if the
arc holds the direction of `-w_c`) less `hw sqrt 2`.
"""

from __future__ import annotations

import math

import numpy as np

from ..game import Game
from ..kinematic.safeset_check import SafeSetCheck
from ..numerics import ROUND_OFF, SAFE_SET_TOL
from ._ring_check_kernels import lens_pass_clear, ramp_gains
from .limits import unsupported_motion

# the checker's window about the ball's bearings, in steps of the certificate's directions (wider
# than the solver's 3; any direction is sound, and all of them are tried where these fail)
LENS_WINDOW = 5

__all__ = ["check_ring_certificate", "min_pass_clearance", "ramp_pass_clear", "lens_clear", "discs_meet"]


def _poly_mul(p, q):
    """Products of polynomials with coefficients in increasing degree along the last axis."""
    out = np.zeros(p.shape[:-1] + (p.shape[-1] + q.shape[-1] - 1,))
    for i in range(p.shape[-1]):
        out[..., i:i + q.shape[-1]] += p[..., i:i + 1] * q
    return out


def _poly_eval(c, t):
    """Values at `t (N, K)` of polynomials `c (N, deg + 1)` (increasing degree), by Horner."""
    out = np.zeros(t.shape)
    for i in range(c.shape[-1] - 1, -1, -1):
        out = out * t + c[..., i:i + 1]
    return out


def _real_roots(c) -> np.ndarray:
    """Real parts of all roots `(N, deg)` of polynomials `c (N, deg + 1)` (increasing degree, the
    leading coefficient nonzero), from the eigenvalues of their companion matrices."""
    deg = c.shape[-1] - 1
    comp = np.zeros(c.shape[:-1] + (deg, deg))
    comp[..., 1:, :-1] = np.eye(deg - 1)
    comp[..., :, -1] = -c[..., :-1] / c[..., -1:]
    return np.linalg.eigvals(comp).real


def _clearance_polys(rel0, ball_v, wc, dx, dw, a: float, v: float, radius: float):
    """`q1, q2 (N, 5)` of `min_pass_clearance` (increasing degree in `tau`)."""
    N = len(rel0)
    d1 = ball_v[None, :] - wc  # q1: |rel0 + d1 tau|^2 - R1(tau)^2
    sq1 = np.stack([(rel0 ** 2).sum(1), 2 * (rel0 * d1).sum(1), (d1 ** 2).sum(1)], -1)
    R1 = np.stack([radius + dx, dw, np.full(N, 0.5 * a)], -1)
    q1 = np.zeros((N, 5))
    q1[:, :3] += sq1
    q1 -= _poly_mul(R1, R1)
    d2 = np.broadcast_to(ball_v, (N, 2))
    sq2 = np.stack([(rel0 ** 2).sum(1), 2 * (rel0 * d2).sum(1), (d2 ** 2).sum(1)], -1)
    R2 = np.stack([radius + dx, np.full(N, v)], -1)
    q2 = np.zeros((N, 5))
    q2[:, :3] += sq2 - _poly_mul(R2, R2)
    return q1, q2


def min_pass_clearance(rel0, ball_v, wc, dx, dw, T: float, a: float, v: float, radius: float) -> np.ndarray:
    """`min over tau in [0, T] of max(q1, q2)` per row (see the module docstring), for ball minus
    centre offsets `rel0 (N, 2)` at `tau = 0`, ball velocity `ball_v (2,)`, velocity centres
    `wc (N, 2)`, blurs `dx, dw (N,)` and `radius = r + eps`. Positive: never intercepted."""
    rel0, wc = np.asarray(rel0, float), np.asarray(wc, float)
    q1, q2 = _clearance_polys(rel0, ball_v, wc, dx, dw, a, v, radius)
    N = len(rel0)
    diff = q1 - q2  # leading coefficient -a^2/4
    deriv1 = q1[:, 1:] * np.arange(1, 5)  # cubic, leading -a^2
    stationary2 = -q2[:, 1:2] / np.where(q2[:, 2:3] != 0, 2 * q2[:, 2:3], 1.0)  # q2' = 0
    candidates = np.concatenate([_real_roots(diff), _real_roots(deriv1), stationary2,
                                 np.broadcast_to(np.linspace(0.0, T, 65), (N, 65))], axis=1)
    candidates = np.clip(candidates, 0.0, T)
    return np.maximum(_poly_eval(q1, candidates), _poly_eval(q2, candidates)).min(axis=1)


def _ramp(s0, tau, a: float, v: float):
    """`_ring_check_kernels.ramp_gain` (distance) elementwise over `s0` and `tau` broadcast together."""
    s0, tau = np.broadcast_arrays(np.asarray(s0, float), np.asarray(tau, float))
    return ramp_gains(np.ascontiguousarray(s0).ravel(), np.ascontiguousarray(tau).ravel(), float(a),
                      float(v)).reshape(s0.shape)


def ramp_pass_clear(rel0, ball_v, wc, dx, dw, T: float, a: float, v: float, radius: float, *,
                    pieces: int = 64, depth: int = 14) -> np.ndarray:
    """Per row: is the pass never intercepted, proved piece by piece? `[0, T]` is cut into `pieces`,
    and a piece that no test below clears is halved, down to `depth` halvings. A piece `[l, h]`
    is clear if on all of it `q1 > 0` or `q2 > 0` (`min_pass_clearance`; the least value of each
    on the piece is at an end or at a stationary point), or if the ramp bound along the fixed unit
    `u` from the centre to the ball at the piece's middle exceeds `radius` on it:
    `u . (b(tau) - x_c) - dx - ramp(min(v, u . w_c + dw), tau)` is linear minus convex in `tau`, so
    its least value is at an end. A row is given up as soon as all three fail at a piece's middle
    (with the direction to the ball there; another direction might do better, so this only costs
    completeness). Same arguments as `min_pass_clearance`."""
    rel0, wc = np.asarray(rel0, float), np.asarray(wc, float)
    N = len(rel0)
    dx, dw = np.broadcast_to(np.asarray(dx, float), N), np.broadcast_to(np.asarray(dw, float), N)
    q1, q2 = _clearance_polys(rel0, ball_v, wc, dx, dw, a, v, radius)
    stationary = np.concatenate([_real_roots(q1[:, 1:] * np.arange(1, 5)),
                                 -q2[:, 1:2] / np.where(q2[:, 2:3] != 0, 2 * q2[:, 2:3], 1.0)], axis=1)
    row = np.repeat(np.arange(N), pieces)
    lo = np.tile(np.arange(pieces) * (T / pieces), N)
    width = np.full(len(row), T / pieces)
    clear = np.ones(N, bool)
    for level in range(depth + 1):
        hi, mid = lo + width, lo + width / 2
        root = stationary[row]
        inner = np.where((root > lo[:, None]) & (root < hi[:, None]), root, mid[:, None])
        ends = np.stack([lo, hi, mid], 1)
        v1 = _poly_eval(q1[row], np.concatenate([ends, inner[:, :3]], 1))
        v2 = _poly_eval(q2[row], np.concatenate([ends, inner[:, 3:]], 1))
        to_ball = rel0[row] + ball_v[None, :] * mid[:, None]
        dist = np.hypot(to_ball[:, 0], to_ball[:, 1])
        u = to_ball / np.where(dist > 0, dist, 1.0)[:, None]
        s0 = np.minimum(v, (u * wc[row]).sum(1) + dw[row])
        along, speed = (u * rel0[row]).sum(1) - dx[row], (u * ball_v[None, :]).sum(1)
        ramp_lo = along + speed * lo - _ramp(s0, lo, a, v)
        ramp_hi = along + speed * hi - _ramp(s0, hi, a, v)
        ok = (v1.min(1) > 0) | (v2.min(1) > 0) | ((np.minimum(ramp_lo, ramp_hi) > radius) & (dist > 0))
        hopeless = (v1[:, 2] <= 0) & (v2[:, 2] <= 0) & ((along + speed * mid - _ramp(s0, mid, a, v) <= radius) |
                                                       (dist == 0))
        clear[row[hopeless]] = False
        failed = ~ok & clear[row]
        if level == depth:
            clear[row[failed]] = False
        if level == depth or not failed.any():
            break
        row, lo, width = np.repeat(row[failed], 2), np.repeat(lo[failed], 2), np.repeat(width[failed] / 2, 2)
        lo[1::2] += width[1::2]
    return clear


def lens_clear(rel0, ball_v, wc, dx, dw, T: float, a: float, v: float, radius: float, pieces: int,
               directions: int) -> np.ndarray:
    """Per row: is the pass never intercepted by the lens test (`_ring_check_kernels.lens_pass_clear`,
    dual bounds along `directions` angles, the ramp and the outer reach, on `pieces` pieces)?
    Same arguments as `min_pass_clearance`."""
    rel0, wc = np.asarray(rel0, float), np.asarray(wc, float)
    N = len(rel0)
    clear = np.zeros(N, bool)
    dx, dw = (np.ascontiguousarray(np.broadcast_to(z, N), float) for z in (dx, dw))
    lens_pass_clear(np.ascontiguousarray(rel0[:, 0]), np.ascontiguousarray(rel0[:, 1]),
                    np.ascontiguousarray(wc[:, 0]), np.ascontiguousarray(wc[:, 1]), dx, dw,
                    float(ball_v[0]), float(ball_v[1]), float(T), int(pieces), int(directions), LENS_WINDOW, float(a),
                    float(v), float(radius), clear)
    return clear


def discs_meet(centres, radii, slack: float) -> np.ndarray:
    """Whether three discs have a common point, per row of `centres (N, 3, 2)`, `radii (N, 3)`,
    each disc grown by `slack` plus a round-off of `1e-12 (1 + |centre| + radius)` for the
    membership tests (a crossing point lies on two circles, so an exact test would miss it)."""
    centres, radii = np.asarray(centres, float), np.asarray(radii, float)
    slack = slack + 1e-12 * (1.0 + np.abs(centres).max(axis=(1, 2)) + radii.max(axis=1))
    points = [centres[:, i] for i in range(3)]
    for i, j in ((0, 1), (0, 2), (1, 2)):
        gap = centres[:, j] - centres[:, i]
        d = np.hypot(gap[:, 0], gap[:, 1])
        safe = np.where(d > 0, d, 1.0)
        along = (d * d + radii[:, i] ** 2 - radii[:, j] ** 2) / (2 * safe)
        h = np.sqrt(np.maximum(radii[:, i] ** 2 - along ** 2, 0.0))
        u = gap / safe[:, None]
        base = centres[:, i] + u * along[:, None]
        normal = np.stack([-u[:, 1], u[:, 0]], -1) * h[:, None]
        points += [base + normal, base - normal]
    meet = np.zeros(len(centres), bool)
    for q in points:
        inside = np.ones(len(centres), bool)
        for i in range(3):
            inside &= np.hypot(*(q - centres[:, i]).T) <= radii[:, i] + slack
        meet |= inside
    return meet


def _covered(leaves: set, level: int, i: int, j: int, k: int, V: float, v: float, deepest: int) -> bool:
    """Is octree node `(level, i, j, k)` a leaf, outside the speed disc, or covered by its children?"""
    if (level, i, j, k) in leaves:
        return True
    side = 2 * V / 2 ** level
    lo = np.array([-V + side * j, -V + side * k])
    gap = np.maximum(np.maximum(lo, -lo - side), 0.0)  # distance from 0 to the square, per axis
    if math.hypot(gap[0], gap[1]) > v:
        return True
    if level >= deepest:
        return False
    return all(_covered(leaves, level + 1, 2 * i + di, 2 * j + dj, 2 * k + dk, V, v, deepest)
               for di in (0, 1) for dj in (0, 1) for dk in (0, 1))


def check_ring_certificate(game: Game, limits, certificate, *, tol: float = SAFE_SET_TOL,
                           max_reports: int = 10) -> SafeSetCheck:
    """Re-verify a `RingCertificate` in `game` against one pursuer bounded by `limits`."""
    cert, found = certificate, []

    def report(message):
        if len(found) < max_reports:
            found.append(message)

    n, p = game.layout.n, game.layout.anchors
    a, v, r, ve = limits.max_acceleration, game.pursuer_speed, game.capture_radius, game.evader_speed
    eps = tol * game.layout.scale
    V = cert.speed_ratio * ve
    if game.pursuers != 1:
        report(f"the ring certificate is for one pursuer, the game has {game.pursuers}")
    motion = unsupported_motion(limits, jerk=True, box=False, what="the ring certificate")
    if motion is not None:
        report(motion)
    if not game.evader_waits:
        report("the ring certificate's evader waits, the game's must pass at once")
    if v > V * (1 + ROUND_OFF):
        report(f"the cells cover speeds up to {V:.9g}, the pursuer's speed is {v:.9g}")
    cells, targets = np.asarray(cert.cells), np.asarray(cert.targets)
    radii = np.asarray(cert.radii, float)
    anchors = sorted(set(int(s) for s in cert.anchors))
    if radii.shape != (n,) or cells.ndim != 2 or cells.shape[1:] != (5,) or targets.shape != (len(cells),):
        report(f"radii must have {n} entries, cells shape (C, 5) and targets (C,)")
    elif not anchors or any(s < 0 or s >= n for s in anchors):
        report(f"anchors must be a non-empty set of anchors of 0..{n - 1}, got {list(cert.anchors)}")
    if found:
        return SafeSetCheck(False, tuple(found), 0)
    g = float(cert.lead)
    directions = int(cert.lens_directions)
    if directions < 0 or directions > 1 << 16:
        report(f"lens_directions must be 0 (none) or a count up to 65536, got {directions}")
        return SafeSetCheck(False, tuple(found), 0)
    if not (math.isfinite(g) and g >= 0):
        report(f"the lead must be a finite time >= 0, got {cert.lead!r}")
        return SafeSetCheck(False, tuple(found), 0)
    for s in anchors:  # a waiting pursuer is farther than rho - g v > r from the ball
        if not radii[s] - g * v > r + eps:
            report(f"radius {radii[s]:.9g} at anchor {s} is not above r + lead v = {r + g * v:.9g}")
    off = int(cert.theta_offset)
    level = cells[:, 1]
    if (level < 0).any() or (cells[:, 2] < 0).any() or (cells[:, 2] >= 2 ** (level + off)).any() or \
            (cells[:, 3:] < 0).any() or (cells[:, 3:] >= 2 ** level[:, None]).any():
        report("a cell index is out of range for its level")
    outgoing = targets == -1
    if not np.isin(cells[:, 0], anchors).all() or not np.isin(targets[~outgoing], anchors).all() or \
            (targets == cells[:, 0]).any():
        report("every cell must be at an anchor of the certificate and pass to another of them, or be -1 "
               "(its states move outwards)")
    if found:
        return SafeSetCheck(False, tuple(found), 0)
    deepest = int(level.max()) if len(level) else 0
    for s in anchors:
        mine = cells[cells[:, 0] == s]
        leaves = set(map(tuple, mine[:, 1:].tolist()))
        gaps = [i for i in range(2 ** off) if not _covered(leaves, 0, i, 0, 0, V, v, deepest)]
        if gaps:
            report(f"anchor {s}: the cells do not cover the circle's states at angles "
                   f"[{360 * gaps[0] / 2 ** off:g}, {360 * (gaps[0] + 1) / 2 ** off:g}) deg")
    if found:
        return SafeSetCheck(False, tuple(found), 0)
    # the cells' enclosing state discs
    dtheta = 2 * np.pi / 2.0 ** (level + off)
    mid = dtheta * (cells[:, 2] + 0.5)
    rho = radii[cells[:, 0]]
    side = 2 * V / 2.0 ** level
    wc = -V + side[:, None] * (cells[:, 3:] + 0.5)
    dw = side / 2 * math.sqrt(2.0)
    # the cell holds the states with x + g w on its arc and w in its square
    xc = p[cells[:, 0]] + rho[:, None] * np.stack([np.cos(mid), np.sin(mid)], -1) - g * wc
    dx = 2 * rho * np.sin(np.minimum(dtheta / 4, np.pi / 2)) + g * dw
    # a cell without a pass: every state's y = x + g w must move away from p_s faster than g a, so
    # that no pursuer first reaches the circle there; the least n . w_c over the arc is at an end,
    # or -|w_c| if the arc holds the direction opposite to w_c
    lo, hi = dtheta * cells[:, 2], dtheta * (cells[:, 2] + 1)
    speed_c = np.hypot(wc[:, 0], wc[:, 1])
    opposite = np.mod(np.arctan2(-wc[:, 1], -wc[:, 0]) - lo, 2 * np.pi) <= hi - lo
    least = np.minimum(np.cos(lo) * wc[:, 0] + np.sin(lo) * wc[:, 1], np.cos(hi) * wc[:, 0] + np.sin(hi) * wc[:, 1])
    least = np.where(opposite, -speed_c, least) - side / 2 * math.sqrt(2.0)
    t_min = game.layout.shortest_lane / ve
    moving_out = least > g * a + eps / t_min
    if (outgoing & ~moving_out).any():
        bad = np.flatnonzero(outgoing & ~moving_out)[0]
        report(f"anchor {cells[bad, 0]}, cell {cells[bad].tolist()} has no pass, but some of its states do not "
               f"move outwards faster than lead a = {g * a:.6g}")
    checked = int(outgoing.sum())
    for s in anchors:
        for t in anchors:
            rows = np.flatnonzero((cells[:, 0] == s) & (targets == t))
            if not len(rows):
                continue
            checked += len(rows)
            length = float(np.linalg.norm(p[t] - p[s]))
            T = length / ve
            ball_v = (p[t] - p[s]) / T
            for chunk in np.array_split(rows, max(1, len(rows) // 20000)):
                clear = min_pass_clearance(p[s] - xc[chunk], ball_v, wc[chunk], dx[chunk], dw[chunk], T, a, v,
                                           r + eps) > 0
                rest = np.flatnonzero(~clear)
                clear[rest] = ramp_pass_clear(p[s] - xc[chunk[rest]], ball_v, wc[chunk[rest]], dx[chunk[rest]],
                                              dw[chunk[rest]], T, a, v, r + eps)
                rest = chunk[~clear]
                if len(rest) and directions:
                    clear[~clear] = lens_clear(p[s] - xc[rest], ball_v, wc[rest], dx[rest], dw[rest], T, a, v,
                                               r + eps, int(cert.samples), directions)
                bad = chunk[~clear]
                if len(bad):
                    report(f"anchor {s}, cell {cells[bad[0]].tolist()}: the pass to {t} may be intercepted")
                # y = x(T) + g w(T) = x + (T + g) w + int_0^T (T + g - s) u(s) ds, and |x(T) - x| <= v T,
                # |w(T)| <= v
                centres = np.stack([np.broadcast_to(p[t], (len(chunk), 2)), xc[chunk] + wc[chunk] * (T + g),
                                    xc[chunk]], 1)
                rad = np.stack([np.full(len(chunk), radii[t] + eps),
                                dx[chunk] + dw[chunk] * (T + g) + a * (0.5 * T * T + g * T),
                                dx[chunk] + v * (T + g)], 1)
                meet = discs_meet(centres, rad, 1e-12 * game.layout.scale)
                # or a half-plane: with u = unit(p_t - x_c), u . (y - x) <= ramp(u . w, T) + g min(v, u . w + a T)
                gap = p[t] - xc[chunk]
                dist = np.hypot(gap[:, 0], gap[:, 1])
                s0 = np.minimum(v, (gap * wc[chunk]).sum(1) / np.where(dist > 0, dist, 1.0) + dw[chunk])
                beyond = dist - dx[chunk] - _ramp(s0, T, a, v) - g * np.minimum(v, s0 + a * T) > radii[t] + eps
                late = chunk[meet & ~beyond]
                if len(late):
                    report(f"anchor {s}, cell {cells[late[0]].tolist()}: the pursuer may end the pass to {t} "
                           f"within {radii[t]:.6g} of it")
    return SafeSetCheck(not found, tuple(found), checked)
