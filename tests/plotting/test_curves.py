"""kpdyn.plotting.curves: win-region maps and k*(a) curves say what they show (legends, titles,
markers), on datasets built without solving anything."""

from pathlib import Path

import numpy as np
import pytest

from kpdyn.study import parse
from kpdyn.study.results import to_dataset

pytest.importorskip("matplotlib")
from kpdyn.plotting import plot_speed_curves, plot_win_regions  # noqa: E402

STUDY = """
[study]
name = "synthetic"
capture_radius = 0.02
critical_speed = false
[grid]
pursuers = [1, 2]
speeds = [0.2, 0.5, 0.9]
accelerations = {accelerations}
[[layouts]]
regular = 4
"""


def dataset(outcomes, accelerations='["kinematic", 10, 100]'):
    """Every verdict cell gets `outcomes(s, a)`, one of "evader", "undecided", "pursuers"."""
    study = parse(STUDY.format(accelerations=accelerations), path=Path("synthetic.toml"))
    nl, nm, ns, na = study.shape
    records = {("verdict", 0, m, s, a): {"outcome": outcomes(s, a), "seconds": 0.0, "message": ""}
               for m in range(nm) for s in range(ns) for a in range(na)}
    return to_dataset(study, records)


def legend_texts(fig):
    return [t.get_text() for leg in fig.legends + [a.get_legend() for a in fig.axes if a.get_legend()]
            for t in leg.get_texts()]


def test_regions_legend_lists_only_verdicts_that_occur():
    no_evader = dataset(lambda s, a: "pursuers" if s == 2 else "undecided")
    texts = legend_texts(plot_win_regions(no_evader))
    assert "evader wins" not in texts and "not computed" not in texts
    assert "pursuers win" in texts and "undecided" in texts
    assert any(t.startswith("k_high") for t in texts)  # the black bars are named
    with_evader = dataset(lambda s, a: "evader" if s == 0 else "pursuers")
    texts = legend_texts(plot_win_regions(with_evader))
    assert "evader wins" in texts and "undecided" not in texts


def test_titles_state_layout_m_and_r():
    ds = dataset(lambda s, a: "pursuers")
    for plot in (plot_win_regions, plot_speed_curves):
        titles = [a.get_title() for a in plot(ds).axes]
        assert titles == ["regular:4, m = 1, r = 0.02", "regular:4, m = 2, r = 0.02"]


def test_no_win_marks_sit_on_the_axis_edge_and_log_axes_have_no_minor_labels():
    fig = plot_speed_curves(dataset(lambda s, a: "pursuers" if a >= 1 else "undecided"))
    fig.canvas.draw()
    ax = fig.axes[0]
    (marks,) = [line for line in ax.lines if line.get_gid() == "no-win"]
    assert np.all(marks.get_ydata() == 0) and marks.get_transform() is not ax.transData  # y in axes units
    assert len(marks.get_xdata()) == 1  # only a = 10 (accelerations ascend, the kinematic row last)
    assert all(not t.get_text() for t in ax.xaxis.get_minorticklabels())
    assert "no pursuer win certified" in " ".join(legend_texts(fig))


def test_kinematic_only_study_gives_no_empty_axis():
    fig = plot_speed_curves(dataset(lambda s, a: "pursuers" if s > 0 else "evader", accelerations='["kinematic"]'))
    ax = fig.axes[0]
    assert any("kinematic-only" in t.get_text() for t in ax.texts)
    assert "kinematic k_high" in legend_texts(fig)
    assert ax.get_xscale() == "linear"
