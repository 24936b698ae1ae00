"""The benchmarks' one timing helper: median wall time of repeated calls."""

import statistics
import time


def timed(fn, repeat, inner=1):
    """`(median seconds per call, last result)` of `fn()` over `repeat` rounds of `inner` calls."""
    times, out = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        for _ in range(inner):
            out = fn()
        times.append((time.perf_counter() - t) / inner)
    return statistics.median(times), out
