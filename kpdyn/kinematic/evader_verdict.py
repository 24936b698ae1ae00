"""The evader side of a verdict: the angular certificate, the grid safe set, or both.

`evader` selects the certificates tried: `"angular"`, `"grid"` (the grid alone), `"none"`, or
`"auto"`: the angular one, then the grid where it can add something at a modest cost (see
`uses_grid`). Every certificate returned re-checks against the game it reports: the grid one by
`check_safe_set`.
"""

from __future__ import annotations

import time

from ..errors import InvalidInputError
from ..game import Game
from ..layout import Layout
from ..outcome import Outcome
from .evader import evader_certificate, evader_speed_bound
from .safeset import estimate_bytes, safe_set
from .safeset_check import check_safe_set

__all__ = ["EVADER_METHODS", "SPEED_CEILING", "check_evader_method", "uses_grid", "evader_low", "default_grid_h",
           "angular_certificate", "grid_certificate", "grid_speed_bound"]

EVADER_METHODS = ("auto", "angular", "grid", "none")
_RELATIVE_H = {1: 0.0025, 2: 0.018}  # cell side / layout diameter: ~1 s (m = 1), ~10-60 s (m = 2)
MEMORY_LIMIT = 4 * 2**30
# k* <= 1 for every layout and m >= 1: a pursuer faster than the ball heads for each pass's target
# and gains (k - 1) L_min per pass, so no evader certificate exists above this ratio
SPEED_CEILING = 1.0


def check_evader_method(evader) -> str:
    if evader not in EVADER_METHODS:
        raise InvalidInputError(f"evader must be one of {EVADER_METHODS}, got {evader!r}")
    return evader


def uses_grid(evader: str, pursuers: int, capture_radius: float, *, bracket: bool = False) -> bool:
    """Whether `evader` asks for the grid certificate in a game with these numbers: `"grid"`
    always; `"auto"` for one pursuer (about a second), and for a bracket (`bracket=True`, one
    bisection) also for two pursuers with `r > 0`, where the angular argument is void."""
    if evader == "grid":
        return True
    return evader == "auto" and (pursuers == 1 or (bracket and pursuers == 2 and capture_radius > 0))


def default_grid_h(layout: Layout, pursuers: int) -> float:
    """Default cell side (distance units): 0.25 % of the diameter for one pursuer, 1.8 % for two."""
    return _RELATIVE_H.get(pursuers, _RELATIVE_H[2]) * layout.scale


def angular_certificate(game: Game, evader: str):
    """The angular certificate if `evader` allows it and it proves an evader win, else None."""
    return evader_certificate(game) if evader in ("auto", "angular") else None


def grid_certificate(game: Game, evader: str, *, h=None, memory_limit: float = MEMORY_LIMIT, progress=None):
    """`(certificate or None, message)`: the grid safe set if `evader` allows it, re-checked.

    With `evader="auto"` a grid over the memory limit gives None and says why (`uses_grid`
    already leaves out games with more pursuers); with `evader="grid"` it raises
    `InvalidInputError`.
    """
    if not uses_grid(evader, game.pursuers, game.capture_radius):
        return None, ""
    h = default_grid_h(game.layout, game.pursuers) if h is None else h
    if evader == "auto":
        need = estimate_bytes(game, h)
        if need > memory_limit:
            return None, f"grid certificate skipped: h = {h:g} needs about {need / 2**30:.1f} GiB"
    result = safe_set(game, h=h, evader_waits=game.evader_waits, memory_limit=memory_limit, progress=progress)
    if not result.success:
        return None, result.message
    report = check_safe_set(game, result.certificate)
    if not report.ok:  # the solver and the checker disagree: never report such a certificate
        return None, f"grid safe set failed its independent check: {report.violations[0]}"
    return result.certificate, result.message


def grid_speed_bound(layout: Layout, pursuers: int, *, low: float, high: float, tol: float,
                     evader_speed: float = 1.0, capture_radius: float = 0.0, h=None,
                     memory_limit: float = MEMORY_LIMIT, progress=None, certify=None, evader_waits: bool = True):
    """Largest speed ratio in `(low, high]` found (by bisection to `tol`) at which a checked grid
    certificate exists: `(k, certificate, probes)`, or `(low, None, probes)`.

    `certify(game) -> (certificate or None, message)` decides a probe (default: the kinematic
    grid with cell side `h`). A certificate at `k` holds at every `k' <= k`; the bisection is a
    search, not a claim that the grid fails above the `k` returned.
    """
    if certify is None:
        def certify(game):
            return grid_certificate(game, "grid", h=h, memory_limit=memory_limit)
    probes = []
    best = None
    lo, hi = low, high
    while hi - lo > tol:
        k = 0.5 * (lo + hi)
        cert, message = certify(Game(layout, pursuers, k * evader_speed, evader_speed, capture_radius, evader_waits))
        probes.append((k, Outcome.EVADER if cert is not None else Outcome.UNDECIDED, message))
        if progress is not None:
            progress(k, cert)
        if cert is not None:
            lo, best = k, cert
        else:
            hi = k
    return (lo, best, tuple(probes)) if best is not None else (low, None, tuple(probes))


def evader_low(layout: Layout, pursuers: int, *, evader: str, h, tol: float, k_max: float,
               evader_speed: float = 1.0, capture_radius: float = 0.0, evader_waits: bool = True):
    """The best kinematic evader bound `evader` allows: `(low, certificate, probes, seconds)`.

    The angular bound first (`"auto"`, `"angular"`), then, where `uses_grid` says so, the grid
    bisected between it and `min(k_max, SPEED_CEILING)`. `certificate` is the angular one when
    the grid adds nothing.
    """
    start = time.perf_counter()
    cert = evader_speed_bound(layout, pursuers, capture_radius)
    low = cert.speed_bound if evader in ("auto", "angular") else 0.0
    probes = ()
    if uses_grid(evader, pursuers, capture_radius, bracket=True):
        k, grid_cert, probes = grid_speed_bound(layout, pursuers, low=low, high=min(k_max, SPEED_CEILING), tol=tol,
                                                evader_speed=evader_speed, capture_radius=capture_radius, h=h,
                                                evader_waits=evader_waits)
        if grid_cert is not None and k > low:
            low, cert = k, grid_cert
    return low, cert, probes, time.perf_counter() - start
