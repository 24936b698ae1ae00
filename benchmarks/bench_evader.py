"""Grid safe-set evader certificate benchmarks: median wall times, printed as tables.

    python benchmarks/bench_evader.py [--repeat 3] [--quick] [--no-memory] [--no-scaling] [--memory-only]

Rows (capture radius r = 0.05 throughout, `safe_set` default `tol`, evader may wait):

- `safe_set` with one pursuer at h = 0.005 on the square (k = 0.6) and the pentagon (k = 0.69);
- `safe_set` with two pursuers on the pentagon at h = 0.035, k = 0.17 (certifies) and k = 0.25
  (no certificate: the safe set empties);
- `check_safe_set` on every certificate found above;
- peak memory of each case, two ways, each case once in a *fresh* Python subprocess:
  the peak resident set size of the whole process (interpreter, numpy, scipy and kpdyn included;
  `VmHWM` from /proc/self/status on Linux, because `ru_maxrss` there is inherited from the
  parent process over fork + exec and would report the benchmark's own peak; `ru_maxrss`
  elsewhere), and the `tracemalloc` peak of the call alone (numpy buffers are traced). The
  baseline row is a child doing only the imports, so `peak - baseline` is what the case adds.
  For a `check` row the child first solves (to get the certificate), so its RSS peak is
  max(solve, check); its traced peak is the check's alone;
- scaling: time and states against 1/h, for m = 1 (square, k = 0.6, h = 0.02 .. 0.0025) and
  m = 2 (pentagon, k = 0.17, h = 0.07 .. 0.035). "states" = anchors x cells^m.

`--quick`: one repeat, skips the two-pursuer rows at h = 0.035 (the slowest: ~17 s certifying,
~75 s failing, ~18 s to check) and their memory rows. Memory rows run each case once more (in a subprocess) and are not repeated.
"""

import argparse
import json
import math
import os
import resource
import subprocess
import sys
import tracemalloc

import kpdyn
from _timing import timed
from kpdyn.kinematic.grid import cell_grid
from kpdyn.kinematic.safeset import estimate_bytes, safe_set
from kpdyn.kinematic.safeset_check import check_safe_set

R = 0.05
SHAPES = {"square": 4, "pentagon": 5}
# (label, shape, pursuers, h, k)
SOLVES = [("m=1 square   h=0.005 k=0.6", "square", 1, 0.005, 0.6),
          ("m=1 pentagon h=0.005 k=0.69", "pentagon", 1, 0.005, 0.69),
          ("m=2 pentagon h=0.035 k=0.17", "pentagon", 2, 0.035, 0.17),
          ("m=2 pentagon h=0.035 k=0.25", "pentagon", 2, 0.035, 0.25)]
SCALING = [("square", 1, h, 0.6) for h in (0.02, 0.01, 0.005, 0.0025)] + \
          [("pentagon", 2, h, 0.17) for h in (0.07, 0.05, 0.035)]
SLOW = {("pentagon", 2, 0.035)}


def game(shape, m, k):
    return kpdyn.Game(kpdyn.regular_polygon(SHAPES[shape]), m, k, 1.0, R)




def maxrss_mib():
    """Peak resident set size of this process (MiB).

    On Linux `ru_maxrss` is *inherited* over fork + exec (the child's value starts at the
    parent's high-water mark, so a child of a 650 MiB benchmark process reports >= 650 MiB even
    if it only imports kpdyn). `VmHWM` in /proc/self/status is the high-water mark of the current
    address space, which exec replaces, so it is the child's own peak; use it where it exists.
    """
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) / 2**10  # kB
    except OSError:
        pass
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss  # KiB on Linux, bytes on macOS
    return rss / (2**20 if sys.platform == "darwin" else 2**10)


def child(spec):
    """Run one case once in this (fresh) process; print peak RSS as JSON."""
    what, shape, m, h, k = spec.split(",")
    out = {"import": maxrss_mib()}
    if what != "baseline":
        g = game(shape, int(m), float(k))
        traced = what.startswith("traced")
        if traced:
            tracemalloc.start()
        res = safe_set(g, h=float(h))
        out["solve"] = tracemalloc.get_traced_memory()[1] / 2**20 if traced else maxrss_mib()
        if what.endswith("check") and res.success:
            if traced:
                tracemalloc.reset_peak()
            check_safe_set(g, res.certificate)
            out["check"] = tracemalloc.get_traced_memory()[1] / 2**20 if traced else maxrss_mib()
    print(json.dumps(out))


