"""`simulate`: play a pursuer strategy against an evader policy, event by event."""

from __future__ import annotations

import math

import numpy as np

from ..errors import InvalidInputError
from ..game import Game
from ..dynamic.limits import Limits, require_motion
from ..kinematic.strategy import Strategy
from ..validation import require_game, require_limits
from .engine import Action, Engine, RestPhase
from .evaders import Evader, RestView
from .motion import Ball, LegKind
from .movers import DynamicMover, KinematicMover
from .timeline import EventKind, Recorder, Timeline

__all__ = ["simulate"]

_ACTION_EVENT = {Action.INTERCEPT: EventKind.INTERCEPT, Action.RESPOND: EventKind.RESPOND,
                 Action.CONTINUE: EventKind.CONTINUE, Action.LOST: EventKind.LOST}
_LEG_EVENT = {LegKind.REPOSITION: EventKind.REPOSITION, LegKind.CLOSE_IN: EventKind.CLOSE_IN,
              LegKind.HUB: EventKind.HUB}


def _check(game, strategy, evader, start_anchor, start_positions, limits, max_passes, tol):
    require_game(game)
    if not isinstance(strategy, Strategy):
        raise InvalidInputError(f"strategy must be a kpdyn Strategy, got {type(strategy).__name__}")
    if not isinstance(evader, Evader):
        raise InvalidInputError(f"evader must be a kpdyn.simulate evader (RandomEvader, GreedyEvader, "
                                f"AdversarialEvader), got {type(evader).__name__}")
    m = game.pursuers
    bad = [i for i, nd in enumerate(strategy.nodes) if np.shape(nd.positions) != (m, 2)]
    if bad:
        raise InvalidInputError(f"strategy node {bad[0]} has positions of shape {np.shape(strategy.nodes[bad[0]].positions)}, "
                                f"the game has {m} pursuer(s)")
    n = game.layout.n
    if isinstance(start_anchor, bool) or not isinstance(start_anchor, (int, np.integer)) or not 0 <= start_anchor < n:
        raise InvalidInputError(f"start_anchor must be an anchor index in [0, {n}), got {start_anchor!r}")
    if start_positions is not None:
        x = np.asarray(start_positions, dtype=float)
        if x.shape != (m, 2) or not np.isfinite(x).all():
            raise InvalidInputError(f"start_positions must be a finite ({m}, 2) array, got shape {x.shape}")
    if require_limits(limits, optional=True) is not None:
        require_motion(limits, jerk=True, box=False, what="the simulator")
    if isinstance(max_passes, bool) or not isinstance(max_passes, (int, np.integer)) or max_passes < 0:
        raise InvalidInputError(f"max_passes must be an integer >= 0, got {max_passes!r}")
    if not (isinstance(tol, (int, float)) and math.isfinite(tol) and tol > 0):
        raise InvalidInputError(f"tol must be a finite number > 0, got {tol!r}")


def _jerk(strategy: Strategy, limits: Limits) -> float | None:
    """The jerk the pursuers play with: no more than the limits allow, nor than the strategy's cap."""
    bounds = [j for j in (strategy.caps.jerk, limits.max_jerk) if j is not None]
    return min(bounds) if bounds else None


def _record_rest(rec: Recorder, phase: RestPhase, until: float):
    s, t = phase.state.anchor, phase.state.time
    for leg in phase.legs:
        start = max(leg.t0, t)
        if start > until:
            break
        rec.leg(start, leg)
        if leg.t0 >= t and leg.kind in _LEG_EVENT:
            rec.event(leg.t0, _LEG_EVENT[leg.kind], anchor=s, node=leg.node)


