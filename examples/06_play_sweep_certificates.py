"""Play every certified pursuer win of a finished sweep or trace against the adversarial evader.

    python examples/06_play_sweep_certificates.py examples/results/pentagon_dynamic.certificates [--depth 2]

Reads the certificates a sweep (`kpdyn sweep`: `cell-*.json`) or a trace (`kpdyn regions --out`:
`high-*.json`) writes beside its results, and plays each pursuer win from every anchor with the
simulator: acceleration-bounded (and jerk-limited, if the strategy is) movers that keep to the
strategy's caps (creeping repositions and close-ins) for a dynamic result, straight lines for a
kinematic one. Prints one line per strategy and a total; a play the evader survives is named.
"""

import argparse
import sys
import time
from pathlib import Path

from kpdyn import Outcome
from kpdyn.persistence import read
from kpdyn.simulate import AdversarialEvader, simulate


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("certificates", type=Path, help="the <output>.certificates folder of a sweep or a trace")
    ap.add_argument("--depth", type=int, default=2, help="passes the adversary looks ahead (default 2)")
    ap.add_argument("--samples", type=int, default=3, help="departure times it tries per rest (default 3)")
    ap.add_argument("--max-passes", type=int, default=40)
    args = ap.parse_args()
    files = sorted([*args.certificates.glob("cell-*.json"), *args.certificates.glob("high-*.json")])
    if not files:
        sys.exit(f"no cell or trace certificates in {args.certificates}")
    plays = captured = 0
    start = time.perf_counter()
    for path in files:
        sol = read(path).value
        if sol.outcome != Outcome.PURSUERS or sol.strategy is None:
            continue
        caught = searched = 0
        for anchor in range(sol.game.layout.n):
            tl = simulate(sol.game, sol.strategy, AdversarialEvader(args.depth, args.samples), start_anchor=anchor,
                          limits=sol.limits, max_passes=args.max_passes)
            ok = tl.captured and not tl.evader_stats["escape proven"]
            caught += ok
            searched += tl.evader_stats["plays searched"]
            if not ok:
                print(f"  NOT CAPTURED: {path.name} from anchor {anchor}")
        plays += sol.game.layout.n
        captured += caught
        accel = "kinematic" if sol.limits is None else f"a={sol.limits.max_acceleration:g}"
        jerk = "" if sol.limits is None or sol.limits.max_jerk is None else f" j={sol.limits.max_jerk:g}"
        print(f"{path.name}: k={sol.game.speed_ratio:.4g} {accel}{jerk}: {caught}/{sol.game.layout.n} captured, "
              f"{searched} evader plays searched")
    print(f"{plays} plays, {captured} captured (adversary depth {args.depth}), {time.perf_counter() - start:.1f} s")
    return 0 if plays == captured else 1


if __name__ == "__main__":
    sys.exit(main())
