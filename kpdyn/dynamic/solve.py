"""Dynamic verdicts: `solve` and `critical_speed` for acceleration-bounded pursuers.

The pipeline is the kinematic one (`kpdyn.kinematic.solve.solve_with`) with the sound motion model
of `model.DynamicModel`, formations built in the inner regions of `interception.inner_lanes`, and
the independent `checker.check_strategy` as the certificate. The evader certificate of the
kinematic game stays valid: bounded acceleration only weakens the pursuers.
"""

from __future__ import annotations

from ..errors import InvalidInputError
from ..game import Game
from ..kinematic.critical import SpeedBracket
from ..kinematic.critical import critical_speed as _kinematic_critical_speed
from ..kinematic.evader import evader_certificate
from ..kinematic.solve import Solution, solve_with
from ..layout import Layout
from .checker import check_strategy
from .interception import inner_lanes
from .limits import Limits
from .model import DynamicModel

__all__ = ["solve", "critical_speed"]


def _limits(limits) -> Limits:
    if not isinstance(limits, Limits):
        raise InvalidInputError(f"limits must be a kpdyn.dynamic.Limits, got {type(limits).__name__}")
    if limits.max_jerk is not None:
        raise InvalidInputError(f"the dynamic solver models double integrators: limits.max_jerk must be None, "
                                f"got {limits.max_jerk!r} (jerk bounds apply to plan_transition and verify)")
    if limits.norm != "euclidean":
        raise InvalidInputError(f"the dynamic solver uses the Euclidean norm, got limits.norm={limits.norm!r}")
    return limits


def solve(game: Game, limits: Limits, *, method: str = "general", tol: float = 1e-9, max_rounds: int = 16) -> Solution:
    """Decide `game` for pursuers bounded by `limits` (see `kpdyn.kinematic.solve` for the options).

    Needs `game.capture_radius > 0` to certify a pursuer win (see `model`); with `r = 0` the
    answer is the evader certificate or undecided.
    """
    if not isinstance(game, Game):
        raise InvalidInputError(f"game must be a kpdyn.Game, got {type(game).__name__}")
    limits = _limits(limits)
    if game.capture_radius <= 0 and evader_certificate(game) is None:
        return Solution(game, "undecided", method, None, None, None,
                        "capture radius 0: a pursuer that has to brake cannot reach the apex of a lane's region "
                        "in time, so no close-in can be certified; give capture_radius > 0", limits=limits)
    model = DynamicModel(game, limits)
    lanes = inner_lanes(game, limits, delay=model.delay)
    return solve_with(game, method=method, tol=tol, max_rounds=max_rounds, lanes=lanes, model=model,
                      checker=lambda g, strategy: check_strategy(g, limits, strategy), limits=limits)


def critical_speed(layout: Layout, pursuers: int, limits: Limits, **options) -> SpeedBracket:
    """Bracket the critical speed ratio with pursuers bounded by `limits`.

    Options as `kpdyn.kinematic.critical_speed` (`tol`, `capture_radius`, `method`, `progress`...).
    The acceleration bound is in distance / time^2, the same units as the layout and speeds.
    """
    limits = _limits(limits)

    def solver(game, **opts):
        return solve(game, limits, **opts)

    return _kinematic_critical_speed(layout, pursuers, solver=solver, **options)
