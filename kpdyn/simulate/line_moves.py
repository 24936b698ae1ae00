"""Straight-line moves of acceleration-bounded pursuers, as exact polynomial pieces from Ruckig.

Every move the dynamic simulator makes lies on one line: a time-optimal rest-to-rest move, a
stop along the current velocity, or a ramp to full speed towards an interception point. Each is
a one-degree-of-freedom Ruckig problem along the line (exact for the Euclidean norm, see
`kpdyn.dynamic.moves`), with the jerk bound if there is one. Ruckig's profile is a list of
phases of constant jerk (constant acceleration without a jerk bound); `phases` reads them off
exactly, so the simulator never samples a trajectory. Units: distance, time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import KpdynError
from .motion import Piece

__all__ = ["Phase", "rest_to_rest", "velocity_change", "position_at", "pieces_on_line"]

_INF = math.inf


@dataclass(frozen=True)
class Phase:
    """One phase along the line: from `p, v, a` (distance, /time, /time^2), jerk `j`, for `duration`."""

    duration: float
    p: float
    v: float
    a: float
    j: float

    def at(self, s: float) -> tuple[float, float, float]:
        """Position, velocity and acceleration `s` (time) into the phase."""
        return (self.p + s * (self.v + s * (0.5 * self.a + s * self.j / 6.0)),
                self.v + s * (self.a + 0.5 * s * self.j), self.a + s * self.j)


def _solve(p0: float, v0: float, a0: float, v_max: float, a_max: float, jerk: float | None,
           target: float | None, velocity: float | None) -> list[Phase]:
    from ruckig import ControlInterface, InputParameter, Result, Ruckig, Trajectory

    inp, tr = InputParameter(1), Trajectory(1)
    inp.current_position, inp.current_velocity, inp.current_acceleration = [p0], [v0], [a0]
    inp.max_velocity, inp.max_acceleration = [v_max], [a_max]
    inp.max_jerk = [_INF if jerk is None else jerk]
    if velocity is None:
        inp.target_position, inp.target_velocity = [target], [0.0]
    else:
        inp.control_interface = ControlInterface.Velocity
        inp.target_velocity = [velocity]
    inp.target_acceleration = [0.0]
    try:
        result = Ruckig(1).calculate(inp, tr)
    except RuntimeError as exc:
        raise KpdynError(f"ruckig failed on a line move from ({p0:g}, {v0:g}, {a0:g}): {exc}") from None
    if result not in (Result.Working, Result.Finished):
        raise KpdynError(f"ruckig failed on a line move from ({p0:g}, {v0:g}, {a0:g}): {result}")
    prof = tr.profiles[0][0]
    out = []
    brake = prof.brake
    if brake.duration > 0:  # a start outside the limits: Ruckig brakes into them first
        out += [Phase(float(t), float(p), float(v), float(a), float(j))
                for t, p, v, a, j in zip(brake.t, brake.p, brake.v, brake.a, brake.j) if t > 0]
    out += [Phase(float(t), float(p), float(v), float(a), float(j))
            for t, p, v, a, j in zip(prof.t, prof.p, prof.v, prof.a, prof.j) if t > 0]
    _check_continuous(out, float(tr.duration), tr)
    return out


def _check_continuous(phases: list[Phase], duration: float, tr) -> None:
    """Each phase ends where the next begins, and the last where Ruckig ends (to rounding)."""
    total = sum(ph.duration for ph in phases)
    if abs(total - duration) > 1e-9 * max(1.0, duration):
        raise KpdynError(f"ruckig's phases last {total!r}, its trajectory {duration!r}")
    end = tr.at_time(duration)
    want = [(nxt.p, nxt.v) for nxt in phases[1:]] + [(float(end[0][0]), float(end[1][0]))]
    for ph, (p, v) in zip(phases, want):
        q, w, _ = ph.at(ph.duration)
        if abs(q - p) > 1e-9 * max(1.0, abs(p)) or abs(w - v) > 1e-9 * max(1.0, abs(v)):
            raise KpdynError(f"a ruckig phase ends at ({q!r}, {w!r}), not at ({p!r}, {v!r})")


def rest_to_rest(distance: float, v_max: float, a_max: float, jerk: float | None) -> list[Phase]:
    """The time-optimal move from rest at 0 to rest at `distance` (>= 0)."""
    if distance <= 0.0:
        return []
    return _solve(0.0, 0.0, 0.0, v_max, a_max, jerk, float(distance), None)


def velocity_change(v0: float, a0: float, v1: float, v_max: float, a_max: float,
                    jerk: float | None) -> list[Phase]:
    """The time-optimal change from velocity `v0` and acceleration `a0` to `v1` at zero acceleration."""
    if v0 == v1 and a0 == 0.0:
        return []
    return _solve(0.0, float(v0), float(a0), v_max, a_max, jerk, None, float(v1))


def position_at(phases: list[Phase], s: float) -> tuple[float, float]:
    """Position and velocity `s` (time) after the start; past the end, coasting at the last velocity."""
    t = 0.0
    for ph in phases:
        if s <= t + ph.duration:
            q, w, _ = ph.at(s - t)
            return q, w
        t += ph.duration
    if not phases:
        return 0.0, 0.0
    q, w, _ = phases[-1].at(phases[-1].duration)
    return q + w * (s - t), w


def pieces_on_line(phases: list[Phase], t0: float, origin, direction, until: float = _INF):
    """`simulate.motion.Piece`s of `phases` laid on the line `origin + x direction`, from time
    `t0`, cut at `t0 + until`. Returns `(pieces, end time, end position, end velocity)`."""
    e = np.asarray(direction, float)
    o = np.asarray(origin, float)
    pieces, t = [], t0
    for ph in phases:
        dt = min(ph.duration, t0 + until - t)
        if dt <= 0:
            break
        pieces.append(Piece(t, t + dt, o + ph.p * e, ph.v * e, ph.a * e, ph.j * e))
        t += dt
    if not pieces:
        return pieces, t0, o.copy(), np.zeros(2)
    last = pieces[-1]
    p, w = last.at(last.t1)
    return pieces, t, p, w
