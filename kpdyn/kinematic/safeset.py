"""Grid safe-set certificates for the evader (docs/model.md section 2, "evader certificates").

States are `(s, c)`: the evader resting at anchor `s`, the pursuers in grid cells
`c = (c_1..c_m)` (`m <= 2`). Every test favours the pursuers (docs/evader-certificates.md):

- a cell *frees* lane `l` only if every point of it is strictly outside the lane's region
  (the square's distance to the hull of two discs exceeds `eps`, `cell_gap.cell_hull_gap`);
- a cell *captures* at `s` if some point of it is within `r + eps` of `p_s`;
- during a pass of time `T` a pursuer may end in any cell at set distance `<= v_p T + eps` from
  its cell (computed exactly by dilating the unsafe cells by one cell, then a Euclidean
  distance transform);
- while the evader waits, the pursuers may move between any two cells that share a point
  (8-connectivity per pursuer, the product for pairs), at any speed.

A state is *good* if some lane out of `s` is freed by every pursuer's cell and every state the
pursuers can reach during the pass is safe at its target. The safe set is the greatest fixed
point of: safe = good, or bad but not connected through bad states to a capture state (the
evader waits, and leaves as soon as the pursuers enter a good state). With
`evader_waits=False` the evader must pass at once: safe = good.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from scipy import ndimage

from ..errors import InvalidInputError
from ..game import Game
from ..numerics import SAFE_SET_TOL
from ..validation import count, require_game
from .grid import CellGrid, cell_grid
from .cell_gap import cells_clear_hull
from .regions import lane_set

__all__ = ["SafeSetCertificate", "SafeSetResult", "safe_set", "estimate_bytes", "MAX_GRID_PURSUERS",
           "sweep_to_fixed_point", "no_fixed_point"]

MAX_GRID_PURSUERS = 2


@dataclass(frozen=True, eq=False)
class SafeSetCertificate:
    """The evader wins from every state marked safe, at every speed ratio `<= speed_ratio`.

    `safe[s]` (bool, shape `(n,) + grid.shape * pursuers`) marks safe states; `action[s]` holds
    the anchor the evader passes to from a safe state, or -1 where it waits. The evader wins from
    a start `(s, x)` when every cell holding the (projected) pursuer positions `x` is safe at `s`.
    """

    pursuers: int
    speed_ratio: float
    capture_radius: float
    evader_waits: bool
    grid: CellGrid
    safe: np.ndarray
    action: np.ndarray
    tol: float
    iterations: int
    kind: str = "safe set"

    @property
    def anchors(self) -> tuple[int, ...]:
        """Anchors at which some state is safe (the evader wins from starts there)."""
        return tuple(int(s) for s in range(len(self.safe)) if self.safe[s].any())

    @property
    def speed_bound(self) -> float:
        """The certificate holds at every speed ratio up to this one."""
        return self.speed_ratio

    @property
    def safe_fraction(self) -> float:
        """Fraction of all states that are safe."""
        return float(self.safe.mean())

    @property
    def reason(self) -> str:
        return (f"grid safe set (h = {self.grid.h:g}, {self.pursuers} pursuer(s)): the evader "
                f"{'waits or ' if self.evader_waits else ''}passes and is never caught from "
                f"{100 * self.safe_fraction:.1f} % of the states, at anchors {list(self.anchors)}, "
                f"for every k <= {self.speed_ratio:.6g}")


@dataclass(frozen=True, eq=False)
class SafeSetResult:
    """Outcome of `safe_set`: `certificate` is set iff `success` (a non-empty, converged safe set)."""

    success: bool
    message: str
    certificate: SafeSetCertificate | None
    iterations: int
    timings: dict = field(default_factory=dict)


def estimate_bytes(game: Game, h: float) -> int:
    """Peak memory of `safe_set(game, h=h)` (bytes, an upper estimate)."""
    grid = cell_grid(game.layout, h)
    n, m = game.layout.n, game.pursuers
    states = grid.cells ** m
    # per anchor: safe + action; per lane: one cached reach mask; working set: distance
    # transforms (float64, two), labels (int32) and a few boolean masks
    return int(states * (2 * n + n * (n - 1) + 2 * 8 + 4 + 8) + 64 * 2**20)


def _check_inputs(game, h, max_iterations, memory_limit):
    require_game(game)
    if game.pursuers > MAX_GRID_PURSUERS:
        raise InvalidInputError(f"pursuers must be <= {MAX_GRID_PURSUERS} for a grid certificate "
                                f"(the state space grows as cells^m), got {game.pursuers}")
    grid = cell_grid(game.layout, h)
    count("max_iterations", max_iterations, 1)
    need = estimate_bytes(game, h)
    if need > memory_limit:
        raise InvalidInputError(f"h = {h:g} needs about {need / 2**30:.2f} GiB for {grid.cells ** game.pursuers:,} "
                                f"states per anchor (memory_limit {memory_limit / 2**30:.2f} GiB); use a larger h")
    return grid


def _free_cells(grid: CellGrid, centres: np.ndarray, lanes, l: int, eps: float) -> np.ndarray:
    """Cells all of whose points lie strictly outside the region of lane `l` (the exact gap from
    the square to the hull of two discs exceeds `eps`); only cells near the region's bounding box
    are evaluated."""
    free = np.ones(grid.shape, bool)
    r = float(np.broadcast_to(lanes.radius(), len(lanes))[l])
    reach = r + lanes.speed_ratio * lanes.lengths[l]
    pad = grid.half_diagonal + eps + grid.h
    lo = np.minimum(lanes.starts[l] - r, lanes.ends[l] - reach) - pad
    hi = np.maximum(lanes.starts[l] + r, lanes.ends[l] + reach) + pad
    size = np.array(grid.shape)
    i0, j0 = np.clip(np.floor((lo - grid.origin) / grid.h).astype(int), 0, size)
    i1, j1 = np.clip(np.ceil((hi - grid.origin) / grid.h).astype(int), 0, size)
    if i0 >= i1 or j0 >= j1:
        return free
    free[i0:i1, j0:j1] = cells_clear_hull(centres[i0:i1, j0:j1], 0.5 * grid.h, lanes.starts[l], r, lanes.ends[l],
                                          reach, eps)
    return free


class _Geometry:
    """The pursuer-favourable tests of one game on one grid, as state-shaped boolean arrays."""

    def __init__(self, game: Game, grid: CellGrid, tol: float):
        self.m, self.n = game.pursuers, game.layout.n
        eps = tol * game.layout.scale
        lanes = lane_set(game)
        centres = grid.centres()
        self.free = np.stack([_free_cells(grid, centres, lanes, l, eps) for l in range(len(lanes))])  # (L, nx, ny)
        self.capture = np.stack([grid.distance_to_point(p) <= game.capture_radius + eps
                                 for p in game.layout.anchors])
        self.sources, self.targets = lanes.sources, lanes.targets
        # reach radius in cells, enlarged by eps
        self.reach = (game.speed_ratio * lanes.lengths + eps) / grid.h

    def lift(self, cells: np.ndarray, combine) -> np.ndarray:
        """A per-cell mask as a state mask: pursuer-wise `combine` (and / or) for pairs."""
        if self.m == 1:
            return cells
        return combine(cells[:, :, None, None], cells[None, None, :, :])


def _slice_distances(mask: np.ndarray, own: tuple[int, int]) -> np.ndarray:
    """Euclidean distance transform (cells) of a pair-state `mask` over the axes `own` of one
    pursuer, slice by slice for every cell of the other (inf in slices without a zero)."""
    other = tuple(a for a in range(4) if a not in own)
    order = other + own
    work = np.ascontiguousarray(mask.transpose(order)).reshape((-1,) + tuple(mask.shape[a] for a in own))
    out = np.full(work.shape, np.inf)
    for i in np.flatnonzero(~work.all(axis=(1, 2))):
        out[i] = ndimage.distance_transform_edt(work[i])
    return out.reshape(tuple(mask.shape[a] for a in order)).transpose(np.argsort(order))


def _reach_safe(unsafe: np.ndarray, radii, m: int) -> dict:
    """For each radius R (cells): states from which no pursuer move of set distance `<= R` per
    pursuer can end in an `unsafe` state."""
    out = {}
    if not unsafe.any():
        return {R: np.ones(unsafe.shape, bool) for R in radii}
    # a cell at offset d from c is reached from some point of c within R iff the centre of some
    # cell next to it (or itself) is within R of c's centre: dilate by one cell, then a distance
    # transform of centres
    grown = ndimage.maximum_filter(unsafe, size=3, mode="constant", cval=False)
    if m == 1:
        dist = ndimage.distance_transform_edt(~grown)
        return {R: dist > R for R in radii}
    first = _slice_distances(~grown, own=(0, 1))
    for R in radii:
        hit = first <= R
        if not hit.any():
            out[R] = np.ones(unsafe.shape, bool)
            continue
        out[R] = _slice_distances(~hit, own=(2, 3)) > R
    return out


def sweep_to_fixed_point(n: int, update, max_iterations: int, progress=None) -> int | None:
    """Call `update(s)` (the states it found unsafe at anchor `s`) for every anchor, sweep after
    sweep, until a sweep finds none: the number of sweeps, or None after `max_iterations`."""
    for sweep in range(1, max_iterations + 1):
        changed = sum(update(s) for s in range(n))
        if progress is not None:
            progress(sweep, changed)
        if changed == 0:
            return sweep
    return None


def no_fixed_point(max_iterations: int, timings: dict) -> SafeSetResult:
    """The result of an iteration stopped at its cap: never a partial certificate."""
    return SafeSetResult(False, f"no fixed point within max_iterations = {max_iterations} sweeps; no certificate",
                         None, max_iterations, timings)


def safe_set(game: Game, *, h: float = 0.01, evader_waits: bool = True, tol: float = SAFE_SET_TOL,
             max_iterations: int = 1000, memory_limit: float = 4 * 2**30, progress=None) -> SafeSetResult:
    """The greatest pursuer-favourable safe set of `game` on a grid of cell side `h` (distance units).

    `tol` (relative to the layout diameter) enlarges every pursuer test; `progress(sweep,
    changed_states)` is called after each sweep over the anchors. Memory is estimated first
    (`estimate_bytes`) and a grid above `memory_limit` bytes is refused. The result carries a
    certificate only if the iteration converged and some state is safe.
    """
    grid = _check_inputs(game, h, max_iterations, memory_limit)
    start = time.perf_counter()
    geo = _Geometry(game, grid, tol)
    m, n = geo.m, geo.n
    shape = grid.shape * m
    structure = np.ones((3,) * (2 * m), bool)
    capture = [geo.lift(geo.capture[s], np.logical_or) for s in range(n)]
    safe = np.stack([~c for c in capture])
    action = np.full((n,) + shape, -1, np.int8)
    lanes_from = [np.flatnonzero(geo.sources == s) for s in range(n)]
    radii_into = [sorted({float(geo.reach[l]) for l in np.flatnonzero(geo.targets == t)}) for t in range(n)]
    reach_cache: dict[int, dict] = {}
    timings = {"geometry": time.perf_counter() - start, "reach": 0.0, "closure": 0.0}
    def update(s: int) -> int:
        t0 = time.perf_counter()
        good = np.zeros(shape, bool)
        act = np.full(shape, -1, np.int8)
        for l in lanes_from[s]:
            t = int(geo.targets[l])
            if t not in reach_cache:
                reach_cache[t] = _reach_safe(~safe[t], radii_into[t], m)
            ok = geo.lift(geo.free[l], np.logical_and) & reach_cache[t][float(geo.reach[l])] & ~good
            act[ok] = t
            good |= ok
        good &= ~capture[s]
        t1 = time.perf_counter()
        if evader_waits:
            labels, _ = ndimage.label(~good, structure=structure)
            caught = np.unique(labels[capture[s]])
            new = ~np.isin(labels, caught[caught > 0]) | good
        else:
            new = good
        timings["reach"] += t1 - t0
        timings["closure"] += time.perf_counter() - t1
        lost = int(np.count_nonzero(safe[s] & ~new))
        if lost:
            safe[s] &= new
            reach_cache.pop(s, None)
        action[s] = np.where(safe[s], act, -1)
        return lost

    sweep = sweep_to_fixed_point(n, update, max_iterations, progress)
    if sweep is None:
        return no_fixed_point(max_iterations, timings)
    timings["total"] = time.perf_counter() - start
    if not safe.any():
        return SafeSetResult(False, f"the safe set is empty on this grid (h = {grid.h:g}, {sweep} sweeps)", None,
                             sweep, timings)
    cert = SafeSetCertificate(m, game.speed_ratio, game.capture_radius, evader_waits, grid, safe, action,
                              tol, sweep)
    return SafeSetResult(True, cert.reason, cert, sweep, timings)
