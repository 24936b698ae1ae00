"""Sampled diagnostic for a candidate evader certificate: levels of the distance to blocking.

    python benchmarks/level_set_probe.py --layout regular:7 --pursuers 3 --speeds 0.21,0.2226,0.23 --levels 0.002,0.02
    python benchmarks/level_set_probe.py --seed 101 --pursuers 2 --speeds 0.21,0.23,0.26 --levels 0.005,0.02

NOT a certificate: it samples. docs/evader-certificates.md ("A candidate: levels of the distance
to blocking") states the certificate and why it would be sound. Per anchor `s`, `phi_s(x)` is the
distance, in the largest of the pursuers' displacements, from the configuration `x` to the set of
configurations that block every lane out of `s`. The evader waits at `s` while `phi_s > a` and
passes when `phi_s = a`; it needs, at every `x` with `phi_s(x) = a`, a lane `s -> t` that no
pursuer can meet (`free > 0`) with `phi_t(x) - a - k |st| > 0`. The table prints, per speed ratio
and level, the least over sampled `x` on the level set at each anchor of the best lane's
`min(free, phi_t - a - k |st|)` (distance units): a negative entry is a configuration where the
condition fails, so no such certificate exists; all entries positive says only that sampling
found no failure.

Blocking sets are `kpdyn.kinematic.blocking.BlockingSets`, from circumscribed polygons of the
regions by default (so `phi` is a lower bound on the distance to blocking), inscribed with
`--inner`. Samples start at random blocking configurations and are pushed along random directions
onto the level set by bisection (`blocking.level_samples`).
"""

import argparse
import itertools
import time

import numpy as np
from bench_random_layouts import anchors_of, random_layout

import kpdyn
from kpdyn.kinematic.blocking import BlockingSets, level_samples
from kpdyn.kinematic.regions import lane_set, margins
from kpdyn.layout import parse_layout


def _slack(game: kpdyn.Game, phi, lanes, s: int, x: np.ndarray, level: float) -> np.ndarray:
    """Best lane's `min(free, phi_t - level - k |st|)` at configurations `x (N, m, 2)` at `s`."""
    margin = margins(lanes, x).max(axis=1)  # (N, L): the best pursuer's margin per lane
    best = np.full(len(x), -np.inf)
    for i, lane in enumerate(game.layout.lanes):
        if lane.source == s:
            slack = np.minimum(-margin[:, i], phi[lane.target](x) - level - game.speed_ratio * lane.length)
            best = np.maximum(best, slack)
    return best


def worst_slack(game: kpdyn.Game, level: float, samples: int, rng, **polygons) -> np.ndarray:
    """Per anchor, the least sampled slack of the best lane on the level set `phi_s = level`;
    `polygons`: `inner`, `segments` of `BlockingSets`."""
    layout = game.layout
    phi = [BlockingSets(game, s, **polygons) for s in range(layout.n)]
    lanes = lane_set(game)
    low, high = layout.anchors.min(axis=0), layout.anchors.max(axis=0)
    worst = np.full(layout.n, np.inf)
    for s in range(layout.n):
        x = level_samples(phi[s], level, samples, rng, low, high)
        worst[s] = _slack(game, phi, lanes, s, x, level).min(initial=np.inf)
    return worst


