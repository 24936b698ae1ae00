"""Dynamic verdicts: `solve` and `critical_speed` for acceleration-bounded pursuers.

The pipeline is the kinematic one (`kpdyn.kinematic.solve.solve_with`) with the sound motion model
of `model.DynamicModel`, formations built in the inner regions of `interception.inner_lanes` (and,
where no formation closes in, the grid strategies ranked in the same regions, at full speed only),
and the independent `checker.check_strategy` as the certificate. The evader certificate of the
kinematic game stays valid: bounded acceleration only weakens the pursuers.
"""

from __future__ import annotations

import time
from dataclasses import replace
from functools import partial

from ..errors import InvalidInputError
from ..game import Game
from ..kinematic.critical import SpeedBracket
from ..kinematic.critical import check_bracket_options as _check_bracket_options
from ..kinematic.critical import critical_speed as _kinematic_critical_speed
from ..kinematic.evader_verdict import angular_certificate, evader_low, grid_certificate
from ..kinematic.evader_verdict import grid_speed_bound
from ..numerics import MARGIN_TOL
from .evader import dynamic_cell_sides, dynamic_grid_certificate, uses_dynamic_grid
from ..kinematic.solve import Solution, check_options, solve_with
from ..outcome import Outcome
from ..kinematic.strategy import Tolerances
from ..kinematic.synthesis import MAX_ROUNDS
from ..layout import Layout
from ..progress import reporter, sweeps
from ..validation import number, require_game, require_limits
from .checker import check_strategy
from .limits import Limits
from .model import DynamicModel

__all__ = ["solve", "critical_speed"]


def _euclidean(limits: Limits) -> Limits:
    """The limits the synthesis plans with: a box bound allows every Euclidean motion (sound)."""
    return limits if limits.norm == "euclidean" else Limits(limits.max_acceleration, limits.max_jerk)


CRUISE_LADDER = (1.0, 0.9, 0.8, 0.7)
CREEP = 1e-5  # braking from the creep speed takes this fraction of the shortest pass time


def creep_speed(game: Game, limits: Limits, creep: float | None) -> float | None:
    """The creep speed (distance / time) of repositions and close-ins: braking from it takes
    `creep` times the shortest pass time; None (no creep) for `creep=None`."""
    if creep is None:
        return None
    return min(game.pursuer_speed, creep * limits.max_acceleration * game.layout.shortest_lane / game.evader_speed)


def _creep(creep) -> float | None:
    if creep is None:
        return None
    c = number("creep", creep)
    if not 0 < c <= 1:
        raise InvalidInputError(f"creep must be a fraction in (0, 1] of the shortest pass time, or None, got {creep!r}")
    return c


def _solve_at(game: Game, limits: Limits, method: str, tol: float, max_rounds: int, evader: str, h,
              progress=None, creep: float | None = CREEP, tolerates: Tolerances = Tolerances(),
              keep_partial: bool = True, grid_strategies: bool = True) -> Solution:
    t0 = time.perf_counter()
    plan = _euclidean(limits)
    model = DynamicModel(game, plan, creep_speed(game, plan, creep), tolerates, grid_strategies)
    lanes = model.all_lanes
    seconds = time.perf_counter() - t0
    if progress is not None:
        progress("inner regions", seconds)
    sol = solve_with(game, method=method, tol=tol, max_rounds=max_rounds, lanes=lanes, model=model,
                     checker=lambda g, strategy: check_strategy(g, plan, strategy), limits=limits,
                     evader=evader, h=h, progress=progress, keep_partial=keep_partial)
    return replace(sol, timings={"inner regions": seconds, **sol.timings})


def _timed(timings, phase, progress, work):
    t0 = time.perf_counter()
    value = work()
    timings[phase] = timings.get(phase, 0.0) + time.perf_counter() - t0
    if progress is not None:
        progress(phase, timings[phase])
    return value


def _rung_timings(timings, fraction, sol):
    """Fold one cruise rung's phase timings into the solve's (`cruise 0.9: synthesis` ...)."""
    prefix = "" if fraction == 1.0 else f"cruise {fraction:g}: "
    for phase, seconds in sol.timings.items():
        timings[prefix + phase] = timings.get(prefix + phase, 0.0) + seconds


