"""Sweep throughput with 1 and 2 local worker processes on a study, printed as a table.

    python benchmarks/bench_sweep.py [--study examples/study_pentagon_hexagon.toml] [--speeds 6]
        [--no-brackets] [--repeat 1]

By default the example study is cut down to `--speeds` speed ratios (the whole study takes tens of
minutes per run); the cells are the same kind of work, so the ratio carries over.
"""

import argparse
import dataclasses
import statistics
import tempfile
import time
from pathlib import Path

from kpdyn.outcome import NOT_COMPUTED
from kpdyn.study import load, run


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--study", default=str(Path(__file__).resolve().parents[1] / "examples" / "study_pentagon_hexagon.toml"))
    ap.add_argument("--speeds", type=int, default=6, help="keep every n-th speed so that this many remain (0: all)")
    ap.add_argument("--no-brackets", action="store_true", help="verdict cells only")
    ap.add_argument("--repeat", type=int, default=1)
    args = ap.parse_args()
    study = load(args.study)
    speeds = study.speeds
    if args.speeds and args.speeds < len(speeds):
        step = len(speeds) / args.speeds
        speeds = tuple(speeds[int(i * step)] for i in range(args.speeds))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for workers in (1, 2):
            times = []
            for r in range(args.repeat):
                s = dataclasses.replace(study, speeds=speeds, critical_speed=not args.no_brackets,
                                        output=Path(tmp) / f"w{workers}_{r}.nc")
                t = time.perf_counter()
                ds = run(s, workers=workers, progress=False)
                times.append(time.perf_counter() - t)
            cells = int((ds["outcome"] != NOT_COMPUTED).sum()) + int(ds["k_high"].notnull().sum())
            rows.append((workers, statistics.median(times), cells))
    base = rows[0][1]
    print(f"{'workers':>7} {'median s':>9} {'cells':>6} {'cells/s':>8} {'speed-up':>8}")
    for workers, t, cells in rows:
        print(f"{workers:7d} {t:9.2f} {cells:6d} {cells / t:8.2f} {base / t:8.2f}")


if __name__ == "__main__":
    main()
