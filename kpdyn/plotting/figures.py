"""Figures of layouts, interception regions, formations, transitions, strategies and simulated
games (matplotlib, imported only inside the functions).

Every function takes computed results and an optional `ax`, draws on it (on a new Agg figure
when `ax` is None, without touching pyplot's global state) and returns the figure. The style
follows the paper's figures: lanes as red dotted lines, interception regions light blue,
pursuers as circles.
"""

from __future__ import annotations

import numpy as np

from ..numerics import MARGIN_TOL

__all__ = ["plot_layout", "plot_regions", "plot_formation", "plot_transition", "plot_strategy", "plot_timeline",
           "formation_regions", "game_title"]

_LANE_STYLE = {"color": "tab:red", "lw": 0.6, "ls": ":", "alpha": 0.7}
_REGION = "#9ecae1"  # light blue


def _axes(ax, size=(5.0, 5.0)):
    if ax is not None:
        return ax
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size)
    FigureCanvasAgg(fig)
    return fig.add_subplot()


def _layout_of(obj):
    return obj.layout if hasattr(obj, "layout") else obj


def _finish(ax, layout, pad=0.25):
    p = layout.anchors
    lo, hi = p.min(axis=0), p.max(axis=0)
    margin = pad * max(hi - lo)
    ax.set_xlim(lo[0] - margin, hi[0] + margin)
    ax.set_ylim(lo[1] - margin, hi[1] + margin)
    ax.set_aspect("equal")
    return ax.figure


def _pursuer_radius(game) -> float:
    return max(game.capture_radius, 0.035 * game.layout.scale)


def game_title(game) -> str:
    """`layout, m, k, r` of `game` in one line, for titles (k = v_p / v_e, r in distance units)."""
    return (f"{game.layout.name or 'layout'}, m = {game.pursuers}, k = v_p/v_e = {game.speed_ratio:.4g}, "
            f"r = {game.capture_radius:g}")


def _side_legend(ax):
    """The legend to the right of the axes, so that it never hides an anchor or a pursuer."""
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, frameon=False)


_BALL = {"marker": "*", "color": "tab:red", "mec": "k", "mew": 0.8, "ms": 13, "ls": "none"}  # never an anchor dot


def plot_layout(layout, ax=None, *, lanes: bool = True, numbers: bool = True, lane_style=None):
    """Anchors numbered, and (with `lanes`) every lane as a thin line. `layout`: a Layout or Game."""
    layout = _layout_of(layout)
    ax = _axes(ax)
    p = layout.anchors
    if lanes:
        from matplotlib.collections import LineCollection

        segs = [(p[i], p[j]) for i in range(layout.n) for j in range(i + 1, layout.n)]
        style = dict(_LANE_STYLE if lane_style is None else lane_style)
        ax.add_collection(LineCollection(segs, colors=style.pop("color"), linewidths=style.pop("lw"),
                                         linestyles=style.pop("ls"), gid="lanes", **style))
    ax.plot(p[:, 0], p[:, 1], "o", color="k", ms=5, zorder=5, gid="anchors")
    if numbers:
        c = p.mean(axis=0)
        off = 0.07 * layout.scale
        for i, q in enumerate(p):
            d = q - c
            d = d / np.hypot(*d) if np.hypot(*d) > 0 else np.array([0.0, 1.0])
            ax.text(*(q + off * d), str(i), ha="center", va="center", fontsize=9, zorder=6)
    return _finish(ax, layout)


def plot_regions(game, lanes=None, ax=None, *, alpha: float = 0.12, color=None):
    """Interception regions of `lanes` (default every lane) as translucent polygons, coloured by
    the lane's source anchor (or all in `color`)."""
    from matplotlib.patches import Polygon

    from ..kinematic.regions import region_polygon

    ax = _axes(ax)
    plot_layout(game.layout, ax)
    lanes = game.layout.lanes if lanes is None else tuple(lanes)
    for lane in lanes:
        c = color or f"C{lane.source % 10}"
        ax.add_patch(Polygon(region_polygon(game, lane), closed=True, fc=c, ec=c, alpha=alpha, lw=0.5,
                             gid="region"))
    return _finish(ax, game.layout)


def _clip(subject: np.ndarray, clip: np.ndarray) -> np.ndarray:
    """Intersection of two convex polygons given counter-clockwise (Sutherland-Hodgman)."""
    out = subject
    for a, b in zip(clip, np.roll(clip, -1, axis=0)):
        if len(out) == 0:
            break
        edge = b - a
        side = edge[0] * (out[:, 1] - a[1]) - edge[1] * (out[:, 0] - a[0])
        pts = []
        for k in range(len(out)):
            p, q, sp, sq = out[k], out[(k + 1) % len(out)], side[k], side[(k + 1) % len(out)]
            if sp >= 0:
                pts.append(p)
            if (sp >= 0) != (sq >= 0):
                pts.append(p + (q - p) * (sp / (sp - sq)))
        out = np.array(pts).reshape(-1, 2)
    return out