def peak(what, shape="-", m=0, h=0.0, k=0.0):
    cmd = [sys.executable, os.path.abspath(__file__), "--child", f"{what},{shape},{m},{h},{k}"]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="one repeat; skip the m = 2, h = 0.035 rows")
    ap.add_argument("--no-memory", action="store_true", help="skip the subprocess peak-memory rows")
    ap.add_argument("--no-scaling", action="store_true", help="skip the scaling table")
    ap.add_argument("--memory-only", action="store_true", help="only the peak-memory rows")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        return child(args.child)
    repeat = 1 if args.quick else args.repeat
    skip = SLOW if args.quick else set()
    memo = {}  # (shape, m, h, k) -> (median seconds, SafeSetResult)

    def run(shape, m, h, k):
        key = (shape, m, h, k)
        if key not in memo:
            g = game(shape, m, k)
            memo[key] = timed(lambda: safe_set(g, h=h), repeat)
        return memo[key]

    print(f"kpdyn grid safe-set benchmarks: r = {R}, median of {repeat} run(s)\n")
    certs = []
    if not args.memory_only:
        print(f"{'case':42s} {'median s':>9s}  {'result':10s} notes")
    for label, shape, m, h, k in ([] if args.memory_only else SOLVES):
        if (shape, m, h) in skip:
            continue
        t, res = run(shape, m, h, k)
        grid = cell_grid(kpdyn.regular_polygon(SHAPES[shape]), h)
        note = (f"{grid.shape[0]}x{grid.shape[1]} cells, {SHAPES[shape] * grid.cells ** m:,} states, "
                f"{res.iterations} sweeps")
        if res.success:
            note += f", safe {100 * res.certificate.safe_fraction:.1f} %"
            certs.append((label, shape, m, h, k, res.certificate))
        tm = res.timings
        note += f" (geometry {tm.get('geometry', 0):.2f} s, reach {tm.get('reach', 0):.2f} s, closure {tm.get('closure', 0):.2f} s)"
        print(f"{'safe_set ' + label:42s} {t:9.3f}  {'certified' if res.success else 'no cert':10s} {note}",
              flush=True)
    for label, shape, m, h, k, cert in certs:
        t, rep = timed(lambda: check_safe_set(game(shape, m, k), cert), repeat)
        print(f"{'check_safe_set ' + label:42s} {t:9.3f}  {'ok' if rep.ok else 'REJECTED':10s} "
              f"{rep.states_checked:,} safe states re-verified", flush=True)

    if not args.no_memory:
        print("\npeak memory (MiB), one fresh subprocess per case and per method:\n"
              "  maxrss = peak RSS of the whole child process: VmHWM of /proc/self/status (Linux), else\n"
              "           getrusage(RUSAGE_SELF).ru_maxrss (which Linux inherits from the parent over fork + exec,\n"
              "           see maxrss_mib); '- base' subtracts the imports-only child\n"
              "  traced = tracemalloc peak during that call alone (numpy buffers are traced), from its start\n"
              "  estimate = kpdyn.kinematic.safeset.estimate_bytes (the solver's own upper estimate)")
        base = peak("baseline")["import"]
        print(f"{'case':42s} {'maxrss':>8s} {'- base':>8s} {'traced':>8s} {'estimate':>9s}")
        print(f"{'baseline (imports only)':42s} {base:8.1f} {0.0:8.1f}")
        for label, shape, m, h, k in SOLVES:
            if (shape, m, h) in skip:
                continue
            est = estimate_bytes(game(shape, m, k), h) / 2**20
            p, q = peak("check", shape, m, h, k), peak("tracedcheck", shape, m, h, k)
            print(f"{'safe_set ' + label:42s} {p['solve']:8.1f} {p['solve'] - base:8.1f} {q['solve']:8.1f} "
                  f"{est:9.1f}", flush=True)
            if "check" in p:
                print(f"{'check_safe_set ' + label:42s} {p['check']:8.1f} {p['check'] - base:8.1f} "
                      f"{q['check']:8.1f}   (maxrss: peak of solve then check)", flush=True)

    if not (args.no_scaling or args.memory_only):
        print(f"\nscaling with 1/h (r = {R}); states = anchors x cells^m")
        print(f"{'layout':9s} {'m':>2s} {'k':>5s} {'h':>7s} {'1/h':>6s} {'cells':>9s} {'states':>13s} "
              f"{'sweeps':>6s} {'median s':>9s} {'us/state':>9s} {'result':9s}")
        prev = {}
        for shape, m, h, k in SCALING:
            if (shape, m, h) in skip:
                continue
            t, res = run(shape, m, h, k)
            grid = cell_grid(kpdyn.regular_polygon(SHAPES[shape]), h)
            states = SHAPES[shape] * grid.cells ** m
            growth = ""
            if m in prev:
                (h0, t0) = prev[m]
                growth = f"  slope d log t / d log(1/h) = {math.log(t / t0) / math.log(h0 / h):.2f}"
            prev[m] = (h, t)
            print(f"{shape:9s} {m:2d} {k:5.2f} {h:7.4f} {1 / h:6.0f} {grid.cells:9,d} {states:13,d} "
                  f"{res.iterations:6d} {t:9.3f} {1e6 * t / states:9.3f} "
                  f"{'certified' if res.success else 'no cert':9s}{growth}", flush=True)


if __name__ == "__main__":
    main()
