"""Content hashes of resolved cases: stable across key order and formatting, for provenance and caching."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from pathlib import Path
from typing import Any

from .loader import SubCase


def _canonical(value: Any) -> Any:
    if dataclasses.is_dataclass(value):
        return {f.name: _canonical(getattr(value, f.name)) for f in dataclasses.fields(value)
                if f.metadata.get("physical", True)}
    if isinstance(value, (list, tuple)):
        return [_canonical(v) for v in value]
    if isinstance(value, float):
        return repr(value) if not math.isfinite(value) else value
    return value


def _file_digest(path: str) -> str:
    p = Path(path)
    return hashlib.sha256(p.read_bytes()).hexdigest() if p.is_file() else f"missing:{p.name}"


def model_dict(subcase: SubCase) -> dict:
    """The physical model as plain data; file references are replaced by their contents' digests."""
    data = _canonical(subcase.model)
    for region in data["aero"]["airfoils"]:
        region["table"] = _file_digest(region["table"])
    if data["airframe"]["modal"] is not None:
        data["airframe"]["modal"]["modes_file"] = None  # its content is in `modes`
    return data


def _digest(data: Any) -> str:
    text = json.dumps(data, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def model_hash(subcase: SubCase) -> str:
    """Hash of the physical model alone."""
    return _digest(model_dict(subcase))


def solver_hash(subcase: SubCase, solver: str, numerics_section: str | None = None) -> str:
    """Hash of the physical model plus the numerics section a solver reads: ``numerics_section``, else the one
    named like the solver ('modal', 'fem'); a solver of another name without a section has none."""
    numerics = numerics_of(subcase, solver, numerics_section)
    return _digest({"model": model_hash(subcase), "solver": solver,
                    "numerics": None if numerics is None else _canonical(numerics)})


def numerics_of(subcase: SubCase, solver: str, numerics_section: str | None = None):
    """The numerics dataclass a solver reads (see solver_hash), or None."""
    return getattr(subcase.numerics, numerics_section or solver, None)
