"""The kinematic keep-away game: a layout, pursuers, speeds and capture radius."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import InvalidInputError
from .layout import Layout
from .validation import count, positive

__all__ = ["Game"]


@dataclass(frozen=True)
class Game:
    """A keep-away game (docs/model.md section 1).

    `pursuer_speed` and `evader_speed` in distance units per time unit; `capture_radius` in
    distance units. The speed ratio is `k = pursuer_speed / evader_speed`. `evader_waits`: the
    evader may rest at an anchor as long as it likes (default); False: it must pass at once on
    every arrival (and at the start).
    """

    layout: Layout
    pursuers: int
    pursuer_speed: float
    evader_speed: float = 1.0
    capture_radius: float = 0.0
    evader_waits: bool = True

    def __post_init__(self):
        if not isinstance(self.layout, Layout):
            raise InvalidInputError(f"layout must be a kpdyn.Layout, got {type(self.layout).__name__}")
        object.__setattr__(self, "pursuers", count("pursuers", self.pursuers, 1))
        object.__setattr__(self, "pursuer_speed", positive("pursuer_speed", self.pursuer_speed))
        object.__setattr__(self, "evader_speed", positive("evader_speed", self.evader_speed))
        object.__setattr__(self, "capture_radius", positive("capture_radius", self.capture_radius, allow_zero=True))
        if not isinstance(self.evader_waits, (bool, np.bool_)):
            raise InvalidInputError(f"evader_waits must be True or False, got {self.evader_waits!r}")
        object.__setattr__(self, "evader_waits", bool(self.evader_waits))

    @property
    def speed_ratio(self) -> float:
        """k = pursuer_speed / evader_speed (dimensionless)."""
        return self.pursuer_speed / self.evader_speed

    def pass_time(self, source: int, target: int) -> float:
        """Flight time of the pass source -> target (time units)."""
        p = self.layout.anchors
        return float(math.hypot(*(p[target] - p[source]))) / self.evader_speed

    def with_speed(self, pursuer_speed: float) -> "Game":
        """The same game with another pursuer speed."""
        return Game(self.layout, self.pursuers, pursuer_speed, self.evader_speed, self.capture_radius,
                    self.evader_waits)
