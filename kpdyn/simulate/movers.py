"""How pursuers move: straight lines at full speed (kinematic) or acceleration-bounded moves.

A mover builds `Leg`s of constant-acceleration pieces (`motion`):

- `go(t0, positions, velocities, targets)`: every pursuer to its target, each on its own
  straight line, each as fast as it can; early arrivals wait. Kinematic: full speed at once.
  Dynamic: a pursuer that is moving first brakes along its velocity (its stop lies on the rest
  of its straight segment, as the dynamic checker assumes), then moves rest-to-rest with
  `kpdyn.dynamic.plan_transition` (Ruckig, time-optimal bang-coast-bang). The Ruckig trajectory
  is split at its phase times into constant-acceleration pieces, each checked against Ruckig's
  own evaluator.
- `intercept(t0, positions, velocities, source, target)`: the earliest interception of the pass
  `source -> target` that starts at `t0`, or None. Kinematic: the first root of
  `|x - b(tau)| = R + v tau`. Dynamic: brake, then accelerate straight to the ball (reach
  `D(tau)`, docs/model.md section 5), the sound inner model of the dynamic checker.
- Repositions and close-ins (the moves made while the ball rests) go at most at the strategy's
  creep speed; every other move at its top speed.
- `close_in_targets(anchor, positions)`: where a rank-0 node walks: the anchor (kinematic) or
  the point `r/2` from it on each pursuer's line (dynamic; `kpdyn.dynamic.model.walk_points`).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import KpdynError
from ..game import Game
from ..numerics import SAMPLE_TOL
from .motion import Leg, LegKind, Piece, first_root, hold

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

    def go(self, t0, positions, velocities, targets, kind, node, goal) -> Leg:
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

    def intercept(self, t0, positions, velocities, source, target) -> Leg | None:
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
    """Double integrators bounded by `limits` (Euclidean norm, no jerk bound) at `pursuer_speed`;
    repositions and close-ins at most at `creep` (distance / time; None: full speed)."""

    def __init__(self, game: Game, limits, radius: float, creep: float | None = None):
        self.game, self.limits, self.radius = game, limits, radius
        self.speed, self.accel = game.pursuer_speed, limits.max_acceleration
        self.creep = self.speed if creep is None else min(creep, self.speed)
        self._games = {}  # one-pursuer games at each move speed, for plan_transition
        self._moves: dict = {}
        self.planned = 0  # Ruckig plans made (cache misses)

    # -- rest-to-rest moves, from Ruckig ---------------------------------------------------
    def _phases(self, d: float, v: float) -> list[float]:
        a = self.accel
        if d <= v * v / a:
            h = math.sqrt(d / a)
            return [h, h]
        return [v / a, d / v - v / a, v / a]

    def _move(self, p, q, v):
        """Relative pieces `(start, duration, p0, v0, acc)` of a rest-to-rest move p -> q at speed <= v."""
        key = (p.tobytes(), q.tobytes(), v)
        hit = self._moves.get(key)
        if hit is not None:
            return hit
        from ..dynamic import plan_transition

        game = self._games.get(v)
        if game is None:
            g = self.game
            game = self._games[v] = Game(g.layout, 1, v, g.evader_speed, g.capture_radius, g.evader_waits)
        tr = plan_transition(p[None, :], q[None, :], game, self.limits, samples=2)
        if not tr.success:
            raise KpdynError(f"plan_transition failed on a rest-to-rest move {p.tolist()} -> {q.tolist()}: {tr.message}")
        self.planned += 1
        bounds = np.concatenate([[0.0], np.cumsum(self._phases(float(math.hypot(*(q - p))), v))])
        states = [tr.at_time(t) for t in bounds]
        pieces, scale = [], self.game.layout.scale
        for k in range(len(bounds) - 1):
            dt = bounds[k + 1] - bounds[k]
            p0, v0 = states[k][0][0], states[k][1][0]
            acc = (states[k + 1][1][0] - v0) / dt if dt > 0 else np.zeros(2)
            end = p0 + v0 * dt + 0.5 * dt * dt * acc
            if math.hypot(*(end - states[k + 1][0][0])) > SAMPLE_TOL * scale:
                raise KpdynError(f"the Ruckig move {p.tolist()} -> {q.tolist()} is not bang-coast-bang "
                                 f"(phase {k} ends {math.hypot(*(end - states[k + 1][0][0])):.3g} off)")
            pieces.append((bounds[k], dt, p0, v0, acc))
        self._moves[key] = hit = (pieces, float(bounds[-1]))
        return hit

    def _brake(self, t0, p, w):
        speed = math.hypot(w[0], w[1])
        if speed == 0.0:
            return [], t0, np.array(p, float)
        dt = speed / self.accel
        acc = w * (-self.accel / speed)
        stop = p + w * dt + 0.5 * dt * dt * acc
        return [Piece(t0, t0 + dt, np.array(p, float), np.array(w, float), acc)], t0 + dt, stop

    def go(self, t0, positions, velocities, targets, kind, node, goal) -> Leg:
        w = np.zeros_like(positions) if velocities is None else velocities
        v = self.creep if kind in (LegKind.REPOSITION, LegKind.CLOSE_IN) else self.speed
        tracks = []
        for p, wj, q in zip(positions, w, targets):
            pieces, start, stop = self._brake(t0, p, wj)
            if math.hypot(*(q - stop)) > 0.0:
                rel, duration = self._move(np.array(stop, float), np.array(q, float), v)
                pieces += [Piece(start + s, start + s + dt, p0, v0, acc) for s, dt, p0, v0, acc in rel]
                start += duration
            tracks.append(tuple(pieces) + (hold(start, q),))
        return _leg(t0, tracks, targets, kind, node, goal)

    # -- interception: brake, then accelerate straight at the ball ---------------------------
    def _reach_time(self, stop, delay, source, target) -> float | None:
        """Earliest `s >= 0` after braking with `|stop - b(delay + s)| <= R + D(s)`, or None."""
        ps, u, T = _pass_geometry(self.game, source, target)
        ve, v, a, R = self.game.evader_speed, self.speed, self.accel, self.radius
        if delay > T:
            return None
        c = stop - ps - (ve * delay) * u
        cc, cu = float(c @ c), float(c @ u)
        if cc <= R * R:
            return 0.0
        end = T - delay
        ramp = v / a
        if math.sqrt(cc) - ve * end - R - (0.5 * a * end * end if end <= ramp else v * end - 0.5 * v * ramp) > 0:
            return None  # even running straight at the ball's path it cannot get there in time
        # accelerating: |c - ve u s|^2 - (R + a s^2/2)^2
        s = first_root([cc - R * R, -2 * ve * cu, ve * ve - R * a, 0.0, -0.25 * a * a], 0.0, min(ramp, end))
        if s is not None or end <= ramp:
            return s
        Rc = R - 0.5 * v * v / a  # coasting: reach radius R + v s - v^2/(2a)
        s0 = ramp
        f0 = cc - 2 * ve * cu * s0 + ve * ve * s0 * s0 - (Rc + v * s0) ** 2
        if f0 <= 0:
            return s0
        return first_root([cc - Rc * Rc, -2 * (ve * cu + Rc * v), ve * ve - v * v], s0, end)

    def intercept(self, t0, positions, velocities, source, target) -> Leg | None:
        ps, u, _ = _pass_geometry(self.game, source, target)
        ve, v, a = self.game.evader_speed, self.speed, self.accel
        tracks, aims, found = [], [], False
        for p, w in zip(positions, velocities):
            pieces, start, stop = self._brake(t0, p, w)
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
            t_acc = min(s, v / a)
            pieces.append(Piece(start, start + t_acc, stop, np.zeros(2), a * e))
            end_pos = stop + 0.5 * a * t_acc * t_acc * e
            if s > t_acc:
                pieces.append(Piece(start + t_acc, start + s, end_pos, v * e, np.zeros(2)))
                end_pos = end_pos + v * (s - t_acc) * e
            tracks.append(tuple(pieces) + (hold(start + s, end_pos),))
            aims.append(end_pos)
        if not found:
            return None
        return _leg(t0, tracks, np.array(aims), LegKind.INTERCEPT, None, None)

    def close_in_targets(self, anchor: int, positions) -> np.ndarray:
        from ..dynamic.model import walk_points

        return walk_points(self.game, anchor, np.asarray(positions, float))
