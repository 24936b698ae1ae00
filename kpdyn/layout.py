"""Anchors and lanes: the fixed sites the ball is passed among."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import InvalidInputError, LayoutFileError
from .numerics import GEOMETRY_EPS
from .validation import positive

__all__ = ["Layout", "Lane", "regular_polygon", "read_layout", "parse_layout", "MAX_LAYOUT_ANCHORS"]

# a layout stores its n(n-1) lanes as objects: 1000 anchors take about 5 s to build
MAX_LAYOUT_ANCHORS = 1000


@dataclass(frozen=True)
class Lane:
    """A directed pass from anchor `source` to anchor `target`, of length `length` (distance units)."""

    source: int
    target: int
    length: float


@dataclass(frozen=True, eq=False)
class Layout:
    """Anchors `p_0..p_{n-1}` in the plane, `n >= 2`, pairwise distinct and finite.

    `anchors` is stored as a read-only `(n, 2)` float array.
    """

    anchors: np.ndarray
    name: str = ""
    lanes: tuple[Lane, ...] = field(init=False, repr=False)

    def __post_init__(self):
        try:
            a = np.array(self.anchors, dtype=float)
        except (TypeError, ValueError):
            raise InvalidInputError(f"anchors must be an (n, 2) array of numbers, got {self.anchors!r}") from None
        if a.ndim != 2 or a.shape[1] != 2:
            raise InvalidInputError(f"anchors must be an (n, 2) array, got shape {a.shape}")
        if a.shape[0] < 2:
            raise InvalidInputError(f"anchors must hold at least 2 points, got {a.shape[0]}")
        if a.shape[0] > MAX_LAYOUT_ANCHORS:
            raise InvalidInputError(f"anchors must hold at most {MAX_LAYOUT_ANCHORS} points (a layout keeps its "
                                    f"n(n-1) lanes), got {a.shape[0]}")
        if not np.all(np.isfinite(a)):
            bad = int(np.argwhere(~np.isfinite(a))[0][0])
            raise InvalidInputError(f"anchors[{bad}] is not finite: {a[bad].tolist()}")
        if float(np.abs(a).max()) > 1e150:
            raise InvalidInputError(f"anchors must have coordinates within +-1e150 (squared distances must stay "
                                    f"finite), got {float(np.abs(a).max()):g}")
        d = np.linalg.norm(a[:, None, :] - a[None, :, :], axis=-1)
        np.fill_diagonal(d, np.inf)
        i, j = np.unravel_index(np.argmin(d), d.shape)
        if d[i, j] <= GEOMETRY_EPS * max(1.0, float(np.abs(a).max())):
            raise InvalidInputError(f"anchors[{min(i, j)}] and anchors[{max(i, j)}] coincide: {a[i].tolist()}")
        a.setflags(write=False)
        object.__setattr__(self, "anchors", a)
        n = a.shape[0]
        lanes = tuple(Lane(s, t, float(np.hypot(*(a[t] - a[s])))) for s in range(n) for t in range(n) if s != t)
        object.__setattr__(self, "lanes", lanes)

    def __reduce__(self):  # rebuild through the constructor: validated, anchors read-only again
        return Layout, (self.anchors, self.name)

    @property
    def n(self) -> int:
        """Number of anchors."""
        return self.anchors.shape[0]

    @property
    def shortest_lane(self) -> float:
        """Length of the shortest lane (distance units)."""
        return min(lane.length for lane in self.lanes)

    @property
    def scale(self) -> float:
        """Diameter of the layout (longest lane), the length scale for tolerances."""
        return max(lane.length for lane in self.lanes)

    def lanes_from(self, source: int) -> tuple[Lane, ...]:
        """Lanes out of anchor `source`, in target order."""
        return tuple(lane for lane in self.lanes if lane.source == source)

    def transformed(self, rotation: float = 0.0, shift=(0.0, 0.0), scale: float = 1.0) -> "Layout":
        """The layout rotated by `rotation` (rad) about the origin, scaled, then shifted."""
        c, s = np.cos(rotation), np.sin(rotation)
        rot = np.array([[c, -s], [s, c]])
        return Layout(scale * self.anchors @ rot.T + np.asarray(shift, float), name=self.name)


def regular_polygon(n: int, radius: float = 1.0) -> Layout:
    """Regular `n`-gon of circumradius `radius`: anchor 0 on the positive y axis, counter-clockwise."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 2 <= n <= MAX_LAYOUT_ANCHORS:
        raise InvalidInputError(f"n must be an integer from 2 to {MAX_LAYOUT_ANCHORS} (a layout keeps its n(n-1) "
                                f"lanes), got {n!r}")
    radius = positive("radius", radius)
    theta = np.pi / 2 + 2 * np.pi * np.arange(n) / n
    return Layout(radius * np.column_stack([np.cos(theta), np.sin(theta)]), name=f"regular:{n}")


def read_layout(path) -> Layout:
    """Read a points file: one `x y` pair per line; blank lines and `#` comments are skipped."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise LayoutFileError(f"cannot read layout file {str(path)!r}: {exc.strerror}") from None
    except UnicodeDecodeError:
        raise LayoutFileError(f"cannot read layout file {str(path)!r}: not a text file of 'x y' lines") from None
    points = []
    for number, line in enumerate(text.splitlines(), start=1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.replace(",", " ").split()
        try:
            if len(parts) != 2:
                raise ValueError
            points.append((float(parts[0]), float(parts[1])))
        except ValueError:
            raise LayoutFileError(f"{path}:{number}: expected two numbers 'x y', got {line!r}") from None
    try:
        return Layout(np.array(points, dtype=float).reshape(-1, 2), name=path.name)
    except InvalidInputError as exc:
        raise LayoutFileError(f"{path}: {exc}") from None


def parse_layout(spec: str) -> Layout:
    """A layout from `regular:N` or a points-file path."""
    if spec.startswith("regular:"):
        value = spec.split(":", 1)[1]
        try:
            n = int(value)
        except ValueError:
            raise InvalidInputError(f"layout 'regular:N' needs an integer N, got {value!r}") from None
        return regular_polygon(n)
    if not Path(spec).exists():
        raise LayoutFileError(f"cannot read layout file {spec!r}: no such file; use regular:N (e.g. regular:5) "
                              "or a file of 'x y' lines")
    return read_layout(spec)
