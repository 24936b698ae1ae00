"""Critical-speed brackets on random layouts (issue 13's table), printed with their widths and times.

    python benchmarks/bench_random_layouts.py [--pursuers 1 2] [--seeds 101 102 ...] [--workers 2] [--projected]

A layout of seed `s` with `n` anchors: `n` points uniform in the unit square from
`numpy.random.default_rng(s)`, the whole set redrawn until every pair is at least 0.25 apart.
Seeds 101-104 have six anchors (the issue's); seeds 200-215 (the default adds them) have 5, 6, 7 in
turn. Each bracket is `kpdyn.critical_speed(layout, m, tol=1e-3)` (with `projected=True` under
`--projected`, for m >= 2); `--workers` brackets run at once, in their own processes.
"""

import argparse
import multiprocessing
import time

import numpy as np

import kpdyn

DEFAULT_SEEDS = [101, 102, 103, 104] + list(range(200, 216))


def anchors_of(seed: int) -> int:
    """Six anchors for the issue's seeds 101-104; 5, 6, 7 in turn from seed 200 on."""
    return 6 if seed < 200 else (5, 6, 7)[(seed - 200) % 3]


def random_layout(seed: int, n: int, min_separation: float = 0.25) -> kpdyn.Layout:
    rng = np.random.default_rng(seed)
    while True:
        p = rng.uniform(0.0, 1.0, (n, 2))
        d = np.linalg.norm(p[:, None] - p[None], axis=-1)
        np.fill_diagonal(d, np.inf)
        if d.min() >= min_separation:
            return kpdyn.Layout(p, name=f"random seed {seed}")


def bracket(job):
    seed, n, m, projected = job
    start = time.perf_counter()
    b = kpdyn.critical_speed(random_layout(seed, n), m, tol=1e-3, projected=projected and m >= 2)
    return seed, n, m, b.low, b.high, time.perf_counter() - start, len(b.probes)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pursuers", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--seeds", type=int, nargs="+", help="seeds (default 101-104 and 200-215)")
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--projected", action="store_true", help="projected synthesis targets (two or more pursuers)")
    args = ap.parse_args()
    jobs = [(s, anchors_of(s), m, args.projected) for m in args.pursuers for s in args.seeds or DEFAULT_SEEDS]
    print(f"{'seed':>5} {'n':>2} {'m':>2} {'low':>7} {'high':>7} {'width':>7} {'seconds':>8} {'probes':>6}", flush=True)
    with multiprocessing.get_context("spawn").Pool(args.workers) as pool:
        for seed, n, m, low, high, seconds, probes in pool.imap(bracket, jobs):
            print(f"{seed:5d} {n:2d} {m:2d} {low:7.4f} {high:7.4f} {high - low:7.4f} {seconds:8.1f} {probes:6d}",
                  flush=True)


if __name__ == "__main__":
    main()
