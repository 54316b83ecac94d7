"""Load a case file: follow its `extends` chain, merge, expand sweeps, and build validated sub-cases."""

from __future__ import annotations

import copy
import dataclasses
import functools
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from . import airframe_table
from .c81 import read_c81
from .errors import CaseError
from .schema import CROSS_FIELD_BOUNDS, SECTIONS, CaseInfo, Model, Numerics, Reference
from .validate import build, field_types, unwrap_optional

NOT_INHERITED = ("case", "sweep", "reference", "extends")
"""Top-level keys that describe one file and never pass to a child."""

TOP_LEVEL_KEYS = ("extends", "case", "sweep", "reference", "numerics", *SECTIONS)

DATA_DIR = Path(__file__).resolve().parent / "data"
PACKAGED = {"paper": DATA_DIR / "paper", "verification": DATA_DIR / "verification"}
"""`extends = "paper:ID"` (or "verification:ID") names a packaged case by id, from a case file anywhere."""

PATH_KEYS = {("airframe", "modal", "modes_file")}
"""Keys whose string value is a file path, resolved against the file that sets it."""


@dataclass(frozen=True, kw_only=True)
class Sweep:
    """One one-parameter sweep declared by a case file."""

    name: str
    key: str
    values: tuple[Any, ...]
    scale: bool

    def member_label(self, value: Any) -> str:
        return f"{self.name}={value}"


@dataclass(frozen=True, kw_only=True)
class SubCase:
    """One analyzable configuration: a case, or one member of one of its sweeps."""

    id: str
    case_id: str
    sweep_parameter: str | None
    sweep_value: Any
    model: Model
    numerics: Numerics
    path: Path

    @property
    def member(self) -> str:
        return "" if self.sweep_parameter is None else f"{self.sweep_parameter}={self.sweep_value}"

    @property
    def missing_airfoil_tables(self) -> tuple[str, ...]:
        return tuple(r.table for r in self.model.aero.airfoils if not Path(r.table).is_file()) \
            if self.model.aero.section_model == "c81" else ()

    @property
    def status(self) -> str:
        return "waiting_for_airfoil_data" if self.missing_airfoil_tables else "ready"


@dataclass(frozen=True, kw_only=True)
class Case:
    """A resolved case file: its metadata, reference values, sweeps and sub-cases."""

    id: str
    path: Path
    info: CaseInfo
    reference: Reference | None
    sweeps: tuple[Sweep, ...]
    chain: tuple[Path, ...]
    provenance: dict[str, Path]
    data: dict
    subcases: tuple[SubCase, ...]

    @property
    def status(self) -> str:
        states = {s.status for s in self.subcases}
        return "waiting_for_airfoil_data" if "waiting_for_airfoil_data" in states else "ready"


def read_toml(path: Path) -> dict:
    try:
        with open(path, "rb") as handle:
            return tomllib.load(handle)
    except FileNotFoundError:
        raise CaseError(path, None, "file not found") from None
    except IsADirectoryError:
        raise CaseError(path, None, "is a directory; expected a TOML case file") from None
    except OSError as exc:
        raise CaseError(path, None, f"cannot be read ({exc.strerror or exc}); expected a readable TOML file") from None
    except UnicodeDecodeError as exc:
        raise CaseError(path, None, f"not UTF-8 text (byte 0x{exc.object[exc.start]:02x} at offset {exc.start}); "
                        "expected a TOML file, which is UTF-8") from None
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(path, None, f"not valid TOML: {exc}") from None


def parent_path(child: Path, parent: str) -> Path:
    """The file an `extends` value names: "paper:ID" or "verification:ID" (a packaged case by id), else a path
    relative to the child's directory."""
    kind, colon, name = parent.partition(":")
    if colon and kind in PACKAGED:
        candidate = PACKAGED[kind] / f"{name}.toml"
        if not candidate.is_file():
            known = ", ".join(p.stem for p in sorted(PACKAGED[kind].glob("*.toml")))
            raise CaseError(child, "extends", f"no {kind} case '{name}'; expected one of: {known}")
        return candidate.resolve()
    return (child.parent / parent).resolve()


