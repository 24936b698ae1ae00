"""Collocation planner benchmarks: median wall times over seeded random instances, as a table.

    python benchmarks/bench_collocation.py [--repeat 20] [--options]

Moves of 2 to 5 pursuers between random points of [-2, 2]^2, v = 1, a = 2, N = 40 intervals.
`--options` adds the main row (m=2, free time) under other IPOPT settings of the first attempt.
"""

import argparse
import re
import statistics
import time

import numpy as np

import kpdyn
from kpdyn.dynamic import collocation
from kpdyn.dynamic.collocation import clear_planner_cache, plan_collocation
from kpdyn.dynamic.limits import Limits
from kpdyn.dynamic.profiles import rest_to_rest_time

LIMITS = Limits(2.0)
SQUARE = np.array([[-2.5, -2.5], [2.5, -2.5], [2.5, 2.5], [-2.5, 2.5]])


def game(m):
    return kpdyn.Game(kpdyn.regular_polygon(5), m, 1.0)


def timed(call, rng, m, repeat, fresh=False):
    """Median seconds, successes and median IPOPT iterations of `call(x0, y)` on random moves."""
    times, iters, ok = [], [], 0
    for _ in range(repeat):
        x0, y = rng.uniform(-2, 2, (m, 2)), rng.uniform(-2, 2, (m, 2))
        if fresh:
            clear_planner_cache()
        t = time.perf_counter()
        tr = call(x0, y)
        times.append(time.perf_counter() - t)
        ok += tr.success
        found = re.search(r"after (\d+) iterations", tr.message)
        iters.append(int(found.group(1)) if found else 0)
    return statistics.median(times), f"{ok}/{repeat}", statistics.median(iters)


def free(x0, y):
    return plan_collocation(x0, y, game(len(x0)), LIMITS)


def fixed(x0, y):  # 1.2 x the proven feasible time t(d) N / (N - 1)
    T = 1.2 * 40 / 39 * float(rest_to_rest_time(np.linalg.norm(y - x0, axis=1), 1.0, LIMITS).max())
    return plan_collocation(x0, y, game(2), LIMITS, duration=T)


def swap(x0, y):  # two pursuers swapping places, kept 0.5 apart
    x0 = np.array([[-1.0, 0.0], [1.0, 0.0]]) + 0.1 * x0
    return plan_collocation(x0, x0[::-1].copy(), game(2), LIMITS, separation=0.5)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=20)
    ap.add_argument("--options", action="store_true", help="compare IPOPT settings on the main row")
    args = ap.parse_args()
    rng, r = np.random.default_rng(0), args.repeat
    t = time.perf_counter()
    tr = free(rng.uniform(-2, 2, (2, 2)), rng.uniform(-2, 2, (2, 2)))
    rows = [("m=2 free, first call in the process", time.perf_counter() - t, f"{int(tr.success)}/1", "-"),
            ("m=2 free, build + solve", *timed(free, rng, 2, max(3, r // 4), fresh=True)),
            ("m=2 free, built", *timed(free, rng, 2, r))]
    try:
        from kpdyn.dynamic.moves import plan_transition

        def warm(x0, y):
            return plan_collocation(x0, y, game(2), LIMITS, warm_start=plan_transition(x0, y, game(2), LIMITS))

        rows.append(("m=2 free, Ruckig warm start (incl. Ruckig)", *timed(warm, rng, 2, r)))
    except ImportError:
        pass
    cases = [("m=1 free", free, 1), ("m=5 free", free, 5), ("m=2 fixed duration", fixed, 2),
             ("m=2 free, keep_inside a square", lambda x0, y: plan_collocation(
                 x0, y, game(2), LIMITS, keep_inside=[SQUARE, SQUARE]), 2),
             ("m=2 free, moving starts |w| <= 0.4", lambda x0, y: plan_collocation(
                 x0, y, game(2), LIMITS, start_velocities=0.2 * x0), 2),
             ("m=2 free, swap with separation 0.5", swap, 2)]
    for name, call, m in cases:
        call(rng.uniform(-2, 2, (m, 2)), rng.uniform(-2, 2, (m, 2)))  # build
        rows.append((name, *timed(call, rng, m, r)))
    if args.options:
        first = dict(collocation.ATTEMPTS[0])
        for label, extra in [("mu monotone", {"ipopt.mu_strategy": "monotone"}),
                             ("mu oracle probing", {"ipopt.mu_oracle": "probing"}),
                             ("limited-memory Hessian", {"ipopt.hessian_approximation": "limited-memory"}),
                             ("tol 1e-8", {"ipopt.tol": 1e-8, "ipopt.constr_viol_tol": 1e-8})]:
            collocation.ATTEMPTS[0].update(extra)
            clear_planner_cache()
            free(rng.uniform(-2, 2, (2, 2)), rng.uniform(-2, 2, (2, 2)))
            rows.append((f"m=2 free, {label}", *timed(free, rng, 2, r)))
            collocation.ATTEMPTS[0].clear()
            collocation.ATTEMPTS[0].update(first)
        clear_planner_cache()
    print(f"{'case (N = 40)':44s} {'median ms':>10s} {'success':>8s} {'iterations':>10s}")
    for name, t, ok, it in rows:
        print(f"{name:44s} {1e3 * t:10.1f} {ok:>8s} {it!s:>10s}")


if __name__ == "__main__":
    main()
