"""Compare a run: per sub-case analysis, paper values per case, and the output tables eigen, trim, flutter,
differences, summary."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from cases.loader import Case, load_case
from cases.results import write_table

from .analysis import SOLVERS, SubcaseAnalysis, analyze_subcase, difference_rows, labelled_eigen, subcase_ids
from .flutter import NO_DATA, FlutterResult
from .paper import PaperComparison, compare_to_paper, reference_for
from .runner import HAS_RESULTS, dropped_reason
from .store import RunTables, provenance
from .tolerances import FAIL, NOT_APPLICABLE, PASS, Tolerances
from .trends import load_trends, trend_table

OUTPUT_TABLES = ("eigen", "trim", "flutter", "differences", "summary", "dropped", "trends")
NOT_FOUND = "not_found"
"""Status of the followed mode in a solver that has results but no mode of that label."""


@dataclass(frozen=True, kw_only=True)
class Comparison:
    """Everything a report shows: the cases, their analyses, the run records and the output tables."""

    cases: dict[str, Case]
    analyses: dict[str, SubcaseAnalysis]
    runs: pd.DataFrame
    tolerances: Tolerances
    eigen: pd.DataFrame
    trim: pd.DataFrame
    flutter: pd.DataFrame
    differences: pd.DataFrame
    summary: pd.DataFrame
    dropped: pd.DataFrame
    """One row per (sub-case, solver, airspeed) asked for that has no roots: the run status and the reason."""
    trends: pd.DataFrame = field(default_factory=pd.DataFrame)
    """The paper's stated effects beside both solvers' values, with sign and size verdicts (compare.trends)."""

    def missing_verdicts(self, scope: str = "all") -> pd.DataFrame:
        """Summary rows where a verdict of the scope could not be formed: no parity verdict (a solver has no
        results), or a paper value that no solver's results could be held against."""
        if self.summary.empty:
            return self.summary
        no_parity = self.summary["parity_verdict"] == NOT_APPLICABLE
        no_paper = (self.summary["paper_value"] != "") & (self.summary["paper_verdict_modal"] == NOT_APPLICABLE) \
            & (self.summary["paper_verdict_fem"] == NOT_APPLICABLE)
        chosen = {"parity": no_parity, "paper": no_paper, "all": no_parity | no_paper}[scope]
        return self.summary[chosen]

    def formed_verdicts(self, scope: str = "all") -> int:
        """How many verdicts of the scope were formed (pass or fail)."""
        if self.summary.empty:
            return 0
        columns = {"parity": ["parity_verdict"], "paper": ["paper_verdict_modal", "paper_verdict_fem"]}
        chosen = columns["parity"] + columns["paper"] if scope == "all" else columns[scope]
        return int(self.summary[chosen].isin([PASS, FAIL]).to_numpy().sum())

    def failed_verdicts(self, scope: str = "all") -> pd.DataFrame:
        """Summary rows with a failing verdict: scope 'parity', 'paper' or 'all'."""
        columns = {"parity": ["parity_verdict"], "paper": ["paper_verdict_modal", "paper_verdict_fem"]}
        chosen = columns["parity"] + columns["paper"] if scope == "all" else columns[scope]
        return self.summary[(self.summary[chosen] == FAIL).any(axis=1)]