def extends_chain(path: Path) -> list[tuple[Path, dict]]:
    """The files of the `extends` chain, root first, each with its parsed data."""
    chain: list[tuple[Path, dict]] = []
    seen: list[Path] = []
    current: Path | None = path.resolve()
    child: Path | None = None
    while current is not None:
        if current in seen:
            loop = " -> ".join(p.name for p in [*seen, current])
            raise CaseError(child, "extends", f"cycle in the extends chain: {loop}")
        if not current.is_file():
            if child is None:
                raise CaseError(current, None, "is a directory; expected a TOML case file" if current.is_dir()
                                else "file not found")
            raise CaseError(child, "extends", f"parent case '{current}' does not exist")
        seen.append(current)
        data = read_toml(current)
        parent = data.get("extends")
        if parent is not None and not isinstance(parent, str):
            raise CaseError(current, "extends", f"expected a relative path or \"paper:CASE_ID\", found {parent!r}")
        chain.append((current, data))
        child, current = current, parent_path(current, parent) if parent else None
    return chain[::-1]


def _absolutize_paths(data: dict, path: Path) -> dict:
    """Resolve file references against the directory of the file that names them."""
    data = copy.deepcopy(data)
    for keys in PATH_KEYS:
        node = data
        for k in keys[:-1]:
            node = node.get(k) if isinstance(node, dict) else None
        if isinstance(node, dict) and isinstance(node.get(keys[-1]), str):
            node[keys[-1]] = str((path.parent / node[keys[-1]]).resolve())
    regions = data.get("aero", {}).get("airfoils") if isinstance(data.get("aero"), dict) else None
    if isinstance(regions, list):
        for region in regions:
            if isinstance(region, dict) and isinstance(region.get("table"), str):
                region["table"] = str((path.parent / region["table"]).resolve())
    return data


def _merge_into(target: dict, source: dict, path: Path, provenance: dict[str, Path], prefix: str = "") -> None:
    for key, value in source.items():
        full = f"{prefix}{key}"
        if isinstance(value, dict) and isinstance(target.get(key), dict):
            _merge_into(target[key], value, path, provenance, f"{full}.")
        else:
            for old in [k for k in provenance if k == full or k.startswith(full + ".")]:
                del provenance[old]
            target[key] = copy.deepcopy(value)
            _record(value, full, path, provenance)


def _record(value: Any, key: str, path: Path, provenance: dict[str, Path]) -> None:
    if isinstance(value, dict) and value and set(value) != {"station_in", "value"}:
        for k, v in value.items():
            _record(v, f"{key}.{k}", path, provenance)
    else:
        provenance[key] = path


def merged_data(chain: list[tuple[Path, dict]]) -> tuple[dict, dict[str, Path]]:
    """Deep-merge the chain (child wins), recording which file set each leaf key."""
    merged: dict = {}
    provenance: dict[str, Path] = {}
    last = len(chain) - 1
    for index, (path, data) in enumerate(chain):
        for key in data:
            if key not in TOP_LEVEL_KEYS:
                raise CaseError(path, key, f"unknown key; expected one of: {', '.join(TOP_LEVEL_KEYS)}")
        inherited = {k: v for k, v in data.items() if index == last or k not in NOT_INHERITED}
        _merge_into(merged, _absolutize_paths(inherited, path), path, provenance)
    return merged, provenance


def _where(provenance: dict[str, Path], fallback: Path):
    def where(key: str) -> Path:
        probe = key.split("[")[0]
        while probe:
            if probe in provenance:
                return provenance[probe]
            hits = [p for k, p in provenance.items() if k.startswith(probe + ".")]
            if hits:
                return hits[-1]
            probe = probe.rpartition(".")[0]
        return fallback
    return where


def _get(data: dict, dotted: str) -> Any:
    node: Any = data
    for part in dotted.split("."):
        if not isinstance(node, dict) or part not in node:
            raise KeyError(dotted)
        node = node[part]
    return node


def _set(data: dict, dotted: str, value: Any) -> None:
    parts = dotted.split(".")
    node = data
    for part in parts[:-1]:
        node = node.setdefault(part, {})
    node[parts[-1]] = value


def schema_field(dotted: str) -> tuple[dataclasses.Field, Any] | None:
    """(field, its type with Optional unwrapped) of the physical-model field a dotted key names, or None."""
    parts = dotted.split(".")
    cls = SECTIONS.get(parts[0])
    found = None
    for part in parts[1:]:
        if cls is None or not dataclasses.is_dataclass(cls):
            return None
        match = [f for f in dataclasses.fields(cls) if f.name == part]
        if not match:
            return None
        tp, _ = unwrap_optional(field_types(cls)[part])
        found = (match[0], tp)
        cls = tp if dataclasses.is_dataclass(tp) else None
    return found


