"""Trace the two win-region boundaries over the acceleration axis (no I/O, no plotting).

For a layout, `m` pursuers and a capture radius, the plane of speed ratio `k` and acceleration
bound `a` splits into three parts: the pursuers win (a checked strategy with a hub), the evader
wins (a checked evader certificate) and undecided. Two curves bound the undecided band:

- `k_high(a)`, the smallest certified pursuer win at `a`. A strategy found at `(k, a)` caps the
  pursuers' speed and acceleration, so it is valid at every `k' >= k`, `a' >= a`; the trace carries
  it upwards in `a` after re-checking it there, so `k_high` never increases with `a`.
- `k_low(a)`, the largest certified evader win at `a`. An evader certificate at `(k, a)` holds at
  every `k' <= k`, `a' <= a` (weaker pursuers); the trace carries it downwards after re-checking,
  so `k_low` never increases with `a` either. The kinematic certificate holds at every `a`.

Each row is bisected using what its neighbours prove and suggest. On the pursuer side the upper
end is a neighbour's strategy, re-checked here, and the first probe sits at a neighbour's
boundary. The lower end is only ever this row's own uncertified probe, or the evader's bound: the
synthesis is not monotone in `k` or `a`, so a failure elsewhere proves nothing here. On the
evader side the bisection runs up to this row's pursuer win or to a probe that failed at a smaller
acceleration (a hint; `low_failed` records it). Rows are then inserted at the geometric midpoint
of the neighbouring pair whose boundaries jump most, until every jump is at most `width`, the
time budget is spent or `max_rows` is reached.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidInputError, KpdynError
from ..game import Game
from ..layout import Layout
from ..numerics import ROUND_OFF
from ..outcome import Outcome
from ..validation import count, fraction, positive, pursuer_count, searchable

__all__ = ["RegionsProblem", "RegionRow", "WinRegions", "trace_regions", "Probe"]


@dataclass(frozen=True)
class RegionsProblem:
    """What a trace is about: the layout, `pursuers`, `capture_radius` (distance),
    `evader_speed` (distance / time), the evader's waiting rule, the synthesis method, the evader
    certificates allowed (`evader`, `h` as in `kpdyn.critical_speed`; `dynamic_evader`: also the
    position-velocity grid where it applies, on `dynamic_cells = (hx, hv)` or the defaults), the
    boundary resolution `tol` (speed ratio) and the largest speed ratio searched, `k_max`."""

    layout: Layout
    pursuers: int
    capture_radius: float = 0.05
    evader_speed: float = 1.0
    evader_waits: bool = True
    method: str = "general"
    evader: str = "auto"
    h: float | None = None
    dynamic_evader: bool = True
    tol: float = 0.01
    k_max: float = 2.0
    dynamic_cells: tuple[float, float] | None = None

    def __post_init__(self):
        if not isinstance(self.layout, Layout):
            raise InvalidInputError(f"layout must be a kpdyn.Layout, got {type(self.layout).__name__}")
        Game(self.layout, self.pursuers, self.evader_speed, self.evader_speed, self.capture_radius,
             self.evader_waits)  # validates pursuers, speeds, radius
        pursuer_count(self.layout.n, self.pursuers)
        searchable(self.layout.n, self.pursuers)
        object.__setattr__(self, "tol", fraction("tol", self.tol))
        object.__setattr__(self, "k_max", positive("k_max", self.k_max))
        if self.h is not None:
            object.__setattr__(self, "h", positive("h", self.h))
        from ..dynamic.evader import dynamic_cell_sides
        from ..kinematic.evader_verdict import check_evader_method

        object.__setattr__(self, "dynamic_cells", dynamic_cell_sides(self.dynamic_cells))
        from ..kinematic.solve import METHODS

        check_evader_method(self.evader)
        if self.method not in METHODS:
            raise InvalidInputError(f"method must be one of {METHODS}, got {self.method!r}")

    def game(self, k: float) -> Game:
        return Game(self.layout, self.pursuers, k * self.evader_speed, self.evader_speed, self.capture_radius,
                    self.evader_waits)


@dataclass(frozen=True)
class Probe:
    """One solve of the trace: `side` is "pursuers" or "evader", `won` whether it certified that
    side, `seconds` its wall time."""

    acceleration: float
    k: float
    side: str
    won: bool
    seconds: float


@dataclass(frozen=True, eq=False)
class RegionRow:
    """One acceleration (distance / time^2; `inf`: the kinematic game) of a trace.

    `high` is the smallest certified pursuer win (`inf` if none up to `k_max`), backed by
    `high_solution`; `high_source` says where its strategy was found ("probe" or "carried from
    a = ..."). `high_failed` is this row's largest uncertified pursuer probe below `high` (`nan`
    when the bisection ended at the evader's bound). `low` is the largest certified evader win,
    backed by `low_certificate` (its `kind`), with `low_source` and `low_failed` (the least
    uncertified evader probe above it, or the search's upper end: a pursuer win, a probe that failed
    at a smaller acceleration, or `k_max`; `nan` when the grid was not tried)."""

    acceleration: float
    high: float
    high_solution: object
    high_source: str
    high_failed: float
    low: float
    low_certificate: object
    low_source: str
    low_failed: float

    @property
    def band(self) -> float:
        """Width of the undecided band `high - low` (speed ratio)."""
        return self.high - self.low

    @property
    def low_kind(self) -> str:
        return getattr(self.low_certificate, "kind", "none") if self.low_certificate is not None else "none"


@dataclass(frozen=True, eq=False)
class WinRegions:
    """Both boundaries at each traced acceleration (ascending; `kinematic` is the `a = inf` row)."""

    problem: RegionsProblem
    rows: tuple[RegionRow, ...]
    kinematic: RegionRow
    probes: tuple[Probe, ...]
    stopped: str
    timings: dict = field(default_factory=dict)

    @property
    def accelerations(self) -> np.ndarray:
        return np.array([r.acceleration for r in self.rows])

    @property
    def dimensionless(self) -> np.ndarray:
        """`a L / v_e^2` with `L` the shortest lane."""
        return self.accelerations * self.problem.layout.shortest_lane / self.problem.evader_speed ** 2

    @property
    def k_high(self) -> np.ndarray:
        return np.array([r.high for r in self.rows])

    @property
    def k_low(self) -> np.ndarray:
        return np.array([r.low for r in self.rows])

    def __repr__(self) -> str:
        p = self.problem
        return (f"WinRegions({p.layout.name or '(points)'!r}, m={p.pursuers}, r={p.capture_radius:g}, "
                f"{len(self.rows)} accelerations, {len(self.probes)} probes)")

    def __str__(self) -> str:
        return self.table()

    def table(self) -> str:
        """An aligned text table: one row per acceleration, then the kinematic row."""
        head = (f"{'a':>10} {'a L/ve^2':>10} {'k_low':>8} {'evader cert':>17} {'k_high':>8} {'failed':>8} "
                f"{'band':>7}  source")
        lines = [head]
        L = self.problem.layout.shortest_lane / self.problem.evader_speed ** 2
        for r in (*self.rows, self.kinematic):
            a = "kinematic" if math.isinf(r.acceleration) else f"{r.acceleration:.4g}"
            d = "inf" if math.isinf(r.acceleration) else f"{r.acceleration * L:.4g}"
            lines.append(f"{a:>10} {d:>10} {r.low:8.4f} {r.low_kind:>17} {r.high:8.4f} {r.high_failed:8.4f} "
                         f"{r.band:7.4f}  {r.high_source}")
        return "\n".join(lines)


class _Budget:
    def __init__(self, seconds: float | None):
        self.start = time.perf_counter()
        self.seconds = seconds

    @property
    def elapsed(self) -> float:
        return time.perf_counter() - self.start

    @property
    def spent(self) -> bool:
        return self.seconds is not None and self.elapsed >= self.seconds


class _Tracer:
    """The probes and re-checks of one trace; rows are kept in a dict by acceleration."""

    def __init__(self, problem: RegionsProblem, progress):
        self.p = problem
        self.progress = progress
        self.probes: list[Probe] = []
        self.rows: dict[float, RegionRow] = {}

    # -- single probes ------------------------------------------------------------------------
    def _record(self, a, k, side, won, t0):
        probe = Probe(a, k, side, won, time.perf_counter() - t0)
        self.probes.append(probe)
        if self.progress is not None:
            self.progress(probe)

    def pursuer_probe(self, k: float, a: float):
        """The solution at `(k, a)` if it certifies a pursuer win from every start, else None."""
        t0 = time.perf_counter()
        game = self.p.game(k)
        if math.isinf(a):
            from ..kinematic.solve import solve

            sol = solve(game, method=self.p.method, evader="none")
        else:
            from ..dynamic.limits import Limits
            from ..dynamic.solve import solve

            sol = solve(game, Limits(a), method=self.p.method, evader="none")
        won = sol.outcome == Outcome.PURSUERS
        self._record(a, k, "pursuers", won, t0)
        return sol if won else None

    def evader_probe(self, k: float, a: float):
        """The position-velocity certificate at `(k, a)` if it certifies an evader win, else None."""
        from ..dynamic.evader import dynamic_grid_certificate
        from ..dynamic.limits import Limits

        t0 = time.perf_counter()
        cert, _ = dynamic_grid_certificate(self.p.game(k), Limits(a), "grid", cells=self.p.dynamic_cells)
        self._record(a, k, "evader", cert is not None, t0)
        return cert

    def uses_dynamic_evader(self, a: float) -> bool:
        from ..dynamic.evader import uses_dynamic_grid
        from ..dynamic.limits import Limits

        return (self.p.dynamic_evader and not math.isinf(a) and self.p.evader in ("auto", "grid")
                and uses_dynamic_grid("auto", self.p.game(1.0), Limits(a)))

    def largest_failure(self, a: float, below: float) -> float:
        """The largest uncertified pursuer probe at `a` below `below` (`nan`: none)."""
        return max((p.k for p in self.probes if p.acceleration == a and p.side == "pursuers" and not p.won
                    and p.k < below), default=math.nan)

    # -- re-checks ------------------------------------------------------------------------------
    def strategy_holds(self, solution, k: float, a: float) -> bool:
        """`solution`'s strategy, at its caps, wins from every start at `(k, a)`."""
        from ..dynamic.limits import Limits
        from ..recheck import strategy_checks

        if solution is None:
            return False
        limits = None if math.isinf(a) else Limits(a)
        try:
            checks = strategy_checks(self.p.game(k), limits, solution.strategy, True)
        except KpdynError:
            return False
        return all(c.ok for c in checks)

    def certificate_holds(self, certificate, k: float, a: float) -> bool:
        """The evader certificate re-verifies at `(k, a)`."""
        from ..codecs import certificate_kind
        from ..dynamic.limits import Limits
        from ..recheck import can_check, certificate_checks

        if certificate is None or not can_check(certificate_kind(certificate)):
            return False
        limits = None if math.isinf(a) else Limits(a)
        try:
            checks = certificate_checks(self.p.game(k), certificate, limits)
        except KpdynError:
            return False
        return bool(checks) and all(c.ok for c in checks)

    # -- one row --------------------------------------------------------------------------------
    def pursuer_side(self, a: float, floor: float, guess: float, known):
        """`(high, solution, source, failed)` at `a`, bisected to `tol` between this row's largest
        uncertified probe (or the evader bound `floor`) and its least win. The first probe is at
        `guess` (a neighbour's boundary; `nan`: none), unless `known` (`(k, solution, source)`, a
        strategy valid here) is already below it; with no win yet, probes step upwards (`tol`, then
        64 `tol`, doubling) up to `k_max`. `failed` is `nan` when the bisection ended at `floor`."""
        tol = self.p.tol
        failed, start_failed, best = floor, math.nan, known
        if not math.isnan(guess) and floor < guess <= self.p.k_max and (best is None or guess < best[0]):
            sol = self.pursuer_probe(guess, a)
            if sol is not None:
                best = (guess, sol, "probe")
            elif best is None or guess > failed:
                failed = start_failed = guess
        if best is None:
            step = tol
            k = failed + step
            while k <= self.p.k_max * (1 + ROUND_OFF):
                sol = self.pursuer_probe(k, a)
                if sol is not None:
                    best = (k, sol, "probe")
                    break
                failed = start_failed = k
                step = 64 * tol if step == tol else 2 * step
                k = min(failed + step, self.p.k_max) if failed < self.p.k_max else math.inf
            if best is None:
                return math.inf, None, f"no win up to k = {self.p.k_max:g}", failed
        while best[0] - failed > tol * (1 + ROUND_OFF):  # no probe for a float rounding of tol
            k = 0.5 * (failed + best[0])
            sol = self.pursuer_probe(k, a)
            if sol is not None:
                best = (k, sol, "probe")
            else:
                failed = start_failed = k
        return best[0], best[1], best[2], start_failed

    def evader_side(self, a: float, known, ceiling: float, failed_hint: float):
        """`(low, certificate, source, failed)` at `a`, probing the position-velocity grid above
        `known` (`(k, certificate, source)`, valid here): first at `known + tol` (the grid often adds
        nothing); then, with an upper end (the row's certified pursuer win `ceiling`, or `failed_hint`,
        a probe not certified at a smaller acceleration), bisect up to it; with none, step up
        (doubling) until a probe fails, then bisect. `failed` is the least uncertified k above
        `low`: a probe, or that upper end."""
        low, cert, source = known
        if not self.uses_dynamic_evader(a):
            return low, cert, source, math.nan
        tol = max(self.p.tol, 0.01)
        upper = min(ceiling, failed_hint if not math.isnan(failed_hint) else math.inf, self.p.k_max)
        if upper - low <= tol:
            return low, cert, source, upper
        c = self.evader_probe(low + tol, a)  # often the grid adds nothing: one probe settles it
        if c is None:
            return low, cert, source, low + tol
        low, cert, source = low + tol, c, "probe"
        failed = upper if upper < self.p.k_max else math.inf
        step = 2 * tol
        while math.isinf(failed) and low + step < self.p.k_max:
            c = self.evader_probe(low + step, a)
            if c is None:
                failed = low + step
            else:
                low, cert, source = low + step, c, "probe"
                step *= 2
        if math.isinf(failed):  # certified up to k_max - step: bisect the rest against k_max
            failed = self.p.k_max
        while failed - low > tol * (1 + ROUND_OFF):
            k = 0.5 * (low + failed)
            c = self.evader_probe(k, a)
            if c is None:
                failed = k
            else:
                low, cert, source = k, c, "probe"
        return low, cert, source, failed


def _geomean(a: float, b: float) -> float:
    return math.sqrt(a * b)


def _jump(lo_row: RegionRow, hi_row: RegionRow, k_max: float) -> float:
    """How far the boundaries move between two neighbouring rows (speed ratio; a missing win
    counts as `k_max`)."""
    def h(x):
        return min(x, k_max)
    return max(abs(h(lo_row.high) - h(hi_row.high)), abs(lo_row.low - hi_row.low))


def trace_regions(problem: RegionsProblem, accelerations=(0.25, 1000.0), *, rows: int = 5, width: float = 0.05,
                  max_rows: int = 12, min_ratio: float = 1.25, budget: float | None = None,
                  progress=None) -> WinRegions:
    """Trace `k_low(a)` and `k_high(a)` for `a` in `[min(accelerations), max(accelerations)]`
    (distance / time^2) and the kinematic row.

    `rows` accelerations, geometrically spaced over that range (or, when `accelerations` holds
    more than two values, those values) are traced first; then rows are inserted where
    the boundaries of neighbours jump by more than `width` (speed ratio), never closer than a
    factor `min_ratio` in `a` (only pairs more than `min_ratio^2` apart are split), up to `max_rows` rows or until `budget` seconds have passed.
    `progress(probe)` is called after every solve (a `Probe`).
    """
    if not isinstance(problem, RegionsProblem):
        raise InvalidInputError(f"problem must be a kpdyn.regions.RegionsProblem, got {type(problem).__name__}")
    try:
        acc = np.asarray(accelerations, dtype=float).ravel()
    except (TypeError, ValueError):
        raise InvalidInputError(f"accelerations must be numbers, got {accelerations!r}") from None
    if len(acc) < 1 or not np.all(np.isfinite(acc)) or np.any(acc <= 0):
        raise InvalidInputError(f"accelerations must be finite values > 0, got {accelerations!r}")
    count("rows", rows, 1)
    count("max_rows", max_rows, 1)
    positive("width", width)
    if not float(min_ratio) > 1:
        raise InvalidInputError(f"min_ratio must be > 1, got {min_ratio!r}")
    if budget is not None:
        positive("budget", budget)
    a_lo, a_hi = float(acc.min()), float(acc.max())
    if len(np.unique(acc)) > 2:  # the rows themselves
        initial = [float(a) for a in np.unique(acc)]
    else:
        rows = 1 if a_lo == a_hi else max(int(rows), 2)
        initial = [a_lo] if rows == 1 else [float(a) for a in np.geomspace(a_lo, a_hi, rows)]
    clock = _Budget(budget)
    tracer = _Tracer(problem, progress)
    timings = {}

    # the kinematic row: both sides, as `kpdyn.critical_speed` finds them
    t0 = time.perf_counter()
    kin = _kinematic_row(problem)
    timings["kinematic"] = time.perf_counter() - t0
    floor = kin.low
    known_low = (kin.low, kin.low_certificate, "kinematic")

    t0 = time.perf_counter()
    table: dict[float, RegionRow] = {}
    # pursuer side, largest acceleration first: each row's first probe is the previous boundary
    highs = {}
    guess = math.nan
    for a in sorted(initial, reverse=True):
        highs[a] = tracer.pursuer_side(a, floor, guess, None)
        guess = highs[a][0] if math.isfinite(highs[a][0]) else math.nan
    # evader side, largest acceleration first: each certificate is carried down after a re-check
    for a in sorted(initial, reverse=True):
        high, sol, source, hfailed = highs[a]
        _require_low(tracer, known_low, floor, a)
        low, cert, lsource, lfailed = tracer.evader_side(a, known_low, high, math.nan)
        table[a] = RegionRow(a, high, sol, source, hfailed, low, cert, lsource, lfailed)
        known_low = _carry_low(known_low, low, cert, lsource, a)
    timings["rows"] = time.perf_counter() - t0

    # refinement where the boundaries move fastest
    t0 = time.perf_counter()
    stopped = "every neighbouring pair within width"
    while True:
        if len(table) >= max_rows:
            stopped = f"max_rows = {max_rows} reached"
            break
        if clock.spent:
            stopped = f"time budget of {budget:g} s spent"
            break
        keys = sorted(table)
        gaps = [(_jump(table[x], table[y], problem.k_max), x, y) for x, y in zip(keys, keys[1:])
                if y / x > min_ratio ** 2]
        gaps = [g for g in gaps if g[0] > width]
        if not gaps:
            break
        _, x, y = max(gaps)
        mid = _geomean(x, y)
        table[mid] = _between(tracer, problem, floor, table[x], table[y], mid)
    timings["refinement"] = time.perf_counter() - t0

    rows_out = _closure(tracer, [table[a] for a in sorted(table)])
    kin = _kinematic_closure(tracer, kin, rows_out)
    timings["total"] = clock.elapsed
    return WinRegions(problem, tuple(rows_out), kin, tuple(tracer.probes), stopped, timings)


def _carry_low(known, low, cert, source, a):
    """The evader bound to start the next (smaller) acceleration from: this row's, if it is
    above the known one (a certificate at `a` holds below `a`, re-checked there)."""
    if low > known[0]:
        return (low, cert, f"carried from a = {a:g}" if source == "probe" else source)
    return known


def _require_low(tracer: _Tracer, known, floor: float, a: float) -> None:
    """Re-check an evader certificate carried down to `a` (the kinematic one, at `floor`, holds
    at every acceleration); a failure is a checker disagreement."""
    low, cert, source = known
    if low > floor and not tracer.certificate_holds(cert, low, a):
        raise KpdynError(f"the evader certificate at k = {low:g} ({source}) does not re-check at the smaller "
                         f"acceleration {a:g}: a checker disagreement")


def _between(tracer: _Tracer, problem: RegionsProblem, floor: float, lower: RegionRow, upper: RegionRow,
             a: float) -> RegionRow:
    """A row at `a` between `lower.acceleration < a < upper.acceleration`."""
    known = None
    if lower.high_solution is not None and tracer.strategy_holds(lower.high_solution, lower.high, a):
        known = (lower.high, lower.high_solution, _source_at(lower, "high"))
    high = tracer.pursuer_side(a, floor, upper.high if math.isfinite(upper.high) else math.nan, known)
    known_low = (upper.low, upper.low_certificate, _source_at(upper, "low"))
    _require_low(tracer, known_low, floor, a)
    low, cert, source, lfailed = tracer.evader_side(a, known_low, high[0], lower.low_failed)
    return RegionRow(a, high[0], high[1], high[2], high[3], low, cert, source, lfailed)


def _source_at(row: RegionRow, side: str) -> str:
    source = row.high_source if side == "high" else row.low_source
    return f"carried from a = {row.acceleration:g}" if source == "probe" else source


def _closure(tracer: _Tracer, rows: list[RegionRow]) -> list[RegionRow]:
    """Make both boundaries non-increasing in `a`, carrying only re-checked certificates; a
    certified evader win at or above a certified pursuer win is a contradiction."""
    from dataclasses import replace

    for i in range(1, len(rows)):  # pursuer wins carry upwards in a
        prev, row = rows[i - 1], rows[i]
        if prev.high < row.high:
            if not tracer.strategy_holds(prev.high_solution, prev.high, row.acceleration):
                raise KpdynError(f"the strategy found at a = {prev.acceleration:g}, k = {prev.high:g} does not "
                                 f"re-check at the larger acceleration {row.acceleration:g}: a checker disagreement")
            rows[i] = replace(row, high=prev.high, high_solution=prev.high_solution,
                              high_source=_source_at(prev, "high"),
                              high_failed=tracer.largest_failure(row.acceleration, prev.high))
    for i in range(len(rows) - 2, -1, -1):  # evader wins carry downwards
        nxt, row = rows[i + 1], rows[i]
        if nxt.low > row.low:
            if not tracer.certificate_holds(nxt.low_certificate, nxt.low, row.acceleration):
                raise KpdynError(f"the evader certificate found at a = {nxt.acceleration:g}, k = {nxt.low:g} does "
                                 f"not re-check at the smaller acceleration {row.acceleration:g}")
            rows[i] = replace(row, low=nxt.low, low_certificate=nxt.low_certificate, low_source=_source_at(nxt, "low"))
    for row in rows:
        if row.low >= row.high:
            raise KpdynError(f"contradiction at a = {row.acceleration:g}: an evader certificate at k = {row.low:g} "
                             f"and a pursuer win at k = {row.high:g}")
    return rows


def _kinematic_row(problem: RegionsProblem) -> RegionRow:
    from ..kinematic.critical import critical_speed

    b = critical_speed(problem.layout, problem.pursuers, tol=problem.tol, evader_speed=problem.evader_speed,
                       capture_radius=problem.capture_radius, method=problem.method, k_max=problem.k_max,
                       evader=problem.evader, h=problem.h, evader_waits=problem.evader_waits)
    failed = max((k for k, outcome, _ in b.probes if k < b.high and outcome != Outcome.PURSUERS), default=math.nan)
    cert = b.low_certificate if b.low > 0 else None  # a bound of 0 says nothing (the angular one at r > 0)
    return RegionRow(math.inf, b.high, b.high_solution, "probe" if b.high_solution is not None else b.message,
                     failed, b.low, cert, "kinematic", math.nan)


def _kinematic_closure(tracer: _Tracer, kin: RegionRow, rows: list[RegionRow]) -> RegionRow:
    """A dynamic strategy is a kinematic one too (more acceleration never hurts): the kinematic
    high is the best of its own and every row's, re-checked kinematically."""
    from dataclasses import replace

    best = min(rows, key=lambda r: r.high)
    if best.high < kin.high and tracer.strategy_holds(best.high_solution, best.high, math.inf):
        return replace(kin, high=best.high, high_solution=best.high_solution, high_source=_source_at(best, "high"))
    return kin
