"""Independent re-check of a dynamic (position-velocity) safe-set certificate.

Like the kinematic checker it verifies an inductive invariant, with its own formulas: the grid
covers the anchors' box grown by `r + v T_max` (so the far state blocks and captures nothing);
no safe state captures; a pass action is free at every time sample with the Lipschitz margin (the
ball's distance to the cell's two reach sets, squares grown by discs) and
lands only in safe states (velocity within `a T`, position within the drifted 2x2 block grown by
`a T^2/2 + rho_w T` or within `v T`, or far); a waiting state has only safe neighbours (the far
state next to every border cell).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import ndimage

from ..game import Game
from ..kinematic.safeset_check import SafeSetCheck, cell_hull_distance
from ..numerics import SAFE_SET_TOL
from ._check_kernels import clear_unsafe_ends, sampled_free, set_distances
from .limits import unsupported_motion

__all__ = ["check_dynamic_safe_set"]


def _centres(grid):
    x = grid.origin[0] + grid.h * (np.arange(grid.shape[0]) + 0.5)
    y = grid.origin[1] + grid.h * (np.arange(grid.shape[1]) + 0.5)
    return np.stack(np.meshgrid(x, y, indexing="ij"), -1)


def _to_box(grid, point):
    lo_x = grid.origin[0] + grid.h * np.arange(grid.shape[0])
    lo_y = grid.origin[1] + grid.h * np.arange(grid.shape[1])
    gx = np.clip(point[0], lo_x, lo_x + grid.h) - point[0]
    gy = np.clip(point[1], lo_y, lo_y + grid.h) - point[1]
    return np.sqrt(gx[:, None] ** 2 + gy[None, :] ** 2)


def _free(game, a, cert, s, t, states, eps):
    """Recompute the free test for the given `(i, j, p, q)` states of pass `s -> t`."""
    p = game.layout.anchors
    ve, v, r = game.evader_speed, game.pursuer_speed, game.capture_radius
    L = float(np.linalg.norm(p[t] - p[s]))
    T = L / ve
    ball_v = (p[t] - p[s]) / L * ve
    half_x, half_w = cert.positions.h / 2, cert.velocities.h / 2
    xc, wc = _centres(cert.positions), _centres(cert.velocities)
    # the speed cap alone: the cell misses the kinematic region (hull of two discs) at every time
    ok = (cell_hull_distance(xc, half_x, p[s], r, p[t], r + v * T) > eps)[states[:, 0], states[:, 1]]
    rest = np.flatnonzero(~ok)
    idx = states[rest]
    ok[rest] = sampled_free(xc[idx[:, 0], idx[:, 1]], wc[idx[:, 2], idx[:, 3]], p[s].astype(float), ball_v, T,
                            int(cert.samples), half_x, half_w, a, v, ve, r, eps)
    return ok


def _end_discs(e, T, a, rho_w):
    """Three discs, each holding the end of a pass relative to `x + c_w T`, for each velocity-cell
    centre change `e` (`(K, 2)`): centres `(K, 3, 2)`, radii `(K, 3)` and which are used `(K, 3)`.
    `|y| <= a T^2/2 + rho_w T`, and `y - e T/2 = int (T/2 - t) u dt + O(rho_w T)` gives
    `|y - e T/2| <= a T^2/4 + rho_w T`; the third is the disc on the chord of their lens, used
    where it holds both of the lens's tips."""
    e = np.atleast_2d(np.asarray(e, float))
    R1, R2 = a * T * T / 2 + rho_w * T, a * T * T / 4 + rho_w * T
    c = 0.5 * T * e
    dc = np.hypot(c[:, 0], c[:, 1])
    lens = (abs(R1 - R2) < dc) & (dc < R1 + R2)
    dc_safe = np.where(lens, dc, 1.0)
    along = (R1 * R1 - R2 * R2 + dc_safe * dc_safe) / (2 * dc_safe)  # centre 1 to the chord
    half = np.sqrt(np.maximum(R1 * R1 - along * along, 0.0))
    tips = lens & (np.abs(R1 - along) <= half) & (np.abs(along - (dc_safe - R2)) <= half)
    centres = np.zeros((len(e), 3, 2))
    centres[:, 1] = c
    centres[:, 2] = (along / dc_safe)[:, None] * c
    radii = np.stack([np.full(len(e), R1), np.full(len(e), R2), half], 1)
    used = np.stack([np.ones(len(e), bool), np.ones(len(e), bool), tips], 1)
    return centres, radii, used


