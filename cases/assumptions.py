"""The readings of ASSUMPTIONS.md as data: each one's case fields, chosen values and alternative readings.

``cases/data/paper/assumptions.toml`` holds one record per entry of ASSUMPTIONS.md. ``load_assumptions`` reads
and validates it: every field is a field of the physical model, every value passes that field's type and bounds
(cases.validate, the loader's own checks), and the ids are exactly those of ASSUMPTIONS.md. ``applicability``
says whether an alternative can change a case (or why it is skipped) and ``apply`` loads the case under it.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .catalog import PAPER_DIR
from .errors import CaseError
from .hashing import model_hash
from .loader import Case, SubCase, load_case, read_toml, schema_field
from .validate import convert

RECORDS_FILE = PAPER_DIR / "assumptions.toml"
MARKDOWN_FILE = PAPER_DIR / "ASSUMPTIONS.md"

_ID = re.compile(r"^\*\*(A-[A-Z0-9]+)[:\s]|^#+ .*\((A-[A-Z0-9]+)\)\s*$", re.MULTILINE)
"""An entry of ASSUMPTIONS.md starts with its id in bold (**A-ROT: ...**) or ends its heading ("## ... (A-NUM)")."""

RECORD_KEYS = {"id", "fields", "chosen", "alternative", "no_alternative"}
ALTERNATIVE_KEYS = {"name", "set", "applies_when", "reason", "available", "needs"}


@dataclass(frozen=True, kw_only=True)
class Alternative:
    """Another reading of one assumption: the field values it sets, and when it applies."""

    assumption: str
    name: str
    reason: str
    settings: dict[str, Any]
    """Dotted model key -> TOML value, applied over the case's own."""
    applies_when: dict[str, Any]
    """Dotted model key -> the value a sub-case must have for the alternative to apply."""
    available: bool = True
    needs: str = ""
    """What is missing before an unavailable alternative can be run."""

    @property
    def label(self) -> str:
        return f"{self.assumption}:{self.name}"


@dataclass(frozen=True, kw_only=True)
class Assumption:
    id: str
    fields: tuple[str, ...]
    chosen: dict[str, Any]
    alternatives: tuple[Alternative, ...]
    no_alternative: str = ""


def markdown_ids(path: Path = MARKDOWN_FILE) -> list[str]:
    """The assumption ids ASSUMPTIONS.md defines, in its order."""
    found = _ID.findall(Path(path).read_text(encoding="utf-8"))
    return list(dict.fromkeys(bold or heading for bold, heading in found))


def field_spec(dotted: str) -> tuple[Any, dict] | None:
    """(type, metadata) of the physical-model field a dotted key names, or None."""
    found = schema_field(dotted)
    return None if found is None else (found[1], dict(found[0].metadata))


def _check_values(values: Any, path: Path, key: str) -> dict[str, Any]:
    if not isinstance(values, dict):
        raise CaseError(path, key, f"expected a table of field = value, found {values!r}")
    for dotted, value in values.items():
        spec = field_spec(dotted)
        if spec is None:
            raise CaseError(path, f"{key}.{dotted}", "unknown field; expected a dotted key of the physical model "
                            "(e.g. aero.inflow; see `whirlpair show`)")
        tp, meta = spec
        try:
            convert(tp, value, dotted, lambda _key: path, meta)
        except CaseError as exc:
            raise CaseError(path, f"{key}.{dotted}", exc.problem) from None
    return dict(values)


def _text(item: dict, name: str, path: Path, key: str, required: bool = True) -> str:
    value = item.get(name, "")
    if not isinstance(value, str) or (required and not value.strip()):
        raise CaseError(path, f"{key}.{name}", f"expected a non-empty string, found {value!r}")
    return value


def _check_table(item: Any, allowed: set[str], what: str, path: Path, key: str) -> None:
    """A TOML table (``what`` names it in the message) whose keys are all ``allowed``."""
    if not isinstance(item, dict):
        raise CaseError(path, key, f"expected a table ({what})")
    unknown = sorted(set(item) - allowed)
    if unknown:
        raise CaseError(path, f"{key}.{unknown[0]}", f"unknown key; expected one of {sorted(allowed)}")


def _alternative(item: Any, assumption: str, path: Path, key: str) -> Alternative:
    _check_table(item, ALTERNATIVE_KEYS, "[[assumption.alternative]]", path, key)
    name = _text(item, "name", path, key)
    available = item.get("available", True)
    if not isinstance(available, bool):
        raise CaseError(path, f"{key}.available", f"expected true or false, found {available!r}")
    settings = _check_values(item.get("set", {}), path, f"{key}.set")
    if available and not settings:
        raise CaseError(path, f"{key}.set", "an available alternative sets at least one field")
    needs = _text(item, "needs", path, key, required=not available)
    return Alternative(assumption=assumption, name=name, reason=_text(item, "reason", path, key),
                       settings=settings, applies_when=_check_values(item.get("applies_when", {}), path,
                                                                      f"{key}.applies_when"),
                       available=available, needs=needs)


