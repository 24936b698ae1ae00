"""The registry of evader-certificate kinds, and JSON helpers for their data.

A certificate file stores an evader certificate as `{"kind": kind, "data": to_dict(c)}`. Each
type registers its kind string with `register_certificate(kind, type, to_dict, from_dict)`,
without touching `kpdyn.persistence`; `"angular"` is today's `EvaderCertificate`. For numpy
data, `encode_array`/`decode_array` store raw little-endian bytes with dtype and shape, and
`encode_bits`/`decode_bits` boolean arrays packed with `numpy.packbits`, both as base64;
`field` reads one typed JSON value. Errors are `InvalidInputError`s naming the field; the
reader adds the file and the path.
"""

from __future__ import annotations

import base64
import math
import zlib
from dataclasses import dataclass
from typing import Callable

import numpy as np

from .errors import InvalidInputError
from .kinematic.evader import EvaderCertificate
from .kinematic.grid import CellGrid
from .kinematic.safeset import SafeSetCertificate
from .dynamic.ring import RingCertificate
from .dynamic.safeset import DynamicSafeSetCertificate

__all__ = ["register_certificate", "certificate_kind", "certificate_to_dict", "from_dict_for", "field", "brief",
           "is_json", "encode_array", "decode_array", "encode_bits", "decode_bits"]


@dataclass(frozen=True)
class _Codec:
    kind: str
    type: type
    to_dict: Callable
    from_dict: Callable


_CODECS: dict[str, _Codec] = {}


def register_certificate(kind: str, certificate_type: type, to_dict: Callable, from_dict: Callable) -> None:
    """Teach `save`/`load` an evader-certificate type, stored as `{"kind": kind, "data": to_dict(c)}`.

    `to_dict` returns JSON data (use `encode_array`/`encode_bits` for arrays); `from_dict` rebuilds
    the certificate and raises `InvalidInputError` (or KeyError/TypeError/ValueError) naming the
    field on malformed data (`field` helps). Registering a kind again replaces it.
    """
    if not isinstance(kind, str) or not kind:
        raise InvalidInputError(f"kind must be a non-empty string, got {kind!r}")
    if not isinstance(certificate_type, type):
        raise InvalidInputError(f"certificate_type must be a class, got {certificate_type!r}")
    if not (callable(to_dict) and callable(from_dict)):
        raise InvalidInputError(f"to_dict and from_dict must be callables, got {to_dict!r}, {from_dict!r}")
    _CODECS[kind] = _Codec(kind, certificate_type, to_dict, from_dict)


def certificate_kind(certificate) -> str:
    """The registered kind string of an evader certificate."""
    for codec in _CODECS.values():
        if type(certificate) is codec.type:
            return codec.kind
    raise InvalidInputError(f"evader_certificate of type {type(certificate).__name__} has no registered kind "
                            f"(known: {sorted(_CODECS)}); see kpdyn.persistence.register_certificate")


# --- JSON field and array helpers ------------------------------------------------------------------

_TYPES = {"an integer": lambda v: isinstance(v, int) and not isinstance(v, bool),
          "a number": lambda v: isinstance(v, (int, float)) and not isinstance(v, bool),
          "a string": lambda v: isinstance(v, str), "a list": lambda v: isinstance(v, list),
          "an object": lambda v: isinstance(v, dict), "a boolean": lambda v: isinstance(v, bool)}


def is_json(kind: str, value) -> bool:
    """Is `value` of the JSON `kind` ("an integer", "a number", ...; booleans are not numbers)?"""
    return _TYPES[kind](value)


def brief(value) -> str:
    """`repr(value)`, cut to 60 characters for an error message."""
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def field(data, key: str, kind: str, *, null: bool = False):
    """`data[key]` checked to be `kind` ("an integer", "a number", "a string", "a list",
    "an object", "a boolean"), or None when `null`; `InvalidInputError` naming `key` otherwise."""
    if not isinstance(data, dict):
        raise InvalidInputError(f"must be a JSON object, got {brief(data)}")
    if key not in data:
        raise InvalidInputError(f"{key} is missing")
    value = data[key]
    if value is None and null:
        return None
    if not _TYPES[kind](value):
        raise InvalidInputError(f"{key} must be {kind}{' or null' if null else ''}, got {brief(value)}")
    return value


def encode_array(a) -> dict:
    """A numeric numpy array as `{"dtype", "shape", "data"}` (little-endian raw bytes, base64)."""
    a = np.asarray(a)
    if a.dtype.kind not in "biuf":
        raise InvalidInputError(f"array dtype must be boolean, integer or float, got {a.dtype}")
    a = a.astype(a.dtype.newbyteorder("<"))  # tobytes() writes C order
    return {"dtype": a.dtype.str, "shape": list(a.shape), "data": base64.b64encode(a.tobytes()).decode("ascii")}


