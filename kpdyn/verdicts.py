"""The top-level verdicts: the kinematic game, or the dynamic one when `limits` is given."""

from __future__ import annotations

from .game import Game
from .layout import Layout

__all__ = ["solve", "critical_speed"]


def solve(game: Game, *, limits=None, **options):
    """Certified verdict for `game`; with `limits` (a `kpdyn.dynamic.Limits`) for
    acceleration-bounded pursuers. Options: `method`, `tol`, `max_rounds`."""
    if limits is None:
        from .kinematic.solve import solve as kinematic

        return kinematic(game, **options)
    from .dynamic.solve import solve as dynamic

    return dynamic(game, limits, **options)


def critical_speed(layout: Layout, pursuers: int, *, limits=None, **options):
    """Certified bracket of the critical speed ratio; with `limits` for the dynamic game.
    Options: `tol`, `capture_radius`, `evader_speed`, `method`, `progress`, `k_max`, `scan`."""
    if limits is None:
        from .kinematic.critical import critical_speed as kinematic

        return kinematic(layout, pursuers, **options)
    from .dynamic.solve import critical_speed as dynamic

    return dynamic(layout, pursuers, limits, **options)
