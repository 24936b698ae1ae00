"""Independent re-check of a dynamic (position-velocity) safe-set certificate.

Like the kinematic checker it verifies an inductive invariant, with its own formulas: the grid
covers the anchors' box grown by `r + v T_max` (so the far state blocks and captures nothing);
no safe state captures; a pass action is free at every time sample with the Lipschitz margin and
lands only in safe states (velocity within `a T`, position within the drifted 2x2 block grown by
`a T^2/2 + rho_w T` or within `v T`, or far); a waiting state has only safe neighbours (the far
state next to every border cell).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import ndimage

from ..game import Game
from ..kinematic.safeset_check import SafeSetCheck, hull_distance, reach_erosion
from ..numerics import SAFE_SET_TOL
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
    rho_x = cert.positions.h / math.sqrt(2.0)
    rho_w = cert.velocities.h / math.sqrt(2.0)
    xc, wc = _centres(cert.positions), _centres(cert.velocities)
    # the speed cap alone: the cell misses the kinematic region (hull of two discs) at every time
    ok = hull_distance(xc[states[:, 0], states[:, 1]], p[s], r, p[t], r + v * T) > rho_x + eps
    rest = np.flatnonzero(~ok)
    taus = np.linspace(0.0, T, cert.samples + 1)
    for chunk in range(0, len(rest), 20000):
        sel = rest[chunk:chunk + 20000]
        idx = states[sel]
        c = xc[idx[:, 0], idx[:, 1]]
        w = wc[idx[:, 2], idx[:, 3]]
        lip = ve + np.maximum(np.hypot(w[:, 0], w[:, 1]) + rho_w + a * T, v)
        need = lip * (T / cert.samples) / 2 + eps
        rel = p[s][None, None, :] + taus[None, :, None] * ball_v[None, None, :] - c[:, None, :]
        capped = np.hypot(rel[..., 0], rel[..., 1]) - rho_x - v * taus[None, :] - r
        moved = rel - taus[None, :, None] * w[:, None, :]
        drift = np.hypot(moved[..., 0], moved[..., 1]) - rho_x - rho_w * taus[None, :] - 0.5 * a * taus[None, :] ** 2 - r
        ok[sel] = (np.maximum(capped, drift) > need[:, None]).all(axis=1)
    return ok


def _arrival(cert, safe_t, far_t, v, a, T, eps, valid):
    """States whose every end state after a pass of time `T` is safe at the target."""
    nx, ny = cert.positions.shape
    hv, hx = cert.velocities.h, cert.positions.h
    s1 = reach_erosion(safe_t | ~valid[None, None], (a * T + eps) / hv, (2, 3))
    wc = _centres(cert.velocities)
    drift = (a * T * T / 2 + hv / math.sqrt(2.0) * T + eps) / hx
    cap = (v * T + eps) / hx
    pad = int(math.ceil((v + hv) * T / hx)) + 4
    out = np.ones(s1.shape, bool)
    for p in range(s1.shape[2]):
        for q in range(s1.shape[3]):
            if not valid[p, q]:
                continue
            board = np.full((nx + 2 * pad, ny + 2 * pad), far_t)
            board[pad:pad + nx, pad:pad + ny] = s1[:, :, p, q]
            near = reach_erosion(board, drift, (0, 1))
            di, dj = (int(math.floor(wc[p, q, 0] * T / hx)), int(math.floor(wc[p, q, 1] * T / hx)))
            block = np.ones((nx, ny), bool)
            for a_i in (0, 1):
                for a_j in (0, 1):
                    i0, j0 = pad + di + a_i, pad + dj + a_j
                    block &= near[i0:i0 + nx, j0:j0 + ny]
            capped = reach_erosion(board, cap, (0, 1))[pad:pad + nx, pad:pad + ny]
            out[:, :, p, q] = block | capped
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
                states = np.argwhere(moving)
                bad = ~_free(game, a, cert, s, t, states, eps)
                if bad.any():
                    report(f"anchor {s}: state {states[bad][0].tolist()} passes to {t} but may meet the ball")
                arrive = _arrival(cert, safe[t], bool(far_safe[t]), v, a, T, eps, valid)
                if (moving & ~arrive).any():
                    report(f"anchor {s}: state {np.argwhere(moving & ~arrive)[0].tolist()} passes to {t} and may "
                           f"arrive in an unsafe state")
    return SafeSetCheck(not v_list, tuple(v_list), int(safe.sum()) + int(far_safe.sum()))
