"""Certified strategies played against random, greedy and adversarial evaders.

    python examples/05_adversarial_play.py [--depth 3] [--samples 4] [--max-passes 100] [--quick]

Each row: a strategy certified at `certified k`, played in a game with pursuer speed `k`. Played
at its own speed it captures every evader; played below it (the pentagon strategy certified at
0.35 in a game at 0.25, under the corollary's bound 0.309) the adversary finds an escape. `--quick`: the square only, adversary
depth 2 with 2 departure samples.
"""

import argparse

import kpdyn
from kpdyn.dynamic import Limits
from kpdyn.simulate import AdversarialEvader, GreedyEvader, RandomEvader, simulate

# (label, layout, pursuers, certified k, played k, capture radius, max acceleration or None)
CASES = [("pentagon", 5, 2, 0.35, 0.35, 0.0, None),
         ("square", 4, 1, 0.75, 0.75, 0.0, None),
         ("pentagon (slow)", 5, 2, 0.35, 0.25, 0.0, None),
         ("pentagon a=50", 5, 2, 0.35, 0.35, 0.05, 50.0)]


def evaders(depth, samples):
    return [("random", RandomEvader(seed=1)), ("greedy", GreedyEvader()), ("adversarial", AdversarialEvader(depth, samples))]


def play(label, n, m, certified, played, radius, accel, *, depth, samples, max_passes, start_anchor=0):
    game = kpdyn.Game(kpdyn.regular_polygon(n), m, certified, capture_radius=radius)
    limits = None if accel is None else Limits(accel)
    sol = kpdyn.solve(game, limits=limits)
    if sol.outcome != kpdyn.Outcome.PURSUERS:
        raise SystemExit(f"{label}: no certified strategy ({sol.message})")
    rows = []
    for name, evader in evaders(depth, samples):
        tl = simulate(game.with_speed(played), sol.strategy, evader, start_anchor=start_anchor, limits=limits,
                      max_passes=max_passes)
        stats = tl.evader_stats
        rows.append({"layout": label, "m": m, "certified k": certified, "k": played, "policy": name,
                     "captured": tl.captured, "capture time": tl.capture_time, "passes": tl.passes,
                     "plays searched": stats.get("plays searched", ""), "escape proven": stats.get("escape proven", "")})
    return rows


def table(rows):
    head = (f"{'layout':16} {'m':>2} {'cert. k':>7} {'k':>5} {'policy':12} {'captured':>8} {'time':>9} "
            f"{'passes':>6} {'plays':>7} {'escape proven':>13}")
    lines = [head, "-" * len(head)]
    for r in rows:
        t = f"{r['capture time']:9.3f}" if r["captured"] else f"{'-':>9}"
        lines.append(f"{r['layout']:16} {r['m']:2d} {r['certified k']:7.3f} {r['k']:5.2f} {r['policy']:12} "
                     f"{str(r['captured']):>8} {t} {r['passes']:6d} {str(r['plays searched']):>7} "
                     f"{str(r['escape proven']):>13}")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--depth", type=int, default=3)
    ap.add_argument("--samples", type=int, default=4)
    ap.add_argument("--max-passes", type=int, default=100)
    ap.add_argument("--cases", default=",".join(c[0] for c in CASES), help="comma-separated labels")
    ap.add_argument("--quick", action="store_true", help="the square only, depth 2, 2 samples (overrides those options)")
    args = ap.parse_args(argv)
    if args.quick:
        args.cases, args.depth, args.samples = "square", 2, 2
    wanted = set(args.cases.split(","))
    rows = []
    for case in CASES:
        if case[0] in wanted:
            rows += play(*case, depth=args.depth, samples=args.samples, max_passes=args.max_passes)
    print(table(rows))
    return rows


if __name__ == "__main__":
    main()
