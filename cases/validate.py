"""Build the typed case model from merged TOML data, checking keys, types, required values and bounds."""

from __future__ import annotations

import dataclasses
import functools
import math
import types
import typing
from collections.abc import Callable
from pathlib import Path
from typing import Any

from .errors import CaseError
from .schema import MAGNITUDE_LIMIT, Distribution

Provenance = Callable[[str], Path | None]
"""Maps a dotted key path to the file that set it (None if no file did)."""


@functools.cache
def field_types(cls: type) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def unwrap_optional(tp: Any) -> tuple[Any, bool]:
    if isinstance(tp, types.UnionType) or typing.get_origin(tp) is typing.Union:
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        if len(args) == 1:
            return args[0], True
    return tp, False


def _type_name(tp: Any) -> str:
    if tp is Distribution:
        return "a number or a table {station_in = [...], value = [...]}"
    if dataclasses.is_dataclass(tp):
        return "a table"
    origin = typing.get_origin(tp)
    if origin is tuple:
        return f"a list of {_type_name(typing.get_args(tp)[0])}"
    return {float: "a number", int: "an integer", str: "a string", bool: "true or false"}.get(tp, str(tp))


def build(cls: type, data: Any, key: str, where: Provenance) -> Any:
    """Turn ``data`` (a dict from TOML) into an instance of dataclass ``cls``."""
    if not isinstance(data, dict):
        raise CaseError(where(key), key or None, f"expected a table, found {data!r}")
    hints = field_types(cls)
    names = {f.name for f in dataclasses.fields(cls)}
    for name in data:
        if name not in names:
            full = f"{key}.{name}" if key else name
            raise CaseError(where(full), full, f"unknown key; expected one of: {', '.join(sorted(names))}")
    values = {}
    for f in dataclasses.fields(cls):
        full = f"{key}.{f.name}" if key else f.name
        if f.name in data:
            values[f.name] = convert(hints[f.name], data[f.name], full, where, f.metadata)
        elif f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
            raise CaseError(where(key) if key else where(""), full,
                            f"required value missing ({f.metadata.get('meaning', '')}; "
                            f"expected {_type_name(hints[f.name])}"
                            + (f" in {f.metadata['unit']}" if f.metadata.get("unit", "-") != "-" else "") + ")")
    return cls(**values)


def convert(tp: Any, value: Any, key: str, where: Provenance, meta: dict | Any = None) -> Any:
    """Convert one TOML value to the declared type, with bounds from the field metadata."""
    meta = meta or {}
    tp, optional = unwrap_optional(tp)
    if value is None and optional:
        return None
    if tp is Distribution:
        return _distribution(value, key, where, meta)
    if dataclasses.is_dataclass(tp):
        return build(tp, value, key, where)
    origin = typing.get_origin(tp)
    if origin is tuple:
        if not isinstance(value, list):
            raise CaseError(where(key), key, f"expected {_type_name(tp)}, found {value!r}")
        item_type = typing.get_args(tp)[0]
        if meta.get("min_items") is not None and len(value) < meta["min_items"]:
            raise CaseError(where(key), key, f"found {len(value)} values; expected at least {meta['min_items']} "
                            f"({meta.get('why')})")
        items = tuple(convert(item_type, v, f"{key}[{i}]", lambda _k, k=key: where(k), meta)
                      for i, v in enumerate(value))
        if meta.get("increasing") and any(b <= a for a, b in zip(items, items[1:])):
            raise CaseError(where(key), key, f"found {list(value)}; expected strictly increasing values "
                            f"({meta.get('why')})")
        return items
    return _scalar(tp, value, key, where, meta)


def _scalar(tp: Any, value: Any, key: str, where: Provenance, meta: dict) -> Any:
    ok = {
        float: isinstance(value, (int, float)) and not isinstance(value, bool),
        int: isinstance(value, int) and not isinstance(value, bool),
        str: isinstance(value, str),
        bool: isinstance(value, bool),
    }.get(tp)
    if ok is None:
        raise TypeError(f"schema type {tp} at {key} is not supported by the case loader")
    if not ok:
        raise CaseError(where(key), key, f"expected {_type_name(tp)}, found {value!r} ({type(value).__name__})")
    if tp is float:
        value = float(value)
        if math.isnan(value):
            raise CaseError(where(key), key, "expected a number, found nan")
        if math.isinf(value) and not meta.get("allow_inf"):
            raise CaseError(where(key), key, f"expected a finite number, found {value!r}"
                            " (only bearing stiffness components may be inf, meaning locked)")
    if tp in (int, float) and math.isfinite(value) and abs(value) > MAGNITUDE_LIMIT:
        raise CaseError(where(key), key, f"value {value!r} is beyond the range of the case language; expected "
                        f"|value| <= {MAGNITUDE_LIMIT:g} (a larger number is a typo or an overflow)")
    _check_bounds(value, key, where, meta)
    return value


def _check_bounds(value: Any, key: str, where: Provenance, meta: dict) -> None:
    unit = meta.get("unit", "-")
    unit_text = "" if unit in ("-", None) else f" {unit}"
    choices = meta.get("choices")
    if choices is not None and value not in choices:
        raise CaseError(where(key), key, f"value {value!r} is not allowed; expected one of {list(choices)}")
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        reason = f" ({meta['why']})" if meta.get("why") else ""
        for bound, holds, text in (("gt", lambda b: value > b, "non-physical value {v}; expected > {b}"),
                                   ("ge", lambda b: value >= b, "non-physical value {v}; expected >= {b}"),
                                   ("lt", lambda b: value < b, "value {v} out of range; expected < {b}"),
                                   ("le", lambda b: value <= b, "value {v} out of range; expected <= {b}")):
            if meta.get(bound) is not None and not holds(meta[bound]):
                raise CaseError(where(key), key, text.format(v=f"{value!r}{unit_text}", b=meta[bound]) + reason)


_NON_NEGATIVE = {"ge": 0.0, "why": "a stiffness cannot be negative"}
"""Every spanwise distribution of the schema is a stiffness (Table 4)."""


def _distribution(value: Any, key: str, where: Provenance, meta: dict) -> Distribution:
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        number = _scalar(float, value, key, where, {**meta, **_NON_NEGATIVE})
        return Distribution(station_in=(0.0,), value=(number,))
    if not isinstance(value, dict) or set(value) != {"station_in", "value"}:
        raise CaseError(where(key), key, f"expected {_type_name(Distribution)}, found {value!r}")
    stations = convert(tuple[float, ...], value["station_in"], f"{key}.station_in", where,
                       {"ge": 0.0, "why": "a station is measured outboard from the hub center"})
    numbers = convert(tuple[float, ...], value["value"], f"{key}.value", where, {**meta, **_NON_NEGATIVE})
    if len(stations) != len(numbers) or not stations:
        raise CaseError(where(key), key, f"station_in and value must have the same non-zero length "
                        f"(found {len(stations)} and {len(numbers)})")
    if any(b <= a for a, b in zip(stations, stations[1:])):
        raise CaseError(where(key), key, f"station_in must increase strictly, found {list(stations)}")
    return Distribution(station_in=stations, value=numbers)
