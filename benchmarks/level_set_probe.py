"""Sampled diagnostic for a candidate evader certificate: levels of the distance to blocking.

    python benchmarks/level_set_probe.py --layout regular:7 --pursuers 3 --speeds 0.21,0.2226,0.23 --levels 0.002,0.02
    python benchmarks/level_set_probe.py --seed 101 --pursuers 2 --speeds 0.21,0.23,0.26 --levels 0.005,0.02
    python benchmarks/level_set_probe.py --seed 101 --pursuers 2 --speeds 0.25 --levels 0.05/0.005/0.1/0.1/0.05/0.1 \
        --refute 10 --anchors all --cap 40000

NOT a certificate: it samples. docs/evader-certificates.md ("A candidate: levels of the distance
to blocking") states the certificate and why it would be sound. Per anchor `s`, `phi_s(x)` is the
distance, in the largest of the pursuers' displacements, from the configuration `x` to the set of
configurations that block every lane out of `s`. The evader waits at `s` while `phi_s > a` and
passes when `phi_s = a`; it needs, at every `x` with `phi_s(x) = a`, a lane `s -> t` that no
pursuer can meet (`free > 0`) with `phi_t(x) - a - k |st| > 0`. The table prints, per speed ratio
and level, the least over sampled `x` on the level set at each anchor of the best lane's
`min(free, phi_t - a - k |st|)` (distance units): a negative entry is a configuration where the
condition fails, so no such certificate exists; all entries positive says only that sampling
found no failure. A level may be one per anchor (`a_s`; the condition is then
`phi_t - a_t - k |st| > 0`).

The seconds column leaves out building the blocking sets, once per speed ratio.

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


def _slack(game: kpdyn.Game, phi, lanes, s: int, x: np.ndarray, levels) -> np.ndarray:
    """Best lane's `min(free, phi_t - a_t - k |st|)` at configurations `x (N, m, 2)` at `s`
    (`levels`: `a_t` per anchor)."""
    margin = margins(lanes, x).max(axis=1)  # (N, L): the best pursuer's margin per lane
    best = np.full(len(x), -np.inf)
    for i, lane in enumerate(game.layout.lanes):
        if lane.source == s:
            arrival = phi[lane.target](x) - levels[lane.target] - game.speed_ratio * lane.length
            slack = np.minimum(-margin[:, i], arrival)
            best = np.maximum(best, slack)
    return best


def blocking_sets(game: kpdyn.Game, **polygons) -> list[BlockingSets]:
    """`phi_s` of every anchor; `polygons`: `inner`, `segments` of `BlockingSets`."""
    return [BlockingSets(game, s, **polygons) for s in range(game.layout.n)]


def worst_slack(game: kpdyn.Game, phi, levels, samples: int, rng) -> np.ndarray:
    """Per anchor, the least sampled slack of the best lane on the level set `phi_s = a_s`
    (`phi`: `blocking_sets(game)`; `levels`: `a_s` per anchor)."""
    layout = game.layout
    lanes = lane_set(game)
    low, high = layout.anchors.min(axis=0), layout.anchors.max(axis=0)
    worst = np.full(layout.n, np.inf)
    for s in range(layout.n):
        x = level_samples(phi[s], levels[s], samples, rng, low, high)
        worst[s] = _slack(game, phi, lanes, s, x, levels).min(initial=np.inf)
    return worst


def refute(game: kpdyn.Game, phi, levels, s: int, depth: int, cap: int | None = None) -> str:
    """Search boxes of configurations at `s`, halving every pursuer's square per step, for a
    configuration that breaks the level condition (`phi`: `blocking_sets(game)`; `levels`: one
    level per anchor).

    Every function involved is 1-Lipschitz in the largest displacement, so with `rho` the half
    diagonal of a square, a box centre `x` with `slack(x) + |phi_s(x) - level| < 0` proves a level-set
    point with negative slack (refuted), and a box with `|phi_s - level| > rho` or `slack > rho` at
    its centre cannot hold one. What is left after `depth` steps is open. With `cap`, only the `cap`
    boxes of least slack are split at each step: a refutation is still a proof, "no failure" is not.
    """
    layout, m = game.layout, game.pursuers
    lanes = lane_set(game)
    low, high = layout.anchors.min(axis=0), layout.anchors.max(axis=0)
    half = 0.5 * (high - low).max()
    x = np.broadcast_to(0.5 * (low + high), (1, m, 2)).copy()
    corners = np.array([[-1.0, -1.0], [-1.0, 1.0], [1.0, -1.0], [1.0, 1.0]])
    children = np.array(list(itertools.product(range(4), repeat=m)))  # (4^m, m)
    capped = False
    for step in range(depth + 1):
        rho = half * np.sqrt(2.0)
        gap = np.abs(phi[s](x) - levels[s])
        x, gap = x[gap <= rho], gap[gap <= rho]
        slack = _slack(game, phi, lanes, s, x, levels)
        if len(x) and (slack + gap).min() < 0:
            i = int(np.argmin(slack + gap))
            where = ", ".join(f"({a:.4f}, {b:.4f})" for a, b in x[i])
            return (f"refuted at step {step}: slack {slack[i]:+.4f} within {gap[i]:.4f} of the level, "
                    f"pursuers at {where}")
        x, slack = x[slack <= rho], slack[slack <= rho]
        if not len(x):
            return f"no failure after step {step} (boxes of side {2 * half:.4f})" + (" (capped)" if capped else "")
        if cap is not None and len(x) > cap:
            capped = True
            x = x[np.argsort(slack)[:cap]]
        if step < depth:
            half /= 2
            x = (x[:, None] + half * corners[children]).reshape(-1, m, 2)
    return f"open after step {depth}: {len(x)} boxes of side {2 * half:.4f} left"


def _levels(text: str, n: int) -> np.ndarray:
    """One level for every anchor (`0.02`) or one per anchor, slash-separated (`0.05/0.005/...`)."""
    values = [float(v) for v in text.split("/")]
    if len(values) not in (1, n):
        raise SystemExit(f"--levels: {text!r} gives {len(values)} levels for {n} anchors")
    return np.full(n, values[0]) if len(values) == 1 else np.array(values)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--layout", default="regular:7", help="regular:N or a points file (default regular:7)")
    parser.add_argument("--seed", type=int, help="a random layout of bench_random_layouts.py instead")
    parser.add_argument("--pursuers", type=int, default=3)
    parser.add_argument("--speeds", default="0.21,0.2226,0.23", help="speed ratios k, comma-separated")
    parser.add_argument("--levels", default="0.002,0.02",
                        help="levels (distance units), comma-separated; each one number for every anchor or "
                             "one per anchor, slash-separated")
    parser.add_argument("--capture-radius", type=float, default=0.0, help="r (distance units, default 0)")
    parser.add_argument("--samples", type=int, default=2000, help="samples per anchor (default 2000)")
    parser.add_argument("--inner", action="store_true",
                        help="regions by inscribed polygons (default: circumscribed, as the certificate would)")
    parser.add_argument("--segments", type=int, default=96, help="polygon sides per circle (default 96)")
    parser.add_argument("--refute", type=int, metavar="DEPTH",
                        help="instead of sampling, search boxes for a failure, DEPTH halvings deep")
    parser.add_argument("--anchors", default="0",
                        help="anchors --refute searches, comma-separated, or 'all' (default 0); it stops at the first "
                             "refuted one")
    parser.add_argument("--cap", type=int, help="--refute splits only this many boxes of least slack per step")
    args = parser.parse_args()
    layout = random_layout(args.seed, anchors_of(args.seed)) if args.seed is not None else parse_layout(args.layout)
    print(f"{layout.name}, m = {args.pursuers}, r = {args.capture_radius}, {args.samples} samples per anchor")
    polygons = {"inner": args.inner, "segments": args.segments}
    speeds = [float(v) for v in args.speeds.split(",")]
    levels = [(text, _levels(text, layout.n)) for text in args.levels.split(",")]
    if args.refute is not None:
        anchors = range(layout.n) if args.anchors == "all" else [int(v) for v in args.anchors.split(",")]
        print("| k | a | anchor | result | seconds |\n|---|---|---|---|---|")
        for k in speeds:
            game = kpdyn.Game(layout, args.pursuers, k, capture_radius=args.capture_radius)
            phi = blocking_sets(game, **polygons)
            for text, level in levels:
                for s in anchors:
                    start = time.perf_counter()
                    found = refute(game, phi, level, s, args.refute, args.cap)
                    print(f"| {k} | {text} | {s} | {found} | {time.perf_counter() - start:.0f} |", flush=True)
                    if found.startswith("refuted"):
                        break
        return
    print("| k | a | least slack over anchors | anchor | failing anchors | seconds |")
    print("|---|---|---|---|---|---|")
    for k in speeds:
        game = kpdyn.Game(layout, args.pursuers, k, capture_radius=args.capture_radius)
        phi = blocking_sets(game, **polygons)
        for text, level in levels:
            start = time.perf_counter()
            worst = worst_slack(game, phi, level, args.samples, np.random.default_rng(0))
            failing = f"{int((worst < 0).sum())} of {layout.n}"
            print(f"| {k} | {text} | {worst.min():+.4f} | {int(worst.argmin())} | {failing} "
                  f"| {time.perf_counter() - start:.0f} |", flush=True)


if __name__ == "__main__":
    main()
