"""Fuzzing as a test: mutated paper cases either load as a valid case or raise CaseError, nothing else.

Hypothesis mutates the paper case files (values of every type, extreme and non-finite numbers, missing and
unknown keys, sweeps), writes each mutant as a TOML file outside the package (its `extends` turned into
"paper:ID"), and loads it. Derandomized with a fixed example count, so every run tries the same cases: about
5 s here (250 examples at ~20 ms each, on a busy 2-core machine).
"""

from __future__ import annotations

import dataclasses
import json
import math
import tempfile
import tomllib
from pathlib import Path

import pytest

hypothesis = pytest.importorskip("hypothesis", reason="the test extra is not installed (pip install -e '.[test]')")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from cases import CaseError, load_case, schema  # noqa: E402
from cases.catalog import paper_case_paths  # noqa: E402
from cases.loader import PATH_KEYS  # noqa: E402
from cases.validate import field_types, unwrap_optional  # noqa: E402

EXAMPLES = 250


def _schema_keys(cls, prefix: str) -> list[str]:
    """Every dotted key of the case language under a section (leaves and tables)."""
    keys = []
    hints = field_types(cls)
    for f in dataclasses.fields(cls):
        key = f"{prefix}.{f.name}"
        keys.append(key)
        tp, _ = unwrap_optional(hints[f.name])
        if dataclasses.is_dataclass(tp) and tp is not schema.Distribution:
            keys += _schema_keys(tp, key)
    return keys


SCHEMA_KEYS = [k for name, cls in {**schema.SECTIONS, "numerics": schema.Numerics}.items()
               for k in _schema_keys(cls, name)] + ["case.title", "reference.followed_mode"]
PAPER = {p.stem: p for p in paper_case_paths()}


def _portable(data: dict, path: Path) -> dict:
    """The file's data made loadable from anywhere: extends by paper id, file references absolute."""
    data = json.loads(json.dumps(data, default=str, allow_nan=True))
    if isinstance(data.get("extends"), str):
        data["extends"] = "paper:" + Path(data["extends"]).stem
    for keys in PATH_KEYS:
        node = data
        for k in keys[:-1]:
            node = node.get(k, {}) if isinstance(node, dict) else {}
        if isinstance(node, dict) and isinstance(node.get(keys[-1]), str):
            node[keys[-1]] = str((path.parent / node[keys[-1]]).resolve())
    for region in data.get("aero", {}).get("airfoils", []) if isinstance(data.get("aero"), dict) else []:
        if isinstance(region, dict) and isinstance(region.get("table"), str):
            region["table"] = str((path.parent / region["table"]).resolve())
    return data


BASES = {stem: _portable(tomllib.loads(p.read_text()), p) for stem, p in PAPER.items()}

EXTREMES = [math.inf, -math.inf, math.nan, 1e308, -1e308, 9223372036854775807, -9223372036854775808, 2 ** 70,
            0, -0.0, 5e-324, 1e15, 1.0000001e15, -1, 1, 0.5, 1e-9]

scalars = st.one_of(
    st.sampled_from(EXTREMES),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(2 ** 64), max_value=2 ** 64),
    st.booleans(),
    st.text(max_size=8),
    st.sampled_from(["linear", "c81", "none", "dual", "elastic", "modal", "fixed", "rigid_pylon", "paper:nothing"]),
)
values = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                       st.dictionaries(st.sampled_from(["station_in", "value", "x"]),
                                                                       inner, max_size=3)), max_leaves=6)


def _set(data: dict, dotted: str, value) -> None:
    node = data
    parts = dotted.split(".")
    for part in parts[:-1]:
        if not isinstance(node.get(part), dict):
            node[part] = {}
        node = node[part]
    node[parts[-1]] = value


def _delete(data: dict, dotted: str) -> None:
    node = data
    parts = dotted.split(".")
    for part in parts[:-1]:
        node = node.get(part)
        if not isinstance(node, dict):
            return
    node.pop(parts[-1], None)