def parse_sweeps(raw: Any, path: Path) -> tuple[Sweep, ...]:
    if raw is None:
        return ()
    if not isinstance(raw, list):
        raise CaseError(path, "sweep", "expected an array of tables ([[sweep]])")
    sweeps = []
    for i, item in enumerate(raw):
        key_path = f"sweep[{i}]"
        if not isinstance(item, dict):
            raise CaseError(path, key_path, "expected a table")
        unknown = set(item) - {"key", "values", "scale", "name"}
        if unknown:
            raise CaseError(path, f"{key_path}.{sorted(unknown)[0]}",
                            "unknown key; expected key, values or scale, name")
        key = item.get("key")
        if not isinstance(key, str):
            raise CaseError(path, f"{key_path}.key", "required: the dotted key of the swept parameter")
        if schema_field(key) is None:
            raise CaseError(path, f"{key_path}.key", f"'{key}' is not a parameter of the physical model")
        has_values, has_scale = "values" in item, "scale" in item
        if has_values == has_scale:
            raise CaseError(path, key_path, "give exactly one of 'values' (absolute) or 'scale' (factors)")
        values = item["values"] if has_values else item["scale"]
        if not isinstance(values, list) or not values:
            raise CaseError(path, f"{key_path}.{'values' if has_values else 'scale'}", "expected a non-empty list")
        if has_scale and not all(isinstance(v, (int, float)) and not isinstance(v, bool) and v > 0 for v in values):
            raise CaseError(path, f"{key_path}.scale", f"scale factors must be positive numbers, found {values!r}")
        default_name = key.rsplit(".", 1)[-1] + ("_scale" if has_scale else "")
        name = item.get("name", default_name)
        if not isinstance(name, str) or not name.isidentifier():
            raise CaseError(path, f"{key_path}.name", f"expected an identifier, found {name!r}")
        labels = [f"{name}={v}" for v in values]
        if len(set(labels)) != len(labels):
            raise CaseError(path, key_path, f"repeated sweep values {values!r}")
        sweeps.append(Sweep(name=name, key=key, values=tuple(values), scale=has_scale))
    names = [s.name for s in sweeps]
    if len(set(names)) != len(names):
        raise CaseError(path, "sweep", f"two sweeps share the name in {names}; give one a distinct 'name'")
    return tuple(sweeps)


def _apply_sweep(data: dict, sweep: Sweep, value: Any, path: Path) -> dict:
    data = copy.deepcopy(data)
    if not sweep.scale:
        _set(data, sweep.key, value)
        return data
    try:
        current = _get(data, sweep.key)
    except KeyError:
        raise CaseError(path, sweep.key, "a scale sweep needs the parameter set explicitly in the case chain") from None
    if isinstance(current, dict) and "value" in current:
        current = {**current, "value": [v * value for v in current["value"]]}
    elif isinstance(current, (int, float)):
        current = current * value
    else:
        raise CaseError(path, sweep.key, f"cannot scale {current!r}")
    _set(data, sweep.key, current)
    return data


def build_model(data: dict, where, path: Path) -> Model:
    sections = {}
    for name, cls in SECTIONS.items():
        sections[name] = build(cls, data.get(name, {}), name, where)
    airframe = sections["airframe"]
    if airframe.model == "modal":
        if airframe.modal is None:
            raise CaseError(where("airframe"), "airframe.modal", "required when airframe.model = 'modal'")
        modes = airframe_table.read_modes(Path(airframe.modal.modes_file))
        sections["airframe"] = dataclasses.replace(airframe, modal=dataclasses.replace(airframe.modal, modes=modes))
    rotor = sections["rotor"]
    if rotor.blade_model == "elastic":
        if rotor.elastic is None:
            raise CaseError(where("rotor"), "rotor.elastic", "required when rotor.blade_model = 'elastic'")
        if rotor.load_path != "dual":
            raise CaseError(where("rotor.load_path"), "rotor.load_path",
                            "the elastic rotor (Table 4) is defined for the dual load path only")
    aero = sections["aero"]
    if aero.loads != "none" and "collective_deg" in data.get("operating", {}):
        raise CaseError(where("operating.collective_deg"), "operating.collective_deg",
                        "only used in vacuum (aero.loads = 'none'); with air loads the zero-torque trim finds the "
                        "collective")
    if aero.section_model == "c81":
        _check_airfoils(aero, where)
    model = Model(**sections)
    _check_cross_field_bounds(model, where)
    return model


def _check_cross_field_bounds(model: Model, where) -> None:
    """Every bound of schema.CROSS_FIELD_BOUNDS that is in force, with its reason quoted when it fails."""
    for bound in CROSS_FIELD_BOUNDS:
        if not bound.applies(model):
            continue
        limit = bound.limit(model)
        for value in bound.values(model):
            if bound.broken_by(value, limit):
                raise CaseError(where(bound.key), bound.key,
                                f"value {value!r} out of range; expected {bound.relation.replace('x', 'value')} "
                                f"{bound.expected} = {limit:.6g} {bound.unit} here ({bound.why})")