def compare_run(tables: RunTables, tolerances: Tolerances = Tolerances()) -> Comparison:
    runs = tables.runs
    cases: dict[str, Case] = {}
    for path in dict.fromkeys(runs["case_path"]):
        case = load_case(Path(path))
        cases[case.id] = case
    subcases = {s.id: s for case in cases.values() for s in case.subcases}
    analyses: dict[str, SubcaseAnalysis] = {}
    eigen_parts = []
    for subcase_id in dict.fromkeys(runs["subcase_id"]):
        ok = runs[(runs["subcase_id"] == subcase_id) & runs["status"].isin(HAS_RESULTS)]["solver"].tolist()
        eigen = {s: tables.eigen[(tables.eigen["subcase_id"] == subcase_id) & (tables.eigen["solver"] == s)]
                 for s in ok} if not tables.eigen.empty else {}
        analyses[subcase_id] = analyze_subcase(subcases[subcase_id], eigen)
        eigen_parts.append(labelled_eigen(analyses[subcase_id], eigen))

    flutter_rows, difference, summary = [], [], []
    for case in cases.values():
        members = [s for s in case.subcases if s.id in analyses]
        followed = _followed_results(case, [analyses[s.id] for s in members])
        for sub in members:
            analysis = analyses[sub.id]
            paper = _paper(case, sub.member, followed, tolerances)
            flutter_rows += _flutter_rows(case, analysis, paper)
            rows = difference_rows(analysis, tolerances)
            difference += rows
            summary.append(_summary_row(case, analysis, runs, rows, paper, tolerances))
    eigen_parts = [e for e in eigen_parts if not e.empty]
    eigen = pd.concat(eigen_parts, ignore_index=True, sort=False) if eigen_parts else pd.DataFrame()
    flutter = pd.DataFrame(flutter_rows)
    return Comparison(
        cases=cases, analyses=analyses, runs=runs, tolerances=tolerances,
        eigen=eigen, trim=tables.trim, flutter=flutter, differences=pd.DataFrame(difference),
        summary=pd.DataFrame(summary), dropped=dropped_speeds(runs, tables, subcases),
        trends=trend_table(load_trends(), flutter, eigen, runs))


DROPPED_COLUMNS = ("subcase_id", "case_id", "solver", "speed_kt", "run_status", "reason")


def dropped_speeds(runs: pd.DataFrame, tables: RunTables, subcases: dict) -> pd.DataFrame:
    """Every airspeed a solver was asked for and has no roots at, with its run status and why (a
    dropped speed is a row, never silence). Skipped tasks were not asked to compute anything and have none."""
    rows = []
    for run in runs.itertuples():
        if run.status not in (*HAS_RESULTS, "failed"):
            continue
        eigen = tables.eigen
        have = set()
        if not eigen.empty:
            mine = eigen[(eigen["subcase_id"] == run.subcase_id) & (eigen["solver"] == run.solver)]
            have = set(mine["speed_kt"].astype(float))
        trim = tables.trim
        if not trim.empty:
            trim = trim[(trim["subcase_id"] == run.subcase_id) & (trim["solver"] == run.solver)]
        for speed in map(float, subcases[run.subcase_id].model.operating.speeds_kt):
            if speed in have:
                continue
            at = trim[trim["speed_kt"].astype(float) == speed] if not trim.empty else trim
            reason = dropped_reason(at.iloc[0] if not at.empty else None) if not trim.empty or run.status != "failed" \
                else run.reason
            rows.append({"subcase_id": run.subcase_id, "case_id": run.case_id, "solver": run.solver,
                         "speed_kt": speed, "run_status": run.status, "reason": reason})
    return pd.DataFrame(rows, columns=list(DROPPED_COLUMNS))


def followed_result(analysis: SubcaseAnalysis, label: str | None, solver: str) -> FlutterResult | None:
    """The stability boundary of the followed mode in one solver; None if the solver has no results."""
    if solver not in analysis.solvers:
        return None
    mode = analysis.mode(label) if label else None
    if mode is None or solver not in mode.track:
        return FlutterResult(status=NOT_FOUND, flutter_speed_kt=np.nan, lowest_speed_kt=np.nan,
                             highest_speed_kt=np.nan)
    return analysis.flutter[(label, solver)]


def _followed_results(case: Case, analyses: list[SubcaseAnalysis]) -> dict[str, dict[str, FlutterResult | None]]:
    """solver -> sweep member -> followed-mode result, for the paper's relative statements."""
    label = case.reference.followed_mode if case.reference else None
    return {solver: {a.subcase.member: followed_result(a, label, solver) for a in analyses} for solver in SOLVERS}


def _paper(case: Case, member: str, followed: dict, tolerances: Tolerances) -> dict[str, PaperComparison] | None:
    ref = reference_for(case.reference, member)
    if ref is None:
        return None
    return {solver: compare_to_paper(ref, followed[solver], tolerances) for solver in SOLVERS}


