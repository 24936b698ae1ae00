"""The pentagon with two pursuers (paper, section 5): a certified strategy, printed node by node.

    python examples/02_pentagon_strategy.py [--speed 0.32]
"""

import argparse

import numpy as np

import kpdyn


def describe(strategy, limit=12):
    """One line per node: anchor, rank, positions, where it moves and how it answers passes."""
    lines = []
    for i, node in enumerate(strategy.nodes[:limit]):
        pos = " ".join(f"({x:+.3f},{y:+.3f})" for x, y in node.positions)
        move = "closes in" if node.reposition is None else f"reposition -> node {node.reposition}"
        answers = ", ".join(f"{t}->node {j}" for t, j in sorted(node.responses.items()))
        lines.append(f"node {i:3d} anchor {node.anchor} rank {node.rank:2d} {pos}  {move}"
                     + (f"; passes: {answers}" if answers else ""))
    return lines


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--speed", type=float, default=0.32)
    args = ap.parse_args(argv)
    game = kpdyn.Game(kpdyn.regular_polygon(5), pursuers=2, pursuer_speed=args.speed)
    sol = kpdyn.solve(game)
    print(sol.summary())
    if sol.strategy is None:
        return sol
    if sol.strategy.hub is not None:
        print("hub:", np.round(sol.strategy.hub, 3).tolist())
    print("\n".join(describe(sol.strategy)))
    report = kpdyn.check_strategy(game, sol.strategy)
    print(f"independent check: ok={report.ok}, {report.nodes_checked} nodes, {report.edges_checked} edges")
    return sol


if __name__ == "__main__":
    main()