def solve(game: Game, limits: Limits, *, method: str = "general", tol: float = MARGIN_TOL, max_rounds: int = MAX_ROUNDS,
          cruise_ladder=CRUISE_LADDER, evader: str = "auto", h: float | None = None, progress=None,
          creep: float | None = CREEP, position_error: float = 0.0, reaction_delay: float = 0.0,
          dynamic_cells=None, keep_partial: bool = True) -> Solution:
    """Decide `game` for pursuers bounded by `limits` (see `kpdyn.kinematic.solve` for the options).

    `limits` may bound the jerk (the moves are then jerk-limited S-curves, `motion_models`) and may
    use the box norm (planned, soundly, with the Euclidean bound it contains).

    Needs `game.capture_radius > 0` to certify a pursuer win (see `model`); with `r = 0` the
    answer is the evader certificate or undecided.

    The inner model's braking delay `v/a` grows with the speed the pursuers use, so a slower
    *cruise speed* can win where full speed is not certified. If full speed is not certified,
    the fractions of `cruise_ladder` of the pursuer speed are tried in turn. A strategy for cruise
    speed `v' <= v` is valid for top speed `v`. It is checked in the game at `v'`, which is
    `solution.stats["cruise speed"]`.

    The evader certificates (`evader`, `h`: see `kpdyn.kinematic.solve`) are the kinematic ones,
    valid here because bounded acceleration only weakens the pursuers. They are tried in the game
    itself only, never in a slower cruise game (an evader win there says nothing about this one).
    For one pursuer a ring certificate (`ring.py`, about a second) is tried first, then the
    position-velocity grid on `dynamic_cells = (hx, hv)` (distance, distance / time; default
    `kpdyn.dynamic.evader.default_cells`); finer cells certify more and cost about
    `(1/hx)^2 (1/hv)^2`.

    Repositions and close-ins *creep* (`model`): braking from their speed takes `creep` times
    the shortest pass time (None: they go at full speed, braking takes `v/a`). The speed, the
    acceleration and the creep speed are recorded in `solution.strategy.caps`, so
    `check_strategy(solution.game, limits, solution.strategy)` checks the result as played.

    `position_error` (distance) and `reaction_delay` (time) make the strategy robust
    (`kpdyn.kinematic.strategy.Tolerances`, recorded in `solution.strategy.tolerates` and checked):
    every blocking margin exceeds the error, and every answer to a pass starts that much later
    and has that much distance to spare. `kpdyn.dynamic.achieved_tolerances` measures what a
    strategy tolerates.

    `progress` as in `kpdyn.kinematic.solve`; `solution.timings` holds every phase, those of a
    slower cruise rung prefixed `cruise 0.9: `.
    """
    require_game(game)
    limits = require_limits(limits)
    ladder = _ladder(cruise_ladder)
    creep = _creep(creep)
    tolerates = Tolerances(position_error, reaction_delay)
    cells = dynamic_cell_sides(dynamic_cells)
    check_options(game, method=method, tol=tol, max_rounds=max_rounds, evader=evader, h=h)
    report = reporter(progress)
    timings = {}
    if game.capture_radius <= 0:
        cert = _timed(timings, "evader certificate", report, lambda: angular_certificate(game, evader))
        note = ""
        if cert is None:
            cert, note = _timed(timings, "grid certificate", report, lambda: grid_certificate(
                game, evader, h=h, progress=sweeps(report, "grid certificate")))
        if cert is None:
            cert, note = _timed(timings, "dynamic evader certificate", report, lambda: dynamic_grid_certificate(
                game, limits, evader, cells=cells, progress=sweeps(report, "dynamic grid certificate")))
        if cert is not None:
            return Solution(game, Outcome.EVADER, method, None, cert, None, cert.reason, timings, limits=limits)
        return Solution(game, Outcome.UNDECIDED, method, None, None, None,
                        "capture radius 0: a pursuer that has to brake cannot reach the apex of a lane's region "
                        "in time, so no close-in can be certified; give capture_radius > 0"
                        + (f"; {note}" if note else ""), timings, limits=limits)
    first = None
    for fraction in ladder:
        cruise = game.with_speed(game.pursuer_speed * fraction)
        # only the first rung's partial strategy is reported, so only it is exported and checked
        # the kinematic grid strategies are tried at full speed only (their slack shrinks with v^2 / a)
        sol = _solve_at(cruise, limits, method, tol, max_rounds, evader if fraction == 1.0 else "none", h, report,
                        creep, tolerates, keep_partial and first is None, grid_strategies=first is None)
        _rung_timings(timings, fraction, sol)
        first = first or sol
        if sol.outcome == Outcome.EVADER or (sol.outcome == Outcome.PURSUERS and fraction == 1.0):
            return replace(sol, game=game, stats={**sol.stats, "cruise speed": cruise.pursuer_speed},
                           timings=timings)
        if sol.outcome == Outcome.PURSUERS:
            note = f"; the pursuers cruise at {cruise.pursuer_speed:.6g} (checked in that game)"
            return replace(sol, game=game, message=sol.message + note,
                           stats={**sol.stats, "cruise speed": cruise.pursuer_speed}, timings=timings)
    cert, note = _timed(timings, "dynamic evader certificate", report, lambda: dynamic_grid_certificate(
        game, limits, evader, cells=cells, progress=sweeps(report, "dynamic grid certificate")))
    if cert is not None:
        return Solution(game, Outcome.EVADER, method, first.strategy, cert, first.check, cert.reason, timings,
                        first.stats, limits)
    return replace(first, game=game, message=first.message + (f"; {note}" if note else ""), timings=timings)


