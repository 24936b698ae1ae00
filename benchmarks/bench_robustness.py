"""Robust dynamic verdicts: the critical speed as a function of position error and reaction delay.

    python benchmarks/bench_robustness.py [--acceleration 5] [--tol 0.01]

Pentagon, two pursuers, r = 0.05 (issue 10). The position error is quoted in units of the layout
diameter, the reaction delay in units of the shortest pass time; each row is one dynamic
`critical_speed` (wall time in the last column) and the tolerances its high strategy achieves.
"""

import argparse
import time

import kpdyn
from kpdyn.dynamic import Limits, achieved_tolerances


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--acceleration", type=float, default=5.0)
    ap.add_argument("--tol", type=float, default=0.01)
    args = ap.parse_args()
    lay, r, lim = kpdyn.regular_polygon(5), 0.05, Limits(args.acceleration)
    t_min = lay.shortest_lane
    print(f"pentagon m=2 r={r} a={args.acceleration:g} (a L/ve^2 = {args.acceleration * t_min:.3g}), tol {args.tol}")
    print(f"{'eps/diam':>9} {'delay/T':>8} {'low':>8} {'high':>8} {'achieved eps/diam':>18} "
          f"{'achieved delay/T':>17} {'seconds':>8}")
    for eps in (0.0, 1e-3, 1e-2):
        for delay in (0.0, 0.05):
            t = time.perf_counter()
            b = kpdyn.critical_speed(lay, 2, limits=lim, capture_radius=r, tol=args.tol, evader="angular",
                                     position_error=eps * lay.scale, reaction_delay=delay * t_min)
            seconds = time.perf_counter() - t
            got = "" if b.high_solution is None else achieved_tolerances(b.high_solution.game, lim,
                                                                         b.high_solution.strategy)
            ach = (f"{got.position_error / lay.scale:18.4g} {got.reaction_delay / t_min:17.4g}" if got
                   else f"{'':18} {'':17}")
            print(f"{eps:9.0e} {delay:8.2f} {b.low:8.4f} {b.high:8.4f} {ach} {seconds:8.1f}", flush=True)


if __name__ == "__main__":
    main()
