"""Study files (TOML): what to sweep, validated before any work starts.

    [study]
    name = "pentagon and hexagon"
    output = "results/example.nc"      # relative to the study file
    capture_radius = 0.02              # distance units (default 0)
    evader_speed = 1.0
    tol = 1e-3                         # critical-speed bracket resolution (speed ratio)
    critical_speed = true              # also bracket k* per (layout, pursuers, acceleration)
    batch = 10                         # verdict cells per task

    [grid]
    pursuers = [1, 2, 3]
    speeds = {start = 0.2, stop = 1.0, num = 20}          # speed ratios k = v_p / v_e, or a list
    accelerations = ["kinematic", 10, 30, 100, 1e3]       # or {start, stop, num} (log spaced)
    jerk = 50.0                                          # optional: one jerk bound for every finite a

    [[layouts]]
    regular = 5                                          # or: points = [[x, y], ...]
    [[layouts]]                                          #     file = "anchors.txt"
    random = {n = 6, seed = 1, min_separation = 0.4, size = 2.0}

Every error names the key, the value and the line of the file.
"""

from __future__ import annotations

import hashlib
import math
import re
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InvalidInputError, KpdynError
from ..layout import Layout, read_layout, regular_polygon

__all__ = ["Study", "StudyError", "load", "parse"]

KINEMATIC = math.inf  # the acceleration coordinate of the kinematic row

_KEYS = {
    "study": {"name", "output", "capture_radius", "evader_speed", "tol", "critical_speed", "batch"},
    "grid": {"pursuers", "speeds", "accelerations", "jerk", "mode", "rows", "width", "max_rows", "budget", "k_max",
             "dynamic_evader"},
    "layouts": {"regular", "points", "file", "random", "name"},
}
_RANDOM_KEYS = {"n", "seed", "min_separation", "size"}


class StudyError(InvalidInputError):
    """A study file that cannot be run; the message names the file, line, key and value."""


@dataclass(frozen=True)
class BoundarySettings:
    """The tracing options of a `mode = "boundaries"` study (`kpdyn.regions.trace_regions`):
    initial `rows`, refinement `width` (speed ratio), `max_rows`, `budget` (seconds per trace, or
    None), the largest speed ratio `k_max`, and whether the position-velocity evader grid is used."""

    rows: int = 5
    width: float = 0.05
    max_rows: int = 12
    budget: float | None = None
    k_max: float = 2.0
    dynamic_evader: bool = True


@dataclass(frozen=True, eq=False)
class Study:
    """A validated study. `speeds` are speed ratios, `accelerations` ascending with `inf` for the
    kinematic game; `text` is the file as read (recorded in the results)."""

    name: str
    path: Path | None
    output: Path
    layouts: tuple[Layout, ...]
    pursuers: tuple[int, ...]
    speeds: tuple[float, ...]
    accelerations: tuple[float, ...]
    capture_radius: float
    evader_speed: float
    tol: float
    critical_speed: bool
    batch: int
    text: str
    jerk: float | None = None  # distance / time^3, for every finite acceleration; None: unbounded
    boundaries: BoundarySettings | None = None  # mode = "boundaries": trace k_low(a), k_high(a) instead

    @property
    def digest(self) -> str:
        """Hash of what determines the results (the file text), for resuming safely."""
        from .. import __version__

        return hashlib.sha256(f"{__version__}\n{self.text}".encode()).hexdigest()[:16]

    @property
    def shape(self) -> tuple[int, int, int, int]:
        return (len(self.layouts), len(self.pursuers), len(self.speeds), len(self.accelerations))


class _Where:
    """Finds the line of a key in the raw TOML text (tomllib does not keep positions)."""

    def __init__(self, text: str, source: str):
        self.lines, self.source = text.splitlines(), source

    def line(self, table: str, key: str | None = None, index: int = 0) -> int | None:
        current, seen = None, -1
        for number, raw in enumerate(self.lines, start=1):
            line = raw.split("#", 1)[0].strip()
            header = re.fullmatch(r"\[\[?\s*([A-Za-z0-9_.\-]+)\s*\]\]?", line)
            if header:
                current = header.group(1)
                if current == table:
                    seen += 1
                    if key is None and seen == index:
                        return number
                continue
            if current == table and seen == index and key is not None and re.match(rf"{re.escape(key)}\s*=", line):
                return number
        return None

    def fail(self, message: str, table: str, key: str | None = None, index: int = 0):
        number = self.line(table, key, index)
        at = f"{self.source}:{number}" if number else self.source
        raise StudyError(f"{at}: {message}")


