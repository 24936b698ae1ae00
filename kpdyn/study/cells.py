"""The work of a study: cells, batches, and evaluating a batch.

A *verdict cell* `(layout, pursuers, speed, acceleration)` indices holds one `solve`; a
*bracket cell* `(layout, pursuers, acceleration)` holds one `critical_speed`. Records are plain
dicts so that they pickle cheaply and serialise to JSON. The only I/O is the certificate file of
a verdict cell, written by the worker when `evaluate_batch` is given a folder for them.
"""

from __future__ import annotations

import math
import time

from .spec import Study

__all__ = ["cells", "batches", "cell_game", "evaluate_batch"]


def cells(study: Study) -> list[tuple]:
    """Every cell key: `("verdict", l, m, s, a)` and, if asked for, `("bracket", l, m, a)`."""
    nl, nm, ns, na = study.shape
    out = [("verdict", l, m, s, a) for l in range(nl) for m in range(nm) for a in range(na) for s in range(ns)]
    if study.critical_speed:
        out += [("bracket", l, m, a) for l in range(nl) for m in range(nm) for a in range(na)]
    return out


def batches(study: Study, keys) -> list[list[tuple]]:
    """Verdict cells in groups of `study.batch` (same layout and pursuers); each bracket alone."""
    verdicts = [k for k in keys if k[0] == "verdict"]
    out = [verdicts[i:i + study.batch] for i in range(0, len(verdicts), study.batch)]
    out += [[k] for k in keys if k[0] == "bracket"]
    return out


def _limits(a: float, jerk: float | None = None):
    if math.isinf(a):
        return None
    from ..dynamic.limits import Limits

    return Limits(a, jerk)


def cell_game(study: Study, key):
    """The `(Game, limits)` of verdict cell `key` (limits None for the kinematic row)."""
    from ..game import Game

    _, l, m, s, a = key
    game = Game(study.layouts[l], study.pursuers[m], study.speeds[s] * study.evader_speed, study.evader_speed,
                study.capture_radius)
    return game, _limits(study.accelerations[a], study.jerk)


def _verdict(study: Study, key, certificates) -> dict:
    from ..verdicts import solve

    game, limits = cell_game(study, key)
    t = time.perf_counter()
    sol = solve(game, limits=limits)
    record = {"key": list(key), "outcome": sol.outcome, "seconds": time.perf_counter() - t,
              "message": sol.message[:200]}
    if certificates is not None:
        from .certificates import write

        name = write(certificates, key, sol)
        if name is not None:
            record["certificate"] = name
    return record


def _bracket(study: Study, key, certificates=None) -> dict:
    from ..verdicts import critical_speed

    _, l, m, a = key
    t = time.perf_counter()
    b = critical_speed(study.layouts[l], study.pursuers[m], limits=_limits(study.accelerations[a], study.jerk), tol=study.tol,
                       capture_radius=study.capture_radius, evader_speed=study.evader_speed)
    return {"key": list(key), "low": b.low, "high": b.high, "seconds": time.perf_counter() - t,
            "probes": len(b.probes)}


def evaluate_batch(study: Study, batch, certificates=None) -> list[dict]:
    """Records of every cell of `batch`, in order. `certificates`: an existing folder (absolute
    path) to save each verdict cell's certificate in, named by the record's `"certificate"`."""
    return [(_verdict if key[0] == "verdict" else _bracket)(study, tuple(key), certificates) for key in batch]
