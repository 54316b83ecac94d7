"""The result-table schema both solvers return: eigen and trim tables, named coordinates, writers.

Eigen table: one row per (sub-case, solver, airspeed, root) with a non-negative
imaginary part; the eigenvector projected onto named physical coordinates is
stored as ``shape_<name>_re`` / ``shape_<name>_im`` columns. Trim table: one row
per (sub-case, solver, airspeed). Coordinates, units and signs are defined once
here (docs/design.md "Results").

Indexing shared by both solvers: blade k = 0 .. N-1 sits at azimuth
psi_k = Omega t + 2 pi k / N, measured from +Z in the direction of rotation
(``rotor.rotation = +1``: angular velocity along +X, aft). Multiblade
coordinates follow docs/design.md with that k: u_0 = (1/N) sum u_k,
u_nc = (2/N) sum u_k cos(n psi_k), u_ns = (2/N) sum u_k sin(n psi_k),
u_d = (1/N) sum u_k (-1)^k.
"""

from __future__ import annotations

import dataclasses
import json
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from .loader import SubCase

try:
    VERSION = metadata.version("whirlpair")
except metadata.PackageNotFoundError:  # running from a source tree without installing
    VERSION = "0+unknown"

# --- named physical coordinates ----------------------------------------------------


@dataclass(frozen=True)
class BladeQuantity:
    """A per-blade physical quantity whose multiblade coordinates are named coordinates."""

    name: str
    unit: str
    meaning: str
    family: str        # the motion it measures, for mode labels: flap, lag or pitch
    station: str       # where on the blade it is measured
    elastic_only: bool  # named only for elastic blades (a rigid blade has no mid-span or twist freedom)


BLADE_QUANTITIES = (
    BladeQuantity("flap", "in", "tip flap displacement in the gimbal-fixed hub frame, positive upstream",
                  "flap", "tip", False),
    BladeQuantity("lag", "in", "tip lag displacement in the gimbal-fixed hub frame, positive opposite to rotation",
                  "lag", "tip", False),
    BladeQuantity("pitch", "rad", "feathering of the cuff/blade at the pitch-horn station relative to the hub, "
                  "nose up: on elastic blades the section's rotation about its own span axis at the trim state, "
                  "on rigid blades the body's rotation about the pitch axis", "pitch", "pitch horn", False),
    BladeQuantity("flap_mid", "in", "flap displacement of the pitch axis at 0.5 R in the gimbal-fixed hub frame, "
                  "positive upstream", "flap", "0.5 R", True),
    BladeQuantity("lag_mid", "in", "lag displacement of the pitch axis at 0.5 R in the gimbal-fixed hub frame, "
                  "positive opposite to rotation", "lag", "0.5 R", True),
    BladeQuantity("twist", "rad", "elastic twist at the tip: the tip section's rotation about its own span axis "
                  "relative to the pitch-horn section's (as pitch), nose up, built-in twist excluded", "pitch", "tip",
                  True),
)
"""Every per-blade quantity with its unit, meaning, motion family and station (docs/design.md "Results")."""

BLADE_QUANTITY = {q.name: q for q in BLADE_QUANTITIES}

GIMBAL_COORDINATES = ("gimbal_1c", "gimbal_1s")

COORDINATE_MEANINGS = {
    "pylon_pitch": ("rad", "rigid-pylon pitch, positive when the shaft tilts toward +Z"),
    "gimbal_1c": ("rad", "gimbal tilt relative to the shaft; blade k flap beta_k = gimbal_1c cos psi_k + ..."),
    "gimbal_1s": ("rad", "... + gimbal_1s sin psi_k, flap positive upstream"),
    **{q.name: (q.unit, q.meaning) for q in BLADE_QUANTITIES},
}
"""Unit and meaning of each coordinate (blade quantities by their per-blade name)."""


