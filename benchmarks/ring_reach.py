"""How far the ring certificate reaches: the largest k it certifies per acceleration, by bisection.

    python benchmarks/ring_reach.py [--layout regular:4] [--accelerations 0.5,1,2,5] [--fine | --all]

One pursuer, r = 0.05. For each acceleration, `k` is bisected in `[0.3, 1.2]` to 0.0035 with
`ring_certificate(game, Limits(a))` (the defaults, or with `--fine` `ring.FINE_SEARCH`, or with
`--all` the verdicts' `ring_search`: the defaults, then the fine search where they fail);
every certificate found is re-checked by `check_ring_certificate`.
The search is not monotone in `k`, so the bisection's answer is a certified speed, not the
largest one: a probe above it may still succeed. Printed per row: the certified `k`, its cells
(outgoing among them) and the median probe time. This produces the tables of
docs/evader-certificates.md ("Measured", the ring certificate).
"""

import argparse
import statistics
import time

import kpdyn
from kpdyn.dynamic import Limits
from kpdyn.dynamic.ring import FINE_SEARCH, OUTGOING, ring_certificate, ring_search
from kpdyn.dynamic.ring_check import check_ring_certificate

R = 0.05


def reach(layout, a: float, search, lo: float = 0.3, hi: float = 1.2, width: float = 0.0035):
    """`(certified k or None, its certificate, probe seconds)` of the bisection at acceleration `a`,
    each probe `search(game, limits)`."""
    best, cert, times = None, None, []
    while hi - lo > width:
        k = 0.5 * (lo + hi)
        game = kpdyn.Game(layout, 1, k, capture_radius=R)
        start = time.perf_counter()
        result = search(game, Limits(a))
        times.append(time.perf_counter() - start)
        if result.success:
            report = check_ring_certificate(game, Limits(a), result.certificate)
            assert report.ok, report.violations
            best, cert, lo = k, result.certificate, k
        else:
            hi = k
    return best, cert, times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--layout", default="regular:4")
    parser.add_argument("--accelerations", default="0.5,1,2,5")
    which = parser.add_mutually_exclusive_group()
    which.add_argument("--fine", action="store_true", help="the finer search of docs/evader-certificates.md")
    which.add_argument("--all", action="store_true", help="the verdicts' ring_search (defaults, then fine)")
    args = parser.parse_args()
    if args.all:
        search = ring_search
    else:
        options = FINE_SEARCH if args.fine else {}

        def search(game, limits):
            return ring_certificate(game, limits, **options)
    layout = kpdyn.regular_polygon(int(args.layout.split(":")[1]))
    print(f"{'a':>6} {'ring k':>8} {'cells':>8} {'outgoing':>8} {'probe s':>8} {'probes':>6}")
    for a in (float(x) for x in args.accelerations.split(",")):
        k, cert, times = reach(layout, a, search)
        cells = f"{len(cert.cells):8,} {int((cert.targets == OUTGOING).sum()):8,}" if cert else f"{'-':>8} {'-':>8}"
        shown = f"{k:8.4f}" if k is not None else f"{'none':>8}"
        print(f"{a:6g} {shown} {cells} {statistics.median(times):8.2f} {len(times):6d}", flush=True)


if __name__ == "__main__":
    main()
