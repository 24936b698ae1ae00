"""Kinematic solver benchmarks: median wall times over several runs, printed as a table.

    python benchmarks/bench_kinematic.py [--repeat 3] [--quick] [--heptagon]
"""

import argparse
import statistics
import time

import kpdyn


def timed(fn, repeat):
    times, out = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times), out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="skip the critical-speed rows")
    ap.add_argument("--heptagon", action="store_true", help="add critical_speed for n=7, m=3 (long)")
    args = ap.parse_args()
    rows = []
    for n, m, k in [(5, 2, 0.35), (5, 1, 0.815), (7, 1, 0.905), (5, 4, 0.05), (7, 3, 0.35)]:
        t, sol = timed(lambda: kpdyn.solve(kpdyn.Game(kpdyn.regular_polygon(n), m, k)), args.repeat)
        rows.append((f"solve n={n} m={m} k={k}", t, sol.outcome, f"{sol.stats.get('line searches', 0)} line searches"))
    if not args.quick:
        for n, m in [(5, 1), (5, 2)] + ([(7, 3)] if args.heptagon else []):
            t, b = timed(lambda: kpdyn.critical_speed(kpdyn.regular_polygon(n), m, tol=1e-3), 1)
            rows.append((f"critical_speed n={n} m={m}", t, f"[{b.low:.4f}, {b.high:.4f}]", f"{len(b.probes)} solves"))
    print(f"{'case':32s} {'median s':>9s}  {'result':22s} notes")
    for name, t, res, note in rows:
        print(f"{name:32s} {t:9.3f}  {res:22s} {note}")


if __name__ == "__main__":
    main()
