"""Curves of critical speeds and win regions (matplotlib). Each function takes computed results and an
optional `ax`, and returns the figure."""

from __future__ import annotations

import numpy as np

from ..outcome import NOT_COMPUTED, Outcome

__all__ = ["plot_speed_curve", "plot_win_regions", "plot_speed_curves"]


def _axes(ax):
    if ax is not None:
        return ax
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt.figure(figsize=(6.0, 4.0)).add_subplot()


_SPEED_LABEL = "speed ratio k = v_p / v_e"
_ACCEL_LABEL = "acceleration a L / v_e^2 (L: shortest lane)"


def _log_ticks(ax, values):
    """Major ticks at `values` (the computed accelerations) and no minor labels, so that a log
    axis spanning less than a few decades never prints overlapping minor labels."""
    from matplotlib.ticker import FixedLocator, NullFormatter, NullLocator

    values = np.unique(np.asarray(values, float)[np.isfinite(values)])
    ax.set_xscale("log")
    if len(values):
        ax.xaxis.set_major_locator(FixedLocator(values))
        ax.set_xticks(values, [_short(v) for v in values], rotation=45, fontsize=7)
    ax.xaxis.set_minor_locator(NullLocator())
    ax.xaxis.set_minor_formatter(NullFormatter())


def _short(v: float) -> str:
    return f"{v:.0f}" if 10 <= v < 1e5 else f"{v:.3g}"


def _no_win_row(ax, x, label="no pursuer win certified (a mark, not a value)"):
    """Crosses on the bottom edge of the axes (x in data, y in axes units), each with a "none"
    note: accelerations without a certified pursuer win, drawn at no speed value."""
    if len(x):
        tr = ax.get_xaxis_transform()
        ax.plot(x, np.zeros(len(x)), "x", color="C3", mew=1.8, ms=8, clip_on=False, transform=tr, zorder=9,
                label=label, gid="no-win")
        for xi in x:
            ax.annotate("none", (xi, 0.0), xycoords=tr, xytext=(6, 3), textcoords="offset points", color="C3",
                        fontsize=7, ha="left", va="bottom")


