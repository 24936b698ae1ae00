"""Studies in `mode = "boundaries"`: one boundary trace (`kpdyn.regions`) per (layout, pursuers).

Each trace is one task, run on the local pool or a Dask cluster like verdict batches. The worker
writes its trace, `<output stem>.traces/trace-l{l}-m{m}.nc`, with the certificates beside it
(`kpdyn.regions.dataset.save`), and returns a small record for the journal. When every trace is in,
they are gathered into the study's output: variables over `(layout, pursuers, row)`, the rows of
each trace padded with NaN to the longest.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from .spec import BoundarySettings, Study

__all__ = ["BoundarySettings", "trace_keys", "trace_task", "trace_folder", "gather"]


def trace_keys(study: Study) -> list[tuple]:
    """One key `("trace", l, m)` per layout and pursuer count."""
    return [("trace", l, m) for l in range(len(study.layouts)) for m in range(len(study.pursuers))]


def trace_folder(study: Study) -> Path:
    return study.output.with_name(study.output.stem + ".traces")


def _trace_file(key) -> str:
    _, l, m = key
    return f"trace-l{l}-m{m}.nc"


def trace_task(study: Study, batch, folder) -> list[dict]:
    """Trace every key of `batch` and save each trace in `folder`; the journal records."""
    from ..regions import RegionsProblem, trace_regions
    from ..regions.dataset import save

    settings = study.boundaries
    out = []
    for key in batch:
        _, l, m = key
        t = time.perf_counter()
        problem = RegionsProblem(study.layouts[l], study.pursuers[m], study.capture_radius, study.evader_speed,
                                 tol=study.tol, k_max=settings.k_max, dynamic_evader=settings.dynamic_evader)
        finite = [a for a in study.accelerations if math.isfinite(a)]
        regions = trace_regions(problem, finite, rows=settings.rows, width=settings.width,
                                max_rows=settings.max_rows, budget=settings.budget)
        path = save(regions, Path(folder) / _trace_file(key))
        out.append({"key": list(key), "file": f"{Path(folder).name}/{path.name}", "rows": len(regions.rows),
                    "probes": len(regions.probes), "stopped": regions.stopped,
                    "seconds": time.perf_counter() - t})
    return out


def gather(study: Study, records: dict):
    """The study's dataset from its saved traces: `(layout, pursuers, row)` variables."""
    import xarray as xr

    from .. import __version__
    from ..regions.dataset import open_regions

    nl, nm = len(study.layouts), len(study.pursuers)
    traces = {key: open_regions(study.output.parent / r["file"]) for key, r in records.items()}
    nr = max((ds.sizes["acceleration"] for ds in traces.values()), default=0)
    row_vars = ("acceleration", "dimensionless", "k_low", "k_high", "k_high_failed", "k_low_failed", "band")
    text_vars = ("low_kind", "high_source", "low_source", "high_certificate", "low_certificate")
    data = {v: np.full((nl, nm, nr), np.nan) for v in row_vars}
    text = {v: np.full((nl, nm, nr), "", dtype=object) for v in text_vars}
    scalars = {v: np.full((nl, nm), np.nan) for v in ("kinematic_low", "kinematic_high", "seconds")}
    probes = np.zeros((nl, nm), np.int32)
    files = np.full((nl, nm), "", dtype=object)
    for key, ds in traces.items():
        _, l, m = key
        n = ds.sizes["acceleration"]
        data["acceleration"][l, m, :n] = ds["acceleration"].values
        for v in row_vars[1:]:
            data[v][l, m, :n] = ds[v].values
        for v in text_vars:
            text[v][l, m, :n] = ds[v].values
        for v in scalars:
            scalars[v][l, m] = float(ds.attrs[v])
        probes[l, m] = ds.sizes["probe"]
        files[l, m] = records[key]["file"]
    dims = ("layout", "pursuers", "row")
    variables = {v: (dims, data[v]) for v in row_vars}
    variables.update({v: (dims, text[v].astype(str)) for v in text_vars})
    variables.update({v: (("layout", "pursuers"), scalars[v]) for v in scalars})
    variables["probes"] = (("layout", "pursuers"), probes)
    variables["trace_file"] = (("layout", "pursuers"), files.astype(str))
    n_max = max(lay.n for lay in study.layouts)
    anchors = np.full((nl, n_max, 2), np.nan)
    for i, lay in enumerate(study.layouts):
        anchors[i, :lay.n] = lay.anchors
    variables["anchors"] = (("layout", "anchor", "xy"), anchors, {"units": "distance"})
    return xr.Dataset(variables, coords={"layout": [lay.name for lay in study.layouts],
                                         "pursuers": list(study.pursuers)},
                      attrs={"mode": "boundaries", "study_name": study.name, "study_file": str(study.path or ""),
                             "study_text": study.text, "study_digest": study.digest, "kpdyn_version": __version__,
                             "capture_radius": study.capture_radius, "evader_speed": study.evader_speed,
                             "tol": study.tol, "k_max": study.boundaries.k_max})
