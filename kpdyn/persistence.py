"""Certificates as JSON files: `save(obj, path)` and `load(path)`, pure I/O.

A file is one JSON object: `"format": "kpdyn-certificate"`, `"version": 1`, a `"kind"`
(`"solution"`, `"strategy"` or `"evader-certificate"`), the game, the limits (or null), and the
data of that kind. Strategies and evader certificates are saved with the game they certify, so
that `kpdyn check FILE` can re-verify them against exactly that game.

Evader certificates are an extension point: each type registers a kind string and a pair
`to_dict(certificate) -> dict`, `from_dict(dict) -> certificate` with `register_certificate`
(`kpdyn.codecs`, re-exported here with its array helpers; `"angular"` is today's
`EvaderCertificate`). Reading validates everything and raises `CertificateFileError` (an `InvalidInputError`) naming
the file and the field.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Callable

import numpy as np

from .codecs import (brief, certificate_kind, certificate_to_dict, decode_array, decode_bits, encode_array,
                     encode_bits, field, from_dict_for, is_json, register_certificate)
from .errors import CertificateFileError, InvalidInputError
from .game import Game
from .kinematic.checker import CheckReport
from .kinematic.solve import METHODS, OUTCOMES, Solution
from .kinematic.strategy import Caps, Strategy, StrategyNode, Tolerances
from .layout import Layout
from .validation import positive, pursuer_points, require_game, require_limits

__all__ = ["FORMAT", "VERSION", "KINDS", "Document", "save", "load", "read", "dumps", "loads",
           "register_certificate", "certificate_kind", "field", "encode_array", "decode_array", "encode_bits",
           "decode_bits"]

FORMAT = "kpdyn-certificate"
VERSION = 1
KINDS = ("solution", "strategy", "evader-certificate")


@dataclass(frozen=True, eq=False)
class Document:
    """A read certificate file: `value` (a `Solution`, `Strategy` or evader certificate) and the
    game it certifies. `cruise_speed` is the speed cap of its strategy, if below the game's speed
    (None: the game's own speed); `source` names the file."""

    kind: str
    value: object
    game: Game
    limits: object = None
    cruise_speed: float | None = None
    source: str = "<string>"


# --- writing ----------------------------------------------------------------------------------------

def _plain(value):
    """Stats and timings as strict JSON: numbers, strings, booleans; anything else is dropped."""
    if isinstance(value, (bool, str)) or value is None:
        return value
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    raise TypeError


def _table(d: dict) -> dict:
    out = {}
    for key, value in d.items():
        try:
            out[str(key)] = _plain(value)
        except TypeError:
            continue
    return out


def _game_dict(game: Game) -> dict:
    return {"anchors": game.layout.anchors.tolist(), "layout_name": game.layout.name, "pursuers": game.pursuers,
            "pursuer_speed": game.pursuer_speed, "evader_speed": game.evader_speed,
            "capture_radius": game.capture_radius, "evader_waits": game.evader_waits}


def _limits_dict(limits) -> dict | None:
    if limits is None:
        return None
    return {"max_acceleration": limits.max_acceleration, "max_jerk": limits.max_jerk, "norm": limits.norm}


def _strategy_dict(strategy: Strategy | None) -> dict | None:
    if strategy is None:
        return None
    nodes = [{"anchor": int(nd.anchor), "positions": np.asarray(nd.positions, float).tolist(), "rank": int(nd.rank),
              "reposition": None if nd.reposition is None else int(nd.reposition),
              "responses": {str(t): int(z) for t, z in sorted(nd.responses.items())}} for nd in strategy.nodes]
    caps = strategy.caps
    return {"nodes": nodes, "hub": None if strategy.hub is None else np.asarray(strategy.hub, float).tolist(),
            "caps": {"speed": caps.speed, "acceleration": caps.acceleration, "creep": caps.creep, "jerk": caps.jerk},
            "tolerates": {"position_error": strategy.tolerates.position_error,
                          "reaction_delay": strategy.tolerates.reaction_delay}}


def _certificate_dict(certificate) -> dict | None:
    return None if certificate is None else certificate_to_dict(certificate)

def _check_dict(check: CheckReport | None) -> dict | None:
    if check is None:
        return None
    return {"ok": bool(check.ok), "violations": list(check.violations), "nodes_checked": int(check.nodes_checked),
            "edges_checked": int(check.edges_checked)}


def dumps(obj, *, game: Game | None = None, limits=None, cruise_speed: float | None = None) -> str:
    """`obj` (a `Solution`, a `Strategy` or an evader certificate) as the text of a certificate file.

    A solution carries its own game, limits and cruise speed; a strategy or certificate needs
    `game=` (and for a dynamic strategy `limits=`, and `cruise_speed=` if it was checked slower).
    """
    from . import __version__

    if isinstance(obj, Solution):
        if game is not None or limits is not None or cruise_speed is not None:
            raise InvalidInputError("a Solution carries its own game, limits and cruise speed: "
                                    "do not pass game=, limits= or cruise_speed=")
        game, limits, cruise_speed = obj.game, obj.limits, obj.stats.get("cruise speed")
        kind = "solution"
    else:
        kind = "strategy" if isinstance(obj, Strategy) else "evader-certificate"
        if kind == "evader-certificate":
            certificate_kind(obj)  # a clear error for an unknown type
        require_game(game, what=f"the kpdyn.Game the {kind} certifies")
    require_limits(limits, optional=True)
    if cruise_speed is not None:
        cruise_speed = positive("cruise_speed", cruise_speed)
    strategy = obj.strategy if kind == "solution" else obj if kind == "strategy" else None
    if strategy is not None:  # the caps are the strategy's own record of the speed it plays at
        strategy = _with_cruise(strategy, cruise_speed)
        cruise_speed = strategy.caps.speed if strategy.caps.speed is not None and \
            strategy.caps.speed < game.pursuer_speed else None
    doc = {"format": FORMAT, "version": VERSION, "kind": kind, "written_by": f"kpdyn {__version__}",
           "game": _game_dict(game), "limits": _limits_dict(limits), "cruise_speed": cruise_speed}
    if kind == "solution":
        doc.update(outcome=obj.outcome, method=obj.method, message=obj.message,
                   strategy=_strategy_dict(strategy), evader_certificate=_certificate_dict(obj.evader_certificate),
                   check=_check_dict(obj.check), stats=_table(obj.stats), timings=_table(obj.timings))
    elif kind == "strategy":
        doc["strategy"] = _strategy_dict(strategy)
    else:
        doc["evader_certificate"] = _certificate_dict(obj)
    return _layout(doc, 0) + "\n"


def _with_cruise(strategy: Strategy, cruise_speed: float | None) -> Strategy:
    """`strategy` with `cruise_speed` as its speed cap, if it has none (files before caps existed)."""
    if cruise_speed is None or strategy.caps.speed is not None:
        return strategy
    return replace(strategy, caps=replace(strategy.caps, speed=cruise_speed))


def _layout(value, depth: int) -> str:
    """Strict JSON, indented to depth 3 (a strategy node or an anchor per line), compact below."""
    scalars = isinstance(value, list) and not any(isinstance(v, (list, dict)) for v in value)
    if depth >= 3 or not isinstance(value, (list, dict)) or scalars or not value:
        return json.dumps(value, allow_nan=False)
    pad = " " * (depth + 1)
    if isinstance(value, dict):
        items = [f"{pad}{json.dumps(k)}: {_layout(v, depth + 1)}" for k, v in value.items()]
        return "{\n" + ",\n".join(items) + "\n" + " " * depth + "}"
    return "[\n" + ",\n".join(pad + _layout(v, depth + 1) for v in value) + "\n" + " " * depth + "]"


def save(obj, path, *, game: Game | None = None, limits=None, cruise_speed: float | None = None) -> Path:
    """Write `obj` to the certificate file `path` (see `dumps`), atomically; returns the path."""
    text = dumps(obj, game=game, limits=limits, cruise_speed=cruise_speed)
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    try:
        tmp.write_text(text)
        os.replace(tmp, path)
    except OSError as exc:
        raise CertificateFileError(f"cannot write certificate file {str(path)!r}: {exc.strerror}") from None
    return path


# --- reading ----------------------------------------------------------------------------------------

class _FieldError(Exception):
    def __init__(self, where: str, problem: str):
        super().__init__(where, problem)
        self.where, self.problem = where, problem


def _at(where: str, fn: Callable, *args, **kwargs):
    """`fn(*args)`, with any error it raises located at `where` (paths nest: `strategy.nodes[3]`)."""
    try:
        return fn(*args, **kwargs)
    except _FieldError as exc:
        raise _FieldError(".".join(part for part in (where, exc.where) if part), exc.problem) from None
    except KeyError as exc:
        raise _FieldError(where, f"{exc.args[0]} is missing") from None
    except (InvalidInputError, TypeError, ValueError) as exc:
        raise _FieldError(where, str(exc)) from None


def _points(data, key: str, m: int) -> np.ndarray:
    value = field(data, key, "a list")
    if not all(isinstance(row, list) and len(row) == 2 and all(is_json("a number", x) for x in row) for row in value):
        raise InvalidInputError(f"{key} must be a list of [x, y] number pairs, got {brief(value)}")
    a = pursuer_points(key, value, m) if m else np.array(value, dtype=float)
    a.setflags(write=False)
    return a


def _game(data) -> Game:
    layout = Layout(_points(data, "anchors", 0), field(data, "layout_name", "a string"))
    return Game(layout, field(data, "pursuers", "an integer"), field(data, "pursuer_speed", "a number"),
                field(data, "evader_speed", "a number"), field(data, "capture_radius", "a number"),
                field(data, "evader_waits", "a boolean") if "evader_waits" in data else True)


def _limits(data):
    if data is None:
        return None
    from .dynamic.limits import Limits

    return Limits(field(data, "max_acceleration", "a number"), field(data, "max_jerk", "a number", null=True),
                  field(data, "norm", "a string"))


def _index(data, key: str, size: int, *, null: bool = False):
    value = field(data, key, "an integer", null=null)
    if value is not None and not 0 <= value < size:
        raise InvalidInputError(f"{key} must be in [0, {size}), got {value}")
    return value


def _node(data, game: Game) -> StrategyNode:
    n = game.layout.n
    responses = field(data, "responses", "an object")
    answers = {}
    for key, value in responses.items():
        if not (key.isdigit() and int(key) < n) or not is_json("an integer", value):
            raise InvalidInputError(f"responses must map target anchors in [0, {n}) to node ids, got "
                                    f"{brief(key)}: {brief(value)}")
        answers[int(key)] = value
    rank = field(data, "rank", "an integer")
    if rank < 0:
        raise InvalidInputError(f"rank must be >= 0, got {rank}")
    return StrategyNode(_index(data, "anchor", n), _points(data, "positions", game.pursuers), rank,
                        field(data, "reposition", "an integer", null=True), answers)


def _strategy(data, game: Game) -> Strategy | None:
    if data is None:
        return None
    nodes = tuple(_at(f"nodes[{i}]", _node, nd, game) for i, nd in enumerate(field(data, "nodes", "a list")))
    hub = None if field(data, "hub", "a list", null=True) is None else _points(data, "hub", game.pursuers)
    caps = _at("caps", _caps, field(data, "caps", "an object")) if "caps" in data else Caps()
    tolerates = _at("tolerates", _tolerates, field(data, "tolerates", "an object")) if "tolerates" in data \
        else Tolerances()
    return Strategy(nodes, hub, caps, tolerates)


def _tolerates(data) -> Tolerances:
    return Tolerances(*(field(data, key, "a number") if key in data else 0.0
                        for key in ("position_error", "reaction_delay")))


def _caps(data) -> Caps:
    return Caps(*(field(data, key, "a number", null=True) if key in data else None
                  for key in ("speed", "acceleration", "creep", "jerk")))


def _certificate(data):
    if data is None:
        return None
    from_dict = from_dict_for(field(data, "kind", "a string"))
    return _at("data", from_dict, field(data, "data", "an object"))


def _check(data) -> CheckReport | None:
    if data is None:
        return None
    violations = field(data, "violations", "a list")
    if not all(isinstance(v, str) for v in violations):
        raise InvalidInputError("violations must be a list of strings")
    return CheckReport(field(data, "ok", "a boolean"), tuple(violations), field(data, "nodes_checked", "an integer"),
                       field(data, "edges_checked", "an integer"))


def _timings(data: dict) -> dict:
    if not all(is_json("a number", v) for v in data.values()):
        raise _FieldError("", f"timings must map names to seconds, got {brief(data)}")
    return dict(data)


def _choice(data, key: str, choices) -> str:
    value = field(data, key, "a string")
    if value not in choices:
        raise InvalidInputError(f"{key} must be one of {choices}, got {value!r}")
    return value


def _document(data, source: str) -> Document:
    def top(key, kind, null=False):  # a top-level field: errors name it, without a path
        return _at("", field, data, key, kind, null=null)

    top("format", "a string")
    if data["format"] != FORMAT:
        raise _FieldError("", f"format must be {FORMAT!r} (not a kpdyn certificate file?), "
                              f"got {brief(data['format'])}")
    if top("version", "an integer") != VERSION:
        raise _FieldError("", f"version must be {VERSION} (the version this kpdyn reads), got {data['version']!r}")
    kind = _at("", _choice, data, "kind", KINDS)
    game = _at("game", _game, top("game", "an object"))
    limits = _at("limits", _limits, top("limits", "an object", null=True))
    cruise = top("cruise_speed", "a number", null=True)
    if cruise is not None and not 0 < cruise <= game.pursuer_speed:
        raise _FieldError("", f"cruise_speed must be in (0, pursuer_speed = {game.pursuer_speed:g}], got {cruise!r}")
    strategy = certificate = None
    if kind in ("solution", "strategy"):
        strategy = _at("strategy", _strategy, top("strategy", "an object", null=kind == "solution"), game)
        strategy = None if strategy is None else _with_cruise(strategy, cruise)
    if kind in ("solution", "evader-certificate"):
        certificate = _at("evader_certificate", _certificate,
                          top("evader_certificate", "an object", null=kind == "solution"))
    if kind == "strategy":
        value = strategy
    elif kind == "evader-certificate":
        value = certificate
    else:
        stats = top("stats", "an object")
        if cruise is not None:
            stats = {**stats, "cruise speed": cruise}
        value = Solution(game, _at("", _choice, data, "outcome", OUTCOMES), _at("", _choice, data, "method", METHODS),
                         strategy, certificate, _at("check", _check, top("check", "an object", null=True)),
                         top("message", "a string"), _timings(top("timings", "an object")), stats, limits)
    return Document(kind, value, game, limits, cruise, source)


def loads(text: str, *, source: str = "<string>") -> Document:
    """Parse the text of a certificate file into a `Document`."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise CertificateFileError(f"{source}: not JSON (line {exc.lineno}, column {exc.colno}: {exc.msg})") from None
    try:
        return _document(data, source)
    except _FieldError as exc:
        where = f"{exc.where}: " if exc.where else ""
        raise CertificateFileError(f"{source}: {where}{exc.problem}") from None


def read(path) -> Document:
    """The `Document` of a certificate file: what it holds and the game it certifies."""
    path = Path(path)
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        reason = getattr(exc, "strerror", None) or str(exc)
        raise CertificateFileError(f"cannot read certificate file {str(path)!r}: {reason}") from None
    return loads(text, source=str(path))


def load(path):
    """The object saved in a certificate file: a `Solution`, `Strategy` or evader certificate."""
    return read(path).value
