"""The dynamic critical speed k*(a) beside the kinematic one, with a plot.

    python examples/03_dynamic_speed_curve.py [--n 5 --m 2] [--accelerations 10,20,50,100,1e3,1e4]
        [--capture-radius 0.02] [--tol 1e-3] [--out k_star_curve.png] [--quick]

Accelerations are in the layout's units (circumradius 1, ball speed 1); the table also gives
them as `a L / v_e^2`. A capture radius > 0 is needed for any dynamic pursuer win (see
kpdyn/dynamic/model.py). `--quick`: the square with one pursuer at two accelerations (1e3, 1e4)
and tol 0.01: under a minute instead of half an hour.
"""

import argparse
import sys

import kpdyn
from kpdyn.dynamic import critical_speed_curve
from kpdyn.plotting import plot_speed_curve


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=5)
    ap.add_argument("--m", type=int, default=2)
    ap.add_argument("--accelerations", default="10,20,50,100,1e3,1e4")
    ap.add_argument("--capture-radius", type=float, default=0.02)
    ap.add_argument("--tol", type=float, default=1e-3)
    ap.add_argument("--out", default="k_star_curve.png")
    ap.add_argument("--quick", action="store_true",
                    help="square, m = 1, accelerations 1e3,1e4, tol 0.01 (overrides those options)")
    args = ap.parse_args(argv)
    if args.quick:
        args.n, args.m, args.accelerations, args.tol = 4, 1, "1e3,1e4", 0.01
    accelerations = [float(a) for a in args.accelerations.split(",")]
    curve = critical_speed_curve(kpdyn.regular_polygon(args.n), args.m, accelerations, tol=args.tol,
                                 capture_radius=args.capture_radius,
                                 progress=lambda a, b: print(f"  a = {a:g}: [{b.low:.4f}, {b.high:.4f}]",
                                                             file=sys.stderr, flush=True))
    print(curve.table())
    fig = plot_speed_curve(curve, title=f"regular:{args.n}, m = {args.m}, r = {args.capture_radius:g}: "
                                        f"k* over the acceleration bound")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"plot: {args.out}")
    return curve


if __name__ == "__main__":
    main()