def _figure_legend(fig, handles, labels):
    """One legend above all panels, in as many columns as the figure's width allows, with the
    panels laid out below it (nothing cut off on a one-panel-wide figure)."""
    if not handles:
        fig.tight_layout()
        return
    ncol = max(1, min(len(handles), int(fig.get_figwidth() // 3.0)))
    rows = -(-len(handles) // ncol)
    fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 1.0), ncol=ncol, fontsize=7,
               frameon=False)
    fig.tight_layout(rect=(0, 0, 1, 1 - (0.17 * rows + 0.05) / fig.get_figheight()))


def plot_speed_curve(curve, ax=None, *, label: str = "", title: str | None = None):
    """`k*(a)` of a `kpdyn.dynamic.SpeedCurve`: the certified highs and lows over the
    dimensionless acceleration `a L / v_e^2` (log axis), beside the kinematic bracket.

    Accelerations without a certified pursuer win are crosses in a row at the bottom of the
    axes, not points at a speed. `title` (default: layout, m, r of the curve's kinematic
    bracket when known) goes on top.
    """
    fresh = ax is None
    ax = _axes(ax)
    x = curve.dimensionless
    finite = np.isfinite(curve.high)
    ax.step(x[finite], curve.high[finite], where="post", marker="o", label=f"{label} dynamic high".strip())
    ax.plot(x, curve.low, "v", color="C0", alpha=0.6, label="evader wins below (low)")
    ax.axhline(curve.kinematic_high, color="k", ls="--", lw=1, label="kinematic high")
    ax.axhline(curve.kinematic.low, color="k", ls=":", lw=1, label="kinematic low")
    _no_win_row(ax, x[~finite])
    _log_ticks(ax, x)
    ax.set_xlabel(_ACCEL_LABEL)
    ax.set_ylabel(_SPEED_LABEL)
    if title is None:
        title = _curve_title(curve)
    if title:
        ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, frameon=False)
    if fresh:
        ax.figure.set_size_inches(8.0, 4.2)
        ax.figure.tight_layout()
    return ax.figure


def _curve_title(curve) -> str:
    """Layout, m and r of the game behind `curve` (read off a certified solution, when there is one)."""
    solutions = [b.high_solution for b in (curve.kinematic, *curve.brackets)]
    game = next((sol.game for sol in solutions if sol is not None), None)
    if game is None:
        return "critical speed ratio k* over the acceleration bound"
    return f"{game.layout.name or 'layout'}, m = {game.pursuers}, r = {game.capture_radius:g}: k* over acceleration"


# colour and legend entry by stored outcome code, in legend order
_OUTCOME_COLOURS = {Outcome.PURSUERS.code: "#31a354", Outcome.UNDECIDED.code: "#bdbdbd", Outcome.EVADER.code: "#d7301f",
                    NOT_COMPUTED: "#ffffff"}
_OUTCOME_NAMES = {Outcome.PURSUERS.code: "pursuers win", Outcome.UNDECIDED.code: "undecided",
                  Outcome.EVADER.code: "evader wins", NOT_COMPUTED: "not computed"}


def _panels(ds, ax):
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    nl, nm = ds.sizes["layout"], ds.sizes["pursuers"]
    if ax is not None:
        return ax.figure, np.atleast_2d(np.asarray(ax, dtype=object)).reshape(nl, nm)
    fig, axes = plt.subplots(nl, nm, figsize=(3.2 * nm + 1.0, 2.8 * nl + 0.6), squeeze=False, sharey=True)
    return fig, axes


def _acceleration_labels(acc):
    return ["kin." if np.isinf(a) else f"{a:g}" for a in acc]


def _brackets(ds, i, j):
    """`(low, high, source)` per acceleration: the bisected brackets where the sweep computed
    them, else the ones read off the speed grid."""
    high = ds["k_high"].isel(layout=i, pursuers=j).values
    if np.isnan(high).all() and "k_high_grid" in ds:
        return (ds["k_low_grid"].isel(layout=i, pursuers=j).values,
                ds["k_high_grid"].isel(layout=i, pursuers=j).values, "speed grid")
    return ds["k_low"].isel(layout=i, pursuers=j).values, high, "bisection"


def _shortest_lane(ds, i) -> float:
    p = ds["anchors"].isel(layout=i).values
    p = p[np.isfinite(p).all(axis=1)]
    d = np.hypot(*(p[:, None, :] - p[None, :, :]).transpose(2, 0, 1))
    return float(d[d > 0].min()) if (d > 0).any() else 1.0


def _dimensionless(ds, i):
    """Accelerations of `ds` as `a L / v_e^2` for layout `i` (`inf` stays: the kinematic game)."""
    ve = float(ds.attrs.get("evader_speed", 1.0))
    return ds["acceleration"].values * _shortest_lane(ds, i) / ve ** 2


def _panel_title(ds, layout, m) -> str:
    return f"{layout}, m = {m}, r = {float(ds.attrs.get('capture_radius', 0.0)):g}"


def plot_win_regions(ds, ax=None):
    """Win-region maps of a results dataset: speed ratio `k = v_p / v_e` (y) x acceleration
    `a L / v_e^2` (x, kinematic at the right), one panel per (layout, pursuers), coloured by
    verdict, with the least certified pursuer-win speed as a black bar.

    The legend lists only the verdicts that occur in `ds` (an evader colour appears only where
    an evader certificate was found). Returns the figure.
    """
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    fig, axes = _panels(ds, ax)
    codes = sorted(_OUTCOME_COLOURS)
    cmap = ListedColormap([_OUTCOME_COLOURS[c] for c in codes])
    norm = BoundaryNorm(np.arange(len(codes) + 1) - 1.5, cmap.N)
    acc = ds["acceleration"].values
    speeds = ds["speed"].values
    x = np.arange(len(acc) + 1) - 0.5
    ys = np.concatenate([[speeds[0] - (speeds[1] - speeds[0]) / 2 if len(speeds) > 1 else speeds[0] - 0.05],
                         (speeds[1:] + speeds[:-1]) / 2,
                         [speeds[-1] + (speeds[-1] - speeds[-2]) / 2 if len(speeds) > 1 else speeds[0] + 0.05]])
    sources = set()
    for i, layout in enumerate(ds["layout"].values):
        ticks = ["kinematic" if np.isinf(d) else _short(d) for d in _dimensionless(ds, i)]
        for j, m in enumerate(ds["pursuers"].values):
            a = axes[i, j]
            grid = ds["outcome"].isel(layout=i, pursuers=j).values  # (speed, acceleration)
            a.pcolormesh(x, ys, grid, cmap=cmap, norm=norm, edgecolors="white", linewidth=0.3)
            _, high, source = _brackets(ds, i, j)
            ok = np.isfinite(high)
            if ok.any():
                sources.add(source)
            a.plot(np.arange(len(acc))[ok], high[ok], "k_", ms=12, mew=2, gid="k_high")
            a.set_xticks(np.arange(len(acc)), ticks, rotation=60, fontsize=7)
            a.set_title(_panel_title(ds, layout, m), fontsize=9)
            if j == 0:
                a.set_ylabel(_SPEED_LABEL, fontsize=8)
            if i == len(ds["layout"]) - 1:
                a.set_xlabel("a L / v_e^2 (L: shortest lane)", fontsize=8)
    present = set(np.unique(ds["outcome"].values).tolist())
    handles = [Patch(fc=_OUTCOME_COLOURS[c], ec="0.5", lw=0.5, label=_OUTCOME_NAMES[c])
               for c in _OUTCOME_NAMES if c in present]
    if sources:
        what = {"bisection": "k_high: bisected critical speed (pursuers win from every start)",
                "speed grid": "k_high: least grid speed with a certified pursuer win"}
        handles += [Line2D([], [], color="k", marker="_", ls="none", ms=12, mew=2, label=what[s])
                    for s in sorted(sources)]
    _figure_legend(fig, handles, [h.get_label() for h in handles])
    return fig


def plot_speed_curves(ds, ax=None):
    """`k*(a)` brackets of a results dataset, one panel per (layout, pursuers): the certified
    `k_high` and `k_low` per acceleration `a L / v_e^2`, the kinematic values as horizontal
    lines, crosses in a row at the bottom where no pursuer win is certified.

    A kinematic-only study has no acceleration axis: each panel shows the kinematic bracket and
    says so. Returns the figure.
    """
    fig, axes = _panels(ds, ax)
    acc = ds["acceleration"].values
    dyn = ~np.isinf(acc)
    for i, layout in enumerate(ds["layout"].values):
        x = _dimensionless(ds, i)
        for j, m in enumerate(ds["pursuers"].values):
            a = axes[i, j]
            low, high, source = _brackets(ds, i, j)
            if dyn.any():
                won = dyn & np.isfinite(high)
                a.plot(x[won], high[won], "o-", label=f"dynamic k_high ({source})")
                a.plot(x[dyn], low[dyn], "v", color="C0", alpha=0.6, label="k_low (evader wins below)")
                _no_win_row(a, x[dyn & ~np.isfinite(high)])
                _log_ticks(a, x[dyn])
                a.set_xlabel(_ACCEL_LABEL, fontsize=8)
            else:
                a.set_xticks([])
                a.text(0.5, 0.5, "kinematic-only study:\nno acceleration axis", transform=a.transAxes,
                       ha="center", va="center", fontsize=8, color="0.4")
            if (~dyn).any():
                kin_high, kin_low = high[~dyn][0], low[~dyn][0]
                if np.isfinite(kin_high):
                    a.axhline(kin_high, color="k", ls="--", lw=1, label="kinematic k_high")
                if np.isfinite(kin_low) and kin_low > 0:
                    a.axhline(kin_low, color="k", ls=":", lw=1, label="kinematic k_low")
            a.set_title(_panel_title(ds, layout, m), fontsize=9)
            if j == 0:
                a.set_ylabel(_SPEED_LABEL, fontsize=8)
    handles = {}
    for a in np.ravel(axes):
        for h, lab in zip(*a.get_legend_handles_labels()):
            handles.setdefault(lab, h)
    _figure_legend(fig, list(handles.values()), list(handles))
    return fig
