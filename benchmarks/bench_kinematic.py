"""Kinematic solver benchmarks: median wall times over several runs, printed as a table.

    python benchmarks/bench_kinematic.py [--repeat 3] [--quick] [--scaling] [--many]

`--quick` skips the critical-speed rows; `--scaling` adds solves at 1.1 x the corollary speed for
n = 5..9 anchors and m = 1..3 pursuers, to show how the cost grows; `--many` adds single probes
just above the certified highs of (7, 3), (9, 4) and (11, 5), where the synthesis grows the most
nodes (the (11, 5) probe takes minutes, so it runs once).
"""

import argparse

import kpdyn
from _timing import timed
from kpdyn.kinematic.bounds import corollary_evader_bound




def solve_row(n, m, k, repeat):
    t, sol = timed(lambda: kpdyn.solve(kpdyn.Game(kpdyn.regular_polygon(n), m, k)), repeat)
    st = sol.stats
    return (f"solve n={n} m={m} k={k:.4g}", t, sol.outcome,
            f"{st.get('formations', 0)} formations, {st.get('synthesis nodes', 0)} nodes, "
            f"{st.get('line searches', 0)} line searches, {st.get('rounds', 0)} rounds")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="skip the critical-speed rows")
    ap.add_argument("--scaling", action="store_true", help="add solves for n = 5..9, m = 1..3")
    ap.add_argument("--many", action="store_true", help="add probes near the highs of (7, 3), (9, 4), (11, 5)")
    args = ap.parse_args()
    rows = [solve_row(n, m, k, args.repeat) for n, m, k in
            [(5, 2, 0.35), (5, 1, 0.815), (7, 1, 0.905), (5, 4, 0.05), (7, 3, 0.35)]]
    if args.scaling:
        rows += [solve_row(n, m, 1.1 * corollary_evader_bound(n, m), args.repeat)
                 for m in (1, 2, 3) for n in range(5, 10) if m < n]
    if args.many:
        rows += [solve_row(n, m, k, args.repeat if n < 11 else 1)
                 for n, m, k in [(7, 3, 0.2600), (9, 4, 0.2424), (11, 5, 0.2196)]]
    if not args.quick:
        for n, m in [(5, 1), (5, 2), (7, 3)]:
            t, b = timed(lambda: kpdyn.critical_speed(kpdyn.regular_polygon(n), m, tol=1e-3), 1)
            rows.append((f"critical_speed n={n} m={m}", t, f"[{b.low:.4f}, {b.high:.4f}]", f"{len(b.probes)} solves"))
    print(f"{'case':32s} {'median s':>9s}  {'result':22s} notes")
    for name, t, res, note in rows:
        print(f"{name:32s} {t:9.3f}  {res:22s} {note}")


if __name__ == "__main__":
    main()