def _flutter_rows(case: Case, analysis: SubcaseAnalysis, paper: dict[str, PaperComparison] | None) -> list[dict]:
    label = case.reference.followed_mode if case.reference else None
    rows = []
    for solver in analysis.solvers:
        lowest_label, _ = analysis.lowest(solver)
        labels = [m.label for m in analysis.modes if solver in m.track]
        if label and label not in labels:
            labels.insert(0, label)  # the followed mode gets a row even when this solver lacks it
        for mode_label in labels:
            result = followed_result(analysis, mode_label, solver)
            row = {**subcase_ids(analysis.subcase), "solver": solver, "mode_label": mode_label,
                   "followed": mode_label == label, "lowest": mode_label == lowest_label,
                   "flutter_speed_kt": result.flutter_speed_kt, "status": result.status,
                   "paper_value": "", "paper_kind": "", "paper_speed_kt": np.nan, "paper_delta_speed_kt": np.nan,
                   "paper_relative_to": "", "paper_band_kt": np.nan, "paper_verdict": ""}
            if mode_label == label and paper is not None:
                p = paper[solver]
                row.update(paper_value=p.text, paper_kind=p.kind, paper_speed_kt=p.speed_kt,
                           paper_delta_speed_kt=p.delta_speed_kt, paper_relative_to=p.relative_to,
                           paper_band_kt=p.band_kt, paper_verdict=p.verdict)
            rows.append(row)
    return rows


def _run_state(runs: pd.DataFrame, subcase_id: str, solver: str) -> str:
    row = runs[(runs["subcase_id"] == subcase_id) & (runs["solver"] == solver)]
    if row.empty:
        return "not run"
    status, reason = row.iloc[0]["status"], row.iloc[0]["reason"]
    return status if status == "ok" else f"{status}: {reason}"


def _summary_row(case: Case, analysis: SubcaseAnalysis, runs: pd.DataFrame, differences: list[dict],
                 paper: dict[str, PaperComparison] | None, tolerances: Tolerances) -> dict:
    sub = analysis.subcase
    label = case.reference.followed_mode if case.reference else None
    row = {**subcase_ids(sub), "figure": case.info.figure, "followed_mode": label or ""}
    found = {}
    for solver in SOLVERS:
        result = followed_result(analysis, label, solver)
        found[solver] = result
        lowest_label, lowest = analysis.lowest(solver) if solver in analysis.solvers else (None, None)
        row.update({
            f"{solver}_run": _run_state(runs, sub.id, solver),
            f"{solver}_status": result.status if result else NO_DATA,
            f"{solver}_flutter_speed_kt": result.flutter_speed_kt if result else np.nan,
            f"{solver}_lowest_mode": lowest_label or "",
            f"{solver}_lowest_status": lowest.status if lowest else ("stable_throughout" if result else NO_DATA),
            f"{solver}_lowest_kt": lowest.flutter_speed_kt if lowest else np.nan,
        })
    followed_rows = [r for r in differences if r["mode_label"] == label and r["quantity"] == "flutter_speed"]
    row["flutter_difference_kt"] = followed_rows[0]["difference"] if followed_rows else np.nan
    row["flutter_verdict"] = followed_rows[0]["verdict"] if followed_rows else NOT_APPLICABLE
    if len(analysis.solvers) < 2:
        parity = NOT_APPLICABLE
    elif label and any(found[s].status == NOT_FOUND for s in SOLVERS):
        parity = FAIL  # both solvers ran, but one of them has no mode by the name the paper follows
    else:
        parity = FAIL if any(r["verdict"] == FAIL for r in differences) else PASS
    row["failed_comparisons"] = sum(r["verdict"] == FAIL for r in differences)
    row["parity_verdict"] = parity
    row["paper_value"] = paper["modal"].text if paper else ""
    row["paper_band_kt"] = paper["modal"].band_kt if paper else np.nan
    for solver in SOLVERS:
        row[f"paper_verdict_{solver}"] = paper[solver].verdict if paper else NOT_APPLICABLE
    return row


def write_outputs(comparison: Comparison, out_dir: Path) -> None:
    """Every output table as CSV and Parquet in out_dir, with the run's hashes in the Parquet metadata."""
    meta = {**provenance(comparison.runs), "tolerances": comparison.tolerances.__dict__}
    for name in OUTPUT_TABLES:
        write_table(getattr(comparison, name), out_dir, name, meta)