def _shape(data) -> tuple[int, ...]:
    shape = field(data, "shape", "a list")
    if not all(_TYPES["an integer"](s) and s >= 0 for s in shape):
        raise InvalidInputError(f"shape must be a list of integers >= 0, got {brief(shape)}")
    return tuple(shape)


def _bytes(data, key: str) -> bytes:
    try:
        return base64.b64decode(field(data, key, "a string"), validate=True)
    except ValueError:
        raise InvalidInputError(f"{key} is not valid base64") from None


def decode_array(data) -> np.ndarray:
    """The read-only array of `encode_array`; checks dtype, shape and length."""
    try:
        dtype = np.dtype(field(data, "dtype", "a string"))
    except TypeError:
        raise InvalidInputError(f"dtype is not a numpy dtype: {brief(data['dtype'])}") from None
    if dtype.kind not in "biuf":
        raise InvalidInputError(f"dtype must be boolean, integer or float, got {dtype}")
    shape, raw = _shape(data), _bytes(data, "data")
    if len(raw) != math.prod(shape) * dtype.itemsize:
        raise InvalidInputError(f"data holds {len(raw)} bytes, shape {list(shape)} of {dtype} needs "
                                f"{math.prod(shape) * dtype.itemsize}")
    return np.frombuffer(raw, dtype=dtype).reshape(shape)


def encode_bits(a) -> dict:
    """A boolean array as `{"shape", "bits"}`: `numpy.packbits` of its flattened values, base64."""
    a = np.asarray(a)
    if a.dtype != bool:
        raise InvalidInputError(f"encode_bits needs a boolean array, got dtype {a.dtype}")
    return {"shape": list(a.shape), "bits": base64.b64encode(np.packbits(a.ravel()).tobytes()).decode("ascii")}


def decode_bits(data) -> np.ndarray:
    """The read-only boolean array of `encode_bits`; checks shape and length."""
    shape, raw = _shape(data), _bytes(data, "bits")
    size = math.prod(shape)
    if len(raw) != (size + 7) // 8:
        raise InvalidInputError(f"bits holds {len(raw)} bytes, shape {list(shape)} needs {(size + 7) // 8}")
    a = np.unpackbits(np.frombuffer(raw, dtype=np.uint8), count=size).astype(bool).reshape(shape)
    a.setflags(write=False)
    return a


def certificate_to_dict(certificate) -> dict:
    """`{"kind": kind, "data": to_dict(certificate)}` for a registered certificate type."""
    kind = certificate_kind(certificate)
    return {"kind": kind, "data": _CODECS[kind].to_dict(certificate)}


def from_dict_for(kind: str) -> Callable:
    """The `from_dict` registered for `kind`; `InvalidInputError` for an unknown kind."""
    if kind not in _CODECS:
        raise InvalidInputError(f"kind {kind!r} is not a registered evader certificate (known: {sorted(_CODECS)})")
    return _CODECS[kind].from_dict


def _angular_to_dict(c: EvaderCertificate) -> dict:
    return {"pursuers": int(c.pursuers), "widths": [float(w) for w in c.widths], "speed_bound": float(c.speed_bound),
            "reason": c.reason, "anchors": [int(a) for a in c.anchors]}


def _angular_from_dict(data: dict) -> EvaderCertificate:
    widths, anchors = field(data, "widths", "a list"), field(data, "anchors", "a list")
    if not all(is_json("a number", w) for w in widths):
        raise InvalidInputError(f"widths must be a list of numbers, got {brief(widths)}")
    if not all(is_json("an integer", a) for a in anchors):
        raise InvalidInputError(f"anchors must be a list of integers, got {brief(anchors)}")
    return EvaderCertificate(field(data, "pursuers", "an integer"), tuple(float(w) for w in widths),
                             float(field(data, "speed_bound", "a number")), field(data, "reason", "a string"),
                             tuple(anchors))


register_certificate("angular", EvaderCertificate, _angular_to_dict, _angular_from_dict)


def _safe_set_to_dict(c: SafeSetCertificate) -> dict:
    action = np.where(c.safe, c.action, -1).astype("<i1")
    return {"pursuers": c.pursuers, "speed_ratio": c.speed_ratio, "capture_radius": c.capture_radius,
            "evader_waits": c.evader_waits, "tol": c.tol, "iterations": c.iterations,
            "grid": _grid_dict(c.grid), "safe": encode_bits(c.safe), "action": _packed(action)}


def _safe_set_from_dict(data: dict) -> SafeSetCertificate:
    return SafeSetCertificate(field(data, "pursuers", "an integer"), field(data, "speed_ratio", "a number"),
                              field(data, "capture_radius", "a number"), field(data, "evader_waits", "a boolean"),
                              _grid_from(data, "grid"), np.asarray(decode_bits(field(data, "safe", "an object")), bool),
                              _unpacked(field(data, "action", "an object"), "action"), field(data, "tol", "a number"),
                              field(data, "iterations", "an integer"))


