"""The dynamic critical speed over a ladder of accelerations, beside the kinematic one.

More acceleration can never turn a pursuer win into a loss. The certificates respect that too:
the inner regions and the reaches of `model` grow with the acceleration, so a strategy the dynamic
checker accepts at acceleration `a` is accepted at every `a' > a`, and by the kinematic checker.
The curve therefore carries each certified `high` upwards in acceleration. It does so only after
re-checking that strategy under the larger acceleration (and the kinematic game), so every
reported `high` is backed by a strategy checked for exactly its own setting. Evader lows go the
other way: a position-velocity certificate at acceleration `a` is re-checked at each smaller
acceleration and carried down, so `low(a)` never increases with `a` either.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import InvalidInputError
from ..kinematic.checker import check_strategy as kinematic_check
from ..kinematic.critical import SpeedBracket
from ..kinematic.critical import critical_speed as kinematic_critical_speed
from ..game import Game
from ..layout import Layout
from .checker import check_strategy
from .limits import Limits
from .evader import check_dynamic_evader
from .solve import critical_speed

__all__ = ["SpeedCurve", "critical_speed_curve"]


@dataclass(frozen=True, eq=False)
class SpeedCurve:
    """Brackets of `k*` per acceleration (ascending), and the kinematic bracket.

    `dimensionless[i] = accelerations[i] * L / v_e**2` with `L` the shortest lane. `high[i]` is
    the best certified high at `accelerations[i]`; `carried[i]` is True when that strategy was
    found at a lower acceleration and re-checked here.
    """

    accelerations: np.ndarray
    dimensionless: np.ndarray
    low: np.ndarray
    high: np.ndarray
    carried: np.ndarray
    brackets: tuple[SpeedBracket, ...]
    kinematic: SpeedBracket
    kinematic_high: float
    timings: dict = field(default_factory=dict)

    def __repr__(self) -> str:
        return (f"SpeedCurve({len(self.accelerations)} accelerations {self.accelerations.min():g}..."
                f"{self.accelerations.max():g}, kinematic [{self.kinematic.low:.4f}, {self.kinematic_high:.4f}])")

    def __str__(self) -> str:
        return self.table()

    def table(self) -> str:
        """An aligned text table of the curve."""
        rows = [f"{'a':>10} {'a L/ve^2':>10} {'low':>8} {'high':>8} {'carried':>8}"]
        for a, d, lo, hi, c in zip(self.accelerations, self.dimensionless, self.low, self.high, self.carried):
            rows.append(f"{a:10.4g} {d:10.4g} {lo:8.4f} {hi:8.4f} {'yes' if c else '':>8}")
        rows.append(f"{'kinematic':>10} {'inf':>10} {self.kinematic.low:8.4f} {self.kinematic_high:8.4f}")
        return "\n".join(rows)


def critical_speed_curve(layout: Layout, pursuers: int, accelerations, *, tol: float = 1e-3,
                         capture_radius: float = 0.02, evader_speed: float = 1.0, method: str = "general",
                         progress=None, evader: str = "auto", h: float | None = None,
                         evader_waits: bool = True) -> SpeedCurve:
    """Dynamic brackets of `k*` at each acceleration (distance / time^2) and the kinematic one.

    `evader` and `h` choose the evader certificates (see `kpdyn.kinematic.critical_speed`). The
    kinematic one is computed once, for the kinematic bracket, and reused at every acceleration;
    where `evader` allows it, each acceleration also tries the position-velocity certificates of
    one pursuer (`kpdyn.dynamic.critical_speed`), so `evader="angular"` or `"none"` skips them.

    `progress(a, bracket)` is called after each acceleration (`a = inf`: the kinematic game).
    """
    try:
        acc = np.sort(np.asarray(accelerations, dtype=float).ravel())
    except (TypeError, ValueError):
        raise InvalidInputError(f"accelerations must be numbers, got {accelerations!r}") from None
    if not len(acc) or not np.all(np.isfinite(acc)) or np.any(acc <= 0):
        raise InvalidInputError(f"accelerations must be a non-empty list of finite values > 0, got {accelerations!r}")
    start = time.perf_counter()
    options = dict(tol=tol, capture_radius=capture_radius, evader_speed=evader_speed, method=method,
                   evader_waits=evader_waits)
    kin = kinematic_critical_speed(layout, pursuers, evader=evader, h=h, **options)
    if progress is not None:
        progress(math.inf, kin)
    brackets = []
    for a in acc:
        b = critical_speed(layout, pursuers, Limits(float(a)), known_low=(kin.low, kin.low_certificate),
                           evader=evader, **options)
        brackets.append(b)
        if progress is not None:
            progress(float(a), b)
    high = np.array([b.high for b in brackets])
    carried = np.zeros(len(acc), dtype=bool)
    best = None  # (high, solution) of the lowest certified high so far
    for i, (a, b) in enumerate(zip(acc, brackets)):
        if best is not None and best[0] < high[i]:
            sol = best[1]  # its caps hold the pursuers to the speed and acceleration it was found at
            if check_strategy(sol.game, Limits(float(a)), sol.strategy).ok:
                high[i], carried[i] = best[0], True
        if b.high_solution is not None and (best is None or b.high < best[0]):
            best = (b.high, b.high_solution)
    kin_high = kin.high
    if best is not None and best[0] < kin_high and kinematic_check(best[1].game, best[1].strategy).ok:
        kin_high = best[0]
    low = np.array([b.low for b in brackets])
    # an evader certificate at acceleration a holds at every a' < a: carry lows downwards, after
    # re-checking a position-velocity certificate at the smaller acceleration
    for i in range(len(acc) - 2, -1, -1):
        if low[i + 1] > low[i]:
            cert = brackets[i + 1].low_certificate
            game = Game(layout, pursuers, low[i + 1] * evader_speed, evader_speed, capture_radius, evader_waits)
            if check_dynamic_evader(game, Limits(float(acc[i])), cert):
                low[i] = low[i + 1]
                brackets[i] = replace(brackets[i], low=low[i], low_certificate=cert)
    dimensionless = acc * layout.shortest_lane / evader_speed ** 2
    return SpeedCurve(acc, dimensionless, low, high, carried, tuple(brackets),
                      kin, kin_high, {"total": time.perf_counter() - start})
