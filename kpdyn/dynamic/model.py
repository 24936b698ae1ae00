"""The synthesis model of acceleration-bounded pursuers: sound inner regions and reaches.

Every move of a strategy is a straight rest-to-rest move, so at any instant a pursuer can brake
within `delay = v/a` and the brake point lies on the rest of its segment (its plan stops by then).
Hence (docs/model.md section 5):

- a lane is *held* through a move by a pursuer whose whole segment lies in the lane's inner region
  for braking delay `delay` (`interception.inner_lanes`; convex, so both ends suffice);
- a *response* node is reachable if each pursuer can brake and then move rest-to-rest to it
  within the pass time: distance at most `R(T - delay)` from both ends of its segment
  (`profiles.rest_to_rest_distance`; the distance to a segment is largest at an end);
- a node *closes in* if some pursuer is within `r` of the anchor, or every lane out of it is
  held by a pursuer whose walk to the point at distance `r/2` from the anchor stays in its inner
  region; the walk then ends in capture. With `r = 0` only the first case remains: a pursuer that
  must brake cannot reach the apex of a lane's region in time.
"""

from __future__ import annotations

import numpy as np

from ..game import Game
from ..kinematic.regions import margins
from .interception import inner_lanes
from .limits import Limits
from .profiles import rest_to_rest_distance

__all__ = ["DynamicModel", "braking_delay", "walk_points"]


def braking_delay(game: Game, limits: Limits) -> float:
    """Longest time (time units) a pursuer at speed <= `pursuer_speed` needs to stop."""
    return game.pursuer_speed / limits.max_acceleration


def walk_points(game: Game, anchor: int, x: np.ndarray) -> np.ndarray:
    """Where each pursuer of `x (m, 2)` stops on its close-in walk: `r/2` from the anchor."""
    p = game.layout.anchors[anchor]
    d = x - p
    dist = np.hypot(d[:, 0], d[:, 1])
    half = 0.5 * game.capture_radius
    scale = np.where(dist > half, half / np.where(dist > 0, dist, 1.0), 1.0)
    return p + d * scale[:, None]


class DynamicModel:
    """`lanes`, `reach` and `closes_in` of the synthesis for double integrators (see module doc)."""

    def __init__(self, game: Game, limits: Limits):
        self.game, self.limits = game, limits
        self.delay = braking_delay(game, limits)
        layout = game.layout
        self._lanes = [inner_lanes(game, limits, layout.lanes_from(s), delay=self.delay) for s in range(layout.n)]
        self._reach = []
        for ls in self._lanes:
            T = np.hypot(*(layout.anchors[ls.targets] - layout.anchors[ls.sources]).T) / game.evader_speed
            self._reach.append(rest_to_rest_distance(np.maximum(T - self.delay, 0.0), game.pursuer_speed, limits))

    def lanes(self, s: int):
        return self._lanes[s]

    def reach(self, s: int) -> np.ndarray:
        return self._reach[s]

    def closes_in(self, s: int, x: np.ndarray, delta: float) -> bool:
        if np.min(np.hypot(*(x - self.game.layout.anchors[s]).T)) <= self.game.capture_radius:
            return True
        if self.game.capture_radius <= 0:
            return False
        ls = self._lanes[s]
        held = (margins(ls, x) >= delta) & (margins(ls, walk_points(self.game, s, x)) >= delta)  # (m, L)
        return bool(held.any(axis=0).all())
