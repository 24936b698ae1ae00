"""The formation catalogue and the transition rows past five pursuers: medians, printed as a table.

    python benchmarks/bench_formations.py [--repeat 3] [--cases 9:4,11:5,12:6,13:6]

Catalogue rows: `formation_catalog` of a regular polygon just above its corollary speed, with the
layout's symmetries (one search per orbit of lane sets) and without (every lane set searched; that
column runs once, it takes minutes at n = 12). Row rows: transition distances from one
configuration to 200 formations (`bottleneck_values`), by the subset programme and by the exact
assignment per target that it replaced (threshold and matching, scipy).
"""

import argparse

import numpy as np

import kpdyn
from _timing import timed
from kpdyn.kinematic import catalog
from kpdyn.kinematic.bounds import corollary_evader_bound
from kpdyn.kinematic.transitions import bottleneck_assignment, bottleneck_values, distance_matrix


def catalogue_row(n, m, repeat):
    game = kpdyn.Game(kpdyn.regular_polygon(n), m, 1.2 * corollary_evader_bound(n, m))
    fast, found = timed(lambda: catalog.formation_catalog(game), repeat)
    saved = catalog.layout_symmetries
    catalog.layout_symmetries = lambda layout: []
    try:
        slow, again = timed(lambda: catalog.formation_catalog(game), 1)
    finally:
        catalog.layout_symmetries = saved
    assert [f.label for f in found] == [f.label for f in again]
    return f"catalogue n={n} m={m} k={game.speed_ratio:.4f}", fast, slow, f"{len(found)} formations"


def row_row(m, repeat):
    rng = np.random.default_rng(m)
    x, targets = rng.uniform(-1, 1, (m, 2)), rng.uniform(-1, 1, (200, m, 2))
    fast, values = timed(lambda: bottleneck_values(x, targets), repeat, inner=10)
    slow, expected = timed(lambda: [bottleneck_assignment(distance_matrix(x, t))[1] for t in targets], repeat)
    assert np.array_equal(values, expected)
    return f"row m={m} (200 targets)", fast, slow, "bit-equal values"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--cases", default="9:4,11:5,12:6,13:6")
    args = ap.parse_args()
    cases = [tuple(int(v) for v in c.split(":")) for c in args.cases.split(",")]
    rows = [row_row(m, args.repeat) for m in (6, 8, 10)]
    rows += [catalogue_row(n, m, args.repeat) for n, m in cases]
    print("seconds (medians); catalogue rows: with symmetries | every lane set searched;"
          " row rows: subset programme | a matching per target")
    print(f"{'case':<36} {'new':>10} {'old':>10}  note")
    for name, fast, slow, note in rows:
        print(f"{name:<36} {fast:10.4f} {slow:10.4f}  {note}", flush=True)


if __name__ == "__main__":
    main()
