"""Position-velocity (dynamic) grid safe-set benchmarks: median wall times and peak memory, printed.

    python benchmarks/bench_dynamic_grid.py [--repeat 1] [--quick]

Rows: the square, one pursuer, r = 0.05, `dynamic_safe_set` then `check_dynamic_safe_set`:

- a = 1, k = 0.6 at the default cells (hx = 0.07, hv = 0.09);
- a = 1, k = 0.7 at hx = 0.035, hv = 0.08, the cells that certify it (the default cells do not);
- a = 0.5, k = 1.0 at hx = 0.025, hv = 0.1 (about 15 minutes; skipped by `--quick`).

Each row prints the states (positions x velocities per anchor), sweeps, the solve's phases, the
check's time, and the process's peak RSS after the row (VmHWM; rows run in order, so it is the
peak so far). Cost grows as position cells x velocity cells x the velocity pairs a pass joins,
`(a T / hv)^2`; the position box grows by `v T_max`, so it grows with k too.

Measured with `--quick` (the slow suite and another grid on the second core): a = 1, k = 0.6:
solve 10 s, check 4.6 s, 0.74 M states, 250 MiB; a = 1, k = 0.7 at (0.035, 0.08): solve 132 s,
check 76 s, 5.6 M states, 618 MiB.
"""

import argparse
import math
import time

import kpdyn
from _timing import timed
from kpdyn.dynamic import Limits
from kpdyn.dynamic.evader import default_cells
from kpdyn.dynamic.safeset import dynamic_grids, dynamic_safe_set
from kpdyn.dynamic.safeset_check import check_dynamic_safe_set

R = 0.05
ROWS = [("a=1   k=0.6 default cells", 1.0, 0.6, None),
        ("a=1   k=0.7 hx=0.035 hv=0.08", 1.0, 0.7, (0.035, 0.08)),
        ("a=0.5 k=1.0 hx=0.025 hv=0.1", 0.5, 1.0, (0.025, 0.1))]
LONG = {"a=0.5 k=1.0 hx=0.025 hv=0.1"}


def peak_rss_mib() -> float:
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 2**10
    return math.nan


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--quick", action="store_true", help="skip the 15-minute row")
    args = ap.parse_args()
    print(f"kpdyn dynamic grid benchmarks: square, m = 1, r = {R}, median of {args.repeat} run(s)\n")
    print(f"{'case':30s} {'solve s':>8s} {'check s':>8s} {'states':>12s} {'sweeps':>6s} {'peak MiB':>9s}  result")
    for label, a, k, cells in ROWS:
        if args.quick and label in LONG:
            continue
        game = kpdyn.Game(kpdyn.regular_polygon(4), 1, k, capture_radius=R)
        hx, hv = cells or default_cells(game)
        positions, velocities, valid = dynamic_grids(game, hx, hv)
        t_solve, res = timed(lambda: dynamic_safe_set(game, Limits(a), hx=hx, hv=hv), args.repeat)
        t_check, ok = math.nan, None
        if res.success:
            t0 = time.perf_counter()
            ok = check_dynamic_safe_set(game, Limits(a), res.certificate).ok
            t_check = time.perf_counter() - t0
        states = positions.cells * int(valid.sum())
        phases = ", ".join(f"{name} {res.timings.get(name, 0):.0f} s" for name in ("geometry", "reach", "closure"))
        result = ("verified" if ok else "check FAILED") if res.success else "no certificate"
        print(f"{label:30s} {t_solve:8.1f} {t_check:8.1f} {states:12,d} {res.iterations:6d} {peak_rss_mib():9.0f}  "
              f"{result} ({phases})")


if __name__ == "__main__":
    main()