def refute(game: kpdyn.Game, level: float, s: int, depth: int, **polygons) -> str:
    """Search boxes of configurations at `s`, halving every pursuer's square per step, for a
    configuration that breaks the level condition.

    Every function involved is 1-Lipschitz in the largest displacement, so with `rho` the half
    diagonal of a square, a box centre `x` with `slack(x) + |phi_s(x) - level| < 0` proves a level-set
    point with negative slack (refuted), and a box with `|phi_s - level| > rho` or `slack > rho` at
    its centre cannot hold one. What is left after `depth` steps is open.
    """
    layout, m = game.layout, game.pursuers
    phi = [BlockingSets(game, t, **polygons) for t in range(layout.n)]
    lanes = lane_set(game)
    low, high = layout.anchors.min(axis=0), layout.anchors.max(axis=0)
    half = 0.5 * (high - low).max()
    x = np.broadcast_to(0.5 * (low + high), (1, m, 2)).copy()
    corners = np.array([[-1.0, -1.0], [-1.0, 1.0], [1.0, -1.0], [1.0, 1.0]])
    children = np.array(list(itertools.product(range(4), repeat=m)))  # (4^m, m)
    for step in range(depth + 1):
        rho = half * np.sqrt(2.0)
        gap = np.abs(phi[s](x) - level)
        x, gap = x[gap <= rho], gap[gap <= rho]
        slack = _slack(game, phi, lanes, s, x, level)
        if len(x) and (slack + gap).min() < 0:
            i = int(np.argmin(slack + gap))
            return f"refuted at step {step}: slack {slack[i]:+.4f} within {gap[i]:.4f} of the level"
        x = x[slack <= rho]
        if not len(x):
            return f"no failure after step {step} (boxes of side {2 * half:.4f})"
        if step < depth:
            half /= 2
            x = (x[:, None] + half * corners[children]).reshape(-1, m, 2)
    return f"open after step {depth}: {len(x)} boxes of side {2 * half:.4f} left"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--layout", default="regular:7", help="regular:N or a points file (default regular:7)")
    parser.add_argument("--seed", type=int, help="a random layout of bench_random_layouts.py instead")
    parser.add_argument("--pursuers", type=int, default=3)
    parser.add_argument("--speeds", default="0.21,0.2226,0.23", help="speed ratios k, comma-separated")
    parser.add_argument("--levels", default="0.002,0.02", help="levels a (distance units), comma-separated")
    parser.add_argument("--capture-radius", type=float, default=0.0, help="r (distance units, default 0)")
    parser.add_argument("--samples", type=int, default=2000, help="samples per anchor (default 2000)")
    parser.add_argument("--inner", action="store_true",
                        help="regions by inscribed polygons (default: circumscribed, as the certificate would)")
    parser.add_argument("--segments", type=int, default=96, help="polygon sides per circle (default 96)")
    parser.add_argument("--refute", type=int, metavar="DEPTH",
                        help="instead of sampling, search boxes at anchor 0 for a failure, DEPTH halvings deep")
    args = parser.parse_args()
    layout = random_layout(args.seed, anchors_of(args.seed)) if args.seed is not None else parse_layout(args.layout)
    print(f"{layout.name}, m = {args.pursuers}, r = {args.capture_radius}, {args.samples} samples per anchor")
    polygons = {"inner": args.inner, "segments": args.segments}
    if args.refute is not None:
        print("| k | a | anchor 0 | seconds |\n|---|---|---|---|")
        for k in (float(v) for v in args.speeds.split(",")):
            for level in (float(v) for v in args.levels.split(",")):
                start = time.perf_counter()
                game = kpdyn.Game(layout, args.pursuers, k, capture_radius=args.capture_radius)
                found = refute(game, level, 0, args.refute, **polygons)
                print(f"| {k} | {level} | {found} | {time.perf_counter() - start:.0f} |", flush=True)
        return
    print("| k | a | least slack over anchors | anchor | failing anchors | seconds |")
    print("|---|---|---|---|---|---|")
    for k in (float(v) for v in args.speeds.split(",")):
        for level in (float(v) for v in args.levels.split(",")):
            start = time.perf_counter()
            game = kpdyn.Game(layout, args.pursuers, k, capture_radius=args.capture_radius)
            worst = worst_slack(game, level, args.samples, np.random.default_rng(0), **polygons)
            failing = f"{int((worst < 0).sum())} of {layout.n}"
            print(f"| {k} | {level} | {worst.min():+.4f} | {int(worst.argmin())} | {failing} "
                  f"| {time.perf_counter() - start:.0f} |", flush=True)


if __name__ == "__main__":
    main()
