"""How solve time grows with n and m: regular polygons at 1.1 x the corollary speed, printed with a fit.

    python benchmarks/bench_scaling.py [--n 5:13] [--m 1:6] [--timeout 300]

Each solve runs once in a process of its own and is stopped after `--timeout` seconds (shown as
`> timeout`). For each m with three or more finished solves, `seconds ~ c n^b` is fitted by least
squares on logarithms.
"""

import argparse
import multiprocessing
import time

import numpy as np

import kpdyn
from kpdyn.kinematic.bounds import corollary_evader_bound


def _span(text):
    lo, hi = (int(x) for x in text.split(":"))
    return range(lo, hi + 1)


def _solve(n, m, out):
    start = time.perf_counter()
    sol = kpdyn.solve(kpdyn.Game(kpdyn.regular_polygon(n), m, 1.1 * corollary_evader_bound(n, m)))
    out.put((time.perf_counter() - start, str(sol.outcome), sol.stats.get("synthesis nodes", 0)))


def timed_solve(n, m, timeout):
    """`(seconds or None, outcome, nodes)` of one solve in a spawned process."""
    ctx = multiprocessing.get_context("spawn")
    out = ctx.Queue()
    proc = ctx.Process(target=_solve, args=(n, m, out))
    proc.start()
    proc.join(timeout)
    if proc.is_alive():
        proc.terminate()
        proc.join()
        return None, "stopped", 0
    return out.get() if not out.empty() else (None, "failed", 0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=_span, default=_span("5:13"))
    ap.add_argument("--m", type=_span, default=_span("1:6"))
    ap.add_argument("--timeout", type=float, default=300.0)
    args = ap.parse_args()
    print(f"{'n':>3} {'m':>2} {'k':>7} {'seconds':>9} {'outcome':>10} {'nodes':>7}", flush=True)
    finished = {}
    for m in args.m:
        for n in args.n:
            if m >= n - 1:  # theorem 2: the pursuers win at every k > 0
                continue
            k = 1.1 * corollary_evader_bound(n, m)
            seconds, outcome, nodes = timed_solve(n, m, args.timeout)
            shown = f"{seconds:9.2f}" if seconds is not None else f"> {args.timeout:g}".rjust(9)
            print(f"{n:3d} {m:2d} {k:7.4f} {shown} {outcome:>10} {nodes:7d}", flush=True)
            if seconds is not None:
                finished.setdefault(m, []).append((n, seconds))
    for m, rows in finished.items():
        if len(rows) >= 3:
            ns, ts = np.array(rows, dtype=float).T
            b, logc = np.polyfit(np.log(ns), np.log(ts), 1)
            print(f"m = {m}: seconds ~ {np.exp(logc):.3g} n^{b:.2f} (n = {int(ns.min())}..{int(ns.max())})")


if __name__ == "__main__":
    main()
