"""Jerk-limited verdicts: the dynamic critical speed over a ladder of jerk bounds (issue 10).

    python benchmarks/bench_jerk.py [--acceleration 5] [--tol 0.005]

Square, one pursuer, r = 0.05. The high of each row is never below the jerk-free one (a jerk bound
only weakens the pursuers) and tends to it as the jerk bound grows.
"""

import argparse
import time

import kpdyn
from kpdyn.dynamic import Limits


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--acceleration", type=float, default=5.0)
    ap.add_argument("--tol", type=float, default=0.005)
    args = ap.parse_args()
    a, lay = args.acceleration, kpdyn.regular_polygon(4)
    print(f"square m=1 r=0.05 a={a:g}, tol {args.tol}")
    print(f"{'jerk / a':>10} {'low':>8} {'high':>8} {'seconds':>8}")
    for ratio in (3, 10, 30, 100, 1000, None):
        t = time.perf_counter()
        lim = Limits(a, None if ratio is None else ratio * a)
        b = kpdyn.critical_speed(lay, 1, limits=lim, capture_radius=0.05, tol=args.tol, evader="angular")
        print(f"{'none' if ratio is None else ratio:>10} {b.low:8.4f} {b.high:8.4f} {time.perf_counter() - t:8.1f}",
              flush=True)


if __name__ == "__main__":
    main()
