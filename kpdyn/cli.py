"""The `kpdyn` command line: `solve`, `check`, `critical-speed`, `verify`, `curve`, `regions`, `sweep` and `plot`."""

from __future__ import annotations

import argparse
import re
import sys
import time

from . import __version__
from .errors import InvalidInputError, KpdynError
from .game import Game
from .layout import parse_layout
from .kinematic.solve import METHODS

__all__ = ["main"]

_FULL_SYNTHESIS = ("kinematic game: search every anchor even on a rotation-symmetric layout (slower; another "
                   "search path, so it can win at speeds where the default does not, and the reverse)")
_PROJECTED = ("kinematic game, two or more pursuers: where no hub is found, synthesise again with extra targets "
              "projected onto the blocking sets (a second synthesis on every undecided probe)")


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit code 2, no usage dump
        print(f"kpdyn: error: {message}", file=sys.stderr)
        raise SystemExit(2)


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="kpdyn", description="Certified keep-away pursuit-evasion verdicts.")
    p.add_argument("--version", action="version", version=f"kpdyn {__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    common = _Parser(add_help=False)
    common.add_argument("--layout", required=True, help="regular:N or a file of 'x y' lines")
    common.add_argument("--pursuers", type=int, required=True, help="number of pursuers m >= 1")
    common.add_argument("--evader-speed", type=float, default=1.0, help="ball speed (default 1)")
    common.add_argument("--capture-radius", type=float, default=0.0, help="capture radius (default 0)")
    common.add_argument("--no-wait", action="store_true",
                        help="the evader must pass at once on every arrival (default: it may wait)")
    common.add_argument("--method", choices=list(METHODS), default="general",
                        help="general: formations, exact transitions, then the grid attractor where they find no "
                             "hub (default); formations: without the grid attractor; paper: the paper's catalogue")
    accel = _Parser(add_help=False)
    accel.add_argument("--max-acceleration", type=float, default=None,
                       help="acceleration bound of the pursuers (distance/time^2); omit for the kinematic game")
    accel.add_argument("--max-jerk", type=float, default=None,
                       help="dynamic game: jerk bound of the pursuers (distance/time^3; default none)")
    accel.add_argument("--creep", type=float, default=None,
                       help="dynamic game: braking time from the creep speed of repositions and close-ins, as a "
                            "fraction of the shortest pass time (default 1e-5)")
    accel.add_argument("--position-error", type=float, default=None,
                       help="dynamic game: certify against pursuers up to this far off their plan (distance)")
    accel.add_argument("--reaction-delay", type=float, default=None,
                       help="dynamic game: certify against pursuers that answer a pass this late (time)")
    accel.add_argument("--dynamic-cells", type=_cell_pair, default=None, metavar="HX,HV",
                       help="dynamic game, one pursuer: position and velocity cell sides of the evader's "
                            "position-velocity grid (distance, distance/time; default 3.5 %% of the layout "
                            "diameter and 0.15 min(v_p, v_e)); a ring certificate is tried before the grid")
    evader = _Parser(add_help=False)
    evader.add_argument("--evader", choices=["auto", "angular", "grid", "none"], default="auto",
                        help="evader certificates: auto (angular, then the grid safe set for m = 1, or m = 2 "
                             "with a capture radius), angular, grid (alone) or none")
    evader.add_argument("--cell-size", type=float, default=None,
                        help="cell side h of the grid safe set (distance units; default 0.25 %% of the layout "
                             "diameter for one pursuer, 1.8 %% for two)")
    s = sub.add_parser("solve", parents=[common, accel, evader], help="verdict at one pursuer speed")
    s.add_argument("--speed", type=float, required=True, help="absolute pursuer speed v_p (k = v_p / v_e)")
    s.add_argument("--save", metavar="FILE", default=None, help="write the solution to a certificate file (JSON)")
    s.add_argument("--full-synthesis", action="store_true", help=_FULL_SYNTHESIS)
    s.add_argument("--projected-targets", action="store_true", help=_PROJECTED)
    h = sub.add_parser("check", help="re-verify a certificate file written by 'kpdyn solve --save'; exit 0 when "
                       "it verifies, 1 when it fails, 2 on bad input")
    h.add_argument("file", help="the certificate file")
    c = sub.add_parser("critical-speed", parents=[common, accel, evader], help="bracket of the critical speed ratio")
    c.add_argument("--tol", type=float, default=1e-3, help="bracket resolution (default 1e-3)")
    c.add_argument("--scan", type=int, default=4,
                   help="probes below the bisected bracket, for wins a failed probe hid (default 4; 0: none)")
    c.add_argument("--workers", type=int, default=1,
                   help="pursuer probes decided at once, one process each (default 1)")
    c.add_argument("--full-synthesis", action="store_true", help=_FULL_SYNTHESIS)
    c.add_argument("--projected-targets", action="store_true", help=_PROJECTED)
    v = sub.add_parser("verify", parents=[common], help="solve the kinematic game, then verify its strategy "
                       "under an acceleration bound")
    v.add_argument("--speed", type=float, required=True, help="absolute pursuer speed v_p (k = v_p / v_e)")
    v.add_argument("--max-acceleration", type=float, required=True, help="acceleration bound (distance/time^2)")
    v.add_argument("--max-jerk", type=float, default=None, help="jerk bound for the moves (distance/time^3)")
    v.add_argument("--slack", type=float, default=1e-3,
                   help="kinematic margin of the strategy, relative to the layout diameter (default 1e-3)")
    k = sub.add_parser("curve", parents=[common, evader], help="dynamic critical speed over accelerations")
    k.add_argument("--accelerations", required=True, help="comma-separated list, e.g. 10,30,100,1e3")
    k.add_argument("--tol", type=float, default=1e-3, help="bracket resolution (default 1e-3)")
    r = sub.add_parser("regions", parents=[common, evader],
                       help="trace the win-region boundaries k_low(a) and k_high(a) over accelerations")
    r.add_argument("--accelerations", required=True,
                   help="a range A:B (rows spaced geometrically) or a comma-separated list of rows, e.g. 0.25:1000")
    r.add_argument("--rows", type=int, default=5, help="rows traced first over a range (default 5)")
    r.add_argument("--tol", type=float, default=0.01, help="resolution of each boundary in k (default 0.01)")
    r.add_argument("--width", type=float, default=0.05,
                   help="insert rows until neighbouring boundaries differ by at most this in k (default 0.05)")
    r.add_argument("--max-rows", type=int, default=12, help="most rows in all (default 12)")
    r.add_argument("--budget", type=float, default=None, help="stop inserting rows after this many seconds")
    r.add_argument("--k-max", type=float, default=2.0, help="largest speed ratio searched (default 2)")
    r.add_argument("--no-dynamic-evader", action="store_true",
                   help="evader certificates from the kinematic game only (no position-velocity grid)")
    r.add_argument("--dynamic-cells", type=_cell_pair, default=None, metavar="HX,HV",
                   help="cell sides of the position-velocity grid (distance, distance/time; default 3.5 %% of "
                        "the layout diameter and 0.15 min(v_p, v_e))")
    r.add_argument("--out", default=None, help="write the trace (netCDF) and its certificates beside it")
    r.add_argument("--plot", default=None, help="write the win-region map (.png, .pdf or .svg)")
    w = sub.add_parser("sweep", help="run a study file (TOML) and write its results (netCDF)")
    w.add_argument("study", help="the study file")
    w.add_argument("--scheduler", default=None, help="address of an existing dask.distributed scheduler")
    w.add_argument("--workers", type=int, default=None, help="local processes (default: the machine's cores)")
    w.add_argument("--resume", action="store_true", help="continue an interrupted sweep from its journal")
    w.add_argument("--overwrite", action="store_true", help="discard an earlier sweep's journal")
    w.add_argument("--quiet", action="store_true", help="no progress bar")
    f = sub.add_parser("plot", help="win-region maps or k*(a) curves from a results file")
    f.add_argument("results", help="a results file written by 'kpdyn sweep'")
    f.add_argument("--out", required=True, help="output figure (.png, .pdf or .svg)")
    f.add_argument("--kind", choices=["regions", "curves"], default="regions")
    return p


def _study_command(args) -> int:
    from pathlib import Path

    from . import study

    if args.command == "sweep":
        if args.resume and args.overwrite:
            raise InvalidInputError("--resume and --overwrite exclude each other")
        spec = study.load(args.study)
        start = time.perf_counter()
        ds = study.run(spec, args.scheduler, workers=args.workers, resume=args.resume, overwrite=args.overwrite,
                       progress=not args.quiet)
        if spec.boundaries is not None:
            print(f"{spec.name}: {ds.sizes['layout'] * ds.sizes['pursuers']} boundary traces, "
                  f"{int(ds['probes'].sum())} probes -> {spec.output} ({time.perf_counter() - start:.1f} s)")
            return 0
        done = int((ds["outcome"] >= 0).sum())
        print(f"{spec.name}: {done} verdict cells, {int(ds['k_high'].notnull().sum())} brackets -> {spec.output} "
              f"({time.perf_counter() - start:.1f} s)")
        return 0
    out = Path(args.out)
    if out.suffix.lower() not in (".png", ".pdf", ".svg"):
        raise InvalidInputError(f"--out must end in .png, .pdf or .svg, got {args.out!r}")
    from .plotting import plot_speed_curves, plot_win_regions

    ds = study.open_results(args.results)
    if ds.attrs.get("mode") == "boundaries":
        if args.kind != "regions":
            raise InvalidInputError(f"--kind curves needs a grid study; {args.results} holds boundary traces "
                                    "(plot them with --kind regions)")
        from .plotting import plot_boundary_study

        fig = plot_boundary_study(ds)
    else:
        fig = (plot_win_regions if args.kind == "regions" else plot_speed_curves)(ds)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=130)
    print(f"{args.kind}: {out}")
    return 0


