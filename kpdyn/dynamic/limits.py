"""Acceleration (and optional jerk) bounds of double-integrator pursuers (docs/model.md section 5)."""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import InvalidInputError
from ..validation import positive

__all__ = ["Limits", "NORMS"]

NORMS = ("euclidean", "box")


@dataclass(frozen=True)
class Limits:
    """Bounds of each pursuer: `|x''| <= max_acceleration` (distance / time^2), optionally
    `|x'''| <= max_jerk` (distance / time^3) for Ruckig moves.

    `norm="euclidean"` bounds the length of the vector (a person, a holonomic robot); `"box"`
    bounds each axis separately, the model Ruckig solves exactly. The speed bound is the game's
    `pursuer_speed`.
    """

    max_acceleration: float
    max_jerk: float | None = None
    norm: str = "euclidean"

    def __post_init__(self):
        object.__setattr__(self, "max_acceleration", positive("max_acceleration", self.max_acceleration))
        if self.max_jerk is not None:
            object.__setattr__(self, "max_jerk", positive("max_jerk", self.max_jerk))
        if self.norm not in NORMS:
            raise InvalidInputError(f"norm must be one of {NORMS}, got {self.norm!r}")
