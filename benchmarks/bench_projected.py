"""Projected synthesis targets (`solve(..., projected=True)`): median time of the sampling, printed.

    python benchmarks/bench_projected.py [--repeat 3] [--quick]

Rows: `projected_targets(game, [0])` on regular polygons just above the angular bound (one
anchor sampled, as the rotation-symmetric synthesis does), and every anchor of the pentagon with
two pursuers and r = 0.05. Printed per row: the targets found and the median seconds. The
numba kernels are compiled (or loaded from their cache) before the first timed call.

Cost: `SAMPLES` (1500) configurations x 30 bisection steps x the polygons of the blocking sets
and their vertices, per anchor sampled, plus building the blocking sets of every anchor (numpy
Sutherland-Hodgman clipping of 256-gons, about 2 s of the (9, 4) row). The polygons and covers
grow with the lanes per anchor and with m.

Measured (`--repeat 3`, medians, nothing else running): (7, 3) 3.3 s, (9, 4) 6.8 s, (11, 5)
10.1 s, (13, 6) 20.8 s (60, 60, 58, 60 targets); the pentagon, r = 0.05, every anchor, 25.6 s
(6 targets). Before the kernels (numpy `(points, edges, 2)` temporaries) (7, 3) and (9, 4) took
14.7 and 29.9 s, and the pentagon at anchor 0 alone 27.1 s against 7.2 s now (one run each, with
another run beside them); the targets are the same bit for bit.
"""

import argparse

import kpdyn
from _timing import timed
from kpdyn.kinematic.projected import projected_targets

ROWS = [(7, 3, 0.24, 0.0, [0]), (9, 4, 0.19, 0.0, [0]), (11, 5, 0.16, 0.0, [0]), (13, 6, 0.14, 0.0, [0]),
        (5, 2, 0.25, 0.05, None)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="the first two rows only")
    args = ap.parse_args()
    projected_targets(kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.32), [0])  # compile the kernels
    print(f"{'n':>3} {'m':>2} {'k':>6} {'r':>5} {'anchors':>8} {'targets':>8} {'seconds':>8}")
    for n, m, k, r, anchors in ROWS[:2] if args.quick else ROWS:
        game = kpdyn.Game(kpdyn.regular_polygon(n), m, k, capture_radius=r)
        seconds, found = timed(lambda: projected_targets(game, anchors), args.repeat)
        shown = "0" if anchors else "all"
        print(f"{n:3d} {m:2d} {k:6.3f} {r:5.2f} {shown:>8} {len(found):8d} {seconds:8.2f}", flush=True)


if __name__ == "__main__":
    main()
