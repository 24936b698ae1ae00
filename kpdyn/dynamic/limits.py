"""Acceleration (and optional jerk) bounds of double-integrator pursuers (docs/model.md section 5)."""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import InvalidInputError
from ..validation import positive

__all__ = ["Limits", "NORMS", "require_motion", "unsupported_motion"]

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


def unsupported_motion(limits: Limits, *, jerk: bool, box: bool, what: str) -> str | None:
    """Why `what` cannot take `limits`, one line naming the field and its value, or None if it can:
    `jerk=False` refuses a jerk bound, `box=False` the box norm."""
    if not jerk and limits.max_jerk is not None:
        return (f"{what} models double integrators without a jerk bound: limits.max_jerk must be None, "
                f"got {limits.max_jerk!r}")
    if not box and limits.norm != "euclidean":
        return f"{what} needs the Euclidean norm: limits.norm must be 'euclidean', got {limits.norm!r}"
    return None


def require_motion(limits: Limits, *, jerk: bool, box: bool, what: str) -> Limits:
    """`limits`, or an `InvalidInputError` if `what` cannot take them (see `unsupported_motion`)."""
    problem = unsupported_motion(limits, jerk=jerk, box=box, what=what)
    if problem is not None:
        raise InvalidInputError(problem)
    return limits


def require_one_pursuer(game, limits: Limits, what: str) -> None:
    """`InvalidInputError` unless `game` and `limits` are valid, `game` has one pursuer and
    `limits` is Euclidean (a jerk bound is fine): what the position-velocity evader certificates take."""
    from ..validation import require_game, require_limits

    require_game(game)
    require_limits(limits)
    if game.pursuers != 1:
        raise InvalidInputError(f"pursuers must be 1 for {what}, got {game.pursuers}")
    require_motion(limits, jerk=True, box=False, what=what)
