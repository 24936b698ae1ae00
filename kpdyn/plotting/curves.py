"""Curves of critical speeds and win regions (matplotlib). Each function takes computed results and an
optional `ax`, and returns the figure."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_speed_curve", "plot_win_regions", "plot_speed_curves"]


def _axes(ax):
    if ax is not None:
        return ax
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt.figure(figsize=(6.0, 4.0)).add_subplot()


def plot_speed_curve(curve, ax=None, *, label: str = ""):
    """`k*(a)` of a `kpdyn.dynamic.SpeedCurve`: the certified highs and lows over the
    dimensionless acceleration `a L / v_e^2` (log axis), beside the kinematic bracket."""
    ax = _axes(ax)
    x = curve.dimensionless
    finite = np.isfinite(curve.high)
    ax.step(x[finite], curve.high[finite], where="post", marker="o", label=f"{label} dynamic high".strip())
    ax.plot(x, curve.low, "v", color="C0", alpha=0.6, label="evader wins below (low)")
    ax.axhline(curve.kinematic_high, color="k", ls="--", lw=1, label="kinematic high")
    ax.axhline(curve.kinematic.low, color="k", ls=":", lw=1, label="kinematic low")
    if not finite.all():
        ax.plot(x[~finite], np.full((~finite).sum(), curve.kinematic_high), "x", color="C3",
                label="no pursuer win certified")
    ax.set_xscale("log")
    ax.set_xlabel("acceleration a L / v_e^2 (L: shortest lane)")
    ax.set_ylabel("speed ratio k = v_p / v_e")
    ax.legend(fontsize=8)
    return ax.figure


_OUTCOME_COLOURS = {-1: "#ffffff", 0: "#d7301f", 1: "#bdbdbd", 2: "#31a354"}
_OUTCOME_NAMES = {-1: "not computed", 0: "evader wins", 1: "undecided", 2: "pursuers win"}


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


def plot_win_regions(ds, ax=None):
    """Win-region maps of a results dataset: speed ratio (y) x acceleration (x, kinematic at the
    right), one panel per (layout, pursuers), coloured by verdict, with the certified `k_high`."""
    from matplotlib.colors import BoundaryNorm, ListedColormap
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
    for i, layout in enumerate(ds["layout"].values):
        for j, m in enumerate(ds["pursuers"].values):
            a = axes[i, j]
            grid = ds["outcome"].isel(layout=i, pursuers=j).values  # (speed, acceleration)
            a.pcolormesh(x, ys, grid, cmap=cmap, norm=norm, edgecolors="white", linewidth=0.3)
            high = _brackets(ds, i, j)[1]
            ok = np.isfinite(high)
            a.plot(np.arange(len(acc))[ok], high[ok], "k_", ms=12, mew=2, label="certified k_high")
            a.set_xticks(np.arange(len(acc)), _acceleration_labels(acc), rotation=60, fontsize=7)
            a.set_title(f"{layout}, m = {m}", fontsize=9)
            if j == 0:
                a.set_ylabel("speed ratio k")
            if i == len(ds["layout"]) - 1:
                a.set_xlabel("acceleration a")
    handles = [Patch(color=_OUTCOME_COLOURS[c], label=_OUTCOME_NAMES[c]) for c in (2, 1, 0)]
    fig.legend(handles=handles, loc="upper center", ncol=3, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    return fig


def plot_speed_curves(ds, ax=None):
    """`k*(a)` brackets of a results dataset, one panel per (layout, pursuers): the certified
    `k_high` and `k_low` per acceleration, the kinematic values as horizontal lines."""
    fig, axes = _panels(ds, ax)
    acc = ds["acceleration"].values
    dyn = ~np.isinf(acc)
    for i, layout in enumerate(ds["layout"].values):
        for j, m in enumerate(ds["pursuers"].values):
            a = axes[i, j]
            low, high, source = _brackets(ds, i, j)
            a.plot(acc[dyn], high[dyn], "o-", label=f"dynamic k_high ({source})")
            a.plot(acc[dyn], low[dyn], "v", color="C0", alpha=0.6, label="k_low")
            if (~dyn).any():
                a.axhline(high[~dyn][0], color="k", ls="--", lw=1, label="kinematic k_high")
                a.axhline(low[~dyn][0], color="k", ls=":", lw=1, label="kinematic k_low")
            if dyn.any():
                a.set_xscale("log")
            a.set_title(f"{layout}, m = {m}", fontsize=9)
            a.set_xlabel("acceleration a")
            if j == 0:
                a.set_ylabel("speed ratio k")
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    return fig
