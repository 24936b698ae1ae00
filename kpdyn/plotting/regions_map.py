"""The win-region map of a boundary trace (`kpdyn.regions`): three regions over speed ratio and
acceleration, readable in greyscale (each region has its own grey level and hatch)."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["plot_region_map", "plot_boundary_study"]

# fill colour, hatch, label; the fills differ in lightness too, so the map reads in greyscale
_PURSUERS = ("#3b6fb6", "//", "pursuers win (certified strategy)")
_EVADER = ("#e8a33d", "\\\\", "evader wins (certified safe set, ring or angular bound)")
_UNDECIDED = ("#f2f2f2", "", "undecided")


def _dataset(regions):
    if hasattr(regions, "rows"):
        from ..regions.dataset import to_dataset

        return to_dataset(regions)
    return regions


def plot_region_map(regions, ax=None, *, inset: bool = True):
    """Draw a trace (a `WinRegions` or the dataset `kpdyn.regions.open_regions` reads).

    x: `a L / v_e^2` on a log axis (L the shortest lane); y: `k = v_p / v_e`. Between traced
    accelerations the regions are the staircases the certificates prove: a pursuer win at
    `(k, a_i)` holds for every `a >= a_i`, an evader win at `(k, a_i)` for every `a <= a_i`.
    The kinematic bracket is drawn as labelled lines, the traced accelerations as ticks on the
    bottom edge, the layout as an inset. Returns the figure.
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    from .figures import _axes, plot_layout

    ds = _dataset(regions)
    ax = _axes(ax, size=(7.0, 4.6))
    fig = ax.figure
    x = np.asarray(ds["dimensionless"].values, float)
    high = np.asarray(ds["k_high"].values, float)
    low = np.asarray(ds["k_low"].values, float)
    kin_low, kin_high = float(ds.attrs["kinematic_low"]), float(ds.attrs["kinematic_high"])
    finite = np.isfinite(high)
    top = 1.1 * max([float(ds.attrs["k_max"]) if not finite.all() else 0.0, *high[finite], kin_high
                     if math.isfinite(kin_high) else 0.0, *low])
    span = (x[0] / 1.3, x[-1] * 1.3) if len(x) else (1.0, 10.0)
    handles = []
    ax.axhspan(0, top, color=_UNDECIDED[0], zorder=0)
    if len(x):
        # pursuers: from each traced a to the next, k >= k_high(a_i); evader: k <= k_low(a_{i+1})
        px = np.concatenate([x, [span[1]]])
        ph = np.concatenate([np.where(finite, high, top), [high[-1] if finite[-1] else top]])
        ax.fill_between(px, ph, top, step="post", fc=_PURSUERS[0], hatch=_PURSUERS[1], ec="white", lw=0,
                        zorder=1, gid="pursuers")
        ex = np.concatenate([[span[0]], x, [span[1]]])  # past the last row: the kinematic bound holds
        el = np.concatenate([[low[0]], low, [min(kin_low, low[-1])]])
        ax.fill_between(ex, 0, el, step="pre", fc=_EVADER[0], hatch=_EVADER[1], ec="white", lw=0, zorder=1,
                        gid="evader")
        if finite.any():
            handles.append(Patch(fc=_PURSUERS[0], hatch=_PURSUERS[1], ec="white", label=_PURSUERS[2]))
        if (low > 0).any():
            handles.append(Patch(fc=_EVADER[0], hatch=_EVADER[1], ec="white", label=_EVADER[2]))
        if (~finite).any() or (high - low > 0).any():
            handles.append(Patch(fc=_UNDECIDED[0], ec="0.6", lw=0.5, label=_UNDECIDED[2]))
        ax.plot(x, np.zeros(len(x)), "|", color="k", ms=8, clip_on=False, zorder=5, gid="rows")
        handles.append(Line2D([], [], color="k", marker="|", ls="none", ms=8, label="traced accelerations"))
        none = ~finite
        if none.any():
            ax.plot(x[none], np.full(none.sum(), 0.97), "v", color="k", ms=5, zorder=5, gid="no-win",
                    transform=ax.get_xaxis_transform())  # a mark at the top edge, not a value
            handles.append(Line2D([], [], color="k", marker="v", ls="none", ms=5,
                                  label=f"no pursuer win up to k = {float(ds.attrs['k_max']):g}"))
    if math.isfinite(kin_high):
        ax.axhline(kin_high, color="k", ls="--", lw=1.0, zorder=3, gid="kinematic-high")
        ax.annotate(f"kinematic k_high = {kin_high:.3f}", (1.0, kin_high), xycoords=("axes fraction", "data"),
                    xytext=(-4, 3), textcoords="offset points", ha="right", va="bottom", fontsize=7,
                    bbox=dict(fc="white", ec="none", pad=0.5, alpha=0.8))
        handles.append(Line2D([], [], color="k", ls="--", lw=1.0, label="kinematic limit (pursuers, a = inf)"))
    if kin_low > 0:
        ax.axhline(kin_low, color="k", ls=":", lw=1.0, zorder=3, gid="kinematic-low")
        ax.annotate(f"kinematic k_low = {kin_low:.3f}", (1.0, kin_low), xycoords=("axes fraction", "data"),
                    xytext=(-4, -3), textcoords="offset points", ha="right", va="top", fontsize=7,
                    bbox=dict(fc="white", ec="none", pad=0.5, alpha=0.8))
        handles.append(Line2D([], [], color="k", ls=":", lw=1.0, label="kinematic limit (evader, a = inf)"))
    ax.set_xscale("log")
    ax.set_xlim(*span)
    ax.set_ylim(0, top)
    ax.set_xlabel("acceleration a L / v_e^2 (L: shortest lane)", fontsize=9)
    ax.set_ylabel("speed ratio k = v_p / v_e", fontsize=9)
    waits = "" if int(ds.attrs.get("evader_waits", 1)) else ", evader may not wait"
    ax.set_title(f"{ds.attrs['layout']}, m = {int(ds.attrs['pursuers'])}, r = {float(ds.attrs['capture_radius']):g}"
                 f"{waits}: who wins", fontsize=10)
    ax.legend(handles=handles, fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0,
              frameon=False)
    if inset:
        from ..layout import Layout

        box = ax.inset_axes([0.02, 0.62, 0.18, 0.26])  # small a, large k: rarely a boundary there
        plot_layout(Layout(np.asarray(ds["anchors"].values, float), ds.attrs["layout"]), box, numbers=False)
        box.set_xticks([])
        box.set_yticks([])
        box.set_facecolor("white")
        box.set_zorder(6)
    fig.tight_layout()
    return fig


