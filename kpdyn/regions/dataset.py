"""`WinRegions` as an xarray Dataset, written to netCDF with its certificates (JSON) beside it.

`save(regions, "out.nc")` writes `out.nc` and the folder `out.certificates/` holding, for each
row, the pursuer solution behind `k_high` and the evader certificate behind `k_low`
(`kpdyn.save` format, re-checkable with `kpdyn check`). `recheck(ds, path)` re-verifies every
point of a saved trace against its own game.
"""

from __future__ import annotations

import datetime
import math
import os
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..errors import InvalidInputError
from ..numerics import ROUND_OFF
from .trace import WinRegions

__all__ = ["to_dataset", "save", "open_regions", "certificate_folder", "recheck_saved"]


def certificate_folder(path) -> Path:
    """The folder beside the netCDF file `path` that holds its certificates."""
    path = Path(path)
    return path.with_name(path.stem + ".certificates")


def _row_name(a: float, side: str) -> str:
    return f"{side}-a{'inf' if math.isinf(a) else format(a, '.6g')}.json"


def to_dataset(regions: WinRegions, certificates: dict | None = None):
    """The trace as an `xarray.Dataset` over `acceleration` (ascending, finite), the kinematic row
    as attributes; `certificates[(a, side)]` names each row's certificate file."""
    import xarray as xr

    from .. import __version__

    p, rows, certificates = regions.problem, regions.rows, certificates or {}

    def column(fn, dtype=float):
        return np.array([fn(r) for r in rows], dtype=dtype)

    def names(side):
        return column(lambda r: certificates.get((r.acceleration, side), ""), object).astype(str)

    probes = regions.probes
    ds = xr.Dataset(
        {
            "dimensionless": (("acceleration",), regions.dimensionless,
                              {"long_name": "a L / v_e^2, L the shortest lane"}),
            "k_high": (("acceleration",), column(lambda r: r.high),
                       {"long_name": "least certified pursuer win (speed ratio; inf: none up to k_max)"}),
            "k_high_failed": (("acceleration",), column(lambda r: r.high_failed),
                              {"long_name": "largest uncertified pursuer probe bounding the search below k_high"}),
            "k_low": (("acceleration",), column(lambda r: r.low),
                      {"long_name": "largest certified evader win (speed ratio)"}),
            "k_low_failed": (("acceleration",), column(lambda r: r.low_failed),
                             {"long_name": "least uncertified evader probe above k_low (nan: none made)"}),
            "band": (("acceleration",), column(lambda r: r.band), {"long_name": "undecided band k_high - k_low"}),
            "low_kind": (("acceleration",), column(lambda r: r.low_kind, object).astype(str)),
            "high_source": (("acceleration",), column(lambda r: r.high_source, object).astype(str)),
            "low_source": (("acceleration",), column(lambda r: r.low_source, object).astype(str)),
            "high_certificate": (("acceleration",), names("high")),
            "low_certificate": (("acceleration",), names("low")),
            "anchors": (("anchor", "xy"), p.layout.anchors, {"units": "distance"}),
            "probe_acceleration": (("probe",), np.array([q.acceleration for q in probes], float)),
            "probe_k": (("probe",), np.array([q.k for q in probes], float)),
            "probe_side": (("probe",), np.array([q.side for q in probes], object).astype(str)),
            "probe_won": (("probe",), np.array([q.won for q in probes], np.int8)),
            "probe_seconds": (("probe",), np.array([q.seconds for q in probes], float), {"units": "s"}),
        },
        coords={"acceleration": ("acceleration", regions.accelerations,
                                 {"long_name": "pursuer acceleration bound", "units": "distance / time^2"})},
        attrs={"layout": p.layout.name or "(points)", "pursuers": p.pursuers, "capture_radius": p.capture_radius,
               "evader_speed": p.evader_speed, "evader_waits": int(p.evader_waits), "method": p.method,
               "evader": p.evader, "dynamic_evader": int(p.dynamic_evader), "tol": p.tol, "k_max": p.k_max,
               "dynamic_cells": "default" if p.dynamic_cells is None else f"{p.dynamic_cells[0]:g},{p.dynamic_cells[1]:g}",
               "shortest_lane": p.layout.shortest_lane,
               "kinematic_low": regions.kinematic.low, "kinematic_high": regions.kinematic.high,
               "kinematic_low_kind": regions.kinematic.low_kind,
               "kinematic_high_source": regions.kinematic.high_source,
               "kinematic_high_certificate": certificates.get((math.inf, "high"), ""),
               "kinematic_low_certificate": certificates.get((math.inf, "low"), ""),
               "stopped": regions.stopped, "seconds": regions.timings.get("total", math.nan),
               "kpdyn_version": __version__,
               "created": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")},
    )
    return ds


def _write_certificates(regions: WinRegions, folder: Path) -> dict:
    from ..kinematic.solve import Solution
    from ..persistence import dumps

    p = regions.problem
    folder.mkdir(parents=True, exist_ok=True)
    names = {}
    for row in (*regions.rows, regions.kinematic):
        limits = None if math.isinf(row.acceleration) else _limits(row.acceleration)
        if row.high_solution is not None:  # the solution, restated for this row's own game
            sol = replace(row.high_solution, game=p.game(row.high), limits=limits)
            names[(row.acceleration, "high")] = _write(folder, _row_name(row.acceleration, "high"), dumps(sol))
        if row.low_certificate is not None:
            game = p.game(row.low)
            sol = Solution(game, "evader", p.method, None, row.low_certificate, None,
                           getattr(row.low_certificate, "reason", ""), limits=limits)
            names[(row.acceleration, "low")] = _write(folder, _row_name(row.acceleration, "low"), dumps(sol))
    return names


def _limits(a: float):
    from ..dynamic.limits import Limits

    return Limits(float(a))


def _write(folder: Path, name: str, text: str) -> str:
    path = folder / name
    tmp = path.with_name(f"{name}.{os.getpid()}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)
    return f"{folder.name}/{name}"


def save(regions: WinRegions, path) -> Path:
    """Write the trace to netCDF at `path` and its certificates to `<stem>.certificates/`."""
    from ..study.results import write_dataset

    path = Path(path)
    if path.suffix.lower() != ".nc":
        raise InvalidInputError(f"the regions file must end in .nc, got {str(path)!r}")
    folder = certificate_folder(path)
    try:
        names = _write_certificates(regions, folder)
        write_dataset(to_dataset(regions, names), path)
    except OSError as exc:
        raise InvalidInputError(f"cannot write {str(path)!r}: {exc.strerror or exc}") from None
    return path


def open_regions(path):
    """A saved trace (loaded into memory)."""
    import xarray as xr

    path = Path(path)
    if not path.exists():
        raise InvalidInputError(f"no regions file {str(path)!r}")
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            out = ds.load()
    except (OSError, ValueError) as exc:
        raise InvalidInputError(f"{path} is not a kpdyn regions file ({type(exc).__name__})") from None
    if "k_high" not in out or "probe_k" not in out:
        raise InvalidInputError(f"{path} is not a kpdyn regions file (no 'k_high' / 'probe_k' variables)")
    return out


def recheck_saved(ds, path) -> list[tuple[float, str, bool, str]]:
    """Re-verify every certificate a saved trace names against the game of its own point:
    `(acceleration, side, ok, detail)` per certificate (`inf`: the kinematic row)."""
    from ..persistence import read
    from ..recheck import recheck

    base = Path(path).parent
    rows = [(float(a), side, str(ds[f"{side}_certificate"].values[i]), float(ds[f"k_{side}"].values[i]))
            for i, a in enumerate(ds["acceleration"].values) for side in ("high", "low")]
    rows += [(math.inf, side, str(ds.attrs[f"kinematic_{side}_certificate"]), float(ds.attrs[f"kinematic_{side}"]))
             for side in ("high", "low")]
    out = []
    for a, side, name, k in rows:
        if not name:
            claims_nothing = (side == "high" and math.isinf(k)) or (side == "low" and k == 0.0)
            out.append((a, side, claims_nothing, "nothing claimed" if claims_nothing else "no certificate"))
            continue
        document = read(base / name)
        report = recheck(document)
        g = document.game
        same = (math.isclose(g.speed_ratio, k, rel_tol=0, abs_tol=ROUND_OFF)
                and (document.limits is None) == math.isinf(a)
                and (document.limits is None or math.isclose(document.limits.max_acceleration, a)))
        out.append((a, side, report.ok and same,
                    "verified" if report.ok and same else ("; ".join(report.lines()) if not report.ok else
                                                           f"the file's game (k = {g.speed_ratio:g}) is not the "
                                                           "point's")))
    return out
