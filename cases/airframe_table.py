"""Reader and writer of airframe modal tables (paper Table 3 layout) stored as TOML."""

from __future__ import annotations

import json
import tomllib
from collections.abc import Sequence
from pathlib import Path

from .errors import CaseError
from .schema import AirframeMode
from .validate import build

SHAPE_KEYS = ("x_in", "y_in", "z_in", "theta_x_rad", "theta_y_rad", "theta_z_rad")


def read_modes(path: Path) -> tuple[AirframeMode, ...]:
    """Read ``[[mode]]`` entries: name, frequency_hz and the six hub shape components per unit modal coordinate."""
    try:
        with open(path, "rb") as handle:
            data = tomllib.load(handle)
    except FileNotFoundError:
        raise CaseError(path, None, "airframe modal table not found") from None
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(path, None, f"not valid TOML: {exc}") from None
    unknown = set(data) - {"mode", "source", "units", "generalized_mass_lb_in_s2"}
    if unknown:
        raise CaseError(path, sorted(unknown)[0],
                        "unknown key; expected mode, source, units, generalized_mass_lb_in_s2")
    if data.get("generalized_mass_lb_in_s2", 1.0) != 1.0:
        raise CaseError(path, "generalized_mass_lb_in_s2",
                        "modes must be normalized to unit generalized mass (Table 3)")
    raw = data.get("mode")
    if not isinstance(raw, list) or not raw:
        raise CaseError(path, "mode", "expected at least one [[mode]] table")
    modes = tuple(build(AirframeMode, m, f"mode[{i}]", lambda _k: path) for i, m in enumerate(raw))
    names = [m.name for m in modes]
    if len(set(names)) != len(names):
        raise CaseError(path, "mode", f"mode names must be unique, found {names}")
    if not all(n.isidentifier() for n in names):
        raise CaseError(path, "mode", f"mode names must be identifiers (they are coordinate names), found {names}")
    return modes


def write_modes(path: Path, modes: Sequence[AirframeMode], source: str, notes: Sequence[str] = ()) -> None:
    """Write modes at unit generalized mass in the layout ``read_modes`` reads, ``notes`` as header comments."""
    lines = [f"# {note}" for note in notes]
    lines += [f"source = {json.dumps(source)}", "generalized_mass_lb_in_s2 = 1.0"]
    for mode in modes:
        lines += ["", "[[mode]]", f"name = {json.dumps(mode.name)}", f"frequency_hz = {mode.frequency_hz!r}"]
        lines += [f"{key} = {getattr(mode, key)!r}" for key in SHAPE_KEYS]
    Path(path).write_text("\n".join(lines) + "\n")
