"""The one-pursuer grid strategy: cost against the cell side, printed as a table (medians).

    python benchmarks/bench_grid_strategy.py [--repeat 3] [--pair | --dynamic]

Rows: random layout seed 101 (six anchors, two inside the hull) at k = 0.62 and 0.60, the regular
pentagon at k = 0.815; cell sides 0.8, 0.4 (the default) and 0.2 % of the diameter. The grid has
about (1.2 / h)^2 points per anchor, and each round is a distance transform and a breadth-first
growth per anchor, so the cost grows as n / h^2 per round.

`--pair`: the two-pursuer (mover, guard) attractor of `pair_grid_strategy` on seed 101 at
k = 0.30, 0.27 and 0.24, on guard lattices of 12, 20, 28 and 36 posts a side (and the anchors).
Per round it runs a distance transform per (anchor, post) that gained states and, per (anchor,
post) whose answers changed, `n - 1` minima over the occupied posts a guard reaches: with
`Q = lattice^2` posts at most `lattice^4 N` work a round (`N` mover points), and memory `n Q N`.

`--dynamic`: `search_grid_strategies` in the dynamic game (the attractors ranked in the inner
regions and rest-to-rest reaches of `DynamicModel`, the moving guard on its 12 and 20 lattices),
then the dynamic checker, on the pentagon with two pursuers and r = 0.05 at k = 0.27 and 0.236
against a = 10, 100 and 1000.
"""

import argparse
import dataclasses

import kpdyn
from _timing import timed
from bench_random_layouts import random_layout
from kpdyn.dynamic import Limits
from kpdyn.dynamic import check_strategy as dynamic_check
from kpdyn.dynamic.model import DynamicModel
from kpdyn.dynamic.solve import CREEP, creep_speed
from kpdyn.kinematic.checker import check_strategy
from kpdyn.kinematic.grid_strategy import grid_strategy, search_grid_strategies
from kpdyn.kinematic.pair_grid_strategy import guard_posts, pair_grid_strategy


def pair(repeat: int):
    layout = random_layout(101, 6)
    pair_grid_strategy(kpdyn.Game(layout, 2, 0.4), posts=guard_posts(kpdyn.Game(layout, 2, 0.4), 4))  # compile
    print(f"{'k':>5s} {'lattice':>7s} {'posts':>5s} {'rounds':>6s} {'nodes':>6s} {'hub':>5s} {'pair s':>7s} "
          f"{'check s':>7s}")
    for k in (0.30, 0.27, 0.24):
        game = kpdyn.Game(layout, 2, k)
        for lattice in (12, 20, 28, 36):
            t, res = timed(lambda: pair_grid_strategy(game, posts=guard_posts(game, lattice)), repeat)
            tc, ok = (timed(lambda: check_strategy(game, res.strategy).ok, repeat) if res.success else (0.0, None))
            st = res.stats
            print(f"{k:5.3f} {lattice:7d} {st['pair posts']:5d} {st['pair rounds']:6d} {st.get('pair nodes', 0):6d} "
                  f"{str(bool(res.success and ok)):>5s} {t:7.2f} {tc:7.3f}", flush=True)


def dynamic(repeat: int):
    print(f"{'k':>6s} {'a':>6s} {'found':>5s} {'nodes':>6s} {'checked':>7s} {'search s':>8s} {'check s':>7s}  won by")
    for k in (0.27, 0.236):
        game = kpdyn.Game(kpdyn.regular_polygon(5), 2, k, capture_radius=0.05)
        for a in (10.0, 100.0, 1000.0):
            plan = Limits(a)
            model = DynamicModel(game, plan, creep_speed(game, plan, CREEP))
            t, res = timed(lambda: search_grid_strategies(game, model=model, lattices=model.pair_lattices), repeat)
            played = dataclasses.replace(res.strategy, caps=model.caps) if res.success else None
            tc, ok = (timed(lambda: dynamic_check(game, plan, played).ok, repeat) if res.success else (0.0, None))
            nodes = len(res.strategy.nodes) if res.success else 0
            how = res.message.split(":")[0] if res.success else "-"
            print(f"{k:6.3f} {a:6g} {str(res.success):>5s} {nodes:6d} {str(ok):>7s} {t:8.2f} {tc:7.3f}  {how}",
                  flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--pair", action="store_true", help="the two-pursuer attractor with a moving guard instead")
    ap.add_argument("--dynamic", action="store_true", help="the grid strategies in the dynamic game instead")
    args = ap.parse_args()
    if args.pair:
        return pair(args.repeat)
    if args.dynamic:
        return dynamic(args.repeat)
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
