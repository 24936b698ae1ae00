"""Critical speed of a layout as a certified bracket `[low, high]` (docs/model.md section 2)."""

from __future__ import annotations

import math
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from functools import partial
from multiprocessing import get_context

from ..errors import InvalidInputError
from ..game import Game
from ..layout import Layout
from ..progress import StderrProgress, reporter
from ..validation import count, flag, fraction, positive, pursuer_count, searchable
from .evader_verdict import check_evader_method, evader_low
from .solve import METHODS, Solution, solve
from .synthesis import MAX_ROUNDS

__all__ = ["SpeedBracket", "critical_speed"]


@dataclass(frozen=True, eq=False)
class SpeedBracket:
    """`low <= k* <= high` (speed ratios). Up to `low` the evader wins from some start
    (`low_certificate`: angular, or a grid safe set, see its `kind` and `anchors`); at `high` the
    pursuers win from every start (`high_solution`, whose strategy has a hub).
    `high` is `inf` when no probe up to the search limit was certified. `probes` lists
    `(k, outcome, seconds)` of every solve made.
    """

    low: float
    high: float
    low_certificate: object  # EvaderCertificate or SafeSetCertificate
    high_solution: Solution | None
    probes: tuple = ()
    message: str = ""
    timings: dict = field(default_factory=dict)

    @property
    def width(self) -> float:
        return self.high - self.low

    def __repr__(self) -> str:
        kind = getattr(self.low_certificate, "kind", None) or type(self.low_certificate).__name__
        return (f"SpeedBracket(low={self.low:.6g}, high={self.high:.6g}, width={self.width:.3g}, "
                f"probes={len(self.probes)}, low_certificate={kind!r})")

    def __str__(self) -> str:
        return f"critical speed ratio k* in [{self.low:.6f}, {self.high:.6f}]\n{self.message}"


def check_bracket_options(layout, pursuers, options) -> tuple[float, float]:
    """Validate the options of a `critical_speed` before any work; `(tol, k_max)` as floats."""
    tol, k_max = fraction("tol", options["tol"]), positive("k_max", options["k_max"])
    count("scan", options["scan"], 0)
    count("max_rounds", options.get("max_rounds", MAX_ROUNDS), 1)
    if options["method"] not in METHODS:
        raise InvalidInputError(f"method must be one of {METHODS}, got {options['method']!r}")
    check_evader_method(options["evader"])
    for name in ("symmetric", "projected"):
        if name in options:
            flag(name, options[name])
    if options.get("h") is not None:
        positive("h", options["h"])
    reporter(options.get("progress"))
    game = Game(layout, pursuers, 1.0 * positive("evader_speed", options["evader_speed"]), options["evader_speed"],
                options["capture_radius"])
    pursuer_count(layout.n, game.pursuers)
    searchable(layout.n, game.pursuers)  # every bracket probes the pursuer side
    return tol, k_max


