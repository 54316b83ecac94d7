"""Results from elsewhere as one more solver: read and check a table, write it in the eigen schema, serve it to a run.

Two forms are read (CSV, or Parquet for the first):

- the project's own eigen table (cases.results: speed_kt, root, frequency_hz, damping_ratio, real_per_s,
  imag_rad_per_s and shape_<coordinate>_re/_im for every named coordinate of the sub-case), tracked and matched
  by shape like a solver's;
- a frequency/damping-vs-airspeed table of named modes (columns mode, a speed, a frequency and a damping, each
  with its unit in its name), the form of curves digitized from a publication or exported from another code:
  no shapes, so each row's mode is its name, and compare matches those modes by label.

Either may hold several sub-cases (a subcase_id column) or one, named on the command line. Every problem is a
TableImportError naming the file, the column and what was expected.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from cases.constants import FT_PER_S_PER_KT
from cases.hashing import model_hash, solver_hash
from cases.loader import SubCase
from cases.results import VERSION, Result, coordinate_names

from .labels import is_possible_label, possible_labels
from .runner import OK, SKIPPED, Outcome
from .tracking import GIVEN_MODE

SPEED_UNITS = {"kt": 1.0, "ft_per_s": 1 / FT_PER_S_PER_KT, "m_per_s": 3.6 / 1.852, "km_per_h": 1 / 1.852}
"""speed_<unit> column -> factor to knots (ft/s as cases.constants; 1 kt = 1.852 km/h exactly)."""
FREQUENCY_UNITS = ("hz", "rad_per_s", "per_rev")
DAMPING_UNITS = ("ratio", "percent_critical", "g")
"""damping_ratio (fraction of critical, positive stable), percent of critical, or structural damping g = 2 zeta."""
EIGEN_COLUMNS = ("speed_kt", "root", "frequency_hz", "damping_ratio", "real_per_s", "imag_rad_per_s")
IMPORTED_FROM = "imported_from"
"""settings key (runs table) that marks an imported result and names its file."""


class TableImportError(ValueError):
    """A table that cannot be imported: the message names the file, the column and the problem."""


def read_table(path: Path) -> pd.DataFrame:
    path = Path(path)
    if not path.is_file():
        raise TableImportError(f"{path}: no such file")
    try:
        return pd.read_parquet(path) if path.suffix == ".parquet" else pd.read_csv(path, comment="#")
    except (ValueError, OSError, pd.errors.ParserError) as exc:
        raise TableImportError(f"{path}: not a readable {'Parquet' if path.suffix == '.parquet' else 'CSV'} table "
                               f"({exc})") from None


def import_table(path: Path, solver: str, subcases: list[SubCase]) -> pd.DataFrame:
    """The checked table as eigen rows of ``solver`` for the given sub-cases (ids and stamps added)."""
    table = read_table(path)
    table.columns = [str(c).strip() for c in table.columns]
    by_id = {s.id: s for s in subcases}
    ids = _subcase_ids(table, path, by_id)
    parts = []
    for subcase_id in dict.fromkeys(ids):
        sub = by_id[subcase_id]
        rows = table[ids == subcase_id]  # its index stays the file's data row, for the messages
        eigen = _curves(rows, path, sub) if "mode" in rows else _eigen(rows, path, sub)
        stamp = {"subcase_id": sub.id, "case_id": sub.case_id, "sweep_parameter": sub.sweep_parameter,
                 "sweep_value": sub.sweep_value, "solver": solver, "model_hash": model_hash(sub),
                 "solver_hash": solver_hash(sub, solver), "whirlpair_version": VERSION}
        parts.append(eigen.assign(**stamp))
    return pd.concat(parts, ignore_index=True)


def _subcase_ids(table: pd.DataFrame, path: Path, by_id: dict[str, SubCase]) -> np.ndarray:
    if "subcase_id" not in table:
        if len(by_id) != 1:
            raise TableImportError(f"{path}: no column 'subcase_id', and --case names {len(by_id)} sub-cases "
                                   f"({', '.join(by_id)}); expected the column, or --case naming one sub-case")
        return np.full(len(table), next(iter(by_id)), dtype=object)
    ids = table["subcase_id"].astype(str).to_numpy()
    unknown = sorted(set(ids) - set(by_id))
    if unknown:
        raise TableImportError(f"{path}: column 'subcase_id' has {', '.join(repr(u) for u in unknown)}, not a sub-case "
                               f"of --case (expected one of {', '.join(by_id)})")
    return ids


def _numbers(rows: pd.DataFrame, column: str, path: Path) -> np.ndarray:
    values = pd.to_numeric(rows[column], errors="coerce").to_numpy(float)
    bad = np.flatnonzero(~np.isfinite(values))
    if bad.size:
        raise TableImportError(f"{path}: column '{column}' data row {rows.index[bad[0]] + 1} is "
                               f"{rows[column].iloc[bad[0]]!r}; "
                               "expected a finite number")
    return values


def _unit_column(rows: pd.DataFrame, path: Path, quantity: str, units) -> tuple[str, str]:
    """(column, unit) of the one column '<quantity>_<unit>'; an error names a missing, unit-less or unknown one."""
    found = [c for c in rows.columns if c == quantity or c.startswith(f"{quantity}_")]
    expected = ", ".join(f"{quantity}_{u}" for u in units)
    if not found:
        raise TableImportError(f"{path}: no {quantity} column; expected one of {expected}")
    if len(found) > 1:
        raise TableImportError(f"{path}: {len(found)} {quantity} columns ({', '.join(found)}); expected one of "
                               f"{expected}")
    unit = found[0][len(quantity) + 1:]
    if unit not in units:
        what = "names no unit" if not unit else f"has the unit '{unit}'"
        raise TableImportError(f"{path}: column '{found[0]}' {what}; expected one of {expected}")
    return found[0], unit


def _curves(rows: pd.DataFrame, path: Path, sub: SubCase) -> pd.DataFrame:
    """Named-mode curves as eigen rows: roots from frequency and damping, the name in given_mode, no shapes."""
    speed_column, speed_unit = _unit_column(rows, path, "speed", SPEED_UNITS)
    frequency_column, frequency_unit = _unit_column(rows, path, "frequency", FREQUENCY_UNITS)
    damping_column, damping_unit = _unit_column(rows, path, "damping", DAMPING_UNITS)
    # rounded to a micro-knot: a speed given in ft/s lands on the case's knot value, not one ulp beside it
    speed_kt = np.round(_numbers(rows, speed_column, path) * SPEED_UNITS[speed_unit], 6)
    frequency = _numbers(rows, frequency_column, path)
    frequency_hz = {"hz": frequency, "rad_per_s": frequency / (2 * math.pi),
                    "per_rev": frequency * sub.model.operating.rotor_speed_rpm / 60.0}[frequency_unit]
    damping = _numbers(rows, damping_column, path)
    zeta = {"ratio": damping, "percent_critical": damping / 100.0, "g": damping / 2.0}[damping_unit]
    if (frequency_hz <= 0).any():
        row = rows.index[int(np.argmax(frequency_hz <= 0))] + 1
        raise TableImportError(f"{path}: column '{frequency_column}' data row {row} is not positive; expected the "
                               "frequency of an oscillating mode")
    if (np.abs(zeta) >= 1).any():
        at = int(np.argmax(np.abs(zeta) >= 1))
        raise TableImportError(f"{path}: column '{damping_column}' data row {rows.index[at] + 1} is {damping[at]:g} "
                               f"({damping_unit}), at or beyond critical damping; check the unit")
    modes = rows["mode"].astype(str).str.strip().to_numpy()
    coordinates = tuple(coordinate_names(sub))
    wrong = [m for m in dict.fromkeys(modes) if not is_possible_label(m, coordinates)]
    if wrong:
        raise TableImportError(f"{path}: column 'mode' has {', '.join(repr(m) for m in wrong)}, not a mode label of "
                               f"{sub.id}; expected one of {', '.join(sorted(possible_labels(coordinates)))}")
    repeated = pd.DataFrame({"mode": modes, "speed_kt": speed_kt}).duplicated().to_numpy()
    if repeated.any():
        i = int(np.argmax(repeated))
        raise TableImportError(f"{path}: mode {modes[i]!r} is given twice at {speed_kt[i]:g} kt (data row "
                               f"{rows.index[i] + 1}); expected one row per mode and airspeed")
    imag = 2 * math.pi * frequency_hz
    eigen = pd.DataFrame({"speed_kt": speed_kt, GIVEN_MODE: modes, "frequency_hz": frequency_hz,
                          "damping_ratio": zeta, "real_per_s": -zeta * imag / np.sqrt(1 - zeta ** 2),
                          "imag_rad_per_s": imag})
    eigen = eigen.sort_values(["speed_kt", "frequency_hz"], kind="stable").reset_index(drop=True)
    eigen.insert(1, "root", eigen.groupby("speed_kt").cumcount())
    return eigen


def _eigen(rows: pd.DataFrame, path: Path, sub: SubCase) -> pd.DataFrame:
    """An eigen table in the project's schema: every column the sub-case's eigen rows have, checked."""
    shapes = [f"shape_{n}_{part}" for n in coordinate_names(sub) for part in ("re", "im")]
    for column in (*EIGEN_COLUMNS, *shapes):
        if column not in rows:
            raise TableImportError(f"{path}: no column '{column}' (an eigen table of {sub.id} has "
                                   f"{', '.join(EIGEN_COLUMNS)} and shape_<coordinate>_re/_im for each of its "
                                   "coordinates; or give a curve table with a 'mode' column)")
    eigen = pd.DataFrame({c: _numbers(rows, c, path) for c in (*EIGEN_COLUMNS, *shapes)})
    eigen["root"] = eigen["root"].astype(int)
    return eigen


def imported_outcomes(path: Path, subcases: list[SubCase]) -> tuple[str, list[Outcome]]:
    """(solver name, one outcome per sub-case) from a file `whirlpair import` wrote: ok with its rows, or skipped
    when the file has none for the sub-case or was made for another model of it."""
    table = read_table(path)
    for column in ("solver", "subcase_id", "model_hash", *EIGEN_COLUMNS):
        if column not in table:
            raise TableImportError(f"{path}: no column '{column}'; expected a table written by `whirlpair import`")
    names = list(dict.fromkeys(table["solver"]))
    if len(names) != 1:
        raise TableImportError(f"{path}: column 'solver' has {len(names)} names ({', '.join(map(str, names))}); "
                               "expected one (import each code's results into a file of its own)")
    solver = str(names[0])
    outcomes = []
    for sub in subcases:
        rows = table[table["subcase_id"] == sub.id].reset_index(drop=True)
        base = dict(subcase_id=sub.id, solver=solver)
        if rows.empty:
            outcomes.append(Outcome(**base, status=SKIPPED, reason=f"{path.name} has no rows for {sub.id}"))
        elif (rows["model_hash"] != model_hash(sub)).any():
            outcomes.append(Outcome(**base, status=SKIPPED, reason=f"{path.name} was imported for another model of "
                                    f"{sub.id} (the case changed since): import it again"))
        else:
            if GIVEN_MODE in rows and rows[GIVEN_MODE].isna().all():
                rows = rows.drop(columns=GIVEN_MODE)
            result = Result(solver=solver, subcase_id=sub.id, model_hash=model_hash(sub),
                            solver_hash=str(rows["solver_hash"].iloc[0]), eigen=rows, trim=pd.DataFrame(),
                            coordinates=tuple(coordinate_names(sub)), settings={IMPORTED_FROM: str(path)})
            outcomes.append(Outcome(**base, status=OK, result=result))
    return solver, outcomes
