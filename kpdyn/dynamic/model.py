"""The synthesis model of acceleration-bounded pursuers: sound inner regions and reaches.

Every move of a strategy is a straight rest-to-rest move. Repositions and close-in walks, made
while the ball rests, *creep*: their speed is capped at `u` (the strategy's `caps.creep`), so at
any instant a pursuer can brake within `delay = u/a` and the brake point lies on the rest of its
segment (its plan stops by then). Time spent creeping costs the pursuers nothing: the evader
gains nothing by waiting, and every move still ends. Responses to a pass go at top speed `v`.
The physics (reach, rest-to-rest moves, braking) comes from `motion_models`; with a jerk bound
braking takes longer and may stop `offset` off the segment, which is taken off every margin
like a position error. Hence (docs/model.md section 5):

- a lane is *held* through a move by a pursuer whose whole segment lies in the lane's inner region
  for braking delay `delay` (`interception.inner_lanes`; convex, so both ends suffice);
- a *response* node is reachable if each pursuer can brake and then move rest-to-rest to it
  within the pass time: distance at most `R(T - delay)` from both ends of its segment
  (`motion_models`; the distance to a segment is largest at an end);
- a node *closes in* if some pursuer is within `r` of the anchor, or every lane out of it is
  held by a pursuer whose walk to the point at distance `r/2` from the anchor stays in its
  region; the walk then ends in capture. The walk stays in the convex inner region (both ends
  suffice), or in the exact region of a pursuer that brakes for `delay` and then starts from
  rest (`interception.lane_margin_from_rest`), which near the anchor is much larger: it holds
  the capture tube around the lane. That region is not convex, but its margin is 1-Lipschitz,
  so margins at the ends of each piece of the walk bound it on the piece. Pieces start at most
  `r/2` long (`WALK_START`) and are halved, where the bound is short, down to `h = r/2048`
  (`WALK_SPACING`) until the bound is at least `h/2 + delta`. Near the dead ring (`close_in`) the
  margin of the best walk can be as thin as 2e-5 of the diameter (the square at a = 5), so the
  pieces must get that fine there; elsewhere they stay coarse. With `r = 0` only
  the first case remains: a pursuer that must brake cannot reach the apex of a lane's region in
  time.
"""

from __future__ import annotations

import numpy as np

from ..game import Game
from ..kinematic.regions import LaneSet, margins
from ..kinematic.strategy import Caps, Tolerances
from .interception import inner_lanes, lane_margin_from_rest
from .limits import Limits
from .motion_models import model_for

__all__ = ["DynamicModel", "walk_points", "WALK_SPACING"]

WALK_SPACING = 1.0 / 2048  # the finest piece of a close-in walk, in units of the capture radius
WALK_START = 0.5  # the longest piece before halving, in units of the capture radius


def walk_points(game: Game, anchor: int, x: np.ndarray) -> np.ndarray:
    """Where each pursuer of `x (m, 2)` stops on its close-in walk: `r/2` from the anchor."""
    p = game.layout.anchors[anchor]
    d = x - p
    dist = np.hypot(d[:, 0], d[:, 1])
    half = 0.5 * game.capture_radius
    scale = np.where(dist > half, half / np.where(dist > 0, dist, 1.0), 1.0)
    return p + d * scale[:, None]


def _shrunk(ls: LaneSet, by: float) -> LaneSet:
    """`ls` with every margin lowered by `by` (distance units): radii shrink, the shapes stay."""
    if by == 0:
        return ls
    return LaneSet(ls.sources, ls.targets, ls.starts, ls.ends, ls.directions, ls.lengths, ls.speed_ratio,
                   np.asarray(ls.capture_radius, float) - by)


# posts a side of the moving guard's lattices in the dynamic game (kpdyn.kinematic.pair_grid_strategy):
# the two coarser of the kinematic four; on the pentagon with two pursuers the finer two took 45 s of
# the 51 of a failing probe (k = 0.236, a = 100), and a trace makes many such probes
PAIR_LATTICES = (12, 20)