@functools.lru_cache(maxsize=64)
def _readable_c81(path: str, mtime_ns: int) -> None:
    read_c81(path)


def _check_airfoils(aero, where) -> None:
    """Regions cover the aerodynamic span; every table that exists parses (a missing one means waiting for data)."""
    for i, region in enumerate(aero.airfoils):
        table = Path(region.table)
        if table.is_file():
            try:
                _readable_c81(str(table), table.stat().st_mtime_ns)
            except CaseError as exc:
                raise CaseError(where("aero.airfoils"), f"aero.airfoils[{i}].table", f"unreadable C81 table: {exc}") \
                    from None
    regions = sorted(aero.airfoils, key=lambda r: r.r_over_R_start)
    if not regions:
        raise CaseError(where("aero.airfoils"), "aero.airfoils", "required when aero.section_model = 'c81'")
    edge = aero.root_cutout_r_over_R
    for region in regions:
        if region.r_over_R_end <= region.r_over_R_start:
            raise CaseError(where("aero.airfoils"), "aero.airfoils", f"region {region.table} ends before it starts")
        if abs(region.r_over_R_start - edge) > 1e-9:
            raise CaseError(where("aero.airfoils"), "aero.airfoils",
                            f"regions must cover the span from the root cutout to the tip without gaps; "
                            f"a region starts at {region.r_over_R_start} where {edge} was expected")
        edge = region.r_over_R_end
    if abs(edge - 1.0) > 1e-9:
        raise CaseError(where("aero.airfoils"), "aero.airfoils", f"regions end at r/R = {edge}, expected 1.0")


def load_case(path: str | Path, overrides: dict[str, Any] | None = None, override_source: Path | None = None) -> Case:
    """Load, merge, validate and expand one case file.

    ``overrides`` (dotted model key -> TOML value) are set over the merged data before the sweeps expand (an
    alternative reading of an assumption, cases.assumptions); errors in them name ``override_source``."""
    path = Path(path).resolve()
    chain = extends_chain(path)
    data, provenance = merged_data(chain)
    for key, value in (overrides or {}).items():
        _set(data, key, copy.deepcopy(value))
        provenance[key] = Path(override_source or path)
    where = _where(provenance, path)
    info = build(CaseInfo, data.get("case", {}), "case", where)
    reference = build(Reference, data["reference"], "reference", where) if "reference" in data else None
    numerics = build(Numerics, data.get("numerics", {}), "numerics", where)
    sweeps = parse_sweeps(data.get("sweep"), path)
    case_id = path.stem
    subcases = []
    model_data = {k: v for k, v in data.items() if k in SECTIONS}
    if not sweeps:
        subcases.append(SubCase(id=case_id, case_id=case_id, sweep_parameter=None, sweep_value=None,
                                model=build_model(model_data, where, path), numerics=numerics, path=path))
    for sweep in sweeps:
        for value in sweep.values:
            member = _apply_sweep(model_data, sweep, value, path)
            sub_where = lambda key, s=sweep: path if key == s.key else where(key)
            subcases.append(SubCase(id=f"{case_id}[{sweep.member_label(value)}]", case_id=case_id,
                                    sweep_parameter=sweep.name, sweep_value=value,
                                    model=build_model(member, sub_where, path), numerics=numerics, path=path))
    if reference is not None:
        _check_reference_members(reference, subcases, path)
    return Case(id=case_id, path=path, info=info, reference=reference, sweeps=sweeps,
                chain=tuple(p for p, _ in chain), provenance=provenance, data=data, subcases=tuple(subcases))


def _check_reference_members(reference: Reference, subcases: list[SubCase], path: Path) -> None:
    members = {s.member for s in subcases}
    for i, ref in enumerate(reference.flutter):
        key = f"reference.flutter[{i}]"
        if ref.member not in members:
            raise CaseError(path, f"{key}.member",
                            f"'{ref.member}' is not a sub-case; expected one of {sorted(members)}")
        if ref.kind == "absolute" and ref.speed_kt is None:
            raise CaseError(path, f"{key}.speed_kt", "required for kind = 'absolute'")
        if ref.kind == "relative":
            if ref.delta_speed_kt is None:
                raise CaseError(path, f"{key}.delta_speed_kt", "required for kind = 'relative'")
            if ref.relative_to not in members:
                raise CaseError(path, f"{key}.relative_to", f"'{ref.relative_to}' is not a sub-case")
