"""Why one pursuer at rest cannot close in: the *dead ring* around an anchor.

A pursuer that captures a resting ball at anchor `s` must get within `r` of it. While it walks
in (a close-in or a reposition, made while the ball rests), the evader may pass along any lane
out of `s`. A walking (creeping) pursuer of the dynamic synthesis holds a lane only where its
margin from rest is positive (`interception.lane_margin_from_rest`; its convex inner regions and
braking delays only shrink that set). Every walk from farther than `d` to within `r` of `s`
crosses the circle of radius `d` about `s`. So if on some circle every point leaves some lane
unheld, one pursuer can never walk in while the ball rests: it can capture there only by
arriving within `r` of the anchor by the end of the pass that brings the ball.

`close_in_ring` measures this: for each radius `d` the best point on the circle (over sampled
angles) of the worst lane's margin, and the worst circle. It is a sampled *diagnostic*, not a
certificate: a negative value says that walks at rest cannot close in there, not that the
evader wins, since a pursuer that keeps moving is not covered. Units: distance.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InvalidInputError
from ..game import Game
from ..validation import require_game, require_limits
from .interception import lane_margin_from_rest
from .limits import Limits

__all__ = ["close_in_ring", "CloseInRing"]


@dataclass(frozen=True)
class CloseInRing:
    """Per radius `radii[i]` (distance), `margins[i]`: the largest, over the sampled points of the
    circle, of the smallest margin from rest over the lanes out of `anchor` (distance)."""

    anchor: int
    radii: np.ndarray
    margins: np.ndarray

    @property
    def worst(self) -> tuple[float, float]:
        """`(radius, margin)` of the worst circle: a negative margin means no walk in from rest."""
        i = int(np.argmin(self.margins))
        return float(self.radii[i]), float(self.margins[i])


def close_in_ring(game: Game, limits: Limits, anchor: int = 0, *, radii=None, angles: int = 361) -> CloseInRing:
    """The dead ring of `anchor` for one pursuer at rest (module doc).

    `radii` (distance, each above `game.capture_radius`; default 64 from just outside `r` to a
    quarter of the shortest lane out of the anchor), `angles` points per circle, evenly spaced
    over the full turn from the direction towards the anchors' centroid (on a regular polygon the
    best point of each circle lies on that line, by symmetry).
    """
    require_game(game)
    limits = require_limits(limits)
    n = game.layout.n
    if isinstance(anchor, bool) or not isinstance(anchor, (int, np.integer)) or not 0 <= anchor < n:
        raise InvalidInputError(f"anchor must be an anchor index in [0, {n}), got {anchor!r}")
    if isinstance(angles, bool) or not isinstance(angles, (int, np.integer)) or angles < 8:
        raise InvalidInputError(f"angles must be an integer >= 8, got {angles!r}")
    lanes = game.layout.lanes_from(int(anchor))
    r = game.capture_radius
    if radii is None:
        shortest = min(lane.length for lane in lanes)
        radii = np.linspace(1.02 * r + 1e-3 * shortest, 0.25 * shortest, 64)
    d = np.asarray(radii, float)
    if d.ndim != 1 or not len(d) or not np.all(np.isfinite(d)) or np.any(d <= r):
        raise InvalidInputError(f"radii must be a 1-D array of distances above the capture radius {r:g}, got {radii!r}")
    inward = game.layout.anchors.mean(axis=0) - game.layout.anchors[anchor]
    start = float(np.arctan2(inward[1], inward[0])) if np.any(inward) else 0.0
    theta = start + np.linspace(0.0, 2 * np.pi, int(angles), endpoint=False)
    ring = np.stack([np.cos(theta), np.sin(theta)], axis=1)  # (A, 2)
    points = game.layout.anchors[anchor] + d[:, None, None] * ring[None, :, :]  # (R, A, 2)
    worst_lane = np.min([lane_margin_from_rest(game, limits, lane, points) for lane in lanes], axis=0)  # (R, A)
    return CloseInRing(int(anchor), d, worst_lane.max(axis=1))
