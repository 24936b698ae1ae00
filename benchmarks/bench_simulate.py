"""Timings of simulated games: medians over repeats of games of up to 100 passes, two pursuers.

    python benchmarks/bench_simulate.py [--repeats 5] [--passes 100]

The pentagon strategy certified at k = 0.35 is played at k = 0.25 (below its speed, so the games
last): the greedy and adversarial evaders then play all 100 passes. Strategies are solved once,
outside the timings.
"""

import argparse
import statistics
import time

import kpdyn
from kpdyn.dynamic import Limits
from kpdyn.simulate import AdversarialEvader, GreedyEvader, RandomEvader, simulate


def scenarios():
    game = kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.35)
    kin = kpdyn.solve(game).strategy
    dgame = kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.35, capture_radius=0.05)
    limits = Limits(50.0)
    dyn = kpdyn.solve(dgame, limits=limits).strategy
    slow, dslow = game.with_speed(0.25), dgame.with_speed(0.25)
    return [("kinematic", "greedy", slow, kin, GreedyEvader, None),
            ("kinematic", "random", slow, kin, lambda: RandomEvader(seed=3), None),
            ("kinematic", "adversarial d3 s4", slow, kin, lambda: AdversarialEvader(3, 4), None),
            ("kinematic", "adversarial d2 s3", game, kin, lambda: AdversarialEvader(2, 3), None),
            ("dynamic a=50", "greedy", dslow, dyn, GreedyEvader, limits),
            ("dynamic a=50", "adversarial d2 s3", dslow, dyn, lambda: AdversarialEvader(2, 3), limits)]


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--passes", type=int, default=100)
    args = ap.parse_args(argv)
    print(f"{'motion':14} {'evader':18} {'k':>5} {'passes':>6} {'captured':>8} {'median s':>9} {'ms/pass':>8} {'plays':>7}")
    rows = []
    for motion, name, game, strategy, make, limits in scenarios():
        times = []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            tl = simulate(game, strategy, make(), start_anchor=0, limits=limits, max_passes=args.passes)
            times.append(time.perf_counter() - t0)
        med = statistics.median(times)
        plays = tl.evader_stats.get("plays searched", "")
        print(f"{motion:14} {name:18} {game.speed_ratio:5.2f} {tl.passes:6d} {str(tl.captured):>8} {med:9.4f} "
              f"{1000 * med / max(tl.passes, 1):8.2f} {str(plays):>7}", flush=True)
        rows.append((motion, name, tl.passes, tl.captured, med))
    return rows


if __name__ == "__main__":
    main()
