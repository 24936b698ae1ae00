"""Boundary tracing (`kpdyn.regions`): monotone, certified points, a failed probe beside each
boundary, the stop rules, bad input, and the saved trace re-checks point by point."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from kpdyn.errors import InvalidInputError, KpdynError
from kpdyn.layout import regular_polygon
from kpdyn.regions import RegionsProblem, trace_regions
from kpdyn.regions.dataset import open_regions, recheck_saved, save
from kpdyn.regions.trace import RegionRow, _closure, _Tracer

TRIANGLE = RegionsProblem(regular_polygon(3), 1, capture_radius=0.05, tol=0.05, dynamic_evader=False)


@pytest.fixture(scope="module")
def trace():
    return trace_regions(TRIANGLE, (3.0, 30.0), rows=2, width=0.1, max_rows=3)


def test_both_boundaries_never_increase_with_acceleration(trace):
    a, high, low = trace.accelerations, trace.k_high, trace.k_low
    assert np.all(np.diff(a) > 0) and len(a) >= 2
    assert np.all(np.diff(high) <= 0) and np.all(np.diff(low) <= 0)
    assert trace.kinematic.high <= high.min() and trace.kinematic.low <= low.min()
    assert np.all(low < high)


def test_every_point_rechecks_in_its_own_game(trace):
    tracer = _Tracer(TRIANGLE, None)
    for row in (*trace.rows, trace.kinematic):
        assert tracer.strategy_holds(row.high_solution, row.high, row.acceleration), row
        assert tracer.certificate_holds(row.low_certificate, row.low, row.acceleration), row
        # a certificate is not accepted where it claims nothing: the evader's above its bound
        assert not tracer.certificate_holds(row.low_certificate, row.high, row.acceleration)


def test_each_boundary_is_within_tol_of_an_uncertified_probe(trace):
    tracer = _Tracer(TRIANGLE, None)
    for row in trace.rows:
        if math.isnan(row.high_failed):  # the search began at the evader's bound and won at once
            assert row.low < row.high <= row.low + TRIANGLE.tol + 1e-12
            continue
        assert row.high_failed < row.high <= row.high_failed + TRIANGLE.tol + 1e-12
        own = [p for p in trace.probes if p.acceleration == row.acceleration and p.k == row.high_failed]
        if own:  # the failure was probed in this row: solving again does not certify it
            assert not own[0].won
            assert tracer.pursuer_probe(row.high_failed, row.acceleration) is None


def test_the_probes_are_recorded(trace):
    assert trace.probes and all(p.seconds >= 0 for p in trace.probes)
    assert {p.side for p in trace.probes} == {"pursuers"}  # no position-velocity grid asked for
    assert all(p.won == (p.k >= r.high) for r in trace.rows for p in trace.probes
               if p.acceleration == r.acceleration and r.high_source == "probe" and p.k in (r.high, r.high_failed))


def test_stop_rules():
    short = trace_regions(TRIANGLE, (3.0, 30.0), rows=2, width=1e-3, max_rows=2)
    assert len(short.rows) == 2 and "max_rows" in short.stopped
    spent = trace_regions(TRIANGLE, (3.0, 30.0), rows=2, width=1e-3, max_rows=8, budget=1e-6)
    assert len(spent.rows) == 2 and "budget" in spent.stopped


def test_a_contradiction_is_refused():
    tracer = _Tracer(TRIANGLE, None)
    row = RegionRow(5.0, 0.4, None, "probe", 0.35, 0.45, None, "probe", math.nan)
    with pytest.raises(KpdynError, match="contradiction"):
        _closure(tracer, [row])


@pytest.mark.parametrize("kwargs, field", [
    (dict(accelerations=(-1.0, 2.0)), "accelerations"), (dict(accelerations=(1.0, math.inf)), "accelerations"),
    (dict(accelerations="fast"), "accelerations"), (dict(rows=0), "rows"), (dict(width=-0.1), "width"),
    (dict(budget=float("nan")), "budget"), (dict(min_ratio=1.0), "min_ratio")])
def test_bad_trace_options(kwargs, field):
    kwargs = {"accelerations": (1.0, 10.0), **kwargs}
    with pytest.raises(InvalidInputError, match=field):
        trace_regions(TRIANGLE, kwargs.pop("accelerations"), **kwargs)


@pytest.mark.parametrize("kwargs, field", [(dict(tol=2.0), "tol"), (dict(tol=0.0), "tol"), (dict(k_max=-1), "k_max"),
                                           (dict(h=0.0), "h"), (dict(method="fast"), "method"),
                                           (dict(evader="best"), "evader"), (dict(pursuers=0), "pursuers")])
def test_bad_problems(kwargs, field):
    with pytest.raises(InvalidInputError, match=field):
        RegionsProblem(regular_polygon(3), **{"pursuers": 1, **kwargs})


def test_saved_trace_rechecks_and_a_tampered_certificate_does_not(trace, tmp_path):
    path = save(trace, tmp_path / "tri.nc")
    ds = open_regions(path)
    np.testing.assert_allclose(ds["k_high"].values, trace.k_high)
    np.testing.assert_allclose(ds["k_low"].values, trace.k_low)
    assert ds.attrs["kinematic_high"] == trace.kinematic.high and ds.attrs["pursuers"] == 1
    results = recheck_saved(ds, path)
    assert len(results) == 2 * len(trace.rows) + 2 and all(ok for _, _, ok, _ in results), results
    # the file of the smallest acceleration claims a slower game than the strategy can win
    name = tmp_path / str(ds["high_certificate"].values[0])
    doc = json.loads(name.read_text())
    doc["game"]["pursuer_speed"] = 0.5 * doc["game"]["pursuer_speed"]
    name.write_text(json.dumps(doc))
    bad = [r for r in recheck_saved(ds, path) if not r[2]]
    assert [(a, side) for a, side, _, _ in bad] == [(float(ds["acceleration"].values[0]), "high")]


def test_a_trace_without_evader_certificates_saves_and_rechecks(tmp_path):
    """`evader="none"`: every k_low is 0 and claims nothing, so there is no evader file to write
    (it used to restate the void bound in a game with pursuer speed 0, and the save failed)."""
    problem = RegionsProblem(regular_polygon(3), 1, capture_radius=0.05, tol=0.05, evader="none",
                             dynamic_evader=False)
    trace = trace_regions(problem, (10.0, 100.0), rows=2, width=0.5, max_rows=2)
    assert np.all(trace.k_low == 0.0) and trace.kinematic.low_certificate is None
    path = save(trace, tmp_path / "none.nc")
    results = recheck_saved(open_regions(path), path)
    assert results and all(ok for _, _, ok, _ in results), results


def test_open_regions_refuses_other_files(tmp_path):
    with pytest.raises(InvalidInputError, match="no regions file"):
        open_regions(tmp_path / "missing.nc")
    (tmp_path / "x.nc").write_text("not netcdf")
    with pytest.raises(InvalidInputError, match="not a kpdyn regions file"):
        open_regions(tmp_path / "x.nc")
    with pytest.raises(InvalidInputError, match=".nc"):
        save(None, tmp_path / "x.txt")


def test_the_map_shows_only_what_exists(trace):
    from kpdyn.plotting.regions_map import plot_region_map

    fig = plot_region_map(trace)
    ax = fig.axes[0]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any("pursuers win" in t for t in labels) and any("evader wins" in t for t in labels)
    assert not any("no pursuer win" in t for t in labels)  # every row has a win
    assert "regular:3, m = 1, r = 0.05" in ax.get_title()
    assert ax.get_xscale() == "log" and len(ax.child_axes) == 1  # the layout inset


def test_cli_matches_the_api(trace, tmp_path):
    cmd = [sys.executable, "-m", "kpdyn.cli", "regions", "--layout", "regular:3", "--pursuers", "1",
           "--capture-radius", "0.05", "--accelerations", "3:30", "--rows", "2", "--tol", "0.05", "--width", "0.1",
           "--max-rows", "3", "--no-dynamic-evader", "--out", str(tmp_path / "r.nc"), "--plot", str(tmp_path / "r.png")]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr
    ds = open_regions(tmp_path / "r.nc")
    np.testing.assert_allclose(ds["k_high"].values, trace.k_high)
    np.testing.assert_allclose(ds["k_low"].values, trace.k_low)
    assert (tmp_path / "r.png").stat().st_size > 0


@pytest.mark.parametrize("args, flag", [(["--accelerations", "1:2:3"], "--accelerations"),
                                        (["--accelerations", "1:10", "--out", "x.txt"], "--out"),
                                        (["--accelerations", "1:10", "--tol", "3"], "--tol"),
                                        (["--accelerations", "1:10", "--rows", "0"], "--rows")])
def test_cli_bad_input_is_one_line(args, flag):
    from kpdyn.cli import main

    cmd = ["regions", "--layout", "regular:3", "--pursuers", "1", *args]
    res = subprocess.run([sys.executable, "-m", "kpdyn.cli", *cmd], capture_output=True, text=True, timeout=120)
    assert res.returncode == 2 and "Traceback" not in res.stderr and flag in res.stderr, res.stderr
    assert len(res.stderr.strip().splitlines()) == 1
    assert main is not None