def _number(where, table, key, value, *, low=None, strict=True, index=0, integer=False):
    ok_type = isinstance(value, int) if integer else isinstance(value, (int, float))
    if isinstance(value, bool) or not ok_type or not math.isfinite(value):
        kind = "an integer" if integer else "a finite number"
        where.fail(f"{table}.{key} must be {kind}, got {value!r}", table, key, index)
    if low is not None and (value <= low if strict else value < low):
        where.fail(f"{table}.{key} must be {'>' if strict else '>='} {low:g}, got {value!r}", table, key, index)
    return value


def _grid(where, key, value, *, log: bool):
    """A list of numbers, or `{start, stop, num}` (log spaced when `log`)."""
    if isinstance(value, dict):
        unknown = set(value) - {"start", "stop", "num"}
        if unknown or not {"start", "stop", "num"} <= set(value):
            where.fail(f"grid.{key} as a table needs exactly start, stop, num; got keys {sorted(value)}", "grid", key)
        start = _number(where, "grid", key, value["start"], low=0.0)
        stop = _number(where, "grid", key, value["stop"], low=0.0)
        num = _number(where, "grid", key, value["num"], low=0, integer=True)
        values = np.geomspace(start, stop, num) if log else np.linspace(start, stop, num)
        return [float(v) for v in values]
    if not isinstance(value, list):
        where.fail(f"grid.{key} must be a list or a table {{start, stop, num}}, got {value!r}", "grid", key)
    return value


def _layout(where, i, entry, base: Path | None) -> Layout:
    if not isinstance(entry, dict):
        where.fail(f"layouts[{i}] must be a table, got {entry!r}", "layouts", None, i)
    unknown = set(entry) - _KEYS["layouts"]
    if unknown:
        where.fail(f"layouts[{i}]: unknown key {sorted(unknown)[0]!r} (known: {sorted(_KEYS['layouts'])})",
                   "layouts", sorted(unknown)[0], i)
    kinds = [k for k in ("regular", "points", "file", "random") if k in entry]
    if len(kinds) != 1:
        where.fail(f"layouts[{i}] needs exactly one of regular, points, file, random; got {kinds or 'none'}",
                   "layouts", None, i)
    kind, value = kinds[0], entry[kinds[0]]
    name = entry.get("name")
    if name is not None and not isinstance(name, str):
        where.fail(f"layouts[{i}].name must be a string, got {name!r}", "layouts", "name", i)
    try:
        if kind == "regular":
            if isinstance(value, bool) or not isinstance(value, int) or value < 2:
                where.fail(f"layouts[{i}].regular must be an integer >= 2, got {value!r}", "layouts", "regular", i)
            layout = regular_polygon(value)
        elif kind == "points":
            layout = Layout(value, name=name or f"points[{i}]")
        elif kind == "file":
            if not isinstance(value, str):
                where.fail(f"layouts[{i}].file must be a path string, got {value!r}", "layouts", "file", i)
            path = Path(value) if base is None or Path(value).is_absolute() else base / value
            layout = read_layout(path)
        else:
            layout = _random_layout(where, i, value)
    except StudyError:
        raise
    except KpdynError as exc:
        where.fail(f"layouts[{i}].{kind} = {value!r}: {exc}", "layouts", kind, i)
    return Layout(layout.anchors, name=name) if name else layout


