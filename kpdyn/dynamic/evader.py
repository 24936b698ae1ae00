"""Evader verdicts against acceleration-bounded pursuers: ring certificates and the
position-velocity grid safe set.

The kinematic certificates stay valid in the dynamic game (bounded acceleration only weakens the
pursuers); this module adds two for one pursuer, which can certify evader wins above the
kinematic critical speed, where inertia alone saves the evader: the ring certificate
(`ring.py`, seconds) first, then the grid (`safeset.py`, minutes). `evader="auto"` tries them
when inertia matters at all (`a L_min / v_e^2 <= INERTIA_LIMIT`), `"grid"` always (m = 1).
"""

from __future__ import annotations

from ..errors import InvalidInputError
from ..game import Game
from ..validation import positive
from ..kinematic.evader_verdict import MEMORY_LIMIT
from .limits import Limits
from .ring import ring_search
from .ring_check import check_ring_certificate
from .safeset import dynamic_safe_set, estimate_dynamic_bytes
from .safeset_check import check_dynamic_safe_set

__all__ = ["INERTIA_LIMIT", "default_cells", "dynamic_cell_sides", "uses_dynamic_grid", "dynamic_grid_certificate",
           "check_dynamic_evader", "dynamic_evader_report"]

_CHECKERS = {"dynamic safe set": check_dynamic_safe_set, "dynamic ring": check_ring_certificate}


def dynamic_evader_report(game: Game, limits: Limits, certificate):
    """The independent checker's report on a position-velocity evader certificate (ring or grid)
    in `game` at `limits`."""
    return _CHECKERS[certificate.kind](game, limits, certificate)


def check_dynamic_evader(game: Game, limits: Limits, certificate) -> bool:
    """Whether a position-velocity evader certificate re-checks in `game` at `limits`;
    certificates of the kinematic game hold at every acceleration."""
    if getattr(certificate, "kind", "") not in _CHECKERS:
        return True
    return dynamic_evader_report(game, limits, certificate).ok

INERTIA_LIMIT = 20.0  # a L_min / v_e^2 above which the dynamic grid is not tried in "auto"


def default_cells(game: Game) -> tuple[float, float]:
    """Default cell sides: positions 3.5 % of the layout diameter, velocities 15 % of the smaller
    of the speed cap and the ball's speed (a velocity cell blurs the end of a pass by `hv T /
    sqrt 2`, so it must not grow with the cap)."""
    return 0.035 * game.layout.scale, 0.15 * min(game.pursuer_speed, game.evader_speed)


def dynamic_cell_sides(cells) -> tuple[float, float] | None:
    """`cells` as `(hx, hv)`, two positive numbers (distance, distance / time), or None (defaults)."""
    if cells is None:
        return None
    try:
        hx, hv = cells
    except (TypeError, ValueError):
        raise InvalidInputError(f"dynamic_cells must be two numbers (hx, hv), got {cells!r}") from None
    return positive("dynamic_cells hx", hx), positive("dynamic_cells hv", hv)


def uses_dynamic_grid(evader: str, game: Game, limits: Limits) -> bool:
    """Whether `evader` asks for the dynamic grid in this game."""
    if game.pursuers != 1 or limits.norm != "euclidean" or evader not in ("auto", "grid"):
        return False
    inertia = limits.max_acceleration * game.layout.shortest_lane / game.evader_speed ** 2
    return evader == "grid" or inertia <= INERTIA_LIMIT


def dynamic_grid_certificate(game: Game, limits: Limits, evader: str, *, cells=None,
                             memory_limit: float = MEMORY_LIMIT, progress=None):
    """`(certificate or None, message)`: a ring certificate if there is one, else the dynamic grid
    safe set on `cells = (hx, hv)` (default `default_cells`), each re-checked by its independent
    checker. `cells` are the grid's; the ring (about a second) is always tried first, by
    `ring.ring_search`: its defaults, then `FINE_SEARCH` (1-60 s, the longest near the boundary
    at a L / v_e^2 about 7). With
    `evader="auto"` a grid over `memory_limit` gives None; `progress(sweep, changed)` is called
    after each sweep of the grid."""
    if not uses_dynamic_grid(evader, game, limits):
        return None, ""
    ring_note = ""
    ring = ring_search(game, limits)
    if ring.success:
        report = check_ring_certificate(game, limits, ring.certificate)
        if report.ok:
            return ring.certificate, ring.message
        ring_note = f"ring certificate failed its independent check: {report.violations[0]}; "
    hx, hv = dynamic_cell_sides(cells) or default_cells(game)
    if evader == "auto" and estimate_dynamic_bytes(game, hx, hv) > memory_limit:
        return None, ring_note + "dynamic grid skipped: over the memory limit"
    try:
        result = dynamic_safe_set(game, limits, hx=hx, hv=hv, memory_limit=memory_limit, progress=progress)
    except InvalidInputError:
        if evader == "grid":
            raise
        return None, ring_note + "dynamic grid not applicable"
    if not result.success:
        return None, ring_note + "dynamic grid: " + result.message
    report = check_dynamic_safe_set(game, limits, result.certificate)
    if not report.ok:
        return None, ring_note + f"dynamic grid safe set failed its independent check: {report.violations[0]}"
    return result.certificate, result.message