def simulate(game: Game, strategy: Strategy, evader: Evader, *, start_anchor: int, start_positions=None,
             limits=None, max_passes: int = 100, seed=None, tol: float = 1e-10) -> Timeline:
    """Play `strategy` (pursuers) against `evader` in `game`, from the ball resting at `start_anchor`.

    The pursuers start at `start_positions` `(m, 2)` (default: the strategy's hub); if that is not
    a node at `start_anchor` they walk to the hub first. With `limits` (a `kpdyn.dynamic.Limits`)
    they are acceleration-bounded, and jerk-limited if `limits.max_jerk` or the strategy's caps say so
    (Ruckig's time-optimal moves along straight lines, braking before a response). The game
    ends at the first capture, or after `max_passes` passes. `seed` seeds the generator handed
    to the evader. Capture means a pursuer within `r + tol * diameter` of the ball (first contact
    solved exactly on each polynomial piece of the motion); interceptions aim at
    `r + tol * diameter / 2`. The strategy may be played in a game slower than the one it was
    certified for: the pursuers then arrive late and some lanes are not held (see `engine`). The
    pursuers keep to `strategy.caps`: no faster (or, dynamic, no harder) than it says, repositions
    and close-ins at its creep speed.
    """
    _check(game, strategy, evader, start_anchor, start_positions, limits, max_passes, tol)
    slack = tol * game.layout.scale
    aim = game.capture_radius + 0.5 * slack
    # the pursuers hold themselves to the strategy's caps (docs/model.md section 3)
    v, a, creep = strategy.caps.resolve(game.pursuer_speed, None if limits is None else limits.max_acceleration)
    play = game.with_speed(v)
    mover = KinematicMover(play, aim) if limits is None else DynamicMover(play, Limits(a, _jerk(strategy, limits)),
                                                                          aim, creep)
    engine = Engine(game, strategy, mover, game.capture_radius + slack)
    rng = np.random.default_rng(seed)
    evader.reset(rng)
    rec = Recorder(game)
    p = game.layout.anchors
    state = engine.start(int(start_anchor), start_positions)
    rec.event(0.0, EventKind.START, anchor=state.anchor, node=state.leg.node)
    passes = 0
    while True:
        s = state.anchor
        phase = engine.rest(state)
        rec.ball(state.time, Ball(state.time, p[s], np.zeros(2), math.inf))
        if passes >= max_passes:
            _record_rest(rec, phase, state.time)
            rec.event(state.time, EventKind.END, anchor=s)
            return rec.finish(False, state.time, None, passes, evader.stats)
        departure = evader.choose(RestView(engine, phase, rng))
        if departure is None or departure.time >= phase.capture_time:
            end = phase.capture_time
            if not math.isfinite(end):  # nobody ever comes, and the evader stays: stop here
                _record_rest(rec, phase, state.time)
                rec.event(state.time, EventKind.END, anchor=s)
                return rec.finish(False, state.time, None, passes, evader.stats)
            _record_rest(rec, phase, end)
            rec.event(end, EventKind.CAPTURE, anchor=s, pursuer=phase.capture_pursuer)
            return rec.finish(True, end, phase.capture_pursuer, passes, evader.stats)
        t, target = float(departure.time), departure.target
        if not (math.isfinite(t) and t >= state.time) or not (isinstance(target, (int, np.integer))
                                                            and 0 <= target < game.layout.n and target != s):
            raise InvalidInputError(f"{type(evader).__name__} chose an invalid departure at anchor {s}, "
                                    f"time {state.time:.6g}: {departure!r}")
        _record_rest(rec, phase, t)
        flight = engine.flight(phase, t, int(target))
        passes += 1
        rec.event(t, EventKind.DEPART, anchor=s, target=int(target))
        rec.event(t, _ACTION_EVENT[flight.action], anchor=s, target=int(target), node=flight.node)
        T = game.pass_time(s, target)
        rec.ball(t, Ball(t, p[s], (p[target] - p[s]) / T, t + T))
        rec.leg(t, flight.leg)
        if flight.captured:
            rec.event(flight.capture_time, EventKind.CAPTURE, anchor=s, target=int(target),
                      pursuer=flight.capture_pursuer)
            return rec.finish(True, flight.capture_time, flight.capture_pursuer, passes, evader.stats)
        rec.event(t + T, EventKind.LAND, anchor=int(target), node=flight.leg.goal if flight.leg.goal is not None
                  and flight.leg.goal >= 0 else None)
        state = flight.landing