def _check_command(args) -> int:
    from .persistence import read
    from .recheck import recheck

    doc = read(args.file)
    g = doc.game
    print(f"{doc.source}: {doc.kind}" + (f", outcome {doc.value.outcome}" if doc.kind == "solution" else "")
          + f"; layout {g.layout.name or '(points)'}, {g.pursuers} pursuer(s), speed ratio k = {g.speed_ratio:.6g}, "
          f"capture radius {g.capture_radius:g}"
          + (f", max acceleration {doc.limits.max_acceleration:g}" if doc.limits is not None else ""))
    report = recheck(doc)
    for line in report.lines():
        print(line)
    print("verified" if report.ok else "NOT verified")
    return 0 if report.ok else 1


def _limits(args):
    if getattr(args, "max_acceleration", None) is None:
        return None
    from .dynamic.limits import Limits

    return Limits(args.max_acceleration, getattr(args, "max_jerk", None))


def _acceleration_range(text: str) -> list[float]:
    """`A:B` (a range) or a comma-separated list."""
    if ":" not in text:
        return _accelerations(text)
    parts = text.split(":")
    try:
        values = [float(x) for x in parts]
    except ValueError:
        values = []
    if len(values) != 2:
        raise InvalidInputError(f"--accelerations must be a range A:B or comma-separated numbers, got {text!r}")
    return values


