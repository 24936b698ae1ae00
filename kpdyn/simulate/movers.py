"""How pursuers move: straight lines at full speed (kinematic) or acceleration-bounded moves.

A mover builds `Leg`s of polynomial pieces (`motion`):

- `go(t0, positions, velocities, targets, ..., accelerations)`: every pursuer to its target, each
  on its own straight line, each as fast as it can; early arrivals wait. Kinematic: full speed at
  once. Dynamic: a pursuer that is moving first stops along its line of motion (its stop lies on
  the rest of its straight segment, as the dynamic checker assumes; with a jerk bound it starts
  from its current acceleration and may overshoot by the model's `brake_offset`), then moves
  rest-to-rest. Both are Ruckig's time-optimal one-dimensional profiles along the line, with the
  jerk bound if there is one, read off phase by phase (`line_moves`), so the motion is exact.
- `intercept(t0, positions, velocities, source, target, accelerations)`: the earliest
  interception of the pass `source -> target` that starts at `t0`, or None. Kinematic: the first
  root of `|x - b(tau)| = R + v tau`. Dynamic: stop, then ramp straight at the ball to full speed
  and coast (reach `D(tau)`, docs/model.md section 5), the sound inner model of the dynamic
  checker; the first contact is a polynomial root on each phase of the ramp.
- Repositions and close-ins (the moves made while the ball rests) go at most at the strategy's
  creep speed, with the motion model's creep acceleration (`creep_acceleration`, which keeps
  the braking delay the synthesis assumed); every other move at its top speed.
- `close_in_targets(anchor, positions)`: where a rank-0 node walks: the anchor (kinematic) or
  the point `r/2` from it on each pursuer's line (dynamic; `kpdyn.dynamic.model.walk_points`).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import KpdynError
from ..game import Game
from ..numerics import SAMPLE_TOL
from .line_moves import Phase, pieces_on_line, position_at, rest_to_rest, velocity_change
from .motion import Leg, LegKind, Piece, first_root, hold, squared

__all__ = ["KinematicMover", "DynamicMover"]

_INF = math.inf


def _frozen(x) -> np.ndarray:
    a = np.array(x, dtype=float)
    a.setflags(write=False)
    return a


def _leg(t0, tracks, targets, kind, node, goal) -> Leg:
    t1 = max([t0] + [track[-1].t0 for track in tracks])
    return Leg(t0, t1, tuple(tracks), _frozen(targets), kind, node, goal)


def _pass_geometry(game: Game, source: int, target: int):
    p = game.layout.anchors
    d = p[target] - p[source]
    length = math.hypot(d[0], d[1])
    return p[source], d / length, length / game.evader_speed


class KinematicMover:
    """Straight lines at `pursuer_speed`; `radius` is the capture radius an interception aims for."""

    def __init__(self, game: Game, radius: float):
        self.game, self.radius = game, radius
        self.speed = game.pursuer_speed

    def go(self, t0, positions, velocities, targets, kind, node, goal, accelerations=None) -> Leg:
        v = self.speed
        tracks = []
        for p, q in zip(positions, targets):
            d = q - p
            length = math.hypot(d[0], d[1])
            if length == 0.0:
                tracks.append((hold(t0, q),))
                continue
            te = t0 + length / v
            tracks.append((Piece(t0, te, np.array(p, float), d * (v / length), np.zeros(2)), hold(te, q)))
        return _leg(t0, tracks, targets, kind, node, goal)

    def intercept_time(self, point, source: int, target: int) -> float | None:
        """Earliest `tau in [0, T]` with `|point - b(tau)| <= radius + v tau`, or None."""
        ps, u, T = _pass_geometry(self.game, source, target)
        ve, vp, R = self.game.evader_speed, self.speed, self.radius
        w = point - ps
        c = w[0] * w[0] + w[1] * w[1] - R * R
        if c <= 0:
            return 0.0
        a = ve * ve - vp * vp
        b = -2.0 * (ve * (w[0] * u[0] + w[1] * u[1]) + R * vp)
        if a == 0.0:
            roots = [-c / b] if b < 0 else []
        else:
            disc = b * b - 4 * a * c
            if disc < 0:
                return None
            q = -0.5 * (b + math.copysign(math.sqrt(disc), b))
            roots = [r for r in ((q / a) if q != 0 else _INF, (c / q) if q != 0 else _INF) if r >= 0]
        tau = min(roots, default=_INF)
        return tau if tau <= T else None

    def intercept(self, t0, positions, velocities, source, target, accelerations=None) -> Leg | None:
        ps, u, _ = _pass_geometry(self.game, source, target)
        ve = self.game.evader_speed
        taus = [self.intercept_time(p, source, target) for p in positions]
        if all(t is None for t in taus):
            return None
        aims = np.array([p if t is None else ps + (ve * t) * u for p, t in zip(positions, taus)])
        return self.go(t0, positions, None, aims, LegKind.INTERCEPT, None, None)

    def close_in_targets(self, anchor: int, positions) -> np.ndarray:
        return np.repeat(self.game.layout.anchors[anchor][None, :], len(positions), axis=0)


class DynamicMover:
    """Pursuers bounded by `limits` (Euclidean norm; acceleration, and jerk if `limits.max_jerk`)
    at `pursuer_speed`; repositions and close-ins at most at `creep` (distance / time; None: full
    speed), with the acceleration the motion model allows a creep (`creep_acceleration`)."""

    def __init__(self, game: Game, limits, radius: float, creep: float | None = None):
        from ..dynamic.motion_models import model_for

        self.game, self.limits, self.radius = game, limits, radius
        self.speed, self.accel, self.jerk = game.pursuer_speed, limits.max_acceleration, limits.max_jerk
        self.creep = self.speed if creep is None else min(creep, self.speed)
        self.creep_accel = model_for(self.speed, limits).creep_acceleration(self.creep)
        # from rest to full speed, then coasting: the farthest-reach motion D(tau) of the model
        ramp = velocity_change(0.0, 0.0, self.speed, self.speed, self.accel, self.jerk)
        end, _ = position_at(ramp, sum(ph.duration for ph in ramp))
        self._ramp = ramp + [Phase(_INF, end, self.speed, 0.0, 0.0)]
        self._moves: dict = {}
        self.planned = 0  # Ruckig plans made (cache misses)

    def _move(self, distance: float, creeping: bool) -> list[Phase]:
        """Phases of the time-optimal rest-to-rest move over `distance`, at creep or top speed."""
        key = (distance, creeping)
        hit = self._moves.get(key)
        if hit is None:
            v, a = (self.creep, self.creep_accel) if creeping else (self.speed, self.accel)
            hit = self._moves[key] = rest_to_rest(distance, v, a, self.jerk)
            self.planned += 1
        return hit

    def _brake(self, t0, p, w, acc):
        """Stop along the current line of motion as fast as the bounds allow (jerk: from the
        current acceleration, which lies on that line). Returns `(pieces, stop time, stop)`."""
        speed = math.hypot(w[0], w[1])
        acc = None if self.jerk is None else acc  # without a jerk bound the acceleration may jump
        size = 0.0 if acc is None else math.hypot(acc[0], acc[1])
        e = w / speed if speed > 0 else (acc / size if size > 0 else np.zeros(2))
        along = 0.0 if acc is None else float(acc @ e)
        if speed == 0.0 and along == 0.0:
            return [], t0, np.array(p, float)
        phases = velocity_change(speed, along, 0.0, self.speed, self.accel, self.jerk)
        pieces, t, stop, _ = pieces_on_line(phases, t0, p, e)
        return pieces, t, stop

    def go(self, t0, positions, velocities, targets, kind, node, goal, accelerations=None) -> Leg:
        w = np.zeros_like(positions) if velocities is None else velocities
        creeping = kind in (LegKind.REPOSITION, LegKind.CLOSE_IN)
        scale = self.game.layout.scale
        tracks = []
        for j, (p, wj, q) in enumerate(zip(positions, w, targets)):
            pieces, start, stop = self._brake(t0, p, wj, None if accelerations is None else accelerations[j])
            d = q - stop
            dist = math.hypot(d[0], d[1])
            if dist > 0.0:
                moved, start, end, _ = pieces_on_line(self._move(dist, creeping), start, stop, d / dist)
                if math.hypot(*(end - q)) > SAMPLE_TOL * scale:
                    raise KpdynError(f"the Ruckig move {stop.tolist()} -> {q.tolist()} ends "
                                     f"{math.hypot(*(end - q)):.3g} off its target")
                pieces += moved
            tracks.append(tuple(pieces) + (hold(start, q),))
        return _leg(t0, tracks, targets, kind, node, goal)

    # -- interception: brake, then accelerate straight at the ball ---------------------------
    def _reach_time(self, stop, delay, source, target) -> float | None:
        """Earliest `s >= 0` after braking with `|stop - b(delay + s)| <= R + D(s)`, or None;
        `D` the ramp to full speed (the model's reach), one polynomial root per phase."""
        ps, u, T = _pass_geometry(self.game, source, target)
        ve, R = self.game.evader_speed, self.radius
        if delay > T:
            return None
        end = T - delay
        c = stop - ps - (ve * delay) * u
        if float(c @ c) <= R * R:
            return 0.0
        reach_end, _ = position_at(self._ramp, end)
        if math.sqrt(float(c @ c)) - ve * end - R - reach_end > 0:
            return None  # even running straight at the ball's path it cannot get there in time
        s0 = 0.0
        for ph in self._ramp:
            if s0 > end:
                return None
            ck = c - (ve * s0) * u
            cc, cu = float(ck @ ck), float(ck @ u)
            rk = R + ph.p
            if cc <= rk * rk:
                return s0
            # |ck - ve u s|^2 - (rk + v s + a s^2/2 + j s^3/6)^2, ascending powers of s
            coeffs = [-x for x in squared([rk, ph.v, 0.5 * ph.a, ph.j / 6.0])]
            coeffs[0] += cc
            coeffs[1] -= 2 * ve * cu
            coeffs[2] += ve * ve
            hit = first_root(coeffs, 0.0, min(ph.duration, end - s0))
            if hit is not None:
                return s0 + hit
            s0 += ph.duration
        return None

    def intercept(self, t0, positions, velocities, source, target, accelerations=None) -> Leg | None:
        ps, u, _ = _pass_geometry(self.game, source, target)
        ve = self.game.evader_speed
        tracks, aims, found = [], [], False
        for j, (p, w) in enumerate(zip(positions, velocities)):
            pieces, start, stop = self._brake(t0, p, w, None if accelerations is None else accelerations[j])
            s = self._reach_time(stop, start - t0, source, target)
            if s is None:
                tracks.append(tuple(pieces) + (hold(start, stop),))
                aims.append(stop)
                continue
            found = True
            aim = ps + (ve * (start - t0 + s)) * u
            d = aim - stop
            dist = math.hypot(d[0], d[1])
            e = d / dist if dist > 0 else np.zeros(2)
            ramp, _, end_pos, _ = pieces_on_line(self._ramp, start, stop, e, until=s)
            tracks.append(tuple(pieces) + tuple(ramp) + (hold(start + s, end_pos),))
            aims.append(end_pos)
        if not found:
            return None
        return _leg(t0, tracks, np.array(aims), LegKind.INTERCEPT, None, None)

    def close_in_targets(self, anchor: int, positions) -> np.ndarray:
        from ..dynamic.model import walk_points

        return walk_points(self.game, anchor, np.asarray(positions, float))
