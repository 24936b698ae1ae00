"""Study results: the journal on disk while a sweep runs, the netCDF dataset when it is done."""

from __future__ import annotations

import datetime
import json
import os
from pathlib import Path

import numpy as np

from ..outcome import NOT_COMPUTED, Outcome
from .spec import Study

__all__ = ["Journal", "to_dataset", "write_dataset", "open_results", "journal_path"]


def journal_path(study: Study) -> Path:
    return study.output.with_name(study.output.name + ".journal.jsonl")


class Journal:
    """Append-only JSON lines: a header with the study digest, then one line per finished cell.

    Each batch is appended with a single write and fsynced, so a sweep killed at any moment
    leaves whole lines plus at most one torn last line, which `read` ignores (that cell is
    recomputed). Records are keyed by cell, so nothing is ever counted twice.
    """

    def __init__(self, path: Path, digest: str):
        self.path, self.digest = Path(path), digest

    def read(self) -> dict:
        """Finished records by cell key (tuple); raises if the journal belongs to another study."""
        from .spec import StudyError

        done = {}
        with open(self.path, "rb") as fh:
            lines = fh.read().split(b"\n")
        for i, raw in enumerate(lines):
            if not raw.strip():
                continue
            try:
                item = json.loads(raw)
            except json.JSONDecodeError:
                if i == len(lines) - 1 or not any(x.strip() for x in lines[i + 1:]):
                    continue  # torn last line of a killed sweep
                raise StudyError(f"{self.path}:{i + 1}: corrupt journal line") from None
            if "digest" in item:
                if item["digest"] != self.digest:
                    raise StudyError(f"{self.path} belongs to another version of the study file "
                                     f"(digest {item['digest']} != {self.digest}); use --overwrite to start again")
                continue
            done[tuple(item["key"])] = item
        return done

    def start(self):
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with open(self.path, "w") as fh:
            fh.write(json.dumps({"digest": self.digest}) + "\n")
            fh.flush()
            os.fsync(fh.fileno())

    def append(self, records):
        data = "".join(json.dumps(r, allow_nan=True) + "\n" for r in records)
        with open(self.path, "a") as fh:
            if fh.tell() and not self._ends_with_newline():
                data = "\n" + data  # after a torn line: start clean
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())

    def _ends_with_newline(self) -> bool:
        with open(self.path, "rb") as fh:
            fh.seek(-1, os.SEEK_END)
            return fh.read(1) == b"\n"