def _regions_command(args, layout) -> int:
    from pathlib import Path

    from .regions import RegionsProblem, trace_regions
    from .regions.dataset import save

    for flag, value in (("--out", args.out), ("--plot", args.plot)):
        suffixes = (".nc",) if flag == "--out" else (".png", ".pdf", ".svg")
        if value is not None and Path(value).suffix.lower() not in suffixes:
            raise InvalidInputError(f"{flag} must end in {' or '.join(suffixes)}, got {value!r}")
    problem = RegionsProblem(layout, args.pursuers, args.capture_radius, args.evader_speed, not args.no_wait,
                             args.method, args.evader, args.cell_size, not args.no_dynamic_evader, args.tol,
                             args.k_max, args.dynamic_cells)
    start = time.perf_counter()

    def report(probe):
        print(f"  a = {probe.acceleration:g}, k = {probe.k:.4f}: {probe.side} "
              f"{'certified' if probe.won else 'not certified'} ({probe.seconds:.1f} s)", file=sys.stderr, flush=True)

    regions = trace_regions(problem, _acceleration_range(args.accelerations), rows=args.rows, width=args.width,
                            max_rows=args.max_rows, budget=args.budget, progress=report)
    print(regions.table())
    print(f"stopped: {regions.stopped}; {len(regions.probes)} probes, time: {time.perf_counter() - start:.2f} s")
    if args.out is not None:
        print(f"saved: {save(regions, args.out)}")
    if args.plot is not None:
        from .plotting.regions_map import plot_region_map

        out = Path(args.plot)
        out.parent.mkdir(parents=True, exist_ok=True)
        plot_region_map(regions).savefig(out, dpi=130)
        print(f"map: {out}")
    return 0


