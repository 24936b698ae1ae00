"""`solve(game)`: a certified verdict for the kinematic game (docs/model.md section 2)."""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace


from ..errors import InvalidInputError
from ..game import Game
from ..numerics import MARGIN_TOL
from ..outcome import Outcome
from ..progress import reporter, sweeps
from ..validation import count, flag, fraction, positive, pursuer_count, require_game, searchable
from .catalog import centre, formation_catalog
from .checker import CheckReport, check_strategy
from .evader import EvaderCertificate
from .evader_verdict import angular_certificate, check_evader_method, grid_certificate
from .formations import GroupCache
from .grid_strategy import search_grid_strategies
from .paper import paper_catalog
from .projected import projected_targets
from .strategy import Caps, Strategy, Tolerances, export_strategy
from .symmetry import anchor_rotations
from .synthesis import MAX_ROUNDS, STEADY_ROUNDS, synthesise
from .transitions import bottleneck_kernel, distance_matrix, greedy_bottleneck

__all__ = ["Solution", "solve", "solve_with", "OUTCOMES", "METHODS"]

OUTCOMES = tuple(Outcome)  # members compare equal to "pursuers", "evader", "undecided"
METHODS = ("general", "formations", "paper")


@dataclass(frozen=True, eq=False)
class Solution:
    """The verdict for one game, with its certificate.

    `outcome` is an `Outcome` (a `str` enum): `PURSUERS == "pursuers"` (a checked strategy with a
    hub: they win from every start), `EVADER == "evader"` (an evader certificate) or
    `UNDECIDED == "undecided"`. An undecided solution may still carry a
    checked `strategy` without hub: it wins from its own nodes (`node_anchors`), not from every
    start (`wins_from` is empty).
    """

    game: Game
    outcome: Outcome
    method: str
    strategy: Strategy | None
    evader_certificate: EvaderCertificate | None
    check: CheckReport | None
    message: str
    timings: dict = field(default_factory=dict)
    stats: dict = field(default_factory=dict)
    limits: object = None  # kpdyn.dynamic.Limits for a dynamic verdict, None for the kinematic game

    def __post_init__(self):
        try:
            object.__setattr__(self, "outcome", Outcome(self.outcome))
        except ValueError:
            raise InvalidInputError(f"outcome must be one of {[o.value for o in Outcome]}, "
                                    f"got {self.outcome!r}") from None

    def __repr__(self) -> str:
        g = self.game
        return (f"Solution(outcome={self.outcome.value!r}, k={g.speed_ratio:.6g}, m={g.pursuers}, "
                f"layout={g.layout.name or '(points)'!r}, method={self.method!r}"
                + (f", max_acceleration={self.limits.max_acceleration:g}" if self.limits is not None else "")
                + ")")

    @property
    def success(self) -> bool:
        """True when the verdict is certified either way."""
        return self.outcome != Outcome.UNDECIDED

    @property
    def wins_from(self) -> tuple[int, ...]:
        """Anchors from which the pursuers win whatever their start: every anchor when the checked
        strategy has a hub (outcome "pursuers"), else none. A hub-less strategy wins only from its
        own node configurations: see `node_anchors`."""
        if self.strategy is None or self.check is None or not self.check.ok or self.strategy.hub is None:
            return ()
        return tuple(range(self.game.layout.n))

    @property
    def node_anchors(self) -> tuple[int, ...]:
        """Anchors at which the checked strategy has nodes: with the ball there and the pursuers
        at one of that anchor's node configurations, they win (hub or not)."""
        if self.strategy is None or self.check is None or not self.check.ok:
            return ()
        return self.strategy.anchors_covered

    def summary(self) -> str:
        """A few human-readable lines."""
        g = self.game
        lines = [f"layout {g.layout.name or '(points)'}: {g.layout.n} anchors, {g.pursuers} pursuer(s), "
                 f"speed ratio k = {g.speed_ratio:.6g}, capture radius {g.capture_radius:g}"
                 + (f", max acceleration {self.limits.max_acceleration:g}" if self.limits is not None else ""),
                 f"verdict: {self.outcome} ({self.method} method)", self.message]
        if self.strategy is not None:
            top = max((nd.rank for nd in self.strategy.nodes), default=0)
            lines.append(f"strategy: {len(self.strategy.nodes)} nodes, highest rank {top}, "
                         f"checker {'ok' if self.check and self.check.ok else 'FAILED'}")
        lines.append("time: " + ", ".join(f"{k} {v:.3f} s" for k, v in self.timings.items()))
        return "\n".join(lines)

    def to_json(self) -> str:
        """The solution as the text of a certificate file (`kpdyn.persistence`, `kpdyn.save`)."""
        from ..persistence import dumps

        return dumps(self)


