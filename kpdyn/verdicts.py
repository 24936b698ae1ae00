"""The top-level verdicts: the kinematic game, or the dynamic one when `limits` is given."""

from __future__ import annotations

from .errors import InvalidInputError
from .game import Game
from .layout import Layout
from .kinematic.synthesis import MAX_ROUNDS
from .numerics import MARGIN_TOL

__all__ = ["solve", "critical_speed"]


_UNSET = object()  # an option that was not given (None means something for `creep`)


def _dynamic_only(limits, **options):
    """The dynamic-only options that were given; refused without `limits`."""
    given = {name: value for name, value in options.items() if value is not _UNSET}
    if limits is None and given:
        name, value = next(iter(given.items()))
        raise InvalidInputError(f"{name} applies to the dynamic game only (give limits), got {value!r}")
    return given


def _kinematic_only(limits, **options):
    """The kinematic-only options that were given; refused with `limits`."""
    given = {name: value for name, value in options.items() if value is not _UNSET}
    if limits is not None and given:
        name, value = next(iter(given.items()))
        raise InvalidInputError(f"{name} applies to the kinematic game only; it was given with limits "
                                f"({name}={value!r})")
    return given


def solve(game: Game, *, limits=None, method: str = "general", tol: float = MARGIN_TOL, max_rounds: int = MAX_ROUNDS,
          evader: str = "auto", h: float | None = None, progress=None, cruise_ladder=_UNSET, creep=_UNSET,
          position_error=_UNSET, reaction_delay=_UNSET, dynamic_cells=_UNSET, keep_partial: bool = True,
          symmetric=_UNSET, projected=_UNSET):
    """Certified verdict for `game`, a `kpdyn.Solution`; with `limits` (a `kpdyn.Limits`) for
    acceleration-bounded pursuers (`kpdyn.dynamic.solve`), else the kinematic game
    (`kpdyn.kinematic.solve`, which documents every option).

    `method`: "general", "formations" or "paper"; `tol`: least blocking margin, relative to the
    layout diameter, in (0, 1); `max_rounds` (>= 1): highest rank of the strategy (rounds past 16
    run only while they gain); `evader`: "auto", "angular", "grid" or "none", with grid cell side
    `h` (distance units); `progress`: None, True (lines on stderr for a long run) or
    `progress(phase, seconds)`; `cruise_ladder` (dynamic game only): fractions of the pursuer speed
    to try when full speed is not certified; `creep` (dynamic game only): braking time from the
    creep speed of repositions and close-ins, as a fraction of the shortest pass time (None: they go
    at full speed); `position_error` (distance) and `reaction_delay` (time), dynamic game only:
    execution errors the strategy must tolerate; `dynamic_cells` (dynamic game only): `(hx, hv)`,
    the position (distance) and velocity (distance / time) cell sides of the position-velocity
    evader grid (default `kpdyn.dynamic.evader.default_cells`); a ring certificate
    (`kpdyn.dynamic.ring`) is tried before the grid. `keep_partial=False`: an undecided solution
    without a hub carries no partial strategy (none is exported or checked). `symmetric` (kinematic
    game only, default True): on a rotation-symmetric layout, synthesise at one anchor and rotate.
    `projected` (kinematic game only, default False): where no hub is found, synthesise again with
    targets projected onto the blocking sets (`kpdyn.kinematic.projected`).

    Refused up front (`InvalidInputError`): more than `n(n-1)` pursuers for `n` anchors, and a
    pursuer-strategy search beyond `n = 64` anchors (`n = 32` with two or more pursuers).
    """
    ladder = _dynamic_only(limits, cruise_ladder=cruise_ladder, creep=creep, position_error=position_error,
                           reaction_delay=reaction_delay, dynamic_cells=dynamic_cells)
    kinematic_only = _kinematic_only(limits, symmetric=symmetric, projected=projected)
    options = dict(method=method, tol=tol, max_rounds=max_rounds, evader=evader, h=h, progress=progress,
                   keep_partial=keep_partial)
    if limits is None:
        from .kinematic.solve import solve as kinematic

        return kinematic(game, **options, **kinematic_only)
    from .dynamic.solve import solve as dynamic

    return dynamic(game, limits, **options, **ladder)


def critical_speed(layout: Layout, pursuers: int, *, limits=None, tol: float = 1e-3, evader_speed: float = 1.0,
                   capture_radius: float = 0.0, method: str = "general", k_max: float = 2.0, scan: int = 4,
                   progress=None, evader: str = "auto", h: float | None = None, max_rounds: int = MAX_ROUNDS,
                   cruise_ladder=_UNSET, solver=None, evader_waits: bool = True, creep=_UNSET,
                   position_error=_UNSET, reaction_delay=_UNSET, dynamic_cells=_UNSET, workers: int = 1,
                   symmetric=_UNSET, projected=_UNSET):
    """Certified bracket `kpdyn.SpeedBracket` of the critical speed ratio k* of `layout` with
    `pursuers` pursuers; with `limits` for the dynamic game (`kpdyn.dynamic.critical_speed`), else
    the kinematic one (`kpdyn.kinematic.critical_speed`, which documents the search).

    `tol`: bracket resolution in (0, 1); `evader_speed`, `capture_radius`: as in `kpdyn.Game`;
    `method`, `evader`, `h`, `max_rounds`: as in `solve`; `k_max`: highest speed ratio probed;
    `scan`: probes below the bisected bracket; `progress`: None, True (lines on stderr for a long
    run) or `progress(k, solution)` after each probe; `cruise_ladder`, `creep`, `position_error`,
    `reaction_delay`, `dynamic_cells`: dynamic game only (see `solve`);
    `solver` (kinematic game only): another decider of each probe, `solver(game, method=...,
    evader="none", max_rounds=...)` returning an object with an `outcome`; `evader_waits=False`:
    the evader must pass at once on every arrival (see `kpdyn.Game`); `workers`: pursuer probes
    decided at once, each in its own process (see `kpdyn.kinematic.critical_speed`); `symmetric`,
    `projected` (kinematic game only): as in `solve`.
    """
    kinematic_only = _kinematic_only(limits, symmetric=symmetric, projected=projected)
    ladder = _dynamic_only(limits, cruise_ladder=cruise_ladder, creep=creep, position_error=position_error,
                           reaction_delay=reaction_delay, dynamic_cells=dynamic_cells)
    if solver is not None:
        if limits is not None:
            raise InvalidInputError("solver applies to the kinematic game only (the dynamic one decides its probes "
                                    "with its cruise ladder)")
        ladder = {"solver": solver}
    options = dict(tol=tol, evader_speed=evader_speed, capture_radius=capture_radius, method=method, k_max=k_max,
                   scan=scan, progress=progress, evader=evader, h=h, max_rounds=max_rounds,
                   evader_waits=evader_waits, workers=workers)
    if limits is None:
        from .kinematic.critical import critical_speed as kinematic

        return kinematic(layout, pursuers, **options, **ladder, **kinematic_only)
    from .dynamic.solve import critical_speed as dynamic

    return dynamic(layout, pursuers, limits, **options, **ladder)
