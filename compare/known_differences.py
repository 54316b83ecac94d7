"""The parity failures whose cause is found and stated (cases/data/paper/known_differences.toml): read, checked,
and looked up by sub-case. A known difference does not pass parity; the report and the slow parity suite name it."""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path

from cases.catalog import PAPER_DIR

KNOWN_DIFFERENCES_FILE = PAPER_DIR / "known_differences.toml"
_FIELDS = {"subcases", "cause", "evidence"}


class KnownDifferenceError(ValueError):
    """The file is malformed: the message names the file, the entry and the problem."""


@dataclass(frozen=True)
class KnownDifference:
    subcases: tuple[str, ...]
    cause: str
    evidence: str


def load_known_differences(path: Path = KNOWN_DIFFERENCES_FILE,
                           known_subcases: set[str] | None = None) -> dict[str, KnownDifference]:
    """Sub-case id -> its known difference; every entry needs all fields, each sub-case one entry, and (when
    known_subcases is given) an id that exists."""
    with open(path, "rb") as handle:
        raw = tomllib.load(handle).get("difference", [])
    found: dict[str, KnownDifference] = {}
    for i, entry in enumerate(raw, start=1):
        fields = set(entry)
        if fields != _FIELDS:
            problem = [f"unknown field(s) {', '.join(sorted(fields - _FIELDS))}"] if fields - _FIELDS else []
            problem += [f"missing {', '.join(sorted(_FIELDS - fields))}"] if _FIELDS - fields else []
            raise KnownDifferenceError(f"{path.name}: difference #{i}: {'; '.join(problem)}")
        if not isinstance(entry["subcases"], list) or not entry["subcases"]:
            raise KnownDifferenceError(f"{path.name}: difference #{i}: subcases must be a non-empty list of ids")
        difference = KnownDifference(tuple(entry["subcases"]), entry["cause"].strip(), entry["evidence"].strip())
        for sub in difference.subcases:
            if known_subcases is not None and sub not in known_subcases:
                raise KnownDifferenceError(f"{path.name}: difference #{i}: no sub-case {sub!r}")
            if sub in found:
                raise KnownDifferenceError(f"{path.name}: difference #{i}: {sub} is listed twice")
            found[sub] = difference
    return found