def _greedy_assignment(starts, targets):
    return greedy_bottleneck(distance_matrix(starts, targets))


def _hub_roots(syn, hub_index):
    """Per anchor, the first node whose configuration is the hub's up to pursuer labels, and the
    labels: `labels[r]` is the pursuer of that node standing at hub row `r` (the lowest unused
    one of the equal rows). Rows are matched by their exact coordinates through a dict, so this
    is linear in `m` per node tried."""
    hub = syn.targets[hub_index]
    hub_rows = [tuple(row) for row in hub.tolist()]
    first_node = {}
    for i, node in enumerate(syn.nodes):
        first_node.setdefault(node.anchor, []).append(i)
    roots = []
    for s in range(len(syn.reached)):
        for i in first_node.get(s, ()):
            where = {}
            for j, row in enumerate(syn.nodes[i].positions.tolist()):
                where.setdefault(tuple(row), []).append(j)
            taken = {key: 0 for key in where}
            labels = []
            for row in hub_rows:
                free = where.get(row)
                if free is None or taken[row] == len(free):
                    break
                labels.append(free[taken[row]])
                taken[row] += 1
            if len(labels) == len(hub_rows):
                roots.append((i, labels))
                break
    return hub, roots


def solve(game: Game, *, method: str = "general", tol: float = MARGIN_TOL, max_rounds: int = MAX_ROUNDS,
          evader: str = "auto", h: float | None = None, progress=None, keep_partial: bool = True,
          symmetric: bool = True, projected: bool = False) -> Solution:
    """Decide `game`: evader certificate first, else synthesise and check a pursuer strategy.

    `method="general"` grows the strategy from every single-anchor, cut and leaving-set formation
    with exact bottleneck transitions and, where that finds no hub, tries the grid attractor
    (`kinematic.grid_strategy`, with guards for m > 1); `method="formations"` is the same without
    the grid attractor (the strategy class the dynamic layer plays); `method="paper"` uses only the
    paper's chain of formations and its greedy assignment. `tol` (relative to the layout diameter,
    in (0, 1)) is the least blocking margin; `max_rounds` (>= 1, default 32) bounds the rounds of the synthesis
    (the rank of its nodes): after 16 a round runs only while the one before reached some target at more
    anchors than ever before (`synthesis.STEADY_ROUNDS`); the one-pursuer grid attractor that follows
    where the synthesis finds no hub gets at most 16 rounds.

    `evader` picks the evader certificates (`kinematic.evader_verdict`): `"auto"` tries the
    angular one first and, when no pursuer win is certified and `m = 1`, the grid safe set with
    cell side `h` (distance units; default `default_grid_h`); `"grid"` (the grid alone, `m <= 2`),
    `"angular"` or `"none"`.

    `progress`: None, True (a line per phase on stderr once the run has taken a few seconds, see
    `kpdyn.progress`) or a callable `progress(phase, seconds)` called as each phase ends. Every
    phase is timed in `solution.timings` (seconds).

    Where no hub is found, the undecided solution carries the strategy that wins from its own
    nodes, checked (a *partial* strategy); `keep_partial=False` skips exporting and checking it
    (the verdict is the same; `critical_speed`'s probes need only the verdict).

    `symmetric` (default True): on a layout whose rotations carry anchor 0 to every anchor (a
    regular polygon), the synthesis searches anchor 0 alone and rotates its nodes to the others
    (`synthesis.synthesise`), n times fewer line searches; False searches every anchor (the search
    of kpdyn before December 22; slower, and a different search path, so at some speeds the one
    wins where the other does not). `solution.stats["symmetric synthesis"]` says which ran.

    `projected` (default False; kinematic, `method="general"`, `m >= 2`): where the synthesis finds
    no hub, run it again with extra close-in targets projected onto the blocking sets
    (`kinematic.projected`), which can win below the catalogue's speeds just above the angular bound.
    It costs a second synthesis on every undecided probe. `solution.stats["projected targets"]`
    says how many were added.

    Limits, refused up front with the reason (`InvalidInputError`): at most `n(n-1)` pursuers for
    `n` anchors (a formation uses at most one pursuer per lane; with `m >= n - 1` the pursuers win
    for every `k > 0`, the paper's theorem 2); and, when no angular evader certificate settles the
    game, a pursuer-strategy search only for `n <= 64` anchors (`n <= 32` with `m >= 2`: the
    partition search's margin arrays outgrow 2 GiB), see `kpdyn.validation.searchable`.
    """
    require_game(game)
    return solve_with(game, method=method, tol=tol, max_rounds=max_rounds, evader=evader, h=h, progress=progress,
                      keep_partial=keep_partial, symmetric=symmetric, projected=projected)


