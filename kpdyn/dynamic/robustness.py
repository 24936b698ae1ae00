"""How much execution error a certified dynamic strategy tolerates (`achieved_tolerances`).

The certified margins of a strategy can be tiny (about 1e-9 of the diameter where the synthesis
stops), which no robot can hold. This measures, with the independent checker, the largest position
error (with no reaction delay) and the largest reaction delay (with no position error) that the
strategy still survives; `kpdyn.dynamic.solve(..., position_error=, reaction_delay=)` asks for them
up front instead.
"""

from __future__ import annotations

from dataclasses import replace

from ..errors import InvalidInputError
from ..game import Game
from ..kinematic.strategy import Strategy, Tolerances
from .checker import check_strategy
from .limits import Limits

__all__ = ["achieved_tolerances"]


def _largest(ok, high: float, rel: float) -> float:
    """Largest `x in [0, high]` with `ok(x)` by bisection to `rel * high` (`ok(0)` is known true)."""
    lo, hi = 0.0, high
    if ok(hi):
        return hi
    while hi - lo > rel * high:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return lo


def achieved_tolerances(game: Game, limits: Limits, strategy: Strategy, *, rel: float = 1e-3) -> Tolerances:
    """The position error (distance) and reaction delay (time) `strategy` tolerates, each alone.

    Each is bisected to `rel` of its search range: the position error up to `r/2` (a close-in
    cannot tolerate more), the reaction delay up to the shortest pass time. Every value returned
    passed `kpdyn.dynamic.check_strategy`. Raises `InvalidInputError` if the strategy fails its
    check without errors.
    """
    if not isinstance(strategy, Strategy):
        raise InvalidInputError(f"strategy must be a kpdyn Strategy, got {type(strategy).__name__}")

    def ok(tolerates):
        return check_strategy(game, limits, replace(strategy, tolerates=tolerates)).ok

    if not ok(Tolerances()):
        raise InvalidInputError("the strategy fails kpdyn.dynamic.check_strategy without any execution error")
    r, t_min = game.capture_radius, game.layout.shortest_lane / game.evader_speed
    # searched just below r / 2: the checker needs r > 2 * position_error, an open bound
    eps = _largest(lambda e: ok(Tolerances(e, 0.0)), 0.5 * r * (1 - 1e-9), rel) if r > 0 else 0.0
    delay = _largest(lambda d: ok(Tolerances(0.0, d)), t_min, rel)
    return Tolerances(eps, delay)
