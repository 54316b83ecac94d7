"""A run directory's raw tables: one row per task (runs), the solvers' eigen and trim rows; written and read back.

`whirlpair run` writes these; `whirlpair report DIR` reads them, so a report
can be remade (or remade with other tolerances) without re-running a solver.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from cases.hashing import model_hash, solver_hash
from cases.loader import SubCase
from cases.results import VERSION, write_table

from .runner import HAS_RESULTS, Outcome

RUN_TABLES = ("runs", "eigen", "trim")


@dataclass(frozen=True, kw_only=True)
class RunTables:
    """The raw outcome of a run: tasks, eigen rows and trim rows of every solver that produced a result."""

    runs: pd.DataFrame
    eigen: pd.DataFrame
    trim: pd.DataFrame


def outcome_tables(outcomes: Sequence[Outcome], subcases: dict[str, SubCase]) -> RunTables:
    runs, eigen, trim = [], [], []
    for o in outcomes:
        sub = subcases[o.subcase_id]
        result = o.result
        runs.append({
            "subcase_id": sub.id, "case_id": sub.case_id, "sweep_parameter": sub.sweep_parameter,
            "sweep_value": sub.sweep_value, "solver": o.solver, "status": o.status, "reason": o.reason,
            "cached": o.cached, "run_time_s": result.run_time_s if result else float("nan"),
            "wall_time_s": o.wall_time_s, "case_path": str(sub.path), "model_hash": model_hash(sub),
            "solver_hash": result.solver_hash if result else solver_hash(sub, o.solver),
            "solver_version": result.version if result else VERSION,
            "settings": json.dumps(dict(result.settings) if result else {}, default=str),
            "warnings": o.warnings,
        })
        if result is not None and o.status in HAS_RESULTS:
            eigen.append(result.eigen)
        if result is not None:  # a failed result's trim rows say why each airspeed failed
            trim.append(result.trim)
    return RunTables(runs=pd.DataFrame(runs), eigen=_concat(eigen), trim=_concat(trim))


def _concat(frames: list[pd.DataFrame]) -> pd.DataFrame:
    frames = [f for f in frames if not f.empty]
    return pd.concat(frames, ignore_index=True, sort=False) if frames else pd.DataFrame()


def provenance(runs: pd.DataFrame) -> dict:
    """What the Parquet metadata of every table records: each sub-case's model hash and each task's solver hash."""
    return {"model_hash": dict(zip(runs["subcase_id"], runs["model_hash"])),
            "solver_hash": {f"{s}:{sol}": h
                            for s, sol, h in zip(runs["subcase_id"], runs["solver"], runs["solver_hash"])}}


def status_counts(runs: pd.DataFrame) -> str:
    """'3 ok, 1 partial, 0 failed, 2 skipped': the run summary line."""
    from .runner import STATUSES

    counts = runs["status"].value_counts().to_dict() if not runs.empty else {}
    return ", ".join(f"{counts.get(s, 0)} {s}" for s in STATUSES)


def write_run(out_dir: Path, tables: RunTables) -> None:
    meta = provenance(tables.runs)
    for name in RUN_TABLES:
        write_table(getattr(tables, name), out_dir, name, meta)


def read_run(out_dir: Path) -> RunTables:
    """The raw tables of a run directory; eigen columns added by a previous report are dropped."""
    out_dir = Path(out_dir)
    missing = [n for n in RUN_TABLES if not (out_dir / f"{n}.parquet").is_file()]
    if missing:
        raise FileNotFoundError(f"{out_dir} is not a whirlpair run directory: no {', '.join(missing)}.parquet "
                                f"(make one with `whirlpair run CASE --out {out_dir}`)")
    tables = {n: pd.read_parquet(out_dir / f"{n}.parquet") for n in RUN_TABLES}
    tables["eigen"] = tables["eigen"].drop(columns=["mode_label", "matched"], errors="ignore")
    return RunTables(**tables)