@dataclass(frozen=True)
class Coordinate:
    """One named coordinate, parsed once: what it measures and which multiblade part it is.

    kind: "airframe" (a Table 3 mode or pylon_pitch), "gimbal" or "blade". For blade
    coordinates, quantity is a BladeQuantity name and part the multiblade part: "0"
    (collective), "<n>c" / "<n>s" (cyclic of harmonic n) or "d" (reactionless); harmonic is
    0 for the collective, n for a cyclic part and None otherwise. The gimbal tilt pair is
    the first cyclic pair of the hub (harmonic 1).
    """

    name: str
    kind: str
    quantity: str
    part: str
    harmonic: int | None

    @property
    def family(self) -> str:
        """The motion it measures: a blade quantity's family, 'gimbal', or the airframe coordinate itself."""
        return BLADE_QUANTITY[self.quantity].family if self.kind == "blade" else self.quantity

    @property
    def unit(self) -> str:
        return COORDINATE_MEANINGS.get(self.quantity, ("-", ""))[0] if self.kind != "gimbal" else "rad"


_MULTIBLADE_PART = re.compile(r"^(0|d|(\d+)([cs]))$")


def parse_coordinate(name: str) -> Coordinate:
    """The record of a coordinate name; a name that is neither gimbal nor blade is an airframe coordinate."""
    if name in GIMBAL_COORDINATES:
        return Coordinate(name=name, kind="gimbal", quantity="gimbal", part=name[-2:], harmonic=1)
    for quantity in sorted(BLADE_QUANTITY, key=len, reverse=True):     # flap_mid before flap
        if name.startswith(quantity + "_"):
            part = name[len(quantity) + 1:]
            match = _MULTIBLADE_PART.match(part)
            if match:
                harmonic = 0 if part == "0" else (int(match[2]) if match[2] else None)
                return Coordinate(name=name, kind="blade", quantity=quantity, part=part, harmonic=harmonic)
    return Coordinate(name=name, kind="airframe", quantity=name, part="", harmonic=None)


