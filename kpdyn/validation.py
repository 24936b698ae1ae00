"""Checks of user input shared by the problem data and the planners: errors name field and value."""

from __future__ import annotations

import math
import numbers

import numpy as np

from .errors import InvalidInputError

__all__ = ["number", "positive", "fraction", "count", "pursuer_points"]


def number(name: str, value) -> float:
    """`value` as a float: an int, float or numpy number; strings and booleans are refused
    (`float("0.5")` would silently accept text). A 0-d numeric numpy array counts as a number."""
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf":
        value = value[()]
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise InvalidInputError(f"{name} must be a number, got {value!r}")
    return float(value)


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


def pursuer_points(name: str, value, m: int) -> np.ndarray:
    """`value` as a finite `(m, 2)` float array, one row per pursuer."""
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
