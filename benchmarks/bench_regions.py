"""Boundary tracing against the equivalent full grid, side by side in one run (issue 11).

    python benchmarks/bench_regions.py [--layout regular:3] [--pursuers 1] [--capture-radius 0.05]
                                       [--accelerations 2:100] [--rows 3] [--tol 0.02] [--k-min 0.3]

First `kpdyn.regions.trace_regions` traces both boundaries. Then every cell of the grid with the
same rows and speed ratios `k_min, k_min + tol, ..., k_max` is solved the way a study cell is
(`kpdyn.solve` for the pursuers, the kinematic evader certificate for the evader; the trace
is run without the position-velocity grid too, so both certify the same things). The table gives both times, the grid's boundaries read off its cells
(least pursuer win, largest evader win) beside the trace's, and the ratio of the times.
"""

import argparse
import math
import time

import numpy as np

import kpdyn
from kpdyn.dynamic import Limits
from kpdyn.layout import parse_layout
from kpdyn.outcome import Outcome
from kpdyn.regions import RegionsProblem, trace_regions


def grid_boundaries(problem, accelerations, speeds):
    """`(k_high, k_low, cells, seconds)` per acceleration from solving every cell.

    Each cell is solved for the pursuers as a study cell is (`kpdyn.solve`, no evader
    certificate). The evader side is the kinematic one: its certificate at `k` is computed once and
    counted for every row, which favours the grid (a study computes it per cell)."""
    t = time.perf_counter()
    evader = {}
    for k in speeds:
        sol = kpdyn.solve(problem.game(float(k)), evader=problem.evader, h=problem.h)
        evader[k] = sol.outcome == Outcome.EVADER
    shared = (time.perf_counter() - t) / len(accelerations)
    out = []
    for a in accelerations:
        t = time.perf_counter()
        high = math.inf
        for k in speeds:
            if evader[k]:
                continue
            limits = None if math.isinf(a) else Limits(float(a))
            if kpdyn.solve(problem.game(float(k)), limits=limits, evader="none").outcome == Outcome.PURSUERS:
                high = min(high, k)
        low = max([k for k in speeds if evader[k]], default=0.0)
        out.append((high, low, len(speeds), time.perf_counter() - t + shared))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--layout", default="regular:3")
    ap.add_argument("--pursuers", type=int, default=1)
    ap.add_argument("--capture-radius", type=float, default=0.05)
    ap.add_argument("--accelerations", default="2:100")
    ap.add_argument("--rows", type=int, default=3)
    ap.add_argument("--tol", type=float, default=0.02)
    ap.add_argument("--k-min", type=float, default=0.3)
    ap.add_argument("--k-max", type=float, default=2.0)
    args = ap.parse_args()
    lo, hi = (float(x) for x in args.accelerations.split(":"))
    problem = RegionsProblem(parse_layout(args.layout), args.pursuers, capture_radius=args.capture_radius,
                             tol=args.tol, k_max=args.k_max, dynamic_evader=False)
    t = time.perf_counter()
    trace = trace_regions(problem, (lo, hi), rows=args.rows)
    t_trace = time.perf_counter() - t
    speeds = np.round(np.arange(args.k_min, args.k_max + 1e-9, args.tol), 6)
    rows = [*trace.rows, trace.kinematic]
    grid = grid_boundaries(problem, [r.acceleration for r in rows], speeds)
    t_grid = sum(g[3] for g in grid)
    print(f"{args.layout} m={args.pursuers} r={args.capture_radius:g}, tol {args.tol:g}, speeds {speeds[0]:g}.."
          f"{speeds[-1]:g} ({len(speeds)})")
    print(f"{'a':>10} {'trace low':>10} {'grid low':>9} {'trace high':>11} {'grid high':>10} {'grid s':>8}")
    for r, (gh, gl, _, s) in zip(rows, grid):
        a = "kinematic" if math.isinf(r.acceleration) else f"{r.acceleration:.4g}"
        print(f"{a:>10} {r.low:10.4f} {gl:9.4f} {r.high:11.4f} {gh:10.4f} {s:8.1f}")
    print(f"trace: {t_trace:.1f} s, {len(trace.probes)} probes + the kinematic bracket; full grid: {t_grid:.1f} s, "
          f"{len(speeds) * len(rows)} cells; ratio {t_trace / t_grid:.3f}")


if __name__ == "__main__":
    main()