def critical_speed(layout: Layout, pursuers: int, *, tol: float = 1e-3, evader_speed: float = 1.0,
                   capture_radius: float = 0.0, method: str = "general", k_max: float = 2.0,
                   scan: int = 4, progress=None, solver=None, evader: str = "auto", h: float | None = None,
                   known_low=None, evader_waits: bool = True, workers: int = 1, **solve_options) -> SpeedBracket:
    """Bracket the critical speed ratio of `layout` with `pursuers` pursuers.

    `low` is the evader certificate's bound. `high` is found by probing upwards from `low`
    (at `low + tol`, then `low + 64 tol`, doubling) until a hub strategy is certified, then
    bisecting down to within `tol` of the last uncertified probe. The synthesis is not monotone
    in k (a probe may fail where a lower one wins), so `scan` evenly spaced probes between `low`
    and that last failure follow; the lowest that wins is bisected down the same way.
    `progress`: None, True (a line per probe and per phase of each probe on stderr once the run
    has taken a few seconds, see `kpdyn.progress`), or a callable `progress(k, solution)` called
    after each probe. Limits on `pursuers` and the layout's size as for `solve`, checked up front.
    `solver(game, method=..., evader="none", **solve_options)` (default the kinematic `solve`)
    decides each pursuer probe.

    `low` is the best evader certificate that `evader` allows (`"auto"`: the angular bound, then,
    where `kinematic.evader_verdict.uses_grid` says so, the largest speed ratio with a checked grid
    safe set of cell side `h`, bisected to `tol` between the angular bound and `k* <= 1`;
    `"angular"`; `"grid"`: the grid alone). `known_low = (k, certificate)` reuses an evader
    certificate found earlier for the same layout, pursuers and capture radius (it holds for every
    motion model no stronger than the kinematic pursuers) instead of searching again.
    `evader_waits=False`: the evader must pass at once on every arrival (see `Game`).

    `workers > 1` decides that many pursuer probes at once, each in its own process: the first
    probes upwards go in pairs, the bisection splits its interval into `workers + 1` parts, and
    the scan goes `workers` probes at a time. The bracket is as certified as a serial one, but it
    may differ (the synthesis is not monotone in k, and the probes differ). `solver` must then be
    picklable (a module-level function or a `functools.partial` of one).
    """
    tol, k_max = check_bracket_options(layout, pursuers, dict(
        tol=tol, k_max=k_max, scan=scan, method=method, evader=evader, h=h, progress=progress,
        evader_speed=evader_speed, capture_radius=capture_radius, **solve_options))
    workers = count("workers", workers, 1)
    report = reporter(progress)
    if isinstance(report, StderrProgress):  # the default reporter also shows each probe's phases
        solve_options = {**solve_options, "progress": report}
    start = time.perf_counter()
    base = Game(layout, pursuers, 1.0 * evader_speed, evader_speed, capture_radius, evader_waits)
    # a probe needs only its verdict: the default solver skips checking partial strategies
    prober = _Prober(base, solver or partial(solve, keep_partial=False), method, solve_options, report)
    timings = {}
    if known_low is not None:
        low, cert = known_low
    else:
        low, cert = _evader_side(prober, timings, layout, pursuers, evader=evader, h=h, tol=tol, k_max=k_max,
                                 evader_speed=evader_speed, capture_radius=capture_radius, evader_waits=evader_waits)
    with prober.pool(workers):
        failed, best = _probe_upwards(prober, low, tol, k_max)
        if best is None:
            timings["total"] = time.perf_counter() - start
            return SpeedBracket(low, math.inf, cert, None, tuple(prober.probes),
                                f"no pursuer win certified up to k = {k_max:g}", timings)
        failed, best = _bisect(prober, failed, best, tol)
        failed, best = _scan_below(prober, low, failed, best, int(scan), tol)
    msg = (f"evader wins below {low:.6g} ({cert.reason}); pursuers win from every start at "
           f"{best[0]:.6g}; not certified at {failed:.6g}")
    timings["total"] = time.perf_counter() - start
    return SpeedBracket(low, best[0], cert, best[1], tuple(prober.probes), msg, timings)


def _decide(solver, game: Game, method: str, solve_options: dict):
    """One pursuer probe, in this process or a worker: `(solution, seconds)`."""
    t = time.perf_counter()
    sol = solver(game, method=method, evader="none", **solve_options)
    return sol, time.perf_counter() - t