def solve_with(game: Game, *, method: str, tol: float, max_rounds: int, lanes=None, model=None,
               checker=check_strategy, limits=None, evader: str = "auto", h=None, progress=None,
               keep_partial: bool = True, symmetric: bool = True, projected: bool = False) -> Solution:
    """The pipeline of `solve` with another motion model (the dynamic layer uses it).

    `lanes`: the convex regions formations are built in (default the game's); `model`: the
    synthesis model (default kinematic); `checker(game, strategy) -> CheckReport` certifies the
    result; `limits` is recorded on the solution; `symmetric` and `projected` as in `solve` (kinematic
    model only).
    The evader certificates are kinematic: they hold for every motion model that is no stronger
    than the kinematic pursuers.
    """
    tol, max_rounds = check_options(game, method=method, tol=tol, max_rounds=max_rounds, evader=evader, h=h)
    symmetric = flag("symmetric", symmetric)
    projected = flag("projected", projected)
    report = reporter(progress)
    timings = _Timings(report)
    with timings("evader certificate"):
        cert = angular_certificate(game, evader)
    if cert is not None:
        return Solution(game, Outcome.EVADER, method, None, cert, None, cert.reason, dict(timings), limits=limits)
    searchable(game.layout.n, game.pursuers)
    sol = _pursuer_side(game, method, tol, max_rounds, lanes, model, checker, limits, timings, keep_partial,
                        symmetric, projected)
    if sol.outcome == Outcome.PURSUERS:
        return sol
    with timings("grid certificate"):
        cert, note = grid_certificate(game, evader, h=h, progress=sweeps(report, "grid certificate"))
    if cert is None:
        message = sol.message + (f"; {note}" if note else "")
        return Solution(game, sol.outcome, method, sol.strategy, None, sol.check, message, dict(timings), sol.stats,
                        limits)
    message = cert.reason
    if sol.strategy is not None and sol.check is not None and sol.check.ok:
        message += f"; a checked pursuer strategy without hub still wins from its own {len(sol.strategy.nodes)} nodes"
    return Solution(game, Outcome.EVADER, method, sol.strategy, cert, sol.check, message, dict(timings), sol.stats,
                    limits)


def check_options(game: Game, *, method, tol, max_rounds, evader, h) -> tuple[float, int]:
    """Validate the options of a solve before any work; `(tol, max_rounds)` as plain numbers."""
    if method not in METHODS:
        raise InvalidInputError(f"method must be one of {METHODS}, got {method!r}")
    tol, max_rounds = fraction("tol", tol), count("max_rounds", max_rounds, 1)
    check_evader_method(evader)
    if h is not None:
        positive("h", h)
    pursuer_count(game.layout.n, game.pursuers)
    return tol, max_rounds


class _Timings(dict):
    """Seconds per phase; `with timings(phase):` times one and reports it to `progress`."""

    def __init__(self, progress=None):
        super().__init__()
        self.progress = progress

    def __call__(self, phase: str):
        return _Phase(self, phase)

    def note(self, phase: str, seconds: float) -> None:
        if self.progress is not None:
            self.progress(phase, seconds)


class _Phase:
    def __init__(self, timings, phase):
        self.timings, self.phase = timings, phase

    def __enter__(self):
        self.start = time.perf_counter()
        return self

    def __exit__(self, *exc):
        seconds = time.perf_counter() - self.start
        self.timings[self.phase] = self.timings.get(self.phase, 0.0) + seconds
        if exc[0] is None:
            self.timings.note(self.phase, seconds)
        return False