def _random_layout(where, i, value) -> Layout:
    if not isinstance(value, dict) or set(value) - _RANDOM_KEYS or not {"n", "seed"} <= set(value):
        where.fail(f"layouts[{i}].random must be a table with n, seed and optional min_separation, size; got {value!r}",
                   "layouts", "random", i)
    n = _number(where, "layouts", "random", value["n"], low=2, strict=False, index=i, integer=True)
    seed = _number(where, "layouts", "random", value["seed"], low=0, strict=False, index=i, integer=True)
    gap = _number(where, "layouts", "random", value.get("min_separation", 0.0), low=0.0, strict=False, index=i)
    size = _number(where, "layouts", "random", value.get("size", 2.0), low=0.0, index=i)
    rng = np.random.default_rng(seed)
    points = []
    for _ in range(20000 * n):
        q = rng.uniform(-size / 2, size / 2, 2)
        if all(math.dist(q, p) >= gap for p in points):
            points.append(q)
            if len(points) == n:
                return Layout(np.array(points), name=f"random:n={n},seed={seed}")
    where.fail(f"layouts[{i}].random: could not place {n} points at least {gap:g} apart in a square of side {size:g}",
               "layouts", "random", i)


def _read_toml(where: _Where, text: str) -> dict:
    """Phase 1: the TOML itself; only known tables, and only known keys in [study] and [grid]."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise StudyError(f"{where.source}: not valid TOML: {exc}") from None
    for key in data:
        if key not in _KEYS:
            where.fail(f"unknown table {key!r} (known: {sorted(_KEYS)})", key)
    for table in ("study", "grid"):
        section = data.get(table, {})
        if not isinstance(section, dict):
            where.fail(f"{table} must be a table", table)
        for key in section:
            if key not in _KEYS[table]:
                where.fail(f"unknown key {table}.{key} = {section[key]!r} (known: {sorted(_KEYS[table])})", table, key)
    return data


def _run_options(where: _Where, study: dict, path: Path | None) -> dict:
    """Phase 2: the [study] table, with defaults: name, output (resolved), radius, speeds, tol, batch."""
    base = path.parent if path else None
    name = study.get("name", path.stem if path else "study")
    if not isinstance(name, str):
        where.fail(f"study.name must be a string, got {name!r}", "study", "name")
    output = study.get("output", f"{path.stem if path else 'study'}.nc")
    if not isinstance(output, str) or not output:
        where.fail(f"study.output must be a path string, got {output!r}", "study", "output")
    output = Path(output) if base is None or Path(output).is_absolute() else base / output
    radius = _number(where, "study", "capture_radius", study.get("capture_radius", 0.0), low=0.0, strict=False)
    ve = _number(where, "study", "evader_speed", study.get("evader_speed", 1.0), low=0.0)
    tol = _number(where, "study", "tol", study.get("tol", 1e-3), low=0.0)
    crit = study.get("critical_speed", True)
    if not isinstance(crit, bool):
        where.fail(f"study.critical_speed must be true or false, got {crit!r}", "study", "critical_speed")
    batch = _number(where, "study", "batch", study.get("batch", 10), low=0, integer=True)
    return dict(name=name, output=output, capture_radius=float(radius), evader_speed=float(ve), tol=float(tol),
                critical_speed=crit, batch=int(batch))


def _layouts(where: _Where, layouts, base: Path | None) -> tuple[Layout, ...]:
    """Phase 3: the [[layouts]] entries, built, with distinct names."""
    if not isinstance(layouts, list) or not layouts:
        where.fail("the study needs at least one [[layouts]] entry", "layouts")
    built = tuple(_layout(where, i, entry, base) for i, entry in enumerate(layouts))
    names = [lay.name for lay in built]
    if len(set(names)) != len(names):
        dup = next(n for n in names if names.count(n) > 1)
        where.fail(f"two layouts are both named {dup!r}; give one a name = \"...\"", "layouts")
    return built


_BOUNDARY_KEYS = ("rows", "width", "max_rows", "budget", "k_max", "dynamic_evader")


def _mode(where: _Where, grid: dict) -> BoundarySettings | None:
    """Phase 4a: `grid.mode` ("grid", the default, or "boundaries") and the tracing options."""
    mode = grid.get("mode", "grid")
    if mode not in ("grid", "boundaries"):
        where.fail(f"grid.mode must be \"grid\" or \"boundaries\", got {mode!r}", "grid", "mode")
    if mode == "grid":
        extra = [key for key in _BOUNDARY_KEYS if key in grid]
        if extra:
            where.fail(f"grid.{extra[0]} is a tracing option: it needs grid.mode = \"boundaries\"", "grid", extra[0])
        return None
    if "speeds" in grid:
        where.fail("grid.speeds is not used with grid.mode = \"boundaries\" (the trace chooses the speeds)",
                   "grid", "speeds")
    d = BoundarySettings()
    rows = _number(where, "grid", "rows", grid.get("rows", d.rows), low=0, integer=True)
    max_rows = _number(where, "grid", "max_rows", grid.get("max_rows", d.max_rows), low=0, integer=True)
    width = _number(where, "grid", "width", grid.get("width", d.width), low=0.0)
    budget = grid.get("budget")
    if budget is not None:
        budget = float(_number(where, "grid", "budget", budget, low=0.0))
    k_max = _number(where, "grid", "k_max", grid.get("k_max", d.k_max), low=0.0)
    dyn = grid.get("dynamic_evader", d.dynamic_evader)
    if not isinstance(dyn, bool):
        where.fail(f"grid.dynamic_evader must be true or false, got {dyn!r}", "grid", "dynamic_evader")
    return BoundarySettings(int(rows), float(width), int(max_rows), budget, float(k_max), dyn)


def _grid_axes(where: _Where, grid: dict) -> dict:
    """Phase 4: the [grid] table: pursuer counts, speed ratios (sorted), accelerations (sorted, the
    kinematic row as `inf`, last) and the optional jerk bound; no repeated values."""
    boundaries = _mode(where, grid)
    for key in ("pursuers", "accelerations") + (("speeds",) if boundaries is None else ()):
        if key not in grid:
            where.fail(f"grid.{key} is required", "grid")
    pursuers = grid["pursuers"]
    if not isinstance(pursuers, list) or not pursuers:
        where.fail(f"grid.pursuers must be a non-empty list of integers >= 1, got {pursuers!r}", "grid", "pursuers")
    for m in pursuers:
        _number(where, "grid", "pursuers", m, low=1, strict=False, integer=True)
    speeds = _grid(where, "speeds", grid["speeds"], log=False) if boundaries is None else [1.0]
    if not speeds:
        where.fail("grid.speeds is empty", "grid", "speeds")
    for k in speeds:
        _number(where, "grid", "speeds", k, low=0.0)
    accelerations = _grid(where, "accelerations", grid["accelerations"], log=True)
    if not accelerations:
        where.fail("grid.accelerations is empty", "grid", "accelerations")
    acc = []
    for a in accelerations:
        if a == "kinematic":
            acc.append(KINEMATIC)
        else:
            if isinstance(a, str):
                where.fail(f"grid.accelerations entries are numbers or \"kinematic\", got {a!r}", "grid", "accelerations")
            acc.append(float(_number(where, "grid", "accelerations", a, low=0.0)))
    jerk = grid.get("jerk")
    if jerk is not None:
        jerk = float(_number(where, "grid", "jerk", jerk, low=0.0))
    for key, values in (("pursuers", pursuers), ("speeds", speeds), ("accelerations", acc)):
        if len(set(values)) != len(values):
            where.fail(f"grid.{key} has repeated values: {values!r}", "grid", key)
    if boundaries is not None:
        if jerk is not None:
            where.fail("grid.jerk is not supported with grid.mode = \"boundaries\"", "grid", "jerk")
        if not any(math.isfinite(a) for a in acc):
            where.fail("grid.accelerations needs a finite acceleration with grid.mode = \"boundaries\" (the "
                       "kinematic row is always traced)", "grid", "accelerations")
    return dict(pursuers=tuple(int(m) for m in pursuers), speeds=tuple(float(k) for k in sorted(speeds)),
                accelerations=tuple(sorted(acc)), jerk=jerk, boundaries=boundaries)


def parse(text: str, *, path: Path | None = None) -> Study:
    """Validate study `text` (TOML); `path` resolves relative file names and names errors."""
    where = _Where(text, str(path) if path else "<study>")
    data = _read_toml(where, text)
    options = _run_options(where, data.get("study", {}), path)
    layouts = _layouts(where, data.get("layouts"), path.parent if path else None)
    axes = _grid_axes(where, data.get("grid", {}))
    return Study(path=path, layouts=layouts, text=text, **options, **axes)


def load(path) -> Study:
    """Read and validate the study file at `path`."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise StudyError(f"cannot read study file {str(path)!r}: {exc.strerror}") from None
    return parse(text, path=path)