class _Prober:
    """Decides the pursuer side at one or several speed ratios, recording `(k, outcome, seconds)`."""

    def __init__(self, base: Game, solver, method: str, solve_options: dict, report):
        self.base, self.solver, self.method = base, solver, method
        self.solve_options, self.report = solve_options, report
        self.probes: list[tuple] = []
        self.workers, self._pool = 1, None

    @contextmanager
    def pool(self, workers: int):
        """A context in which `many` decides probes on `workers` processes (none for one)."""
        self.workers = workers
        try:
            yield self
        finally:
            self._stop()
            self.workers = 1

    def _processes(self):
        """The worker processes, started when first needed (and again after `_stop`)."""
        if self._pool is None:
            self._pool = get_context("spawn").Pool(self.workers)
        return self._pool

    def _stop(self):
        """End the worker processes and whatever probes they are still deciding."""
        if self._pool is not None:
            self._pool.terminate()
            self._pool.join()
            self._pool = None

    def _record(self, k: float, sol: Solution, seconds: float) -> Solution:
        self.probes.append((k, sol.outcome, seconds))
        if self.report is not None:
            self.report(k, sol)
        return sol

    def __call__(self, k: float) -> Solution:
        sol, seconds = _decide(self.solver, self.base.with_speed(k * self.base.evader_speed), self.method,
                               self.solve_options)
        return self._record(k, sol, seconds)

    def many(self, ks) -> list[Solution]:
        """Solutions at the speed ratios of `ks`, in order, up to the first pursuer win (every
        caller stops there), decided at once on the worker processes if there are any. Probes
        still running above a win are stopped, not waited for: higher speeds often take longest."""
        ks = list(ks)
        out: list[Solution] = []
        if self.workers < 2 or len(ks) < 2:
            for k in ks:
                out.append(self(k))
                if out[-1].outcome == "pursuers":
                    break
            return out
        options = {key: value for key, value in self.solve_options.items() if key != "progress"}
        pool = self._processes()
        jobs = [pool.apply_async(_decide, (self.solver, self.base.with_speed(k * self.base.evader_speed), self.method,
                                           options)) for k in ks]
        for k, job in zip(ks, jobs):
            out.append(self._record(k, *job.get()))
            if out[-1].outcome == "pursuers":
                if not all(later.ready() for later in jobs[len(out):]):
                    self._stop()
                break
        return out


def _evader_side(prober: _Prober, timings: dict, layout, pursuers, **options):
    """The evader's bound `(low, certificate)`; its grid probes are recorded with zero seconds."""
    low, cert, grid_probes, seconds = evader_low(layout, pursuers, **options)
    prober.probes.extend((k, outcome, 0.0) for k, outcome, _ in grid_probes)
    timings["evader certificate"] = seconds
    return low, cert


def _probe_upwards(probe: _Prober, low: float, tol: float, k_max: float):
    """`(failed, best)`: the last uncertified probe and the first win `(k, solution)`, None if
    none up to `k_max`.

    Failing probes are the expensive ones: try just above `low` (often tight), then jump far
    (64 tol) and double, so that the bisection starts from a short bracket. With workers, the
    next `probe.workers` of these speeds are decided at once.
    """
    ks, step = [], tol
    while low + step <= k_max:
        ks.append(low + step)
        step = 64 * tol if step == tol else 2 * step
    failed = low
    for i in range(0, len(ks), probe.workers):
        chunk = ks[i:i + probe.workers]
        for k, sol in zip(chunk, probe.many(chunk)):
            if sol.outcome == "pursuers":
                return failed, (k, sol)
            failed = k
    return failed, None


def _bisect(probe: _Prober, failed: float, best: tuple, tol: float):
    """Shrink `[failed, best]` until it is at most `tol` wide; the new `(failed, best)`. One
    worker halves it; `w` workers split it into `w + 1` parts and keep the part where the first
    win lies."""
    while best[0] - failed > tol:
        w = probe.workers
        ks = [failed + (best[0] - failed) * i / (w + 1) for i in range(1, w + 1)]
        for k, sol in zip(ks, probe.many(ks)):
            if sol.outcome == "pursuers":
                best = (k, sol)
                break
            failed = k
    return failed, best


def _scan_below(probe: _Prober, low: float, failed: float, best: tuple, scan: int, tol: float):
    """The synthesis is not monotone in k: probe `scan` evenly spaced speeds in `(low, failed)`
    when there is room (over `2 tol`), and bisect down from the lowest that wins."""
    if failed - low > 2 * tol:
        grid = [low + (failed - low) * i / (scan + 1) for i in range(1, scan + 1)]
        below = low
        for i in range(0, len(grid), probe.workers):
            chunk = grid[i:i + probe.workers]
            for k, sol in zip(chunk, probe.many(chunk)):
                if sol.outcome == "pursuers":
                    return _bisect(probe, below, (k, sol), tol)
                below = k
    return failed, best
