"""Checks of user input shared by the problem data and the planners: errors name field and value."""

from __future__ import annotations

import math
import numbers

import numpy as np

from .errors import InvalidInputError

__all__ = ["number", "positive", "fraction", "count", "pursuer_points", "pursuer_count", "searchable", "require_game",
           "require_limits", "MAX_ANCHORS"]


def number(name: str, value) -> float:
    """`value` as a float: an int, float or numpy number; strings and booleans are refused
    (`float("0.5")` would silently accept text). A 0-d numeric numpy array counts as a number."""
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf":
        value = value[()]
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise InvalidInputError(f"{name} must be a number, got {value!r}")
    try:
        return float(value)
    except OverflowError:  # an int beyond the float range
        raise InvalidInputError(f"{name} must be a number within the float range, got {value!r}") from None


def positive(name: str, value, *, allow_zero: bool = False) -> float:
    """`value` as a finite float `> 0` (`>= 0` with `allow_zero`)."""
    x = number(name, value)
    if not math.isfinite(x) or x < 0 or (x == 0 and not allow_zero):
        raise InvalidInputError(f"{name} must be finite and {'>=' if allow_zero else '>'} 0, got {value!r}")
    return x


def fraction(name: str, value) -> float:
    """`value` as a float in the open interval `(0, 1)`: a relative tolerance."""
    x = number(name, value)
    if not 0 < x < 1:  # also refuses nan and inf
        raise InvalidInputError(f"{name} must be a number in (0, 1), got {value!r}")
    return x


def count(name: str, value, minimum: int) -> int:
    """`value` as a plain `int >= minimum`: any integer type (numpy included), not bool or float."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral) or value < minimum:
        raise InvalidInputError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def flag(name: str, value) -> bool:
    """`value` as a bool; a clear error for anything but True or False."""
    if not isinstance(value, (bool, np.bool_)):
        raise InvalidInputError(f"{name} must be True or False, got {value!r}")
    return bool(value)


def pursuer_points(name: str, value, m: int) -> np.ndarray:
    """`value` as a finite `(m, 2)` float array, one row per pursuer."""
    if type(value) is np.ndarray and value.dtype == np.float64 and value.shape == (m, 2):
        total = 0.0  # finite unless some entry is not (or the sum overflows: then check each)
        for x, y in value.tolist():
            total += x + y
        if math.isfinite(total):
            return value.copy()
    try:
        a = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be an ({m}, 2) array of numbers, got {value!r}") from None
    if a.shape != (m, 2):
        raise InvalidInputError(f"{name} must have shape ({m}, 2) (one row per pursuer), got {a.shape}")
    if not np.isfinite(a).all():
        j = int(np.argwhere(~np.isfinite(a))[0][0])
        raise InvalidInputError(f"{name}[{j}] is not finite: {a[j].tolist()}")
    return a


_CLASSES: dict = {}


def _class(name: str):
    """`kpdyn.Game` or `kpdyn.dynamic.Limits`, imported once (their modules import this one)."""
    if name not in _CLASSES:
        if name == "Game":
            from .game import Game as cls
        else:
            from .dynamic.limits import Limits as cls
        _CLASSES[name] = cls
    return _CLASSES[name]


def require_game(value, name: str = "game", *, what: str = "a kpdyn.Game"):
    """`value` if it is a `kpdyn.Game`; else an error saying `{name} must be {what}`."""
    if not isinstance(value, _class("Game")):
        raise InvalidInputError(f"{name} must be {what}, got {type(value).__name__}")
    return value


def require_limits(value, name: str = "limits", *, optional: bool = False):
    """`value` if it is a `kpdyn.dynamic.Limits` (or None, with `optional`: the kinematic game)."""
    if optional and value is None:
        return None
    if not isinstance(value, _class("Limits")):
        raise InvalidInputError(f"{name} must be a kpdyn.dynamic.Limits{' or None' if optional else ''}, "
                                f"got {type(value).__name__}")
    return value


# The pursuer side of `solve` (formations, synthesis) cannot use more pursuers than lanes: a
# formation puts at most one pursuer on each group of lanes, and spare pursuers only double one.
# Its cost grows with the number of anchors n: the partition search of a formation against the
# L = 2 floor(n/2) ceil(n/2) lanes of the widest cut holds an (L, L, n(n-1)) margin array (8 bytes
# each, over 2 GiB from n = 33 when m >= 2), and the lane-pair tables hold (n(n-1))^2 entries
# filled in Python (m = 1 took 15 s at n = 14 and 42 s at n = 20, growing about as n^3.3).
MAX_ANCHORS = 64
MAX_PARTITION_BYTES = 2 * 2**30


def partition_bytes(n: int) -> int:
    """Bytes of the largest margin array the partition search builds for `n` anchors (m >= 2)."""
    lanes = 2 * (n // 2) * ((n + 1) // 2)
    return 8 * lanes * lanes * n * (n - 1)


def pursuer_count(n: int, m: int) -> None:
    """Refuse `m > n(n-1)` pursuers for `n` anchors: the formation search can use at most one per lane."""
    if m > n * (n - 1):
        raise InvalidInputError(
            f"pursuers must be at most n(n-1) = {n * (n - 1)} for {n} anchors (a formation uses at most one "
            f"pursuer per lane, and with m >= n - 1 = {n - 1} the pursuers win for every k > 0, the paper's "
            f"theorem 2), got {m}")


def searchable(n: int, m: int) -> None:
    """Refuse a pursuer-strategy search that cannot finish: `n > MAX_ANCHORS`, or, for `m >= 2`,
    a partition search whose margin array would exceed `MAX_PARTITION_BYTES`."""
    if n > MAX_ANCHORS:
        raise InvalidInputError(
            f"layout has {n} anchors; the pursuer-strategy search handles at most {MAX_ANCHORS} (its lane-pair "
            f"tables grow as n^4 and its run time about as n^3.3: 42 s at n = 20)")
    if m >= 2 and partition_bytes(n) > MAX_PARTITION_BYTES:
        raise InvalidInputError(
            f"layout has {n} anchors; with {m} pursuers the formation search needs {partition_bytes(n) / 2**30:.1f} "
            f"GiB for its widest cut (more than {MAX_PARTITION_BYTES / 2**30:.0f} GiB from n = 33): use n <= 32 "
            f"or one pursuer")