@st.composite
def mutants(draw) -> dict:
    stem = draw(st.sampled_from(sorted(BASES)))
    data = json.loads(json.dumps(BASES[stem], allow_nan=True))
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["set", "set", "set", "delete", "unknown", "sweep", "speeds", "extends"]))
        key = draw(st.sampled_from(SCHEMA_KEYS))
        if kind == "set":
            _set(data, key, draw(values))
        elif kind == "delete":
            _delete(data, draw(st.sampled_from(SCHEMA_KEYS + ["extends", "case", "operating", "sweep"])))
        elif kind == "unknown":
            _set(data, key.rsplit(".", 1)[0] + "." + draw(st.sampled_from(["chrod_in", "x", "speeds"])), draw(values))
        elif kind == "sweep":
            sweep = {"key": draw(st.one_of(st.sampled_from(SCHEMA_KEYS), st.text(max_size=6)))}
            sweep[draw(st.sampled_from(["values", "scale"]))] = draw(st.lists(scalars, max_size=4))
            if draw(st.booleans()):
                sweep["name"] = draw(st.one_of(st.text(max_size=5), st.just("twin")))
            data["sweep"] = data.get("sweep", [])[:1] + [sweep] if isinstance(data.get("sweep"), list) else [sweep]
        elif kind == "speeds":
            _set(data, "operating.speeds_kt", draw(st.lists(st.one_of(st.floats(-10, 3000), st.sampled_from(EXTREMES)),
                                                            max_size=5)))
        else:
            data["extends"] = draw(st.sampled_from(["paper:" + s for s in sorted(PAPER)] + ["paper:nope", "nope.toml",
                                                                                         7, ""]))
    return data


def _toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf") if math.isinf(value) else repr(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return "{" + ", ".join(f"{json.dumps(k)} = {_toml_value(v)}" for k, v in value.items()) + "}"


def to_toml(data: dict) -> str:
    """Every top-level key as one `"key" = value` line (inline tables): valid TOML for any nesting."""
    return "".join(f"{json.dumps(k)} = {_toml_value(v)}\n" for k, v in data.items())


def assert_valid(case) -> None:
    """What loaded is a valid case by the schema's own declarations, re-checked here field by field."""
    assert case.subcases
    for sub in case.subcases:
        for section in ("operating", "rotor", "aero", "airframe"):
            _check(getattr(sub.model, section))
        _check(sub.numerics)
        for bound in schema.CROSS_FIELD_BOUNDS:
            if bound.applies(sub.model):
                assert not any(bound.broken_by(v, bound.limit(sub.model)) for v in bound.values(sub.model)), bound.key


def _check(obj) -> None:
    for f in dataclasses.fields(obj):
        value, meta = getattr(obj, f.name), f.metadata
        if dataclasses.is_dataclass(value) and not isinstance(value, schema.Distribution):
            _check(value)
            continue
        if isinstance(value, schema.Distribution):
            numbers = (*value.station_in, *value.value)
        elif isinstance(value, tuple):
            if meta.get("min_items"):
                assert len(value) >= meta["min_items"], f.name
            if value and dataclasses.is_dataclass(value[0]):
                for item in value:
                    _check(item)
                continue
            numbers = value
        else:
            numbers = (value,)
        for x in numbers:
            if isinstance(x, bool) or not isinstance(x, (int, float)):
                if meta.get("choices") and x is not None:
                    assert x in meta["choices"], f.name
                continue
            assert not math.isnan(x), f.name
            assert math.isfinite(x) or meta.get("allow_inf"), (f.name, x)
            assert not math.isfinite(x) or abs(x) <= schema.MAGNITUDE_LIMIT, (f.name, x)
            for bound, holds in (("gt", lambda b, x=x: x > b), ("ge", lambda b, x=x: x >= b),
                                 ("lt", lambda b, x=x: x < b), ("le", lambda b, x=x: x <= b)):
                if meta.get(bound) is not None and not isinstance(value, schema.Distribution):
                    assert holds(meta[bound]), (f.name, x, bound)


@settings(max_examples=EXAMPLES, derandomize=True, database=None, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(mutants())
def test_a_mutated_paper_case_loads_valid_or_raises_case_error(data):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "mutant.toml"
        path.write_text(to_toml(data), encoding="utf-8")
        try:
            case = load_case(path)
        except CaseError as exc:
            assert str(exc).strip() and "\n" not in str(exc)   # one paragraph for a person
            return
        assert_valid(case)


def test_the_unmutated_portable_paper_cases_load():
    # the fuzz's starting points are valid: a mutator whose bases never loaded would only ever test refusals
    with tempfile.TemporaryDirectory() as folder:
        for stem, data in BASES.items():
            path = Path(folder) / f"{stem}.toml"
            path.write_text(to_toml(data), encoding="utf-8")
            assert_valid(load_case(path))
