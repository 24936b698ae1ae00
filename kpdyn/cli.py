"""The `kpdyn` command line: `kpdyn solve ...` and `kpdyn critical-speed ...`."""

from __future__ import annotations

import argparse
import sys
import time

from .errors import KpdynError
from .game import Game
from .layout import parse_layout

__all__ = ["main"]


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit code 2, no usage dump
        print(f"kpdyn: error: {message}", file=sys.stderr)
        raise SystemExit(2)


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="kpdyn", description="Certified keep-away pursuit-evasion verdicts.")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    common = _Parser(add_help=False)
    common.add_argument("--layout", required=True, help="regular:N or a file of 'x y' lines")
    common.add_argument("--pursuers", type=int, required=True, help="number of pursuers m >= 1")
    common.add_argument("--evader-speed", type=float, default=1.0, help="ball speed (default 1)")
    common.add_argument("--capture-radius", type=float, default=0.0, help="capture radius (default 0)")
    common.add_argument("--method", choices=["general", "paper"], default="general")
    s = sub.add_parser("solve", parents=[common], help="verdict at one pursuer speed")
    s.add_argument("--speed", type=float, required=True, help="pursuer speed")
    c = sub.add_parser("critical-speed", parents=[common], help="bracket of the critical speed ratio")
    c.add_argument("--tol", type=float, default=1e-3, help="bracket resolution (default 1e-3)")
    return p


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    try:
        layout = parse_layout(args.layout)
        if args.command == "solve":
            from .kinematic.solve import solve

            game = Game(layout, args.pursuers, args.speed, args.evader_speed, args.capture_radius)
            print(solve(game, method=args.method).summary())
            return 0
        from .kinematic.critical import critical_speed

        Game(layout, args.pursuers, 1.0, args.evader_speed, args.capture_radius)  # validate early
        start = time.perf_counter()

        def progress(k, sol):
            print(f"  probe k = {k:.6f}: {sol.outcome}", file=sys.stderr, flush=True)

        b = critical_speed(layout, args.pursuers, tol=args.tol, evader_speed=args.evader_speed,
                           capture_radius=args.capture_radius, method=args.method, progress=progress)
        print(f"critical speed ratio k* in [{b.low:.6f}, {b.high:.6f}]")
        print(b.message)
        print(f"time: {time.perf_counter() - start:.2f} s, {len(b.probes)} solves")
        return 0
    except KpdynError as exc:
        print(f"kpdyn: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