def _ladder(cruise_ladder) -> tuple[float, ...]:
    try:
        ladder = tuple(number("cruise_ladder", f) for f in cruise_ladder)
    except (TypeError, InvalidInputError):
        raise InvalidInputError(f"cruise_ladder must be a sequence of fractions in (0, 1], got {cruise_ladder!r}") \
            from None
    if not ladder or any(not 0 < f <= 1 for f in ladder):
        raise InvalidInputError(f"cruise_ladder must hold fractions in (0, 1], got {cruise_ladder!r}")
    return ladder


def critical_speed(layout: Layout, pursuers: int, limits: Limits, *, tol: float = 1e-3, evader_speed: float = 1.0,
                   capture_radius: float = 0.0, method: str = "general", k_max: float = 2.0, scan: int = 4,
                   progress=None, evader: str = "auto", h: float | None = None, max_rounds: int = MAX_ROUNDS,
                   cruise_ladder=CRUISE_LADDER, known_low=None, evader_waits: bool = True,
                   creep: float | None = CREEP, position_error: float = 0.0,
                   reaction_delay: float = 0.0, dynamic_cells=None, workers: int = 1) -> SpeedBracket:
    """Bracket the critical speed ratio with pursuers bounded by `limits`.

    Options as `kpdyn.kinematic.critical_speed` (`tol`, `capture_radius`, `method`, `progress`,
    `evader`, `h`, `known_low`...), plus `cruise_ladder`, `creep`, `position_error`,
    `reaction_delay` and `dynamic_cells` (see `solve`), and `workers` (pursuer probes decided at
    once, each in its own process; see `kpdyn.kinematic.critical_speed`).
    The acceleration bound is in distance / time^2, the same units as the layout and speeds.

    `low` is the kinematic evader bound (valid here: bounded acceleration only weakens the
    pursuers) or, for one pursuer where inertia matters (`kpdyn.dynamic.evader`), the largest speed
    ratio with a checked position-velocity safe set, bisected to `max(tol, 0.01)` up to `k_max`.
    """
    limits = require_limits(limits)
    ladder = _ladder(cruise_ladder)
    creep = _creep(creep)
    Tolerances(position_error, reaction_delay)  # validated before any work
    cells = dynamic_cell_sides(dynamic_cells)
    options = dict(tol=tol, evader_speed=evader_speed, capture_radius=capture_radius, method=method, k_max=k_max,
                   scan=scan, progress=progress, evader=evader, h=h, max_rounds=max_rounds, evader_waits=evader_waits)
    tol, k_max = _check_bracket_options(layout, pursuers, options)
    waits = evader_waits
    known = known_low
    if known is None:
        low, cert, _, _ = evader_low(layout, pursuers, evader=evader, h=h, tol=tol, k_max=k_max,
                                     evader_speed=evader_speed, capture_radius=capture_radius, evader_waits=waits)
        known = (low, cert)
    probe_game = Game(layout, pursuers, max(known[0], tol) * evader_speed, evader_speed, capture_radius, waits)
    if uses_dynamic_grid(evader, probe_game, limits):
        def certify(game):
            return dynamic_grid_certificate(game, limits, "grid", cells=cells)

        k, dyn_cert, _ = grid_speed_bound(layout, pursuers, low=known[0], high=k_max, tol=max(tol, 0.01),
                                          evader_speed=evader_speed, capture_radius=capture_radius, certify=certify,
                                          evader_waits=waits)
        if dyn_cert is not None and k > known[0]:
            known = (k, dyn_cert)

    # the cruise ladder keeps the probes closer to monotone in k; a partial, so that workers can take it
    solver = partial(_probe, limits=limits, cruise_ladder=ladder, creep=creep, position_error=position_error,
                     reaction_delay=reaction_delay, dynamic_cells=cells, keep_partial=False)
    return _kinematic_critical_speed(layout, pursuers, solver=solver, known_low=known, workers=workers, **options)


def _probe(game: Game, limits: Limits, **options) -> Solution:
    """One pursuer probe of `critical_speed` (module level: worker processes import it)."""
    return solve(game, limits, **options)