register_certificate("safe set", SafeSetCertificate, _safe_set_to_dict, _safe_set_from_dict)


def _packed(a) -> dict:
    a = np.asarray(a).astype("<i1")
    return {"shape": list(a.shape), "zlib": base64.b64encode(zlib.compress(a.tobytes(), 6)).decode("ascii")}


def _unpacked(packed, key: str) -> np.ndarray:
    try:
        raw = zlib.decompress(base64.b64decode(field(packed, "zlib", "a string"), validate=True))
    except (ValueError, zlib.error):
        raise InvalidInputError(f"{key}.zlib is not valid base64 of zlib data") from None
    shape = tuple(_shape(packed))
    if len(raw) != math.prod(shape):
        raise InvalidInputError(f"{key} holds {len(raw)} bytes, shape {list(shape)} needs {math.prod(shape)}")
    return np.frombuffer(raw, dtype="<i1").reshape(shape).astype(np.int8)


def _grid_dict(grid: CellGrid) -> dict:
    return {"origin": list(grid.origin), "h": grid.h, "shape": list(grid.shape)}


def _grid_from(data, key: str) -> CellGrid:
    grid_data = field(data, key, "an object")
    origin, shape = field(grid_data, "origin", "a list"), field(grid_data, "shape", "a list")
    if len(origin) != 2 or len(shape) != 2 or not all(_TYPES["an integer"](s) and s >= 1 for s in shape):
        raise InvalidInputError(f"{key} must have a 2-number origin and a 2-integer shape, got {brief(grid_data)}")
    return CellGrid((float(origin[0]), float(origin[1])), field(grid_data, "h", "a number"), (shape[0], shape[1]))


def _dynamic_to_dict(c: DynamicSafeSetCertificate) -> dict:
    return {"speed_ratio": c.speed_ratio, "capture_radius": c.capture_radius, "max_acceleration": c.max_acceleration,
            "positions": _grid_dict(c.positions), "velocities": _grid_dict(c.velocities),
            "valid_velocity": encode_bits(c.valid_velocity), "safe": encode_bits(c.safe),
            "action": _packed(np.where(c.safe, c.action, -1)), "far_safe": [bool(x) for x in c.far_safe],
            "far_action": [int(x) for x in c.far_action], "samples": c.samples, "tol": c.tol,
            "iterations": c.iterations}


def _dynamic_from_dict(data: dict) -> DynamicSafeSetCertificate:
    return DynamicSafeSetCertificate(
        field(data, "speed_ratio", "a number"), field(data, "capture_radius", "a number"),
        field(data, "max_acceleration", "a number"), _grid_from(data, "positions"), _grid_from(data, "velocities"),
        np.asarray(decode_bits(field(data, "valid_velocity", "an object")), bool),
        np.asarray(decode_bits(field(data, "safe", "an object")), bool), _unpacked(field(data, "action", "an object"), "action"),
        np.array(field(data, "far_safe", "a list"), bool), np.array(field(data, "far_action", "a list"), np.int8),
        field(data, "samples", "an integer"), field(data, "tol", "a number"), field(data, "iterations", "an integer"))


register_certificate("dynamic safe set", DynamicSafeSetCertificate, _dynamic_to_dict, _dynamic_from_dict)


def _ring_to_dict(c: RingCertificate) -> dict:
    return {"speed_ratio": c.speed_ratio, "capture_radius": c.capture_radius, "max_acceleration": c.max_acceleration,
            "radii": list(c.radii), "lead": c.lead, "anchors": list(c.anchors), "theta_offset": c.theta_offset,
            "cells": encode_array(np.asarray(c.cells, np.int32)), "targets": encode_array(np.asarray(c.targets, np.int8)),
            "samples": c.samples, "tol": c.tol, "lens_directions": c.lens_directions}


def _ring_from_dict(data: dict) -> RingCertificate:
    cells = np.asarray(decode_array(field(data, "cells", "an object")), np.int64)
    targets = np.asarray(decode_array(field(data, "targets", "an object")), np.int64)
    if cells.ndim != 2 or cells.shape[1:] != (5,) or targets.shape != (len(cells),):
        raise InvalidInputError(f"cells must have shape (C, 5) and targets (C,), got {list(cells.shape)} and "
                                f"{list(targets.shape)}")
    return RingCertificate(
        field(data, "speed_ratio", "a number"), field(data, "capture_radius", "a number"),
        field(data, "max_acceleration", "a number"), tuple(float(x) for x in field(data, "radii", "a list")),
        field(data, "lead", "a number"), tuple(int(s) for s in field(data, "anchors", "a list")),
        field(data, "theta_offset", "an integer"), cells, targets, field(data, "samples", "an integer"),
        field(data, "tol", "a number"),
        lens_directions=field(data, "lens_directions", "an integer") if "lens_directions" in data else 0)


register_certificate("dynamic ring", RingCertificate, _ring_to_dict, _ring_from_dict)