def _pursuer_side(game, method, tol, max_rounds, lanes, model, checker, limits, timings, keep_partial,
                  symmetric=True, projected=False) -> Solution:
    """Synthesise and check a pursuer strategy (no evader certificate); without a hub, the partial
    strategy only if `keep_partial`."""
    with timings("formations"):
        cache = GroupCache(game, tol=tol, lanes=lanes)
        if method != "paper":
            catalog = formation_catalog(game, cache=cache)
            targets = [f.positions for f in catalog] + [centre(game)]
            labels = [f.label for f in catalog] + ["centre"]
            assignment = bottleneck_kernel
        else:
            catalog = paper_catalog(game, cache=cache)
            targets = [f.positions for f in catalog]
            labels = [f.label for f in catalog]
            assignment = _greedy_assignment
    start = time.perf_counter()

    def round_done(rounds, nodes):
        timings.note(f"synthesis round {rounds} ({nodes} nodes)", time.perf_counter() - start)

    with timings("synthesis"):
        syn = synthesise(game, targets, labels, tol=tol, max_rounds=max_rounds, assignment=assignment, model=model,
                         symmetric=symmetric,
                         progress=round_done if timings.progress is not None else None)
    stats = {"formations": len(catalog), "rounds": syn.rounds, "synthesis nodes": len(syn.nodes),
             "line searches": syn.line_searches, "group solves": cache.solves, "symmetric synthesis": syn.symmetric}
    if projected and syn.hub is None and model is None and method == "general" and game.pursuers >= 2:
        with timings("projected targets"):
            # with rotations the synthesis closes its targets under them: one anchor's samples suffice
            one = symmetric and anchor_rotations(game.layout) is not None
            extra = projected_targets(game, [0] if one else None)
        if extra:
            with timings("synthesis with projected targets"):
                names = labels + [f"projected blocking {i}" for i in range(len(extra))]
                again = synthesise(game, targets + extra, names, tol=tol, max_rounds=max_rounds, assignment=assignment,
                                   model=model, symmetric=symmetric)
            if again.hub is not None:
                syn = again
                stats.update({"rounds": syn.rounds, "synthesis nodes": len(syn.nodes),
                              "line searches": syn.line_searches})
        stats["projected targets"] = len(extra)
    grid = None
    # a model plays the grid strategies in its own regions and reaches if it says so (the checker decides)
    if syn.hub is None and method == "general" and (model is None or getattr(model, "grid_strategies", False)):
        with timings("grid strategy"):  # formations miss anchors where no one point blocks every lane
            grid = search_grid_strategies(game, tol=tol, max_rounds=min(max_rounds, STEADY_ROUNDS), model=model,
                                          lattices=getattr(model, "pair_lattices", None))
        stats.update({f"grid {key}": value for key, value in grid.stats.items()})
        if grid.success and model is not None:
            grid = replace(grid, strategy=replace(grid.strategy, caps=model.caps, tolerates=model.tolerates))
    grid_note = f", {grid.message}" if grid is not None else ""
    if not syn.nodes and not (grid is not None and grid.success):
        return Solution(game, Outcome.UNDECIDED, method, None, None, None,
                        f"no formation closes in at any anchor{grid_note}, and no evader certificate either",
                        dict(timings), stats, limits)
    if syn.hub is None and not (grid is not None and grid.success) and not keep_partial:
        return Solution(game, Outcome.UNDECIDED, method, None, None, None,
                        f"no hub found in {syn.rounds} rounds ({len(syn.nodes)} nodes; the partial strategy was "
                        f"not kept){grid_note}", dict(timings), stats, limits)
    # the pursuers cap themselves at this game's speed (and the model's acceleration and creep), so
    # the strategy also wins in every faster or more agile game (docs/model.md section 3)
    caps = getattr(model, "caps", None) or Caps(game.pursuer_speed)
    tolerates = getattr(model, "tolerates", None) or Tolerances()
    with timings("hub"):
        if grid is not None and grid.success:
            strategy = grid.strategy
            message = f"pursuers win from every start: {grid.message}"
        elif syn.hub is not None:
            hub, roots = _hub_roots(syn, syn.hub)
            strategy = export_strategy(syn, roots, hub, caps, tolerates)
            message = f"pursuers win from every start: hub '{syn.labels[syn.hub]}' is a node at every anchor"
        else:
            strategy = export_strategy(syn, [(i, range(game.pursuers)) for i in range(len(syn.nodes))], caps=caps,
                                       tolerates=tolerates)
            message = (f"no hub found in {syn.rounds} rounds; the strategy wins only from its own "
                       f"{len(strategy.nodes)} nodes" + (f"; {grid.message}" if grid is not None else ""))
    with timings("check"):
        report = checker(game, strategy)
    if not report.ok:
        return Solution(game, Outcome.UNDECIDED, method, strategy, None, report,
                        f"the synthesised strategy failed its check ({len(report.violations)} violations): "
                        f"{report.violations[0]}", dict(timings), stats, limits)
    outcome = Outcome.PURSUERS if strategy.hub is not None else Outcome.UNDECIDED
    return Solution(game, outcome, method, strategy, None, report, message, dict(timings), stats, limits)
