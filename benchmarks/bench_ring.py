"""Ring certificate benchmarks: median wall times of the solver and its checker, printed.

    python benchmarks/bench_ring.py [--repeat 3] [--layout regular:4]

Rows: one pursuer, r = 0.05, `ring_certificate(game, Limits(a))` with the defaults (radii and
leads tried in turn until one closes), then `check_ring_certificate`; the last row fails (every
radius is tried and refused). Printed per row: the verdict, the radius and lead that closed, the
cells, and the median times. Cost grows with the cells, which are octree leaves refined where a
lane's tests are tight (the angle and both velocity axes halved together), times `samples` time
intervals per lane; it does not depend on `k` through a grid, unlike the dynamic grid, whose
position box grows by `v T_max`.

Measured (`--repeat 3`, medians, the other core idle): a = 0.5, k = 0.9: 0.10 s, 5,040 cells
(328 outgoing), check 0.07 s; a = 1, k = 0.87: 0.09 s, 6,656 cells (552), check 0.06 s; a = 2,
k = 0.8: 0.11 s, 10,184 cells (984), check 0.09 s; a = 5, k = 0.62 (no certificate): 0.49 s.
Before outgoing cells (session 21, rows k = 0.84 and 0.79 at a = 1 and 2, where 0.87 and 0.8 had
no certificate): 0.13, 0.37, 0.41 and 0.93 s; before the interception test was compiled: 1.2,
3.4, 4.0 and 8.0 s.
"""

import argparse

import kpdyn
from _timing import timed
from kpdyn.dynamic import Limits
from kpdyn.dynamic.ring import OUTGOING, ring_certificate
from kpdyn.dynamic.ring_check import check_ring_certificate

R = 0.05
ROWS = [(0.5, 0.9), (1.0, 0.87), (2.0, 0.8), (5.0, 0.62)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--layout", default="regular:4")
    args = parser.parse_args()
    layout = kpdyn.regular_polygon(int(args.layout.split(":")[1]))
    print(f"{'a':>5} {'k':>6} {'verdict':>9} {'rho':>7} {'lead':>7} {'cells':>8} {'outgoing':>8} {'solve s':>8} {'check s':>8}")
    for a, k in ROWS:
        game = kpdyn.Game(layout, 1, k, capture_radius=R)
        solve_s, result = timed(lambda: ring_certificate(game, Limits(a)), args.repeat)
        if result.success:
            cert = result.certificate
            check_s, report = timed(lambda: check_ring_certificate(game, Limits(a), cert), args.repeat)
            assert report.ok, report.violations
            print(f"{a:5g} {k:6g} {'evader':>9} {cert.radii[cert.anchors[0]]:7.4f} {cert.lead:7.4f} "
                  f"{len(cert.cells):8,} {int((cert.targets == OUTGOING).sum()):8,} {solve_s:8.2f} {check_s:8.3f}")
        else:
            print(f"{a:5g} {k:6g} {'none':>9} {'-':>7} {'-':>7} {'-':>8} {'-':>8} {solve_s:8.2f} {'-':>8}")


if __name__ == "__main__":
    main()
