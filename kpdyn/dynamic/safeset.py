"""Grid safe sets over positions and velocities: evader wins against one acceleration-bounded pursuer.

The pursuer is a double integrator, `|x''| <= a`, `|x'| <= v` (Euclidean). A state is
`(s, X, W)`: the evader resting at anchor `s`, the pursuer's position in cell `X` (side `hx`) and
its velocity in cell `W` (side `hv`, cells meeting the disc `|w| <= v`), or the *far* state: a
position outside every cell. The position cells cover the anchors' bounding box grown by
`r + v T_max`, so a far pursuer can neither block a pass nor capture. Every test favours the
pursuer (docs/evader-certificates.md, "the dynamic grid"):

- reach in time `tau` from `(x, w)`: `Disc(x + w tau, a tau^2/2)` intersected with `Disc(x, v tau)`;
- a cell frees lane `l` if `max(box(b - c - c_w tau, hx/2 + tau hv/2) - a tau^2/2,
  box(b - c, hx/2) - v tau) > r` at every `tau` in `[0, T]` (`box(d, s)`: the distance from `d`
  to the square of half side `s` about 0; the position cell plus `tau` times the velocity cell
  is that square about `c + c_w tau`): checked on `samples + 1` times with the Lipschitz margin
  `(v_e + max(|c_w| + rho_w + a T, v)) delta / 2`;
- arrival after a pass of time `T`: velocity within `a T` of the cell (set distance), position
  within `a T^2/2 + rho_w T` of the cell moved by `c_w T` (the 2x2 block of cells holding it)
  and within `v T` of the cell, or far;
- while the evader waits: any path of cells sharing a point (positions and velocities), with
  the far state next to every border cell.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from ..errors import InvalidInputError
from ..game import Game
from ..kinematic.grid import CellGrid
from ..kinematic.cell_gap import cells_clear_hull
from ..kinematic.regions import lane_set
from ..kinematic.safeset import SafeSetResult, no_fixed_point, sweep_to_fixed_point
from ..numerics import SAFE_SET_TOL
from ..validation import count, positive
from .limits import Limits, require_one_pursuer

__all__ = ["DynamicSafeSetCertificate", "dynamic_safe_set", "dynamic_grids",
           "estimate_dynamic_bytes"]


@dataclass(frozen=True, eq=False)
class DynamicSafeSetCertificate:
    """The evader wins from every safe state against one pursuer with at most `max_acceleration`
    and `speed_ratio * v_e`. `safe[s]` `(NX, NY, NV, NV)`, `action[s]` (target anchor or -1 to
    wait), `far_safe[s]` and `far_action[s]` for the far state; `valid_velocity` marks velocity
    cells meeting the speed disc."""

    speed_ratio: float
    capture_radius: float
    max_acceleration: float
    positions: CellGrid
    velocities: CellGrid
    valid_velocity: np.ndarray
    safe: np.ndarray
    action: np.ndarray
    far_safe: np.ndarray
    far_action: np.ndarray
    samples: int
    tol: float
    iterations: int
    pursuers: int = 1
    evader_waits: bool = True
    kind: str = "dynamic safe set"

    @property
    def anchors(self) -> tuple[int, ...]:
        return tuple(int(s) for s in range(len(self.safe)) if self.safe[s].any() or self.far_safe[s])

    @property
    def speed_bound(self) -> float:
        return self.speed_ratio

    @property
    def safe_fraction(self) -> float:
        valid = np.broadcast_to(self.valid_velocity, self.safe.shape[1:])
        return float(self.safe[:, valid].mean()) if valid.any() else 0.0

    @property
    def reason(self) -> str:
        return (f"dynamic grid safe set (hx = {self.positions.h:g}, hv = {self.velocities.h:g}, a = "
                f"{self.max_acceleration:g}): the evader waits or passes and is never caught from "
                f"{100 * self.safe_fraction:.1f} % of the position-velocity states, at anchors {list(self.anchors)}, "
                f"for every k <= {self.speed_ratio:.6g} and acceleration <= {self.max_acceleration:g}")


def dynamic_grids(game: Game, hx: float, hv: float) -> tuple[CellGrid, CellGrid, np.ndarray]:
    """Position cells over the anchors' box grown by `r + v T_max`, velocity cells over the speed
    disc, and the mask of velocity cells meeting the disc."""
    hx, hv = positive("hx", hx), positive("hv", hv)
    p = game.layout.anchors
    v = game.pursuer_speed
    grow = game.capture_radius + v * game.layout.scale / game.evader_speed + hx
    lo, hi = p.min(axis=0) - grow, p.max(axis=0) + grow
    shape = tuple(int(math.ceil((hi[d] - lo[d]) / hx)) for d in range(2))
    positions = CellGrid((float(lo[0]), float(lo[1])), hx, shape)
    nv = int(math.ceil(2 * v / hv))
    velocities = CellGrid((-0.5 * nv * hv, -0.5 * nv * hv), hv, (nv, nv))
    valid = velocities.distance_to_point((0.0, 0.0)) <= v
    return positions, velocities, valid


def estimate_dynamic_bytes(game: Game, hx: float, hv: float) -> int:
    positions, velocities, _ = dynamic_grids(game, hx, hv)
    n = game.layout.n
    states = positions.cells * velocities.cells
    # per state: free masks (one per lane), safe, action and capture (per anchor), the arrival
    # cache (about two per target), and about 80 bytes of working arrays (labels, masks, the
    # checker's copies); traced peaks on the square reach 0.8 of this (tested)
    return int(states * (5 * n + n * (n - 1) + 80) + 64 * 2**20)


def _free_masks(game: Game, limits: Limits, positions, velocities, valid, samples, eps) -> np.ndarray:
    """`(L, NX, NY, NV, NV)`: states all of whose points free lane `l` (see the module docstring)."""
    from ._safeset_kernels import free_states

    lanes = lane_set(game)
    centres = positions.centres()
    wc = velocities.centres()
    v, ve, a, r = game.pursuer_speed, game.evader_speed, limits.max_acceleration, game.capture_radius
    out = np.ones((len(lanes),) + positions.shape + velocities.shape, bool)
    for l in range(len(lanes)):
        T = lanes.lengths[l] / ve
        # the speed cap alone frees the cells apart from the kinematic region (hull of two discs)
        kin_free = cells_clear_hull(centres, 0.5 * positions.h, lanes.starts[l], r, lanes.ends[l], r + v * T, eps)
        free_states(centres[..., 0], centres[..., 1], wc[..., 0], wc[..., 1], valid, kin_free,
                    float(lanes.starts[l][0]), float(lanes.starts[l][1]), float(lanes.directions[l][0] * ve),
                    float(lanes.directions[l][1] * ve), T, r, 0.5 * positions.h, 0.5 * velocities.h, a, v, ve,
                    int(samples), eps, out[l])
    return out


def velocity_pairs(velocities: CellGrid, valid: np.ndarray, dv: float) -> list[tuple[int, int, np.ndarray]]:
    """For each valid velocity cell `W'` as `(p, q, sources)`: the valid cells `W` with set distance
    to `W'` at most `dv` (distance / time), `sources` an `(k, 2)` index array."""
    idx = np.argwhere(valid)
    out = []
    for p, q in idx:
        gap = np.maximum(np.abs(idx - (p, q)) - 1, 0) * velocities.h
        out.append((int(p), int(q), idx[np.hypot(gap[:, 0], gap[:, 1]) <= dv]))
    return out


def end_discs(e: np.ndarray, T: float, a: float, rho_w: float) -> tuple[np.ndarray, np.ndarray]:
    """Discs that each hold the end of a pass of time `T` (s) relative to `x + c_w T`, for end
    minus start velocity-cell centres `e` (`(..., 2)`, distance / time): `(centres (3, ..., 2),
    radii (3, ...))`.

    The end offset `y` satisfies `|y| <= R1 = a T^2/2 + rho_w T` and, by the midpoint lemma,
    `|y - e T/2| <= R2 = a T^2/4 + rho_w T`. The three discs are those two and the disc on the
    chord of their lens (where both caps are minor; else the smaller of the two again)."""
    c = 0.5 * T * np.asarray(e, float)
    dist = np.hypot(c[..., 0], c[..., 1])
    r1, r2 = a * T * T / 2 + rho_w * T, a * T * T / 4 + rho_w * T
    unit = np.divide(c, dist[..., None], out=np.zeros_like(c), where=dist[..., None] > 0)
    safe_dist = np.where(dist > 0, dist, 1.0)
    x0 = (dist ** 2 + r1 ** 2 - r2 ** 2) / (2 * safe_dist)
    lens = (dist > 0) & (x0 >= 0) & (x0 <= dist) & (x0 <= r1)
    chord = np.sqrt(np.maximum(r1 ** 2 - np.minimum(x0, r1) ** 2, 0.0))
    centres = np.stack([np.zeros_like(c), c, np.where(lens[..., None], unit * x0[..., None], c)])
    radii = np.stack([np.full(dist.shape, r1), np.full(dist.shape, r2), np.where(lens, chord, r2)])
    return centres, radii


def _pass_arrival(s1: np.ndarray, far_safe: bool, pairs, shift: np.ndarray, radius: np.ndarray, cap: float,
                  pad: int) -> np.ndarray:
    """`E[X, W]`: every state `(X', W')` the pursuer may end a pass in is safe in `s1`.

    For each end velocity cell `W'` and each start cell `W` that reaches it (`pairs`), the end
    position lies within `radius[d, W, W']` (cells) of the 2x2 block holding `X + shift[d, W, W']`
    for each disc `d` of `end_discs`, *and* within `cap` of `X` (the speed cap); safety of any
    one of these sets suffices. Positions off the grid are the far state."""
    from ._safeset_kernels import arrival_pairs

    nx, ny = s1.shape[:2]
    out = np.ones(s1.shape, bool)
    base = np.full((nx + 2 * pad, ny + 2 * pad), far_safe)
    inner = (slice(pad, pad + nx), slice(pad, pad + ny))
    for p2, q2, sources in pairs:
        base[inner] = s1[:, :, p2, q2]
        if base.all():
            continue
        dist = ndimage.distance_transform_edt(~ndimage.maximum_filter(~base, size=3, mode="constant",
                                                                      cval=not far_safe))
        # the smallest distance over the 2x2 block whose corner cell is at each index
        corner = np.minimum(np.minimum(dist[:-1, :-1], dist[1:, :-1]), np.minimum(dist[:-1, 1:], dist[1:, 1:]))
        arrival_pairs(corner, dist[inner] > cap, sources, p2, q2, shift, radius, pad, out)
    return out


def dynamic_safe_set(game: Game, limits: Limits, *, hx: float = 0.05, hv: float = 0.1, samples: int = 128,
                     tol: float = SAFE_SET_TOL, max_iterations: int = 500, memory_limit: float = 4 * 2**30,
                     progress=None) -> SafeSetResult:
    """The greatest pursuer-favourable safe set against one double-integrator pursuer.

    `hx`, `hv`: cell sides for positions (distance) and velocities (distance / time); `samples`:
    time samples per pass for the free test. Memory is estimated first and a grid above
    `memory_limit` bytes is refused. A certificate only if the iteration converged and some state
    is safe.
    """
    require_one_pursuer(game, limits, "the dynamic grid certificate")
    count("samples", samples, 8)
    count("max_iterations", max_iterations, 1)
    need = estimate_dynamic_bytes(game, hx, hv)
    if need > memory_limit:
        raise InvalidInputError(f"hx = {hx:g}, hv = {hv:g} need about {need / 2**30:.2f} GiB (memory_limit "
                                f"{memory_limit / 2**30:.2f} GiB); use larger cells")
    start = time.perf_counter()
    positions, velocities, valid = dynamic_grids(game, hx, hv)
    n, a, v, ve = game.layout.n, limits.max_acceleration, game.pursuer_speed, game.evader_speed
    eps = tol * game.layout.scale
    lanes = lane_set(game)
    free = _free_masks(game, limits, positions, velocities, valid, samples, eps)
    shape = positions.shape + velocities.shape
    capture = np.stack([np.broadcast_to((positions.distance_to_point(p) <= game.capture_radius + eps)[:, :, None, None],
                                        shape) for p in game.layout.anchors])
    valid4 = np.broadcast_to(valid[None, None], shape)
    safe = ~capture & valid4
    far_safe = np.ones(n, bool)
    action = np.full((n,) + shape, -1, np.int8)
    far_action = np.full(n, -1, np.int8)
    wc = velocities.centres()
    timings = {"geometry": time.perf_counter() - start, "reach": 0.0, "closure": 0.0}
    # per lane: reach radii in cells and the integer part of the drift c_w T / hx
    T = lanes.lengths / ve
    pad = int(math.ceil(2 * (v + velocities.half_diagonal) * T.max() / hx)) + 3  # holds every shifted block
    reach_cache: dict = {}
    border = np.zeros((positions.shape[0] + 2, positions.shape[1] + 2), bool)
    border[[0, -1], :] = border[:, [0, -1]] = True
    structure = np.ones((3, 3, 3, 3), bool)

    def arrival(l):
        t = int(lanes.targets[l])
        key = (t, round(float(T[l]), 12))
        if key not in reach_cache:
            # the end velocity lies within a T of the start; the end position in the lens of
            # Disc(x + w T, a T^2/2) and Disc(x + (w + w') T / 2, a T^2/4) (midpoint lemma)
            pairs = velocity_pairs(velocities, valid, a * T[l] + eps)
            e = wc[None, None, :, :, :] - wc[:, :, None, None, :]
            centre, rad = end_discs(e, T[l], a, velocities.half_diagonal)
            shift = np.floor((wc[None, :, :, None, None, :] * T[l] + centre) / hx).astype(int)
            grid_ok = _pass_arrival(safe[t], bool(far_safe[t]), pairs, shift, (rad + eps) / hx,
                                    (v * T[l] + eps) / hx, pad)
            # the far state: after T it is far, or within v T (+ eps, as every reach) of the grid's
            # outside, any velocity; a cell with d cells between it and the outside is d + 1 away
            # in the padded transform
            band = ndimage.distance_transform_edt(np.pad(np.ones(positions.shape, bool), 1)) <= (v * T[l] + eps) / hx + 1
            band = band[1:-1, 1:-1]
            far_ok = bool(far_safe[t]) and bool(safe[t][band][:, valid].all())
            reach_cache[key] = (grid_ok, far_ok)
        return reach_cache[key]

    def update(s: int) -> int:
        t0 = time.perf_counter()
        good = np.zeros(shape, bool)
        act = np.full(shape, -1, np.int8)
        far_good, far_act = False, -1
        for l in np.flatnonzero(lanes.sources == s):
            grid_ok, far_ok = arrival(l)
            ok = free[l] & grid_ok & ~good
            act[ok] = lanes.targets[l]
            good |= ok
            if far_ok and not far_good:
                far_good, far_act = True, int(lanes.targets[l])
        good &= ~capture[s]
        t1 = time.perf_counter()
        bad = ~good & valid4
        padded = np.zeros((shape[0] + 2, shape[1] + 2) + velocities.shape, bool)
        padded[1:-1, 1:-1] = bad
        if not far_good:  # the far state, next to every border cell
            padded[border] = valid
        if not game.evader_waits:  # the evader never waits: only good states are safe
            padded[:] = True
        labels, _ = ndimage.label(padded, structure=structure)
        caught = np.unique(labels[1:-1, 1:-1][capture[s] & bad])
        caught = caught[caught > 0]
        lost_grid = np.isin(labels[1:-1, 1:-1], caught) & bad
        new = valid4 & ~lost_grid
        new_far = far_good or not np.isin(labels[border], caught).any()
        timings["reach"] += t1 - t0
        timings["closure"] += time.perf_counter() - t1
        lost = int(np.count_nonzero(safe[s] & ~new)) + int(far_safe[s] and not new_far)
        if lost:
            safe[s] &= new
            far_safe[s] = far_safe[s] and new_far
            for key in [key for key in reach_cache if key[0] == s]:
                del reach_cache[key]
        action[s] = np.where(safe[s], act, -1)
        far_action[s] = far_act if far_safe[s] else -1
        return lost

    sweep = sweep_to_fixed_point(n, update, max_iterations, progress)
    if sweep is None:
        return no_fixed_point(max_iterations, timings)
    timings["total"] = time.perf_counter() - start
    if not safe.any() and not far_safe.any():
        return SafeSetResult(False, f"the safe set is empty on this grid ({sweep} sweeps)", None, sweep, timings)
    cert = DynamicSafeSetCertificate(game.speed_ratio, game.capture_radius, a, positions, velocities, valid, safe,
                                     action, far_safe, far_action, int(samples), tol, sweep,
                                     evader_waits=game.evader_waits)
    return SafeSetResult(True, cert.reason, cert, sweep, timings)