def _covering_corners(shift):
    """Lower-left cells of the 2x2 blocks that hold a cell moved by `shift` (`(D, 2)`, cells):
    corners `(D, 9, 2)` and which hold it `(D, 9)`. The floor always; where a shift lies within
    rounding (1e-9 cells) of an integer also the other block that holds it up to that rounding
    (absorbed by `eps`), so no rounding of the centre decides the verdict."""
    shift = np.atleast_2d(np.asarray(shift, float))
    n = np.floor(shift)
    frac = shift - n
    options = n[:, :, None] + np.array([0.0, -1.0, 1.0])  # (D, axis, option)
    holds = np.stack([np.ones_like(frac, bool), frac < 1e-9, 1.0 - frac < 1e-9], -1)
    corners = np.stack(np.broadcast_arrays(options[:, 0, :, None], options[:, 1, None, :]), -1)
    held = holds[:, 0, :, None] & holds[:, 1, None, :]
    return corners.reshape(len(shift), 9, 2).astype(np.int64), held.reshape(len(shift), 9)


def _arrival(cert, safe_t, far_t, v, a, T, eps, valid):
    """States whose every end state after a pass of time `T` is safe at the target: for each
    pair of velocity cells `(W, W')` within set distance `a T`, the end position lies in one of
    `_end_discs` about the 2x2 block holding `X + c_w T + centre`, or within `v T` of `X`."""
    nx, ny = cert.positions.shape
    hv, hx = cert.velocities.h, cert.positions.h
    rho_w = hv / math.sqrt(2.0)
    wc = _centres(cert.velocities)
    cap = (v * T + eps) / hx
    pad = int(math.ceil(2 * (v + hv) * T / hx)) + 4
    cells = np.argwhere(valid)
    out = np.ones(safe_t.shape, bool)
    for p2, q2 in cells:
        board = np.full((nx + 2 * pad, ny + 2 * pad), far_t)
        board[pad:pad + nx, pad:pad + ny] = safe_t[:, :, p2, q2]
        if board.all():
            continue
        dist = set_distances(~board)
        capped = dist[pad:pad + nx, pad:pad + ny] > cap
        di = np.maximum(np.abs(cells[:, 0] - p2) - 1, 0) * hv
        dj = np.maximum(np.abs(cells[:, 1] - q2) - 1, 0) * hv
        near = cells[np.sqrt(di * di + dj * dj) <= a * T + eps]
        w = wc[near[:, 0], near[:, 1]]
        centres, radii, used = _end_discs(wc[p2, q2] - w, T, a, rho_w)
        corners, held = _covering_corners(((w[:, None, :] * T + centres) / hx).reshape(-1, 2))
        keep = (held & used.reshape(-1, 1)).reshape(len(near), -1)  # per pair: disc x block
        limits = np.repeat((radii + eps) / hx, 9, axis=1)[keep]
        starts = np.concatenate([[0], np.cumsum(keep.sum(1))]).astype(np.int64)
        offsets = pad + corners.reshape(len(near), -1, 2)[keep]
        clear_unsafe_ends(dist, capped, starts, offsets, limits, near.astype(np.int64), out)
    return out