def formation_regions(game, formation, *, tol: float = MARGIN_TOL) -> list[np.ndarray]:
    """For each pursuer of `formation` (a `Formation` or positions `(m, 2)`), the polygon where it
    blocks every lane of its group (empty `(0, 2)` if it blocks none): the paper's light-blue
    regions. Inner polygons of `region_polygon`, intersected."""
    from ..kinematic.regions import region_polygon

    _, groups = _formation_parts(game, formation, tol)
    out = []
    for group in groups:
        poly = np.zeros((0, 2))
        for i, lane in enumerate(group):
            piece = region_polygon(game, lane, segments=96)
            poly = piece if i == 0 else _clip(poly, piece)
        out.append(poly)
    return out


def _formation_parts(game, formation, tol):
    from ..kinematic.regions import lane_margin

    if hasattr(formation, "groups"):
        return np.asarray(formation.positions, float), list(formation.groups)
    x = np.asarray(formation, float).reshape(-1, 2)
    scale = tol * game.layout.scale
    groups = [tuple(l for l in game.layout.lanes if lane_margin(game, l, xj) >= scale) for xj in x]
    return x, groups


def plot_formation(game, formation, ax=None, *, color: str = "tab:blue", label: str | None = None,
                   lane_regions: bool = False, tol: float = MARGIN_TOL, legend: str | None = None):
    """A formation in the style of the paper's Figure 1: each pursuer's common region (light
    blue: where it blocks every lane of its group), the pursuers as circles and, with
    `lane_regions`, the region of every lane it blocks (faint).

    `formation`: a `kpdyn.kinematic.Formation` (its groups say which pursuer blocks which lanes)
    or positions `(m, 2)` (each pursuer then blocks the lanes it has margin >= `tol` on).
    `label` is the title; `legend`, if given, names the pursuers in the axes' legend (e.g. "hub").
    """
    from matplotlib.patches import Circle, Polygon

    from ..kinematic.regions import region_polygon

    ax = _axes(ax)
    positions, groups = _formation_parts(game, formation, tol)
    plot_layout(game.layout, ax)
    if lane_regions:
        for lane in {lane for group in groups for lane in group}:
            ax.add_patch(Polygon(region_polygon(game, lane), closed=True, fc=_REGION, ec="none", alpha=0.15,
                                 gid="region"))
    for poly in formation_regions(game, formation, tol=tol):
        if len(poly) >= 3:
            ax.add_patch(Polygon(poly, closed=True, fc=_REGION, ec="tab:blue", lw=0.8, alpha=0.6, gid="group"))
    rad = _pursuer_radius(game)
    for j, x in enumerate(positions):
        ax.add_patch(Circle(x, rad, fc=color, ec="k", lw=0.8, zorder=7, gid="pursuer"))
    if legend:
        ax.plot([], [], "o", color=color, mec="k", ms=9, label=legend)
        ax.plot([], [], "s", color=_REGION, mec="tab:blue", ms=9, alpha=0.6, label="where each pursuer blocks its lanes")
        ax.legend(fontsize=8, loc="lower right")
    if label is None and hasattr(formation, "label"):
        label = formation.label
    if label:
        ax.set_title(label, fontsize=10)
    return _finish(ax, game.layout)


def plot_transition(starts, targets, ax=None, *, color: str = "tab:orange", label: str | None = None,
                    radius: float | None = None):
    """Arrows from `starts[j]` to `targets[j]` (`(m, 2)`), hollow circles at the starts and filled
    ones at the targets. Pursuer `j` moves to `targets[j]` (assign first with
    `kpdyn.kinematic.bottleneck_transition` for identical pursuers)."""
    from matplotlib.patches import Circle, FancyArrowPatch

    fresh = ax is None
    ax = _axes(ax)
    x0 = np.asarray(starts, float).reshape(-1, 2)
    x1 = np.asarray(targets, float).reshape(-1, 2)
    if x0.shape != x1.shape:
        from ..errors import InvalidInputError

        raise InvalidInputError(f"targets must have the shape of starts {x0.shape}, got {x1.shape}")
    span = max(float(np.ptp(np.vstack([x0, x1]), axis=0).max()), 1e-9)
    rad = 0.03 * span if radius is None else radius
    for a, b in zip(x0, x1):
        ax.add_patch(Circle(a, rad, fc="none", ec=color, lw=1.2, zorder=7, gid="start"))
        ax.add_patch(Circle(b, rad, fc=color, ec="k", lw=0.8, zorder=7, gid="target"))
        if np.hypot(*(b - a)) > 0:
            ax.add_patch(FancyArrowPatch(a, b, arrowstyle="-|>", mutation_scale=10, color=color, lw=1.2,
                                         shrinkA=0, shrinkB=0, zorder=6, gid="transition"))
    if label:
        ax.plot([], [], color=color, label=label)
        ax.legend(fontsize=8, loc="lower right")
    if fresh:
        pts = np.vstack([x0, x1])
        lo, hi = pts.min(axis=0) - 3 * rad, pts.max(axis=0) + 3 * rad
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_aspect("equal")
    return ax.figure