def multiblade_parts(blade_count: int) -> list[str]:
    """The multiblade parts of N blades in order: 0, 1c, 1s, ..., and d for even N."""
    parts = ["0"]
    for n in range(1, (blade_count - 1) // 2 + 1):
        parts += [f"{n}c", f"{n}s"]
    if blade_count % 2 == 0:
        parts.append("d")
    return parts


def multiblade_names(quantity: str, blade_count: int) -> list[str]:
    """Multiblade coordinate names of one per-blade quantity: u_0, u_nc, u_ns, ..., and u_d for even N."""
    return [f"{quantity}_{part}" for part in multiblade_parts(blade_count)]


def blade_quantities(subcase: SubCase) -> tuple[BladeQuantity, ...]:
    """The per-blade quantities a sub-case names: flap, lag, pitch, and for elastic blades the mid-span and twist."""
    elastic = subcase.model.rotor.blade_model == "elastic"
    return tuple(q for q in BLADE_QUANTITIES if elastic or not q.elastic_only)


def coordinates(subcase: SubCase) -> tuple[Coordinate, ...]:
    """The named coordinates of a sub-case, in the order the eigen table stores them."""
    airframe = subcase.model.airframe
    if airframe.model == "rigid_pylon":
        names = ["pylon_pitch"]
    elif airframe.model == "modal":
        names = [m.name for m in airframe.modal.modes]
    else:
        names = []
    names += list(GIMBAL_COORDINATES)
    for quantity in blade_quantities(subcase):
        names += multiblade_names(quantity.name, subcase.model.rotor.blade_count)
    return tuple(parse_coordinate(n) for n in names)


def coordinate_names(subcase: SubCase) -> list[str]:
    """The names of `coordinates(subcase)`, in the same order."""
    return [c.name for c in coordinates(subcase)]


# --- tables -----------------------------------------------------------------------------

ID_COLUMNS = ("subcase_id", "case_id", "sweep_parameter", "sweep_value", "solver", "speed_kt")

EIGEN_COLUMNS = {
    "root": ("-", "root index at this speed, in order of increasing frequency"),
    "frequency_hz": ("Hz", "imaginary part / 2 pi (0 for a real root)"),
    "damping_ratio": ("-", "fraction of critical, positive = stable: -real / |eigenvalue|"),
    "real_per_s": ("1/s", "real part of the eigenvalue"),
    "imag_rad_per_s": ("rad/s", "imaginary part of the eigenvalue (non-negative)"),
}

TRIM_COLUMNS = {
    "status": ("-", "converged, or failed: <reason>"),
    "commanded_collective_deg": ("deg",
                                 "root pitch a rigid, unloaded link would give at the trimmed swashplate position"),
    "pitch_075_deg": ("deg", "actual blade pitch at 0.75 R, including twist"),
    "thrust_lb": ("lb", "rotor thrust along -X (upstream); a windmill's is negative"),
    "torque_residual_in_lb": ("in-lb", "rotor shaft torque left at the trim solution (target zero)"),
    "inflow_ft_per_s": ("ft/s", "uniform induced velocity at trim (signed, 0 with no inflow model)"),
}
"""Common trim columns; each solver adds its own (harmonic-balance residual and iterations,
or periodicity residual and revolutions)."""

ELASTIC_TRIM_COLUMNS = {
    "coning_deg": ("deg", "steady tip flap slope of the pitch axis in the gimbal-fixed hub frame, positive upstream"),
    "tip_flap_in": ("in",
                    "steady tip flap deflection (pitch axis at R) in the gimbal-fixed hub frame, positive upstream"),
    "tip_lag_in": ("in", "steady tip lag deflection in the gimbal-fixed hub frame, positive opposite to rotation"),
    "tip_twist_deg": ("deg", "steady elastic twist of the tip section relative to the pitch-horn section, nose up"),
    "pitch_lag_coupling": ("rad/rad", "K_pz = -d theta_horn / d zeta: feathering of the pitch-horn section per unit "
                           "lag zeta = tip lag / R (positive lag back) when the blade alone (hub, gimbal and "
                           "swashplate held) deflects statically with its tip lag prescribed, under its linearized "
                           "stiffness at the trim state without aerodynamic terms; positive = lag back, pitch down"),
}
"""Trim columns every solver adds for elastic blades (docs/design.md "Conventions of the elastic stage")."""


TABLE_TRIM_COLUMNS = {
    "mach_clamped_panels": ("-", "panels per blade whose Mach number lies outside their C81 table's Mach range at "
                           "trim (the coefficients are clamped there: a warning, not a failure)"),
}
"""Trim columns every solver adds when the section model is C81 tables (docs/design.md "Airfoil tables")."""


UNSTEADY_TRIM_COLUMNS = {
    "aero_state_roots": ("-", "roots of the unsteady-aerodynamic states themselves (real in the rotating frame, "
                         "heavily damped), left out of the eigen table, which holds the structure's roots"),
    "aero_state_least_damping": ("-", "the least damping ratio among those roots (an unstable one would show here)"),
}
"""Trim columns every solver adds with unsteady aerodynamics (aero.unsteady_model = thin_airfoil)."""


def trim_columns(subcase: SubCase) -> dict[str, tuple[str, str]]:
    """The trim columns a sub-case's result must carry."""
    elastic = subcase.model.rotor.blade_model == "elastic"
    tables = subcase.model.aero.section_model == "c81"
    unsteady = subcase.model.aero.unsteady_model == "thin_airfoil"
    return {**TRIM_COLUMNS, **(ELASTIC_TRIM_COLUMNS if elastic else {}), **(TABLE_TRIM_COLUMNS if tables else {}),
            **(UNSTEADY_TRIM_COLUMNS if unsteady else {})}

STAMP_COLUMNS = ("model_hash", "solver_hash", "whirlpair_version")


def root_order(eigenvalues: Sequence[complex], real_tolerance: float = 1e-9) -> tuple[np.ndarray, np.ndarray]:
    """Which eigenvalues become eigen-table rows, in row order, and which of those are real.

    Kept: roots with a non-negative imaginary part, one per complex pair; a root whose imaginary
    part is below ``real_tolerance`` times its magnitude is real (frequency 0). Order: increasing
    frequency, real roots first. Returns (indices into ``eigenvalues``, is_real of each kept root).
    """
    lam = np.asarray(eigenvalues, dtype=complex)
    magnitude = np.abs(lam)
    is_real = np.abs(lam.imag) <= real_tolerance * np.maximum(magnitude, 1e-300)
    keep = np.flatnonzero(is_real | (lam.imag > 0))
    keep = keep[np.argsort(np.where(is_real[keep], 0.0, lam.imag[keep]), kind="stable")]
    return keep, is_real[keep]


def root_rows(eigenvalues: Sequence[complex], shapes: np.ndarray, names: Sequence[str],
              real_tolerance: float = 1e-9) -> list[dict[str, Any]]:
    """Rows for one operating point, selected and ordered by `root_order`.

    ``shapes[:, j]`` is root j's eigenvector projected onto ``names``.
    """
    lam = np.asarray(eigenvalues, dtype=complex)
    shapes = np.asarray(shapes, dtype=complex)
    if shapes.shape != (len(names), lam.size):
        raise ValueError(f"shapes must be {len(names)} x {lam.size}, found {shapes.shape}")
    keep, real = root_order(lam, real_tolerance)
    magnitude = np.abs(lam)
    rows = []
    for order, (j, is_real) in enumerate(zip(keep, real)):
        value = complex(lam[j].real, 0.0 if is_real else lam[j].imag)
        row = {
            "root": order,
            "frequency_hz": value.imag / (2 * math.pi),
            "damping_ratio": -value.real / magnitude[j] if magnitude[j] > 0 else 0.0,
            "real_per_s": value.real,
            "imag_rad_per_s": value.imag,
        }
        for i, name in enumerate(names):
            row[f"shape_{name}_re"] = shapes[i, j].real
            row[f"shape_{name}_im"] = shapes[i, j].imag
        rows.append(row)
    return rows


@dataclass(frozen=True, kw_only=True)
class Result:
    """What a solver's ``analyze`` returns for one sub-case and all of its airspeeds."""

    solver: str
    subcase_id: str
    model_hash: str
    solver_hash: str
    eigen: pd.DataFrame
    trim: pd.DataFrame
    coordinates: tuple[str, ...]
    settings: Mapping[str, Any] = field(default_factory=dict)
    run_time_s: float = 0.0
    version: str = VERSION


def make_result(subcase: SubCase, solver: str, eigen_rows: list[dict], trim_rows: list[dict],
                coordinates: Sequence[str], run_time_s: float, numerics_section: str | None = None) -> Result:
    """Assemble a Result, adding the id and stamp columns to every row. ``numerics_section``: the case's
    numerics section the solver read, when it is not the one named like the solver (cases.hashing)."""
    from .hashing import model_hash, numerics_of, solver_hash

    stamp = {"model_hash": model_hash(subcase), "solver_hash": solver_hash(subcase, solver, numerics_section),
             "whirlpair_version": VERSION}
    ids = {"subcase_id": subcase.id, "case_id": subcase.case_id, "sweep_parameter": subcase.sweep_parameter,
           "sweep_value": subcase.sweep_value, "solver": solver}
    missing = [c for c in ("speed_kt", *trim_columns(subcase)) if trim_rows and c not in trim_rows[0]]
    if missing:
        raise ValueError(f"trim rows lack required columns {missing}")
    eigen = pd.DataFrame([{**ids, **row, **stamp} for row in eigen_rows])
    trim = pd.DataFrame([{**ids, **row, **stamp} for row in trim_rows])
    numerics = numerics_of(subcase, solver, numerics_section)
    settings = dataclasses.asdict(numerics) if numerics is not None else {}
    return Result(solver=solver, subcase_id=subcase.id, model_hash=stamp["model_hash"],
                  solver_hash=stamp["solver_hash"], eigen=eigen, trim=trim, coordinates=tuple(coordinates),
                  settings=settings, run_time_s=run_time_s)


def write_table(table: pd.DataFrame, out_dir: Path | str, name: str,
                provenance: Mapping[str, Any] | None = None) -> None:
    """Write ``name.csv`` and ``name.parquet`` in ``out_dir``; provenance goes into the Parquet metadata."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    table = table.copy()
    if "sweep_value" in table:  # mixed int/float/None values: keep them as written
        table["sweep_value"] = table["sweep_value"].map(lambda v: "" if v is None else str(v))
    table.to_csv(out / f"{name}.csv", index=False)
    arrow = pa.Table.from_pandas(table, preserve_index=False)
    meta = dict(arrow.schema.metadata or {})
    meta[b"whirlpair"] = json.dumps({"whirlpair_version": VERSION, **(provenance or {})}, default=str).encode()
    pq.write_table(arrow.replace_schema_metadata(meta), out / f"{name}.parquet")
