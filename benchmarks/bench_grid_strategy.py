"""The one-pursuer grid strategy: cost against the cell side, printed as a table (medians).

    python benchmarks/bench_grid_strategy.py [--repeat 3]

Rows: random layout seed 101 (six anchors, two inside the hull) at k = 0.62 and 0.60, the regular
pentagon at k = 0.815; cell sides 0.8, 0.4 (the default) and 0.2 % of the diameter. The grid has
about (1.2 / h)^2 points per anchor, and each round is a distance transform and a breadth-first
growth per anchor, so the cost grows as n / h^2 per round.
"""

import argparse

import kpdyn
from _timing import timed
from bench_random_layouts import random_layout
from kpdyn.kinematic.checker import check_strategy
from kpdyn.kinematic.grid_strategy import grid_strategy


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    cases = [("seed 101", random_layout(101, 6), 0.62), ("seed 101", random_layout(101, 6), 0.60),
             ("pentagon", kpdyn.regular_polygon(5), 0.815)]
    grid_strategy(kpdyn.Game(kpdyn.regular_polygon(4), 1, 0.8))  # compile the kernel first
    print(f"{'layout':10s} {'k':>5s} {'h/diam':>7s} {'points':>8s} {'rounds':>6s} {'nodes':>6s} {'hub':>5s} "
          f"{'grid s':>7s} {'check s':>7s}")
    for name, layout, k in cases:
        game = kpdyn.Game(layout, 1, k)
        for rel in (0.008, 0.004, 0.002):
            t, res = timed(lambda: grid_strategy(game, h=rel * layout.scale), args.repeat)
            tc, ok = (timed(lambda: check_strategy(game, res.strategy).ok, args.repeat) if res.success else (0.0, None))
            st = res.stats
            print(f"{name:10s} {k:5.3f} {rel:7.3f} {st['grid points']:8d} {st['rounds']:6d} {st.get('nodes', 0):6d} "
                  f"{str(bool(res.success and ok)):>5s} {t:7.3f} {tc:7.3f}")


if __name__ == "__main__":
    main()