def check_dynamic_safe_set(game: Game, limits, certificate, *, tol: float = SAFE_SET_TOL,
                           max_reports: int = 10) -> SafeSetCheck:
    """Re-verify a `DynamicSafeSetCertificate` in `game` with pursuers bounded by `limits`."""
    cert, v_list = certificate, []

    def report(message):
        if len(v_list) < max_reports:
            v_list.append(message)

    n = game.layout.n
    a, v, r, ve = limits.max_acceleration, game.pursuer_speed, game.capture_radius, game.evader_speed
    eps = tol * game.layout.scale
    shape = (n,) + tuple(cert.positions.shape) + tuple(cert.velocities.shape)
    if game.pursuers != 1:
        report(f"the dynamic grid certificate is for one pursuer, the game has {game.pursuers}")
    motion = unsupported_motion(limits, jerk=True, box=False, what="the dynamic grid certificate")
    if motion is not None:
        report(motion)
    if cert.safe.shape != shape or cert.action.shape != shape or cert.far_safe.shape != (n,):
        report(f"arrays must have shape {shape} and ({n},)")
    if v_list:
        return SafeSetCheck(False, tuple(v_list), 0)
    # the far state must be unable to block or capture: the grid covers the box grown by r + v T_max
    anchors = game.layout.anchors
    reach = r + v * max(np.linalg.norm(anchors[i] - anchors[j]) for i in range(n) for j in range(n)) / ve
    pos = cert.positions
    lo = np.array(pos.origin)
    hi = lo + pos.h * np.array(pos.shape)
    if (lo > anchors.min(0) - reach).any() or (hi < anchors.max(0) + reach).any():
        report(f"the position grid does not cover the anchors' box grown by r + v T_max = {reach:.6g}")
    wc = _centres(cert.velocities)
    gap = np.maximum(np.abs(wc) - cert.velocities.h / 2, 0.0)
    valid = np.hypot(gap[..., 0], gap[..., 1]) <= v  # velocity cells meeting the speed disc
    safe, action = cert.safe & valid[None, None, None], cert.action
    far_safe, far_action = cert.far_safe, cert.far_action
    edge = np.zeros(pos.shape, bool)
    edge[[0, -1], :] = edge[:, [0, -1]] = True
    arrivals: dict = {}
    for s in range(n):
        if len(v_list) >= max_reports:
            break
        capture = (_to_box(pos, anchors[s]) <= r + eps)[:, :, None, None] & valid[None, None]
        if (safe[s] & capture).any():
            report(f"anchor {s}: a capture state is marked safe")
        waiting = safe[s] & (action[s] == -1)
        if (waiting.any() or (far_safe[s] and far_action[s] == -1)) and not (cert.evader_waits and game.evader_waits):
            report(f"anchor {s}: a safe state waits, but the evader may not wait in this check")
        if waiting.any():
            closed = ndimage.minimum_filter(safe[s] | ~valid[None, None], size=3, mode="constant", cval=bool(far_safe[s]))
            if (waiting & ~closed).any():
                report(f"anchor {s}: waiting state {np.argwhere(waiting & ~closed)[0].tolist()} touches an unsafe state")
        if far_safe[s] and far_action[s] == -1 and not (safe[s][edge] | ~valid[None]).all():
            report(f"anchor {s}: the far state waits next to an unsafe border state")
        for t in range(n):
            if len(v_list) >= max_reports:
                break
            moving = safe[s] & (action[s] == t)
            far_moving = bool(far_safe[s] and far_action[s] == t)
            if t == s:
                if moving.any() or far_moving:
                    report(f"anchor {s}: a safe state passes to its own anchor")
                continue
            if not (moving.any() or far_moving):
                continue
            T = float(np.linalg.norm(anchors[t] - anchors[s])) / ve
            if far_moving:
                ix, iy = np.arange(pos.shape[0]), np.arange(pos.shape[1])
                depth = np.minimum(np.minimum(ix, ix[::-1])[:, None], np.minimum(iy, iy[::-1])[None, :])
                band = depth * pos.h <= v * T + eps
                if not (far_safe[t] and (safe[t][band] | ~valid[None]).all()):
                    report(f"anchor {s}: the far state passes to {t} but may arrive in an unsafe state")
            if moving.any():
                slab = max(1, 1_000_000 // max(1, moving[0].size))  # position rows per batch: bounded index arrays
                for i0 in range(0, pos.shape[0], slab):
                    states = np.argwhere(moving[i0:i0 + slab])
                    states[:, 0] += i0
                    bad = ~_free(game, a, cert, s, t, states, eps)
                    if bad.any():
                        report(f"anchor {s}: state {states[bad][0].tolist()} passes to {t} but may meet the ball")
                        break
                key = (t, round(T, 12))
                if key not in arrivals:
                    arrivals[key] = _arrival(cert, safe[t], bool(far_safe[t]), v, a, T, eps, valid)
                arrive = arrivals[key]
                if (moving & ~arrive).any():
                    report(f"anchor {s}: state {np.argwhere(moving & ~arrive)[0].tolist()} passes to {t} and may "
                           f"arrive in an unsafe state")
    return SafeSetCheck(not v_list, tuple(v_list), int(safe.sum()) + int(far_safe.sum()))
