"""Re-verify a saved certificate (`kpdyn check FILE`) against the game it reports.

Nothing in the file is trusted but the game, the limits and the strategy's caps: a pursuer strategy
is re-checked by the independent checker of its motion model (kinematic, or the dynamic one), at
the caps it records (the checker first checks that the game allows them), an evader certificate is
recomputed from the game. Evader
certificate kinds other than `"angular"` plug in with `register_check`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from .errors import InvalidInputError
from .game import Game
from .kinematic.solve import Solution
from .numerics import ROUND_OFF
from .outcome import Outcome
from .persistence import Document, certificate_kind

__all__ = ["Check", "RecheckReport", "recheck", "register_check", "strategy_checks", "certificate_checks",
           "can_check"]


@dataclass(frozen=True)
class Check:
    """One re-verification: `ok` and a one-line `detail`."""

    name: str
    ok: bool
    detail: str

    def __str__(self) -> str:
        return f"{self.name}: {'ok' if self.ok else 'FAILED'}: {self.detail}"


@dataclass(frozen=True)
class RecheckReport:
    """`ok` iff every check passes (and there is at least one)."""

    source: str
    checks: tuple[Check, ...]

    @property
    def ok(self) -> bool:
        return bool(self.checks) and all(c.ok for c in self.checks)

    def lines(self) -> list[str]:
        """One line per check."""
        return [str(c) for c in self.checks]


_CHECKS: dict[str, Callable] = {}


def register_check(kind: str, check: Callable) -> None:
    """Re-verification of an evader-certificate kind: `check(game, certificate) -> [Check, ...]`."""
    if not isinstance(kind, str) or not kind or not callable(check):
        raise InvalidInputError(f"register_check needs a kind string and a callable, got {kind!r}, {check!r}")
    _CHECKS[kind] = check


def can_check(kind: str) -> bool:
    """Whether evader certificates of `kind` have a registered re-verification."""
    return kind in _CHECKS


def strategy_checks(game: Game, limits, strategy, claim_hub: bool) -> list[Check]:
    """Re-verify `strategy` in `game` (dynamic with `limits`, else kinematic), at its caps and
    tolerances; with `claim_hub` also that it has a hub."""
    return _strategy_checks(game, limits, strategy, claim_hub)


def certificate_checks(game: Game, certificate, limits=None) -> list[Check]:
    """Re-verify an evader certificate in `game` (a failing check if its kind has none registered)."""
    return _certificate_checks(game, certificate, limits)


def _strategy_checks(game: Game, limits, strategy, claim_hub: bool) -> list[Check]:
    if limits is None:
        from .kinematic.checker import check_strategy

        report = check_strategy(game, strategy)
        where = f"kinematic game, pursuer speed {game.pursuer_speed:g}"
    else:
        from .dynamic.checker import check_strategy

        caps = strategy.caps
        report = check_strategy(game, limits, strategy)  # at the strategy's caps
        where = (f"dynamic game, max acceleration {limits.max_acceleration:g}, pursuer speed {game.pursuer_speed:g}"
                 + (f"; the pursuers cap themselves at speed {caps.speed:g}" if caps.speed is not None
                    and caps.speed != game.pursuer_speed else "")
                 + (f", acceleration {caps.acceleration:g}" if caps.acceleration is not None
                    and caps.acceleration != limits.max_acceleration else "")
                 + (f", creep {caps.creep:.4g}" if caps.creep is not None else "")
                 + (f"; tolerating a position error {strategy.tolerates.position_error:g} and a reaction delay "
                    f"{strategy.tolerates.reaction_delay:g}" if strategy.tolerates.any else ""))
    detail = f"{report.nodes_checked} nodes, {report.edges_checked} edges ({where})"
    if not report.ok:
        more = f" (+{len(report.violations) - 1} more)" if len(report.violations) > 1 else ""
        detail = f"{report.violations[0]}{more} ({where})"
    checks = [Check("strategy", report.ok, detail)]
    if claim_hub:
        checks.append(Check("hub", strategy.hub is not None,
                            "a node configuration at every anchor: pursuers win from every start" if strategy.hub
                            is not None else "the outcome 'pursuers' needs a hub, the strategy has none"))
    return checks


def _certificate_checks(game: Game, certificate, limits=None) -> list[Check]:
    kind = certificate_kind(certificate)
    if kind not in _CHECKS:
        return [Check("evader certificate", False, f"no re-verification registered for kind {kind!r}")]
    check = _CHECKS[kind]
    return list(check(game, certificate, limits) if kind in _NEEDS_LIMITS else check(game, certificate))


def _angular(game: Game, certificate) -> list[Check]:
    from .kinematic.evader import evader_certificate

    fresh = evader_certificate(game)
    k = game.speed_ratio
    if fresh is None:
        return [Check("evader certificate", False, f"recomputed for the game, the angular argument does not prove an "
                      f"evader win at k = {k:.6g}")]
    same = (certificate.pursuers == fresh.pursuers and tuple(certificate.anchors) == tuple(fresh.anchors)
            and len(certificate.widths) == len(fresh.widths)
            and np.allclose(certificate.widths, fresh.widths, rtol=ROUND_OFF, atol=ROUND_OFF)
            and np.isclose(certificate.speed_bound, fresh.speed_bound, rtol=ROUND_OFF, atol=ROUND_OFF))
    return [Check("evader certificate", True, f"recomputed: evader wins for k < {fresh.speed_bound:.6g}, the game has "
                  f"k = {k:.6g} ({fresh.reason})"),
            Check("stored certificate", same, "matches the recomputed one" if same else
                  f"differs from the recomputed one (speed bound {certificate.speed_bound!r} vs "
                  f"{fresh.speed_bound!r}, anchors {list(certificate.anchors)} vs {list(fresh.anchors)})")]


register_check("angular", _angular)


def _safe_set(game: Game, certificate) -> list[Check]:
    from .kinematic.safeset_check import check_safe_set

    report = check_safe_set(game, certificate)
    if not report.ok:
        return [Check("evader certificate", False, f"grid safe set: {report.violations[0]}")]
    return [Check("evader certificate", True, f"grid safe set re-checked in the game (k = {game.speed_ratio:.6g}, "
                  f"r = {game.capture_radius:g}): {report.states_checked:,} safe states at anchors "
                  f"{list(certificate.anchors)}, h = {certificate.grid.h:g}")]


register_check("safe set", _safe_set)


def _dynamic_check(name: str, counted: str):
    """The re-verification of a position-velocity certificate kind (`dynamic_evader_report`)."""
    def check(game: Game, certificate, limits) -> list[Check]:
        from .dynamic.evader import dynamic_evader_report
        from .dynamic.limits import Limits

        if limits is None:  # a bare certificate: check it against the acceleration it states
            limits = Limits(certificate.max_acceleration)
        report = dynamic_evader_report(game, limits, certificate)
        if not report.ok:
            return [Check("evader certificate", False, f"{name}: {report.violations[0]}")]
        return [Check("evader certificate", True, f"{name} re-checked in the game (k = {game.speed_ratio:.6g}, "
                      f"r = {game.capture_radius:g}, a = {limits.max_acceleration:g}): "
                      f"{report.states_checked:,} {counted}")]
    return check


_NEEDS_LIMITS = {"dynamic safe set", "dynamic ring"}
register_check("dynamic safe set", _dynamic_check("dynamic grid safe set", "safe states"))
register_check("dynamic ring", _dynamic_check("ring certificate", "cells"))


def recheck(document: Document) -> RecheckReport:
    """Re-verify what `document` (from `kpdyn.persistence.read`) claims, for its own game."""
    if not isinstance(document, Document):
        raise InvalidInputError(f"document must be a kpdyn.persistence.Document, got {type(document).__name__}")
    game, value = document.game, document.value
    if document.kind == "strategy":
        checks = _strategy_checks(game, document.limits, value, False)
    elif document.kind == "evader-certificate":
        checks = _certificate_checks(game, value, document.limits)
    else:
        checks = _solution_checks(document, value)
    return RecheckReport(document.source, tuple(checks))


def _solution_checks(document: Document, sol: Solution) -> list[Check]:
    game = document.game
    if sol.outcome == Outcome.EVADER:
        if sol.evader_certificate is None:
            return [Check("evader certificate", False,
                          "the outcome 'evader' needs an evader certificate, there is none")]
        return _certificate_checks(game, sol.evader_certificate, sol.limits)
    if sol.outcome == Outcome.UNDECIDED and sol.strategy is not None and sol.check is not None and not sol.check.ok:
        return [Check("outcome", True, "undecided: the strategy failed its check when solved, the file claims "
                      "no win to re-verify")]
    if sol.strategy is None:
        if sol.outcome == Outcome.PURSUERS:
            return [Check("strategy", False, "the outcome 'pursuers' needs a strategy, there is none")]
        return [Check("outcome", True, "undecided, without a strategy: the file claims nothing to re-verify")]
    checks = _strategy_checks(game, document.limits, sol.strategy, sol.outcome == Outcome.PURSUERS)
    if sol.outcome == Outcome.UNDECIDED and checks[0].ok:
        anchors = sorted({nd.anchor for nd in sol.strategy.nodes})
        checks.append(Check("outcome", True, f"undecided: the strategy wins from its own nodes, at anchors {anchors}"))
    return checks
