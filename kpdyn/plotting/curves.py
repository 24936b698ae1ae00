"""Curves of critical speeds and win regions (matplotlib). Each function takes computed results and an
optional `ax`, and returns the figure."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_speed_curve"]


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
