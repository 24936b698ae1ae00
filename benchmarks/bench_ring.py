"""Ring certificate benchmarks: median wall times of the solver and its checker, printed.

    python benchmarks/bench_ring.py [--repeat 3] [--layout regular:4]

Rows: one pursuer, r = 0.05, `ring_certificate(game, Limits(a))` with the defaults (radii and
leads tried in turn until one closes), then `check_ring_certificate`; the last row fails (every
radius is tried and refused). Printed per row: the verdict, the radius and lead that closed, the
cells, and the median times. Cost grows with the cells, which are octree leaves refined where a
lane's tests are tight (the angle and both velocity axes halved together), times `samples` time
intervals per lane; it does not depend on `k` through a grid, unlike the dynamic grid, whose
position box grows by `v T_max`.

Measured (`--repeat 3`, medians, the other core idle), with outgoing cells and the ramp bound:
a = 0.5, k = 0.9: 0.11 s, 4,592 cells (312 outgoing), check 0.04 s; a = 1, k = 0.9: 0.22 s,
8,360 cells (320), check 0.12 s; a = 2, k = 0.88: 0.33 s, 7,136 cells (560), check 0.17 s;
a = 5, k = 0.64: 1.25 s, 11,760 cells (328), check 0.53 s; a = 5, k = 0.7 (no certificate):
1.16 s. Before either (session 21, rows k = 0.84, 0.79 and 0.62 at a = 1, 2 and 5, the most it
proved then): 0.37, 0.41 and 0.93 s (failing); before the interception test was compiled: 3.4,
4.0 and 8.0 s.
"""

import argparse

import kpdyn
from _timing import timed
from kpdyn.dynamic import Limits
from kpdyn.dynamic.ring import OUTGOING, ring_certificate
from kpdyn.dynamic.ring_check import check_ring_certificate

R = 0.05
ROWS = [(0.5, 0.9), (1.0, 0.9), (2.0, 0.88), (5.0, 0.64), (5.0, 0.7)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--layout", default="regular:4")
    args = parser.parse_args()
    layout = kpdyn.regular_polygon(int(args.layout.split(":")[1]))
    print(f"{'a':>5} {'k':>6} {'verdict':>9} {'rho':>7} {'lead':>7} {'cells':>8} {'outgoing':>8} "
          f"{'solve s':>8} {'check s':>8}")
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
