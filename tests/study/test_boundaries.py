"""Studies in mode = "boundaries": the file format, a run equal to the API's trace, the no-op re-run,
the figure, and the same numbers on a 2-worker Dask cluster."""

import io

import numpy as np
import pytest

from kpdyn.layout import regular_polygon
from kpdyn.regions import RegionsProblem, trace_regions
from kpdyn.study import parse, run
from kpdyn.study.spec import StudyError

STUDY = """
[study]
name = "tiny trace"
output = "out/trace.nc"
capture_radius = 0.05
tol = 0.05

[grid]
mode = "boundaries"
pursuers = [1]
accelerations = [3, 30]
rows = 2
max_rows = 2
dynamic_evader = false

[[layouts]]
regular = 3
"""


@pytest.fixture(scope="module")
def api_trace():
    problem = RegionsProblem(regular_polygon(3), 1, capture_radius=0.05, tol=0.05, dynamic_evader=False)
    return trace_regions(problem, [3.0, 30.0], rows=2, max_rows=2)


def _study(tmp_path, text=STUDY):
    path = tmp_path / "s.toml"
    path.write_text(text)
    return parse(text, path=path)


def test_a_boundaries_run_equals_the_api(tmp_path, api_trace):
    study = _study(tmp_path)
    assert study.boundaries.rows == 2 and study.boundaries.dynamic_evader is False
    ds = run(study, workers=1, progress=False)
    np.testing.assert_allclose(ds["k_high"].values[0, 0], api_trace.k_high)
    np.testing.assert_allclose(ds["k_low"].values[0, 0], api_trace.k_low)
    assert float(ds["kinematic_high"][0, 0]) == api_trace.kinematic.high
    assert (tmp_path / "out" / str(ds["trace_file"].values[0, 0])).exists()
    # a finished study: nothing is recomputed, and it says so
    stream = io.StringIO()
    again = run(study, workers=1, progress=False, stream=stream)
    assert "already complete (1 traces)" in stream.getvalue()
    np.testing.assert_allclose(again["k_high"].values, ds["k_high"].values)
    from kpdyn.plotting import plot_boundary_study

    fig = plot_boundary_study(ds)
    assert "regular:3, m = 1, r = 0.05" in fig.axes[0].get_title()


def test_a_dask_cluster_gives_the_same_numbers(tmp_path, api_trace):
    distributed = pytest.importorskip("distributed")
    study = _study(tmp_path)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c, \
            distributed.Client(c) as client:
        ds = run(study, client, progress=False)
    np.testing.assert_allclose(ds["k_high"].values[0, 0], api_trace.k_high)
    np.testing.assert_allclose(ds["k_low"].values[0, 0], api_trace.k_low)


@pytest.mark.parametrize("change, message", [
    (("mode = \"boundaries\"", "mode = \"lines\""), "grid.mode must be"),
    (("rows = 2", "rows = 0"), "grid.rows"),
    (("max_rows = 2", "max_rows = 2\nspeeds = [0.5]"), "grid.speeds is not used"),
    (("max_rows = 2", "max_rows = 2\njerk = 10.0"), "grid.jerk is not supported"),
    (("accelerations = [3, 30]", "accelerations = [\"kinematic\"]"), "needs a finite acceleration"),
    (("dynamic_evader = false", "dynamic_evader = 1"), "grid.dynamic_evader must be true or false"),
    (("mode = \"boundaries\"", "mode = \"grid\"\nspeeds = [0.5]"), "tracing option"),
])
def test_bad_boundary_studies(tmp_path, change, message):
    with pytest.raises(StudyError, match=message):
        _study(tmp_path, STUDY.replace(*change))
