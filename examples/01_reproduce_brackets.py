"""Critical-speed brackets for the cases of the paper, beside its numbers and the corollary.

    python examples/01_reproduce_brackets.py [--tol 1e-3] [--method general|paper] [--quick]

`--quick`: two small cases (3:1, 4:3) at tol 0.01, seconds instead of minutes.
"""

import argparse
import time

import kpdyn
from kpdyn.kinematic.bounds import PAPER_LEMMA_SPEEDS, corollary_evader_bound

CASES = [(5, 2), (6, 2), (6, 3), (7, 2), (7, 3), (8, 3)]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tol", type=float, default=1e-3)
    ap.add_argument("--method", default="general")
    ap.add_argument("--cases", default=",".join(f"{n}:{m}" for n, m in CASES))
    ap.add_argument("--quick", action="store_true",
                    help="two small cases (3:1, 4:3) at tol 0.01 instead of --cases and --tol: seconds")
    args = ap.parse_args(argv)
    if args.quick:
        args.cases, args.tol = "3:1,4:3", 0.01
    print(f"{'n':>3} {'m':>3} {'corollary':>10} {'low':>8} {'high':>8} {'paper':>7} {'solves':>6} {'s':>7}")
    for item in args.cases.split(","):
        n, m = (int(v) for v in item.split(":"))
        t = time.perf_counter()
        b = kpdyn.critical_speed(kpdyn.regular_polygon(n), m, tol=args.tol, method=args.method)
        paper = PAPER_LEMMA_SPEEDS.get((n, m), float("nan"))
        print(f"{n:3d} {m:3d} {corollary_evader_bound(n, m):10.4f} {b.low:8.4f} {b.high:8.4f} {paper:7.3f} "
              f"{len(b.probes):6d} {time.perf_counter() - t:7.1f}", flush=True)


if __name__ == "__main__":
    main()