def plot_strategy(game, strategy, anchor=None, ax=None):
    """Nodes of `strategy` at `anchor` (default every anchor), pursuers coloured by rank, with an
    arrow along each reposition edge (solid; dashed to the anchor for a close-in node), the hub
    as large hollow circles and the resting ball as a red star. The title states layout, m, k
    and r; the legend names ranks, edges, hub and ball. Returns the figure."""
    from matplotlib import colormaps
    from matplotlib.patches import FancyArrowPatch

    fresh = ax is None
    ax = _axes(ax, size=(7.2, 5.0))
    plot_layout(game.layout, ax)
    nodes = [nd for nd in strategy.nodes if anchor is None or nd.anchor == anchor]
    top = max((nd.rank for nd in strategy.nodes), default=0)
    cmap = colormaps["viridis"]
    p = game.layout.anchors
    kinds = set()
    for nd in nodes:
        c = cmap(nd.rank / max(top, 1))
        x = np.asarray(nd.positions, float)
        ax.plot(x[:, 0], x[:, 1], "o", color=c, ms=5, zorder=7, gid="node")
        if nd.reposition is None:
            ends, style = np.repeat(p[nd.anchor][None, :], len(x), axis=0), "--"
        else:
            ends, style = np.asarray(strategy.nodes[nd.reposition].positions, float), "-"
        for a, b in zip(x, ends):
            if np.hypot(*(b - a)) > 0:
                kinds.add(style)
                ax.add_patch(FancyArrowPatch(a, b, arrowstyle="-|>", mutation_scale=8, color=c, lw=0.9, ls=style,
                                             zorder=6, gid="reposition"))
    ranks = sorted({nd.rank for nd in nodes})
    shown = ranks if len(ranks) <= 6 else [ranks[0], *ranks[len(ranks) // 3::max(1, len(ranks) // 3)][:3], ranks[-1]]
    for r in sorted(set(shown)):
        ax.plot([], [], "o", color=cmap(r / max(top, 1)), label=f"node of rank {r}")
    if "-" in kinds:
        ax.plot([], [], "-", color="0.3", lw=0.9, label="reposition (ball resting)")
    if "--" in kinds:
        ax.plot([], [], "--", color="0.3", lw=0.9, label="close-in to the ball")
    if strategy.hub is not None:
        for x in np.asarray(strategy.hub, float):
            ax.plot(*x, "o", mfc="none", mec="tab:blue", mew=1.5, ms=14, zorder=8, gid="hub")
        ax.plot([], [], "o", mfc="none", mec="tab:blue", mew=1.5, ms=10, label="hub")
    ax.plot([], [], "o", color="k", ms=5, label="anchor")
    where = "every anchor" if anchor is None else f"anchor {anchor}"
    if anchor is not None:
        ax.plot(*p[anchor], zorder=9, gid="ball", label=f"ball (resting at anchor {anchor})", **_BALL)
    ax.set_title(f"{game_title(game)}\nstrategy nodes at {where} ({len(nodes)} of {len(strategy.nodes)})",
                 fontsize=9)
    _side_legend(ax)
    fig = _finish(ax, game.layout)
    if fresh:
        fig.subplots_adjust(left=0.08, right=0.7, top=0.9, bottom=0.08)
    return fig


def plot_timeline(timeline, times=None, ax=None, *, samples: int = 600):
    """Paths of the pursuers (coloured) and the ball (black) over `times` (default `samples`
    instants over the game plus every event time); circles at the start, a star at the capture."""
    fresh = ax is None
    ax = _axes(ax, size=(7.2, 5.0))
    game = timeline.game
    plot_layout(game.layout, ax, lane_style={"color": "0.7", "lw": 0.4, "ls": "-"})
    if times is None:
        times = np.union1d(np.linspace(0.0, timeline.end_time, samples), timeline.event_times())
    ball, pursuers = timeline.sample(times)
    ax.plot(ball[:, 0], ball[:, 1], "-", color="k", lw=1.6, label="ball path", gid="path")
    ax.plot(*ball[0], zorder=9, label="ball at the start", **_BALL)
    for j in range(pursuers.shape[1]):
        c = f"C{j % 10}"
        ax.plot(pursuers[:, j, 0], pursuers[:, j, 1], "-", color=c, lw=1.2, label=f"pursuer {j}", gid="path")
        ax.plot(*pursuers[0, j], "o", mfc="none", mec=c, ms=7)
        ax.plot(*pursuers[-1, j], "o", color=c, ms=6)
    if timeline.captured:
        ax.plot(*timeline.capture_point, "*", color="gold", mec="k", ms=14, zorder=9, label="capture", gid="capture")
    ax.plot([], [], "o", mfc="none", mec="0.3", ms=7, label="pursuer start")
    ax.plot([], [], "o", color="0.3", ms=6, label="pursuer end")
    ax.set_title(f"{game_title(game)}\n{timeline.summary()}", fontsize=8)
    _side_legend(ax)
    fig = _finish(ax, game.layout)
    if fresh:
        fig.subplots_adjust(left=0.08, right=0.7, top=0.9, bottom=0.08)
    return fig