def _trace_view(ds, i: int, j: int):
    """The map data of trace `(layout i, pursuers j)` of a boundaries study's dataset."""
    import xarray as xr

    sel = ds.isel(layout=i, pursuers=j)
    keep = np.isfinite(sel["acceleration"].values)
    anchors = sel["anchors"].values
    anchors = anchors[np.isfinite(anchors).all(axis=1)]
    return xr.Dataset(
        {"dimensionless": (("acceleration",), sel["dimensionless"].values[keep]),
         "k_high": (("acceleration",), sel["k_high"].values[keep]),
         "k_low": (("acceleration",), sel["k_low"].values[keep]),
         "anchors": (("anchor", "xy"), anchors)},
        attrs={"layout": str(ds["layout"].values[i]), "pursuers": int(ds["pursuers"].values[j]),
               "capture_radius": float(ds.attrs["capture_radius"]), "evader_waits": 1,
               "kinematic_low": float(sel["kinematic_low"]), "kinematic_high": float(sel["kinematic_high"]),
               "k_max": float(ds.attrs.get("k_max", 2.0))})


def plot_boundary_study(ds):
    """One win-region map per (layout, pursuers) of a `mode = "boundaries"` study. Returns the figure."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    nl, nm = ds.sizes["layout"], ds.sizes["pursuers"]
    fig = Figure(figsize=(9.5 * nm, 4.6 * nl))
    FigureCanvasAgg(fig)
    axes = fig.subplots(nl, nm, squeeze=False)
    for i in range(nl):
        for j in range(nm):
            plot_region_map(_trace_view(ds, i, j), axes[i, j])
    fig.tight_layout()
    return fig