def _accelerations(text: str) -> list[float]:
    try:
        return [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise InvalidInputError(f"--accelerations must be comma-separated numbers, got {text!r}") from None


# the API names fields (`pursuer_speed`); where the CLI is the caller, the message names the flag
_FLAGS = {"layout": "--layout", "pursuers": "--pursuers", "pursuer_speed": "--speed", "evader_speed": "--evader-speed",
          "capture_radius": "--capture-radius", "max_acceleration": "--max-acceleration",
          "max_jerk": "--max-jerk", "tol": "--tol", "scan": "--scan", "h": "--cell-size", "creep": "--creep",
          "position_error": "--position-error", "reaction_delay": "--reaction-delay",
          "dynamic_cells": "--dynamic-cells",
          "width": "--width", "rows": "--rows", "max_rows": "--max-rows", "budget": "--budget", "k_max": "--k-max",
          "workers": "--workers", "symmetric": "--full-synthesis", "projected": "--projected-targets"}


def _cell_pair(text: str) -> tuple[float, float]:
    """`--dynamic-cells HX,HV` as two floats (checked for sign by the API)."""
    parts = text.split(",")
    try:
        if len(parts) != 2:
            raise ValueError
        return float(parts[0]), float(parts[1])
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be two numbers HX,HV, got {text!r}") from None


def _dynamic_options(args) -> dict:
    """The dynamic-only flags that were given (the API refuses them without --max-acceleration)."""
    names = ("creep", "position_error", "reaction_delay", "dynamic_cells")
    return {name: getattr(args, name) for name in names if getattr(args, name, None) is not None}


def _kinematic_options(args) -> dict:
    """The kinematic-only flags that were given (the API refuses them with --max-acceleration)."""
    options = {"symmetric": False} if getattr(args, "full_synthesis", False) else {}
    if getattr(args, "projected_targets", False):
        options["projected"] = True
    return options


def _message(command: str, exc: Exception) -> str:
    if command in ("sweep", "plot", "check"):  # a file names its own fields
        return str(exc)
    flags = {**_FLAGS, "tol": "--slack"} if command == "verify" else _FLAGS
    match = re.match(r"(\w+)\b", str(exc))
    if isinstance(exc, InvalidInputError) and match and match.group(1) in flags:
        return flags[match.group(1)] + str(exc)[match.end():]
    return str(exc)


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    try:
        if args.command in ("sweep", "plot"):
            return _study_command(args)
        if args.command == "check":
            return _check_command(args)
        layout = parse_layout(args.layout)
        limits = _limits(args)
        if args.command == "solve":
            from .verdicts import solve

            game = Game(layout, args.pursuers, args.speed, args.evader_speed, args.capture_radius, not args.no_wait)
            sol = solve(game, limits=limits, method=args.method, evader=args.evader, h=args.cell_size, progress=True,
                        **_dynamic_options(args), **_kinematic_options(args))
            print(sol.summary())
            if args.save is not None:
                from .persistence import save

                print(f"saved: {save(sol, args.save)}")
            return 0
        if args.command == "verify":
            from .dynamic.verify import verify
            from .kinematic.solve import solve

            game = Game(layout, args.pursuers, args.speed, args.evader_speed, args.capture_radius)
            sol = solve(game, method=args.method, tol=args.slack)
            print(sol.summary())
            if sol.strategy is None or not sol.check.ok:
                print("nothing to verify: the kinematic game has no checked strategy")
                return 1
            report = verify(game, limits, sol.strategy)
            print(report.table())
            print(f"holds: {sum(h.ok for h in report.holds)} of {len(report.holds)} pass")
            print("every edge and hold passes" if report.ok else f"first failure: {report.first_failure}")
            return 0 if report.ok else 1
        Game(layout, args.pursuers, 1.0, args.evader_speed, args.capture_radius)  # validate early
        if args.command == "regions":
            return _regions_command(args, layout)
        start = time.perf_counter()
        options = dict(tol=args.tol, evader_speed=args.evader_speed, capture_radius=args.capture_radius,
                       method=args.method, evader=args.evader, h=args.cell_size, evader_waits=not args.no_wait)
        if args.command == "curve":
            from .dynamic.curve import critical_speed_curve

            def report(a, b):
                print(f"  a = {a:g}: [{b.low:.6f}, {b.high:.6f}]", file=sys.stderr, flush=True)

            curve = critical_speed_curve(layout, args.pursuers, _accelerations(args.accelerations),
                                         progress=report, **options)
            print(curve.table())
            print(f"time: {time.perf_counter() - start:.2f} s")
            return 0
        from .verdicts import critical_speed

        b = critical_speed(layout, args.pursuers, limits=limits, progress=True, scan=args.scan,
                           workers=args.workers, **options, **_dynamic_options(args), **_kinematic_options(args))
        print(f"critical speed ratio k* in [{b.low:.6f}, {b.high:.6f}]")
        print(b.message)
        print(f"time: {time.perf_counter() - start:.2f} s, {len(b.probes)} solves")
        return 0
    except KpdynError as exc:
        print(f"kpdyn: error: {_message(args.command, exc)}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