class DynamicModel:
    """`lanes`, `reach` and `closes_in` of the synthesis for acceleration-bounded pursuers, optionally
    jerk-limited (see module doc).

    `creep`: the speed cap of repositions and close-ins (distance / time; None: full speed);
    `caps` records it, with the game's speed and the acceleration, on the strategy.
    `tolerates` (a `Tolerances`): a reaction delay adds to every braking delay, a position error
    is taken off every margin and every reach, and off the capture radius of a close-in.
    `grid_strategies`: whether the synthesis may fall back on the grid strategies
    (`kpdyn.kinematic.grid_strategy.search_grid_strategies`), played in these regions and reaches,
    the moving guard on `pair_lattices`.
    """

    def __init__(self, game: Game, limits: Limits, creep: float | None = None,
                 tolerates: Tolerances = Tolerances(), grid_strategies: bool = True):
        self.game, self.limits, self.tolerates = game, limits, tolerates
        self.grid_strategies, self.pair_lattices = bool(grid_strategies), PAIR_LATTICES
        v = game.pursuer_speed
        self.motion = model_for(v, limits)
        u = v if creep is None else min(creep, v)
        # a stop may lie `offset` off the segment (jerk); it counts like a position error
        self.offset = tolerates.position_error + self.motion.brake_offset(u)
        self.delay = self.motion.brake_time(u) + tolerates.reaction_delay
        self.caps = Caps(v, limits.max_acceleration, None if creep is None else u, limits.max_jerk)
        layout = game.layout
        self._lanes = [_shrunk(inner_lanes(game, limits, layout.lanes_from(s), delay=self.delay), self.offset)
                       for s in range(layout.n)]
        self.all_lanes = _shrunk(inner_lanes(game, limits, delay=self.delay), self.offset)
        self._reach = []
        for ls in self._lanes:
            T = np.hypot(*(layout.anchors[ls.targets] - layout.anchors[ls.sources]).T) / game.evader_speed
            self._reach.append(self.motion.rest_to_rest_distance(T - self.delay) - self.offset)

    def lanes(self, s: int):
        return self._lanes[s]

    def reach(self, s: int) -> np.ndarray:
        return self._reach[s]

    def walk_held(self, s: int, points: np.ndarray, delta: float) -> np.ndarray:
        """`(N, L)`: which lanes out of `s` a pursuer at each of `points` holds at both ends of its
        close-in walk, in the convex inner regions (margin `>= delta`), so all along it; none if
        the capture radius is not above twice the position error (see `closes_in`)."""
        ls = self._lanes[s]
        points = np.asarray(points, float).reshape(-1, 2)
        if self.game.capture_radius <= 2 * self.offset:
            return np.zeros((len(points), len(ls)), dtype=bool)
        return (margins(ls, points) >= delta) & (margins(ls, walk_points(self.game, s, points)) >= delta)

    def closes_in(self, s: int, x: np.ndarray, delta: float) -> bool:
        eps = self.offset
        if np.min(np.hypot(*(x - self.game.layout.anchors[s]).T)) <= self.game.capture_radius - eps:
            return True
        if self.game.capture_radius <= 2 * eps:  # the walk ends r/2 from the anchor: r/2 + eps < r
            return False
        ls = self._lanes[s]
        q = walk_points(self.game, s, x)
        held = self.walk_held(s, x, delta)  # (m, L)
        out = {lane.target: lane for lane in self.game.layout.lanes_from(s)}
        for li in np.flatnonzero(~held.any(axis=0)):  # lanes the convex regions do not hold
            lane = out[int(ls.targets[li])]
            if not any(self._walk_holds(lane, x[j], q[j], delta + eps) for j in range(len(x))):
                return False
        return True

    def _walk_holds(self, lane, start: np.ndarray, end: np.ndarray, delta: float) -> bool:
        """Does the walk `start -> end` hold `lane` throughout, in the exact region after braking?

        The margin is 1-Lipschitz, so on a piece of length `l` with end margins `m1, m2` it is at
        least `(m1 + m2 - l) / 2`. Pieces are halved until that is `>= h/2 + delta` (`h` the
        walk spacing); a point below it, or a piece shorter than `h` that is not proven, fails.
        So a proven walk has margin `>= h/2 + delta` everywhere, which leaves the checker room
        (it halves down to `h/2`).
        """
        h = WALK_SPACING * self.game.capture_radius
        need = 0.5 * h + delta
        length = float(np.hypot(*(end - start)))

        def mu(t):
            pts = start + (end - start) * t[:, None]
            return lane_margin_from_rest(self.game, self.limits, lane, pts, delay=self.delay)

        t = np.linspace(0.0, 1.0, max(int(np.ceil(length / (WALK_START * self.game.capture_radius))), 1) + 1)
        m = mu(t)
        lo, hi, m_lo, m_hi = t[:-1], t[1:], m[:-1], m[1:]
        while len(lo):
            if min(m_lo.min(), m_hi.min()) < need:
                return False
            piece = (hi - lo) * length
            open_ = 0.5 * (m_lo + m_hi - piece) < need
            if np.any(open_ & (piece <= h)):
                return False
            lo, hi, m_lo, m_hi = lo[open_], hi[open_], m_lo[open_], m_hi[open_]
            mid = 0.5 * (lo + hi)
            m_mid = mu(mid) if len(mid) else mid
            lo, hi = np.concatenate([lo, mid]), np.concatenate([mid, hi])
            m_lo, m_hi = np.concatenate([m_lo, m_mid]), np.concatenate([m_mid, m_hi])
        return True
