"""Evader policies: when to leave an anchor, and along which lane.

Each rest, the simulator hands the evader a `RestView`: the anchor, the time, when the pursuers
will capture if it stays, and `predict(time, target)`: what the pursuers will do for a pass
(the evader sees the pursuers and knows their deterministic strategy, the worst case for them).
The evader returns a `Departure` or None (it stays and is captured).

- `RandomEvader`: a uniformly random lane, at a uniformly random time before the capture.
- `GreedyEvader`: leaves at once, on the lane whose target is farthest from the nearest pursuer
  at its response positions (or, if every lane is intercepted, the latest interception).
- `AdversarialEvader`: a depth-limited search over plays (departure time x lane, `depth` passes
  deep). A play scores, best first: a proven escape (the game returns to a settled state already
  on the play: a deterministic cycle the evader can repeat forever), then surviving `depth`
  passes, then a later capture. Settled states are memoised.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidInputError
from .engine import Engine, Flight, RestPhase

__all__ = ["Departure", "RestView", "Evader", "RandomEvader", "GreedyEvader", "AdversarialEvader"]

_INF = math.inf
_ESCAPE, _SURVIVE, _CAPTURED = 2, 1, 0


@dataclass(frozen=True)
class Departure:
    """Leave the current anchor at `time` (time units, absolute) towards anchor `target`."""

    time: float
    target: int


@dataclass(frozen=True, eq=False)
class RestView:
    """What the evader sees while resting: the game, the pursuers, and their strategy."""

    engine: Engine
    phase: RestPhase
    rng: np.random.Generator

    @property
    def game(self):
        return self.engine.game

    @property
    def time(self) -> float:
        return self.phase.state.time

    @property
    def anchor(self) -> int:
        return self.phase.state.anchor

    @property
    def capture_time(self) -> float:
        """When the pursuers capture the ball if it stays (inf if never)."""
        return self.phase.capture_time

    @property
    def targets(self) -> tuple[int, ...]:
        return tuple(t for t in range(self.game.layout.n) if t != self.anchor)

    def positions_at(self, t: float) -> np.ndarray:
        """Pursuer positions `(m, 2)` at time `t` if the evader stays until then."""
        return self.phase.positions_at(t)

    def horizon(self) -> float:
        """Time until capture if the evader stays (the longest pass time if it is never captured)."""
        if math.isfinite(self.capture_time):
            return self.capture_time - self.time
        return max(self.game.pass_time(self.anchor, t) for t in self.targets)

    def departure_times(self, samples: int) -> np.ndarray:
        """`samples` evenly spaced departure times in `[time, capture_time)`, the first at once."""
        return self.time + self.horizon() * np.arange(samples) / samples

    def predict(self, time: float, target: int) -> Flight:
        """The pass to `target` leaving at `time`: capture, or the landing state."""
        return self.engine.flight(self.phase, time, target)


class Evader:
    """Base class: `choose(view) -> Departure | None`; `reset(rng)` before each game; `stats`."""

    def reset(self, rng: np.random.Generator) -> None:
        self.rng = rng

    @property
    def stats(self) -> dict:
        return {}

    def choose(self, view: RestView) -> Departure | None:  # pragma: no cover - interface
        raise NotImplementedError


class RandomEvader(Evader):
    """A random lane at a random time before the capture; `wait` scales the time (0: at once).
    With `seed=None` it draws from the simulator's generator (`simulate(seed=...)`)."""

    def __init__(self, seed=None, wait: float = 1.0):
        if not (isinstance(wait, (int, float)) and 0.0 <= wait <= 1.0):
            raise InvalidInputError(f"wait must be a number in [0, 1], got {wait!r}")
        self.seed, self.wait = seed, float(wait)

    def reset(self, rng):
        self.rng = rng if self.seed is None else np.random.default_rng(self.seed)

    def choose(self, view):
        target = int(self.rng.choice(view.targets))
        return Departure(view.time + self.wait * float(self.rng.uniform()) * view.horizon(), target)


class GreedyEvader(Evader):
    """Leave at once, towards the target farthest from the nearest pursuer's response position."""

    def choose(self, view):
        best, best_score = None, None
        p = view.game.layout.anchors
        for t in view.targets:
            flight = view.predict(view.time, t)
            if flight.captured:
                score = (_CAPTURED, flight.capture_time)
            else:
                gap = np.hypot(*(flight.leg.targets - p[t]).T).min()
                score = (_SURVIVE, float(gap))
            if best_score is None or score > best_score:
                best, best_score = t, score
        return Departure(view.time, best)


class AdversarialEvader(Evader):
    """Search `depth` passes ahead over `departure_samples` departure times per rest and every lane.

    `stats`: `plays searched` (complete plays evaluated, over every search), `searches`,
    `escape proven` (a cycle through settled states was found: the evader can repeat it forever),
    `best` (the last search's verdict: "escape", "survives depth" or "captured").
    """

    def __init__(self, depth: int = 3, departure_samples: int = 4):
        for name, value in (("depth", depth), ("departure_samples", departure_samples)):
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise InvalidInputError(f"{name} must be an integer >= 1, got {value!r}")
        self.depth, self.samples = depth, departure_samples
        self.reset(None)

    def reset(self, rng):
        self.rng = rng
        self._memo: dict = {}
        self._plays = self._searches = 0
        self._proven = False
        self._best = ""

    @property
    def stats(self) -> dict:
        return {"plays searched": self._plays, "searches": self._searches, "escape proven": self._proven,
                "best": self._best}

    def _search(self, engine: Engine, phase: RestPhase, depth: int, path: frozenset):
        """Best `(score, move)` from `phase`; score `(level, duration)`, move `(delay, target)` or None."""
        state = phase.state
        key = state.key()
        if key is not None:
            hit = self._memo.get((key, depth)) or self._memo.get((key, "escape"))
            if hit is not None:
                return hit
        view = RestView(engine, phase, self.rng)
        best = ((_CAPTURED, phase.capture_time - state.time), None)  # stay
        self._plays += 1
        inner = path | {key} if key is not None else path
        for time in view.departure_times(self.samples):
            for target in view.targets:
                flight = engine.flight(phase, float(time), target)
                if flight.captured:
                    score = (_CAPTURED, flight.capture_time - state.time)
                    self._plays += 1
                else:
                    land = flight.landing
                    lk = land.key()
                    elapsed = land.time - state.time
                    if lk is not None and (lk in inner or (lk, "escape") in self._memo):
                        score = (_ESCAPE, _INF)
                        self._plays += 1
                    elif depth == 1:
                        score = (_SURVIVE, elapsed)
                        self._plays += 1
                    else:
                        sub, _ = self._search(engine, engine.rest(land), depth - 1, inner)
                        score = (sub[0], elapsed + sub[1])
                if score > best[0]:
                    best = (score, (float(time) - state.time, target))
                if best[0][0] == _ESCAPE:
                    break
            if best[0][0] == _ESCAPE:
                break
        if key is not None:
            self._memo[(key, "escape") if best[0][0] == _ESCAPE else (key, depth)] = best
        return best

    def choose(self, view):
        self._searches += 1
        (level, _), move = self._search(view.engine, view.phase, self.depth, frozenset())
        self._best = {_ESCAPE: "escape", _SURVIVE: f"survives {self.depth} passes", _CAPTURED: "captured"}[level]
        self._proven = self._proven or level == _ESCAPE
        if move is None:
            return None
        return Departure(view.time + move[0], move[1])
