"""The paper's figures, redrawn from kpdyn's certified results.

    python examples/04_paper_figures.py --out DIR [--quick]

figure1.png: the pentagon with two pursuers at k = 0.32 (paper, Figure 1): the hub of the
certified strategy (blue: the cut formation {2, 3} | {0, 1, 4}), where the pursuers walk when
the ball rests at anchor 0 (red), at anchor 2 (yellow), and the reply to the pass 2 -> 3 (light
blue). formations_*.png: formations against i = ceil(n/2) .. 1 adjacent anchors (the paper's
Figures 2-5) and the exact bottleneck transitions between consecutive ones. The formations are
kpdyn's largest-margin representatives, so the transition lengths are not a feasibility test
(the certified strategies choose other points); `solve` is the test. `--quick`: figure 1 and the
pentagon's formations only.
"""

import argparse
from pathlib import Path

import numpy as np

import kpdyn
from kpdyn.kinematic import bottleneck_transition
from kpdyn.kinematic.formations import cut_lanes, formation_for_lanes, leaving_lanes
from kpdyn.plotting import game_title, plot_formation, plot_layout, plot_transition

CASES = [("regular:5", 2, 0.32), ("regular:6", 3, 0.27), ("regular:7", 3, 0.28), ("uneven:7", 3, 0.4)]


def uneven_heptagon(seed: int = 1) -> kpdyn.Layout:
    """A seeded perturbed heptagon: angles jittered by up to a quarter step, radii in [0.55, 1.15]
    (seed 1 puts anchor 2 inside the hull of the others: a non-convex placement)."""
    rng = np.random.default_rng(seed)
    n = 7
    angles = np.pi / 2 + 2 * np.pi * np.arange(n) / n + rng.uniform(-0.25, 0.25, n) * 2 * np.pi / n
    radii = rng.uniform(0.55, 1.15, n)
    return kpdyn.Layout(np.column_stack([radii * np.cos(angles), radii * np.sin(angles)]), name=f"uneven:7 seed {seed}")


def node_at(strategy, anchor, positions):
    return next(i for i, nd in enumerate(strategy.nodes) if nd.anchor == anchor and np.array_equal(nd.positions, positions))


def figure1(out: Path, figure):
    game = kpdyn.Game(kpdyn.regular_polygon(5), pursuers=2, pursuer_speed=0.32)
    # the every-anchor search: its hub strategy is the paper's (at anchor 0 the hub repositions
    # before closing in); the rotation-symmetric one finds a hub that closes in at anchor 0 at once
    st = kpdyn.solve(game, symmetric=False).strategy
    hub = np.asarray(st.hub)
    cut = formation_for_lanes(game, cut_lanes(game, {2, 3}))  # its groups say who blocks what
    same = cut is not None and np.allclose(np.sort(cut.positions, axis=0), np.sort(hub, axis=0), atol=1e-9)
    ax = figure(1, 1, (6, 6.8))[0]
    plot_formation(game, cut if same else hub, ax, label=f"kpdyn's Figure 1: {game_title(game)}",
                   legend="hub" + (": cut formation {2, 3} | {0, 1, 4}" if same else ""))
    red = st.nodes[st.nodes[node_at(st, 0, hub)].reposition]
    at2 = st.nodes[node_at(st, 2, hub)]
    yellow = st.nodes[at2.reposition]
    light = st.nodes[at2.responses[3]]
    plot_transition(hub, red.positions, ax, color="tab:red", label="ball at 0: close in")
    plot_transition(hub, yellow.positions, ax, color="gold", label="ball at 2: close in")
    plot_transition(yellow.positions, light.positions, ax, color="lightskyblue", label="pass 2 -> 3: reply")
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.05), ncol=2, frameon=False)  # off the anchors
    ax.figure.savefig(out / "figure1.png", dpi=120)
    return {"hub": hub, "red": red.positions, "yellow": yellow.positions}


def formation_row(spec, m, k, out: Path, figure):
    layout = uneven_heptagon() if spec == "uneven:7" else kpdyn.regular_polygon(int(spec.split(":")[1]))
    game = kpdyn.Game(layout, pursuers=m, pursuer_speed=k)
    n = game.layout.n
    sizes = list(range((n + 1) // 2, 0, -1))
    axes = figure(1, len(sizes) + 1, (3.2 * (len(sizes) + 1), 3.4))
    found = []
    for ax, size in zip(axes, sizes):
        offsets = range(-((size - 1) // 2), size // 2 + 1)  # adjacent anchors, centred on anchor c
        f, side = None, []
        for c in range(n):  # anchor 0 first, the next centre if no formation exists there
            side = sorted((c + i) % n for i in offsets)
            f = formation_for_lanes(game, leaving_lanes(game, side), label=f"against {size} state(s) {side}")
            if f is not None:
                break
        (plot_formation(game, f, ax) if f is not None else plot_layout(game.layout, ax))
        found.append(f)
    plot_layout(game.layout, axes[-1])
    reach = k * game.evader_speed * min(game.pass_time(s, t) for s in range(n) for t in range(n) if s != t)
    worst = 0.0
    for a, b, c in zip(found, found[1:], range(len(found))):
        if a is None or b is None:
            continue
        perm, dist = bottleneck_transition(a.positions, b.positions)
        worst = max(worst, dist)
        plot_transition(a.positions, b.positions[perm], axes[-1], color=f"C{c}")
    axes[-1].set_title(f"transitions: longest {worst:.2f}, v_p T_min {reach:.2f}", fontsize=9)
    name = spec.replace(":", "")
    axes[0].figure.suptitle(game_title(game), fontsize=10)
    axes[0].figure.savefig(out / f"formations_{name}_{m}.png", dpi=100)
    return found, worst, reach


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, type=Path)
    ap.add_argument("--cases", default=",".join(c[0] for c in CASES))
    ap.add_argument("--quick", action="store_true", help="figure 1 and the pentagon's formations only (--cases regular:5)")
    args = ap.parse_args(argv)
    if args.quick:
        args.cases = CASES[0][0]
    args.out.mkdir(parents=True, exist_ok=True)
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    def figure(rows, cols, size):
        fig = Figure(figsize=size, layout="constrained")
        FigureCanvasAgg(fig)
        return list(np.ravel(fig.subplots(rows, cols)))

    corners = figure1(args.out, figure)
    print("figure1: hub", np.round(corners["hub"], 3).tolist(), "anchor-0 close-in", np.round(corners["red"], 3).tolist())
    wanted = set(args.cases.split(","))
    for spec, m, k in CASES:
        if spec in wanted:
            found, worst, reach = formation_row(spec, m, k, args.out, figure)
            print(f"{spec:10} m={m} k={k}: formations {sum(f is not None for f in found)}/{len(found)}, "
                  f"longest transition {worst:.3f}, v_p * shortest pass time {reach:.3f}")
    return sorted(p.name for p in args.out.glob("*.png"))


if __name__ == "__main__":
    print(main())
