"""Dynamic layer benchmarks: median wall times over several runs, printed as a table.

    python benchmarks/bench_dynamic.py [--repeat 5] [--quick]

`--quick` skips the dynamic critical-speed row (about half a minute).
"""

import argparse

import numpy as np

import kpdyn
from _timing import timed
from kpdyn.dynamic import (Limits, check_strategy, critical_speed, plan_transition, rest_to_rest_time, transition_time,
                           verify)




def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    rows = []
    lim = Limits(3.0)
    d = np.random.default_rng(0).uniform(0.0, 3.0, 1_000_000)
    t, _ = timed(lambda: rest_to_rest_time(d, 0.5, lim), args.repeat)
    rows.append(("rest_to_rest_time, 1e6 distances", t, "closed form"))
    game = kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.5)
    x0, x1 = np.array([[0.0, 0.0], [0.5, 0.2]]), np.array([[1.0, 0.3], [-0.4, 0.1]])
    t, _ = timed(lambda: transition_time(x0, x1, game, lim), args.repeat, inner=1000)
    rows.append(("transition_time m=2 (ruckig, rest)", t, "Euclidean straight line"))
    w = np.array([[0.3, 0.1], [-0.2, 0.2]])
    t, _ = timed(lambda: transition_time(x0, x1, game, lim, start_velocities=w), args.repeat, inner=1000)
    rows.append(("transition_time m=2 (ruckig, moving)", t, "inner box model"))
    t, _ = timed(lambda: plan_transition(x0, x1, game, lim), args.repeat, inner=20)
    rows.append(("plan_transition m=2 (ruckig, 201 samples)", t, ""))
    try:
        from kpdyn.dynamic.collocation import plan_collocation

        plan_collocation(x0, x1, game, lim, intervals=40)  # first build
        t, tr = timed(lambda: plan_collocation(x0, x1, game, lim, intervals=40), args.repeat)
        rows.append(("collocation m=2 N=40, free time", t, f"success={tr.success}, after the first build"))
    except ImportError:
        rows.append(("collocation", float("nan"), "not available"))
    pent = kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.35, capture_radius=0.02)
    strategy = kpdyn.solve(pent, tol=1e-3).strategy
    t, rep = timed(lambda: verify(pent, Limits(10.0), strategy), args.repeat)
    rows.append((f"verify pentagon m=2 ({len(strategy.nodes)} nodes)", t, f"ok={rep.ok}"))
    for k in (0.5, 0.9):  # issue 10: under 10 s at a = 2, where dynamics matter
        game = kpdyn.Game(kpdyn.regular_polygon(5), 2, k, capture_radius=0.05)
        t, sol = timed(lambda: kpdyn.solve(game, limits=Limits(2.0)), 1 if args.quick else 3)
        rows.append((f"solve pentagon m=2 r=0.05 a=2 k={k}", t, f"{sol.outcome.value}, "
                     f"{sol.stats.get('synthesis nodes', 0)} synthesis nodes"))
    for k in (0.8, 1.0):  # the square's close-in walk: thin near the dead ring at 0.8, not at 1.0
        game = kpdyn.Game(kpdyn.regular_polygon(4), 1, k, capture_radius=0.05)
        t, sol = timed(lambda: kpdyn.solve(game, limits=Limits(5.0), evader="none"), 1 if args.quick else 3)
        t_check, rep = timed(lambda: check_strategy(sol.game, Limits(5.0), sol.strategy), args.repeat)
        rows.append((f"solve square m=1 r=0.05 a=5 k={k}", t, f"{sol.outcome.value}; checker {t_check:.3f} s, "
                     f"ok={rep.ok}"))
    if not args.quick:
        t, b = timed(lambda: critical_speed(kpdyn.regular_polygon(5), 2, Limits(100.0), capture_radius=0.02,
                                            tol=1e-3), 1)
        rows.append(("critical_speed pentagon m=2 a=100", t, f"[{b.low:.4f}, {b.high:.4f}], {len(b.probes)} solves"))
    print(f"{'case':44s} {'median':>12s}  notes")
    for name, t, note in rows:
        unit = f"{t * 1e6:9.1f} us" if t < 1e-3 else f"{t:9.4f} s "
        print(f"{name:44s} {unit:>12s}  {note}")


if __name__ == "__main__":
    main()
