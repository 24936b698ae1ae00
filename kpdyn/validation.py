"""Checks of user input shared by the problem data and the planners: errors name field and value."""

from __future__ import annotations

import math

import numpy as np

from .errors import InvalidInputError

__all__ = ["positive", "pursuer_points"]


def positive(name: str, value, *, allow_zero: bool = False) -> float:
    """`value` as a finite float `> 0` (`>= 0` with `allow_zero`)."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(x) or x < 0 or (x == 0 and not allow_zero):
        raise InvalidInputError(f"{name} must be finite and {'>=' if allow_zero else '>'} 0, got {value!r}")
    return x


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