def _record(item: Any, index: int, path: Path, known: list[str]) -> Assumption:
    key = f"assumption[{index}]"
    _check_table(item, RECORD_KEYS, "[[assumption]]", path, key)
    ident = _text(item, "id", path, key)
    if ident not in known:
        raise CaseError(path, f"{key}.id", f"'{ident}' is not an assumption of ASSUMPTIONS.md (its ids: "
                        f"{', '.join(known)})")
    key = f"assumption[{ident}]"
    fields = item.get("fields", [])
    if not isinstance(fields, list) or not all(isinstance(f, str) for f in fields):
        raise CaseError(path, f"{key}.fields", f"expected a list of dotted field keys, found {fields!r}")
    for dotted in fields:
        if field_spec(dotted) is None:
            raise CaseError(path, f"{key}.fields", f"unknown field '{dotted}'; expected a dotted key of the physical "
                            "model")
    chosen = _check_values(item.get("chosen", {}), path, f"{key}.chosen")
    raw = item.get("alternative", [])
    if not isinstance(raw, list):
        raise CaseError(path, f"{key}.alternative", "expected an array of tables ([[assumption.alternative]])")
    alternatives = tuple(_alternative(a, ident, path, f"{key}.alternative[{i}]") for i, a in enumerate(raw))
    names = [a.name for a in alternatives]
    if len(set(names)) != len(names):
        raise CaseError(path, f"{key}.alternative", f"two alternatives share a name in {names}")
    for alt in alternatives:
        stray = sorted(set(alt.settings) - set(fields))
        if stray:
            raise CaseError(path, f"{key}.alternative[{alt.name}].set", f"field '{stray[0]}' is not one of the "
                            f"assumption's fields {fields}")
    no_alternative = _text(item, "no_alternative", path, key, required=not alternatives)
    return Assumption(id=ident, fields=tuple(fields), chosen=chosen, alternatives=alternatives,
                      no_alternative=no_alternative)


def load_assumptions(path: Path | str = RECORDS_FILE, markdown: Path | str = MARKDOWN_FILE) -> tuple[Assumption, ...]:
    """Every record, validated; ASSUMPTIONS.md and the records must list the same ids (CaseError otherwise)."""
    path = Path(path)
    data = read_toml(path)
    unknown = sorted(set(data) - {"assumption"})
    if unknown:
        raise CaseError(path, unknown[0], "unknown key; expected [[assumption]] tables only")
    raw = data.get("assumption", [])
    if not isinstance(raw, list):
        raise CaseError(path, "assumption", "expected an array of tables ([[assumption]])")
    known = markdown_ids(Path(markdown))
    records = tuple(_record(item, i, path, known) for i, item in enumerate(raw))
    ids = [r.id for r in records]
    repeated = sorted({i for i in ids if ids.count(i) > 1})
    if repeated:
        raise CaseError(path, "assumption", f"'{repeated[0]}' has more than one record")
    missing = [i for i in known if i not in ids]
    if missing:
        raise CaseError(path, "assumption", f"no record for {', '.join(missing)} (ASSUMPTIONS.md lists them)")
    return records


def alternatives(records: tuple[Assumption, ...]) -> list[Alternative]:
    return [a for r in records for a in r.alternatives]


def model_value(sub: SubCase, dotted: str) -> Any:
    """The resolved value of a dotted key in one sub-case (None where a parent section is absent)."""
    node: Any = sub.model
    for part in dotted.split("."):
        if node is None:
            return None
        node = getattr(node, part)
    return node


def _holds(sub: SubCase, dotted: str, wanted: Any) -> bool:
    return model_value(sub, dotted) == wanted


def applicability(alternative: Alternative, case: Case) -> str:
    """Why the alternative is skipped for this case ('' when it applies to at least one sub-case)."""
    if not alternative.available:
        return f"not yet available: {alternative.needs}"
    swept = [s.key for s in case.sweeps if s.key in alternative.settings]
    if swept:
        return f"the case sweeps {swept[0]}: its own sub-cases carry this reading"
    applies = [s for s in case.subcases if all(_holds(s, k, v) for k, v in alternative.applies_when.items())]
    if not applies:
        condition = ", ".join(f"{k} = {v!r}" for k, v in alternative.applies_when.items())
        return f"applies only where {condition}"
    return ""


def swept_pair(alternative: Alternative, chosen: dict[str, Any], case: Case) -> tuple[SubCase, SubCase] | None:
    """Where the case itself sweeps the alternative's one field over both the chosen and the alternative value
    (Fig. 6 runs both rotor-mass accountings): (the member with the chosen value, the member with the
    alternative's). The alternative's result is then that member's; None otherwise."""
    if not alternative.available or len(alternative.settings) != 1:
        return None
    (key, value), = alternative.settings.items()
    sweep = next((s for s in case.sweeps if s.key == key and not s.scale), None)
    if sweep is None or key not in chosen:
        return None
    members = {s.sweep_value: s for s in case.subcases if s.sweep_parameter == sweep.name}
    if chosen[key] in members and value in members:
        return members[chosen[key]], members[value]
    return None


def apply(alternative: Alternative, case: Case, records_file: Path = RECORDS_FILE) -> Case:
    """The case loaded with the alternative's field values over its own (errors name the records file)."""
    return load_case(case.path, overrides=alternative.settings, override_source=records_file)


def changed_subcases(alternative: Alternative, case: Case, altered: Case) -> list[tuple[SubCase, SubCase]]:
    """(baseline, altered) sub-case pairs the alternative applies to and changes (by the model hash)."""
    pairs = []
    for base, other in zip(case.subcases, altered.subcases, strict=True):
        if all(_holds(base, k, v) for k, v in alternative.applies_when.items()) \
                and model_hash(base) != model_hash(other):
            pairs.append((base, other))
    return pairs
