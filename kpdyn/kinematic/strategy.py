"""A pursuer strategy as plain data: ranked nodes with fixed pursuer labels (docs/model.md section 2)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidInputError
from ..numerics import ROUND_OFF

__all__ = ["Caps", "Tolerances", "Responses", "StrategyNode", "Strategy", "export_strategy"]


class Responses(Mapping):
    """A read-only `{target anchor: node id}` mapping that pickles and deep-copies.

    (`types.MappingProxyType` is read-only too, but cannot be pickled.)
    """

    __slots__ = ("_items",)

    def __init__(self, items=()):
        try:
            items = {int(t): int(z) for t, z in dict(items).items()}
        except (TypeError, ValueError):
            raise InvalidInputError(f"responses must map target anchors to node ids, got {items!r}") from None
        object.__setattr__(self, "_items", items)

    def __getitem__(self, target):
        return self._items[target]

    def __iter__(self):
        return iter(self._items)

    def __len__(self):
        return len(self._items)

    def __setattr__(self, name, value):
        raise AttributeError("Responses is read-only")

    def __reduce__(self):
        return Responses, (self._items,)

    def __hash__(self):
        return hash(frozenset(self._items.items()))

    def __repr__(self):
        return f"Responses({self._items!r})"


def _frozen_array(name: str, value) -> np.ndarray:
    try:
        a = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be an array of numbers, got {value!r}") from None
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class StrategyNode:
    """Evader resting at `anchor`, pursuer `j` at `positions[j]` (distance units).

    `rank` 0 closes in; otherwise the pursuers walk straight to node `reposition` while the evader
    rests, and a pass to anchor `t` is answered by walking straight to node `responses[t]`.
    """

    anchor: int
    positions: np.ndarray
    rank: int
    reposition: int | None
    responses: Responses

    def __post_init__(self):
        # read-only positions and responses; any mapping (dict, MappingProxyType) is accepted
        object.__setattr__(self, "positions", _frozen_array("positions", self.positions))
        if not isinstance(self.responses, Responses):
            object.__setattr__(self, "responses", Responses(self.responses))

    def __reduce__(self):  # rebuild through the constructor, so the copy is read-only again
        return StrategyNode, (self.anchor, self.positions, self.rank, self.reposition, self.responses)


def _cap(name: str, value) -> float | None:
    if value is None:
        return None
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InvalidInputError(f"caps.{name} must be a number > 0 or None, got {value!r}") from None
    if not (np.isfinite(x) and x > 0) or isinstance(value, bool):
        raise InvalidInputError(f"caps.{name} must be a finite number > 0 or None, got {value!r}")
    return x


@dataclass(frozen=True)
class Caps:
    """Bounds the pursuers hold themselves to while they play a strategy (docs/model.md section 3).

    - `speed`: top speed of every move (distance / time); None: the game's `pursuer_speed`.
    - `acceleration`: top acceleration (distance / time^2) of a dynamic strategy; None: the
      limits' `max_acceleration`.
    - `creep`: top speed of repositions and close-in walks (distance / time), the moves made
      while the ball rests; None: `speed`. Creeping keeps braking short, so the lanes held during
      a move are nearly those held at rest; responses to a pass still go at `speed`.
    - `jerk`: top jerk (distance / time^3) of a jerk-limited strategy; None: the strategy may use
      any jerk (a double-integrator strategy), so it needs limits without a jerk bound.

    A strategy certified with caps wins in every game whose pursuers are at least as fast and
    at least as agile: the checkers verify it at the caps, after checking that the game allows them.
    """

    speed: float | None = None
    acceleration: float | None = None
    creep: float | None = None
    jerk: float | None = None

    def __post_init__(self):
        for name in ("speed", "acceleration", "creep", "jerk"):
            object.__setattr__(self, name, _cap(name, getattr(self, name)))

    def violation(self, speed: float, acceleration: float | None = None, jerk: float | None = None) -> str | None:
        """Why a game with `speed` (and `acceleration`, `jerk`: dynamic, None unbounded) cannot
        play these caps, or None."""
        if self.speed is not None and self.speed > speed * (1 + ROUND_OFF):
            return f"the strategy moves at {self.speed:.9g}, faster than the pursuer speed {speed:.9g}"
        if self.acceleration is not None and acceleration is not None and \
                self.acceleration > acceleration * (1 + ROUND_OFF):
            return (f"the strategy accelerates at {self.acceleration:.9g}, more than the max acceleration "
                    f"{acceleration:.9g}")
        if jerk is not None and (self.jerk is None or self.jerk > jerk * (1 + ROUND_OFF)):
            return (f"the strategy needs jerk {'without bound' if self.jerk is None else f'{self.jerk:.9g}'}, "
                    f"more than the max jerk {jerk:.9g}")
        if self.creep is not None and self.creep > (self.speed or speed) * (1 + ROUND_OFF):
            return f"the strategy creeps at {self.creep:.9g}, faster than its top speed {self.speed or speed:.9g}"
        return None

    def resolve(self, speed: float, acceleration: float | None = None) -> tuple[float, float | None, float]:
        """`(speed, acceleration, creep)` the pursuers actually use in a game allowing `speed`, `acceleration`."""
        v = min(speed, self.speed) if self.speed is not None else speed
        a = acceleration if self.acceleration is None or acceleration is None else min(acceleration, self.acceleration)
        return v, a, min(v, self.creep) if self.creep is not None else v


@dataclass(frozen=True)
class Tolerances:
    """Execution errors a dynamic strategy is certified against (docs/model.md section 5).

    - `position_error` (distance): every pursuer may be up to this far from where the strategy
      puts it, at every instant; every blocking margin then exceeds it, every response has that
      much distance to spare, and it must stay below `r/2` (the close-in ends `r/2` from the anchor).
    - `reaction_delay` (time): a pursuer starts its answer to a pass only this long after the pass
      starts (until then it carries on with its move).
    """

    position_error: float = 0.0
    reaction_delay: float = 0.0

    def __post_init__(self):
        for name in ("position_error", "reaction_delay"):
            value = getattr(self, name)
            try:
                x = float(value)
            except (TypeError, ValueError):
                raise InvalidInputError(f"{name} must be a number >= 0, got {value!r}") from None
            if isinstance(value, bool) or not (np.isfinite(x) and x >= 0):
                raise InvalidInputError(f"{name} must be a finite number >= 0, got {value!r}")
            object.__setattr__(self, name, x)

    @property
    def any(self) -> bool:
        """True when some tolerance is positive."""
        return self.position_error > 0 or self.reaction_delay > 0


@dataclass(frozen=True, eq=False)
class Strategy:
    """A finite ranked strategy; `hub` `(m, 2)` is a node configuration at every anchor, or None;
    `caps` what the pursuers limit themselves to while playing it; `tolerates` the execution errors
    it is certified against (dynamic strategies)."""

    nodes: tuple[StrategyNode, ...]
    hub: np.ndarray | None
    caps: Caps = Caps()
    tolerates: Tolerances = Tolerances()

    def __post_init__(self):
        object.__setattr__(self, "nodes", tuple(self.nodes))
        if self.hub is not None:
            object.__setattr__(self, "hub", _frozen_array("hub", self.hub))
        if not isinstance(self.caps, Caps):
            raise InvalidInputError(f"caps must be a kpdyn Caps, got {type(self.caps).__name__}")
        if not isinstance(self.tolerates, Tolerances):
            raise InvalidInputError(f"tolerates must be a kpdyn Tolerances, got {type(self.tolerates).__name__}")

    def __reduce__(self):
        return Strategy, (self.nodes, self.hub, self.caps, self.tolerates)

    @property
    def anchors_covered(self) -> tuple[int, ...]:
        """Anchors at which the strategy has at least one node."""
        return tuple(sorted({node.anchor for node in self.nodes}))


def export_strategy(synthesis, roots, hub=None, caps: Caps = Caps(), tolerates: Tolerances = Tolerances()) -> Strategy:
    """Relabel the part of a synthesis reachable from `roots` into fixed-label nodes.

    `roots` are `(node id, labels)`: exported pursuer `j` is the node's pursuer `labels[j]`;
    every edge's permutation is applied so that pursuer `j` keeps its label along edges.
    """
    nodes = synthesis.nodes
    index: dict[tuple, int] = {}
    order: list[tuple[int, tuple]] = []

    def visit(i: int, labels: tuple) -> int:
        key = (i, labels)
        if key not in index:
            index[key] = len(order)
            order.append(key)
        return index[key]

    for r, labels in roots:
        visit(r, tuple(int(v) for v in labels))
    out, done = [], 0
    while done < len(order):
        i, labels = order[done]
        node = nodes[i]
        lab = np.array(labels)
        rep = None
        if node.reposition is not None:
            j, perm = node.reposition
            rep = visit(j, tuple(int(v) for v in perm[lab]))
        responses = {t: visit(j, tuple(int(v) for v in perm[lab])) for t, (j, perm) in node.responses.items()}
        out.append(StrategyNode(node.anchor, node.positions[lab], node.rank, rep, Responses(responses)))
        done += 1
    return Strategy(tuple(out), hub, caps, tolerates)
