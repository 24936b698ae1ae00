"""The record of one simulated game: events, the verdict, and positions at any time."""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field
from enum import Enum
from functools import cached_property

import numpy as np

from ..game import Game

__all__ = ["EventKind", "Event", "Timeline"]


class EventKind(str, Enum):
    """Kinds of `Event`, in the vocabulary of the paper."""

    START = "start"            # the game begins (ball at rest)
    HUB = "hub"                # pursuers walk to the hub
    REPOSITION = "reposition"  # a node's reposition leg begins (ball at rest)
    CLOSE_IN = "close-in"      # a rank-0 node walks to the anchor
    DEPART = "depart"          # the evader passes source -> target
    RESPOND = "respond"        # pursuers walk to the response node
    INTERCEPT = "intercept"    # pursuers go for the earliest interception point
    CONTINUE = "continue"      # pursuers keep walking (to the hub)
    LOST = "lost"              # neither answered nor interceptable: back to the hub
    LAND = "land"              # the ball comes to rest at the target
    CAPTURE = "capture"        # a pursuer is within the capture radius of the ball
    END = "end"                # max_passes reached without capture


@dataclass(frozen=True)
class Event:
    """What happened at `time` (time units). `anchor` is where the ball rests or the pass starts,
    `target` the pass target; `node` a strategy node id; `pursuer` the capturing pursuer."""

    time: float
    kind: EventKind
    anchor: int | None = None
    target: int | None = None
    node: int | None = None
    pursuer: int | None = None

    def __str__(self) -> str:
        parts = [f"t={self.time:9.4f}", f"{self.kind.value:10}"]
        if self.anchor is not None:
            parts.append(f"anchor {self.anchor}" + (f" -> {self.target}" if self.target is not None else ""))
        if self.node is not None:
            parts.append(f"node {self.node}")
        if self.pursuer is not None:
            parts.append(f"pursuer {self.pursuer}")
        return "  ".join(parts)


@dataclass(frozen=True, eq=False)
class Timeline:
    """One game, sampled exactly: the ball and the pursuers on `[0, end_time]`.

    `captured` with `capture_time`, `capture_point` (the ball's position then) and
    `capture_pursuer`; `passes` the number of passes begun; `evader_stats` what the evader
    reported (for `AdversarialEvader`: plays searched, escape proven). `capture_time` is NaN and
    `capture_point` None when the evader was not captured within `max_passes`.
    """

    game: Game
    events: tuple
    captured: bool
    capture_time: float
    capture_point: np.ndarray | None
    capture_pursuer: int | None
    passes: int
    end_time: float
    evader_stats: dict = field(default_factory=dict)
    _balls: tuple = field(default=(), repr=False)   # (from time, Ball) in time order
    _legs: tuple = field(default=(), repr=False)    # (from time, Leg) in time order

    def state_at(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Ball position `(2,)` and pursuer positions `(m, 2)` at time `t` (clamped to the game)."""
        t = min(max(float(t), 0.0), self.end_time)
        i = max(bisect.bisect_right(self._ball_starts, t) - 1, 0)
        k = max(bisect.bisect_right(self._leg_starts, t) - 1, 0)
        return self._balls[i][1].at(t), self._legs[k][1].state(t)[0]

    @cached_property
    def _ball_starts(self) -> list:
        return [b[0] for b in self._balls]

    @cached_property
    def _leg_starts(self) -> list:
        return [g[0] for g in self._legs]

    def sample(self, times) -> tuple[np.ndarray, np.ndarray]:
        """`state_at` over `times (N,)`: ball `(N, 2)` and pursuers `(N, m, 2)`."""
        times = np.asarray(times, dtype=float).ravel()
        ball = np.empty((len(times), 2))
        pursuers = np.empty((len(times), self.game.pursuers, 2))
        for i, t in enumerate(times):
            ball[i], pursuers[i] = self.state_at(t)
        return ball, pursuers

    def event_times(self, kind: EventKind | None = None) -> np.ndarray:
        """Times of the events (of one `kind`)."""
        return np.array([e.time for e in self.events if kind is None or e.kind is kind])

    def summary(self) -> str:
        """One line: outcome, time, passes."""
        if self.captured:
            return (f"captured at t = {self.capture_time:.6g} by pursuer {self.capture_pursuer} after "
                    f"{self.passes} pass(es)")
        return f"not captured: {self.passes} pass(es) up to t = {self.end_time:.6g}"


class Recorder:
    """Collects the pieces of a `Timeline` while the game is played."""

    def __init__(self, game: Game):
        self.game = game
        self.events: list[Event] = []
        self.balls: list = []
        self.legs: list = []

    def event(self, *args, **kwargs):
        self.events.append(Event(*args, **kwargs))

    def ball(self, t: float, ball):
        self.balls.append((t, ball))

    def leg(self, t: float, leg):
        if self.legs and self.legs[-1][1] is leg:
            return
        self.legs.append((t, leg))

    def finish(self, captured: bool, time: float, pursuer, passes: int, stats: dict) -> Timeline:
        point = None
        if captured:
            i = max(bisect.bisect_right([b[0] for b in self.balls], time) - 1, 0)
            point = self.balls[i][1].at(time)
        return Timeline(self.game, tuple(self.events), captured, time if captured else math.nan, point,
                        pursuer, passes, time, dict(stats), tuple(self.balls), tuple(self.legs))