def to_dataset(study: Study, records: dict):
    """An `xarray.Dataset` of the records (cells without a record are marked not computed);
    pass the records of `kpdyn.study.monotone.close` for a map with the closure."""
    import xarray as xr

    from .. import __version__

    nl, nm, ns, na = study.shape
    outcome = np.full((nl, nm, ns, na), NOT_COMPUTED, dtype=np.int8)
    seconds = np.full((nl, nm, ns, na), np.nan)
    message = np.full((nl, nm, ns, na), "", dtype=object)
    carried = np.zeros((nl, nm, ns, na), dtype=bool)
    low, high = np.full((nl, nm, na), np.nan), np.full((nl, nm, na), np.nan)
    b_seconds, probes = np.full((nl, nm, na), np.nan), np.full((nl, nm, na), -1, dtype=np.int32)
    for key, r in records.items():
        if key[0] == "verdict":
            _, l, m, s, a = key
            outcome[l, m, s, a] = Outcome(r["outcome"]).code
            seconds[l, m, s, a], message[l, m, s, a] = r["seconds"], r["message"]
            carried[l, m, s, a] = "carried_from" in r
        else:
            _, l, m, a = key
            low[l, m, a], high[l, m, a] = r["low"], r["high"]
            b_seconds[l, m, a], probes[l, m, a] = r["seconds"], r["probes"]
    # brackets read off the grid: every verdict is certified, so the least speed the pursuers win
    # at bounds k* from above, the largest the evader wins at bounds it from below
    speeds = np.asarray(study.speeds)[None, None, :, None]
    grid_high = np.where(outcome == Outcome.PURSUERS.code, speeds, np.inf).min(axis=2)
    grid_low = np.where(outcome == Outcome.EVADER.code, speeds, 0.0).max(axis=2)
    n_max = max(lay.n for lay in study.layouts)
    anchors = np.full((nl, n_max, 2), np.nan)
    for i, lay in enumerate(study.layouts):
        anchors[i, :lay.n] = lay.anchors
    dims4, dims3 = ("layout", "pursuers", "speed", "acceleration"), ("layout", "pursuers", "acceleration")
    codes = [NOT_COMPUTED] + sorted(o.code for o in Outcome)
    ds = xr.Dataset(
        {
            "outcome": (dims4, outcome, {"long_name": "verdict",
                                         "flag_values": np.array(codes, dtype=np.int8),
                                         "flag_meanings": " ".join("not_computed" if c == NOT_COMPUTED
                                                                   else Outcome.from_code(c).value for c in codes)}),
            "solve_seconds": (dims4, seconds, {"units": "s"}),
            "message": (dims4, message.astype(str)),
            "carried": (dims4, carried, {"long_name": "verdict carried from a monotone neighbour and re-checked in "
                                                      "this cell (the message names the source)"}),
            "k_low": (dims3, low, {"long_name": "critical speed ratio bracket, evader wins below"}),
            "k_high": (dims3, high, {"long_name": "critical speed ratio bracket, pursuers win from every start"}),
            "bracket_seconds": (dims3, b_seconds, {"units": "s"}),
            "bracket_probes": (dims3, probes),
            "k_high_grid": (dims3, grid_high, {"long_name": "least grid speed ratio with a certified pursuer win"}),
            "k_low_grid": (dims3, grid_low, {"long_name": "largest grid speed ratio with an evader certificate"}),
            "anchors": (("layout", "anchor", "xy"), anchors, {"units": "distance"}),
        },
        coords={"layout": [lay.name for lay in study.layouts], "pursuers": list(study.pursuers),
                "speed": ("speed", list(study.speeds), {"long_name": "speed ratio k = v_p / v_e"}),
                "acceleration": ("acceleration", list(study.accelerations),
                                 {"long_name": "pursuer acceleration bound (inf: kinematic)",
                                  "units": "distance / time^2"})},
        attrs={"study_name": study.name, "study_file": str(study.path or ""), "study_text": study.text,
               "study_digest": study.digest, "kpdyn_version": __version__,
               "capture_radius": study.capture_radius, "evader_speed": study.evader_speed, "bracket_tol": study.tol,
               "created": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")},
    )
    return ds


def write_dataset(ds, path: Path):
    """Write `ds` to netCDF atomically (a temporary file, then a rename)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    ds.to_netcdf(tmp, engine="netcdf4")
    os.replace(tmp, path)


def open_results(path):
    """The results dataset of a finished sweep (loaded into memory)."""
    import xarray as xr

    from .spec import StudyError

    path = Path(path)
    expected = "expects a results file written by `kpdyn sweep` (netCDF, the study's output)"
    if not path.exists():
        raise StudyError(f"no results file {str(path)!r}")
    if path.suffix.lower() == ".toml":
        raise StudyError(f"{path} is a study file: kpdyn plot {expected}; run `kpdyn sweep {path}` first "
                         f"and plot the file named by its study.output")
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            out = ds.load()
    except (OSError, ValueError) as exc:
        raise StudyError(f"{path} is not a kpdyn results file: kpdyn plot {expected} "
                         f"({type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else 'unreadable'})") from None
    if "outcome" not in out and out.attrs.get("mode") != "boundaries":
        raise StudyError(f"{path} is not a kpdyn results file (no 'outcome' variable)")
    return out

