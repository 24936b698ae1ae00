"""The monotone closure of a finished sweep (docs/model.md section 3).

A pursuer win at `(k, a)` is a win at every `k' >= k`, `a' >= a` (the kinematic row, `a = inf`,
is the largest), an evader win at every `k' <= k`, `a' <= a`. The solver is incomplete, so a map
can leave a cell undecided above a win; the closure carries the win there, but only after
re-checking the source cell's certificate in the undecided cell's own game: a strategy at its
caps with the checker of that cell's motion model (and its hub), an evader certificate with the
re-verification registered for its kind (`kpdyn.recheck.register_check`; a kind without one is
not carried). A carried record gets `"outcome"`, a `"message"` naming the source and
`"carried_from"` (the source key); nothing else changes.

Sources are the cells the solver itself certified (`"pursuers"` or `"evader"`) whose record
names a certificate file; records without one (journals of earlier versions) are not sources.
A certificate that re-checks in a cell certified the other way is a contradiction: one of the
two is unsound, and `close` raises `ContradictionError` naming both cells.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from ..errors import KpdynError
from ..outcome import Outcome
from .cells import cell_game
from .certificates import cell_file, read
from .spec import Study

__all__ = ["Closure", "ContradictionError", "close"]


class ContradictionError(KpdynError):
    """A pursuer win and an evader certificate that both re-check in one cell."""


@dataclass(frozen=True)
class Closure:
    """`records`: every record, carried ones replaced; `carried`: their keys, in cell order;
    `unreadable`: certificate names of source cells whose file could not be read."""

    records: dict
    carried: tuple[tuple, ...]
    unreadable: tuple[str, ...]


def _pursuers_hold(study: Study, key, solution) -> bool:
    """The source's strategy, at its caps, wins from every start (a hub) in the game of `key`."""
    from ..recheck import strategy_checks

    if solution.strategy is None:
        return False
    game, limits = cell_game(study, key)
    try:
        checks = strategy_checks(game, limits, solution.strategy, True)
    except KpdynError:  # a strategy the checker cannot take is not a win
        return False
    return bool(checks) and all(c.ok for c in checks)


def _evader_holds(study: Study, key, solution) -> bool:
    """The source's evader certificate re-verifies in the game of `key` (a kinematic certificate
    is checked in the kinematic game, which bounds every acceleration from the evader's side)."""
    from ..codecs import certificate_kind
    from ..recheck import can_check, certificate_checks

    certificate = solution.evader_certificate
    if certificate is None or not can_check(certificate_kind(certificate)):
        return False
    game, limits = cell_game(study, key)
    try:
        checks = certificate_checks(game, certificate, limits)
    except KpdynError:
        return False
    return bool(checks) and all(c.ok for c in checks)


def _describe(study: Study, key) -> str:
    _, l, m, s, a = key
    return (f"cell (layout {study.layouts[l].name!r}, m={study.pursuers[m]}, k={study.speeds[s]:g}, "
            f"a={study.accelerations[a]:g}; {cell_file(key)})")


def _carried(study: Study, record: dict, outcome: Outcome, source) -> dict:
    _, _, _, s, a = source
    return {**record, "outcome": outcome, "carried_from": list(source),
            "message": f"carried from cell (k={study.speeds[s]:g}, a={study.accelerations[a]:g}), re-checked here"}


def close(study: Study, records: dict, load: Callable | None = None) -> Closure:
    """The monotone closure of `records` (cell key -> record, as the runner collects them).

    `load(name)` gives the `Solution` saved under a record's `"certificate"` name, or None
    (default: read it from the study's certificate folder). Only verdict records change.
    """
    load = load or (lambda name: read(study, name))
    solutions, unreadable = {}, []

    def solution(key):
        if key not in solutions:
            name = records[key].get("certificate")
            solutions[key] = None if name is None else load(name)
            if name is not None and solutions[key] is None:
                unreadable.append(name)
        return solutions[key]

    verdicts = sorted(k for k in records if k[0] == "verdict")
    wins, losses = {}, {}  # sources by (layout, pursuers)
    for k in verdicts:
        side = {Outcome.PURSUERS: wins, Outcome.EVADER: losses}.get(records[k]["outcome"])
        if side is not None and "certificate" in records[k]:
            side.setdefault(k[1:3], []).append(k)

    def first_holding(target, sources, holds):
        """The nearest source that re-checks in `target`, or None."""
        s, a = target[3], target[4]
        for src in sorted(sources, key=lambda q: (abs(q[3] - s) + abs(q[4] - a), q)):
            sol = solution(src)
            if sol is not None and holds(study, target, sol):
                return src
        return None

    out, carried = dict(records), []
    for key in verdicts:
        _, l, m, s, a = key
        own = records[key]["outcome"]  # an Outcome, or its value when read from a journal
        win = lose = None
        if own != Outcome.PURSUERS:
            below = [q for q in wins.get((l, m), ()) if q[3] <= s and q[4] <= a and q != key]
            win = first_holding(key, below, _pursuers_hold)
        if own != Outcome.EVADER:
            above = [q for q in losses.get((l, m), ()) if q[3] >= s and q[4] >= a and q != key]
            lose = first_holding(key, above, _evader_holds)
        if own == Outcome.EVADER and win is not None:
            raise ContradictionError(f"the pursuer win of {_describe(study, win)} re-checks in {_describe(study, key)}, "
                                     f"which has an evader certificate: one of the two is unsound")
        if own == Outcome.PURSUERS and lose is not None:
            raise ContradictionError(f"the evader certificate of {_describe(study, lose)} re-checks in "
                                     f"{_describe(study, key)}, which is a pursuer win: one of the two is unsound")
        if win is not None and lose is not None:
            raise ContradictionError(f"{_describe(study, key)} would be both a pursuer win carried from "
                                     f"{_describe(study, win)} and an evader win carried from "
                                     f"{_describe(study, lose)}: one of the two certificates is unsound")
        if win is not None or lose is not None:
            out[key] = _carried(study, records[key], Outcome.PURSUERS if win is not None else Outcome.EVADER,
                                  win or lose)
            carried.append(key)
    return Closure(out, tuple(carried), tuple(unreadable))
