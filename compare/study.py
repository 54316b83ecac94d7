"""Compare a run: per sub-case analysis, paper values per case, and the output tables eigen, trim, flutter,
differences, summary."""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from cases.hashing import model_hash
from cases.loader import Case, SubCase, load_case
from cases.results import write_table

from . import truncation
from .analysis import SubcaseAnalysis, analyze_subcase, difference_rows, labelled_eigen, subcase_ids
from .campbell import campbell_table
from .flutter import NO_DATA, FlutterResult
from .imported import IMPORTED_FROM
from .known_differences import load_known_differences
from .paper import PaperComparison, compare_to_paper, reference_for
from .runner import HAS_RESULTS, dropped_reason
from .store import RunTables, provenance
from .tolerances import FAIL, NOT_APPLICABLE, PASS, Tolerances
from .tracking import GIVEN_MODE
from .trends import load_trends, trend_table

DEFAULT_SOLVERS = ("modal", "fem")
"""The pair `whirlpair compare` runs when no --solvers is given; a run of one solver is reported beside it."""
OUTPUT_TABLES = ("eigen", "trim", "flutter", "differences", "summary", "dropped", "trends", "campbell")
EXPLAINED_BY = "explained_by"
"""Column of the differences table: on a failing comparison that refining the discretizations explains
(compare.truncation), 'truncation' (solver_modal's basis and C(k)) or 'aero_realization' (both solvers' C(k));
else empty."""
Refine = Callable[[str, list[SubCase]], pd.DataFrame]
"""(solver, refined sub-cases) -> that solver's eigen rows of each (compare.truncation: refined_modal, refined_fem)."""
NOT_FOUND = "not_found"
"""Status of the followed mode in a solver that has results but no mode of that label."""


@dataclass(frozen=True, kw_only=True)
class Comparison:
    """Everything a report shows: the cases, their analyses, the run records and the output tables."""

    cases: dict[str, Case]
    solvers: tuple[str, ...]
    """The solvers reported, the baseline first: each has its columns in the summary and trends."""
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
    campbell: pd.DataFrame = field(default_factory=pd.DataFrame)
    """Frequency, damping and participation per mode and operating point (compare.campbell)."""

    def _paper_columns(self) -> list[str]:
        return [f"paper_verdict_{s}" for s in self.solvers]

    def missing_verdicts(self, scope: str = "all") -> pd.DataFrame:
        """Summary rows where a verdict of the scope could not be formed: no parity verdict (a solver has no
        results), or a paper value that no solver's results could be held against."""
        if self.summary.empty:
            return self.summary
        no_parity = self.summary["parity_verdict"] == NOT_APPLICABLE
        no_paper = (self.summary["paper_value"] != "") \
            & (self.summary[self._paper_columns()] == NOT_APPLICABLE).all(axis=1)
        chosen = {"parity": no_parity, "paper": no_paper, "all": no_parity | no_paper}[scope]
        return self.summary[chosen]

    def formed_verdicts(self, scope: str = "all") -> int:
        """How many verdicts of the scope were formed (pass or fail)."""
        if self.summary.empty:
            return 0
        columns = {"parity": ["parity_verdict"], "paper": self._paper_columns()}
        chosen = columns["parity"] + columns["paper"] if scope == "all" else columns[scope]
        return int(self.summary[chosen].isin([PASS, FAIL]).to_numpy().sum())

    def failed_verdicts(self, scope: str = "all") -> pd.DataFrame:
        """Summary rows with a failing verdict: scope 'parity', 'paper' or 'all'."""
        columns = {"parity": ["parity_verdict"], "paper": self._paper_columns()}
        chosen = columns["parity"] + columns["paper"] if scope == "all" else columns[scope]
        return self.summary[(self.summary[chosen] == FAIL).any(axis=1)]


def reported_solvers(runs: pd.DataFrame, solvers: Sequence[str] | None = None,
                     baseline: str | None = None) -> tuple[str, ...]:
    """The solvers a comparison reports, the baseline first: those asked for, else those of the run (a lone
    solver beside the default pair, the other shown as not run)."""
    chosen = list(solvers) if solvers else list(dict.fromkeys(runs["solver"]))
    if not solvers and len(chosen) < 2:
        chosen += [s for s in DEFAULT_SOLVERS if s not in chosen]
    if baseline is not None:
        chosen = [baseline] + [s for s in chosen if s != baseline]
    return tuple(chosen)


def compare_run(tables: RunTables, tolerances: Tolerances = Tolerances(), solvers: Sequence[str] | None = None,
                baseline: str | None = None, refine: Refine | None = None,
                ran: Mapping[str, SubCase] | None = None) -> Comparison:
    """Analyze a run: ``solvers`` (default: those of the run) against ``baseline`` (default: the first).

    ``refine`` (Refine: runs refined sub-cases) lets the elastic sub-cases' failing modal/FE comparisons be tested
    for discretization (compare.truncation); without it they stay failures. ``ran``: the sub-cases as run, where
    they are not their case files' own (a variant of a paper sub-case under its id); only a sub-case whose model
    is the one run (its model hash) is refined."""
    runs = tables.runs
    solvers = reported_solvers(runs, solvers, baseline)
    cases: dict[str, Case] = {}
    for path in dict.fromkeys(runs["case_path"]):
        case = load_case(Path(path))
        cases[case.id] = case
    subcases = {s.id: s for case in cases.values() for s in case.subcases} | dict(ran or {})
    analyses: dict[str, SubcaseAnalysis] = {}
    eigen_parts = []
    for subcase_id in dict.fromkeys(runs["subcase_id"]):
        ran = runs[(runs["subcase_id"] == subcase_id) & runs["status"].isin(HAS_RESULTS)]["solver"].tolist()
        ok = [s for s in solvers if s in ran]
        eigen = {s: _eigen_of(tables.eigen, subcase_id, s) for s in ok} if not tables.eigen.empty else {}
        analyses[subcase_id] = analyze_subcase(subcases[subcase_id], eigen, baseline=solvers[0])
        eigen_parts.append(labelled_eigen(analyses[subcase_id], eigen))

    rows_of = {sub_id: difference_rows(analysis, tolerances) for sub_id, analysis in analyses.items()}
    for rows in rows_of.values():
        for row in rows:
            row[EXPLAINED_BY] = ""
    if refine is not None:
        hashes = dict(zip(runs["subcase_id"], runs["model_hash"]))
        same = {sub_id: rows for sub_id, rows in rows_of.items() if model_hash(subcases[sub_id]) == hashes[sub_id]}
        _explain_truncation(same, subcases, analyses, tables.eigen, refine, tolerances, solvers[0])
    flutter_rows, difference, summary = [], [], []
    for case in cases.values():
        members = [s for s in case.subcases if s.id in analyses]
        followed = _followed_results(case, [analyses[s.id] for s in members], solvers)
        for sub in members:
            analysis = analyses[sub.id]
            paper = _paper(case, sub.member, followed, tolerances, solvers)
            flutter_rows += _flutter_rows(case, analysis, paper)
            difference += rows_of[sub.id]
            summary.append(_summary_row(case, analysis, runs, rows_of[sub.id], paper, solvers))
    eigen_parts = [e for e in eigen_parts if not e.empty]
    eigen = pd.concat(eigen_parts, ignore_index=True, sort=False) if eigen_parts else pd.DataFrame()
    flutter = pd.DataFrame(flutter_rows)
    return Comparison(
        cases=cases, solvers=solvers, analyses=analyses, runs=runs, tolerances=tolerances,
        eigen=eigen, trim=tables.trim, flutter=flutter, differences=pd.DataFrame(difference),
        summary=pd.DataFrame(summary), dropped=dropped_speeds(runs, tables, subcases),
        trends=trend_table(load_trends(), flutter, eigen, runs, solvers),
        campbell=campbell_table(list(analyses.values())))


def _explain_truncation(rows_of: dict[str, list[dict]], subcases: dict, analyses: dict[str, SubcaseAnalysis],
                        eigen: pd.DataFrame, refine: Refine, tolerances: Tolerances, baseline: str) -> None:
    """Mark the failing rows that refining the discretizations explains (compare.truncation) with EXPLAINED_BY:
    'truncation' where solver_modal's refined run does (or, for a root row the other tests leave, its finest run at
    that airspeed), 'aero_realization' where, with unsteady aerodynamics, that and solver_fem's refined C(k) at the
    row's airspeed together do."""
    failing = {sub_id: [r for r in rows if r["verdict"] == FAIL and truncation.applies(subcases[sub_id], r)]
               for sub_id, rows in rows_of.items()}
    failing = {sub_id: rows for sub_id, rows in failing.items() if rows}
    if not failing:
        return
    refined = refine(truncation.MODAL, [truncation.refined_modal(subcases[sub_id]) for sub_id in failing])
    pair = (truncation.MODAL, truncation.FEM)
    roots = {sub_id: truncation.cell_roots(analyses[sub_id], {s: _eigen_of(eigen, sub_id, s) for s in pair})
             for sub_id in failing}
    left: dict[str, list[dict]] = {}
    modal_of = {}
    for sub_id, rows in failing.items():
        modal = _eigen_of(refined, sub_id, truncation.MODAL) if not refined.empty else pd.DataFrame()
        modal_of[sub_id] = modal
        if modal.empty:
            continue                                     # no refined run: nothing is explained
        own = {truncation.MODAL: modal, truncation.FEM: _eigen_of(eigen, sub_id, truncation.FEM)}
        order = sorted(own, key=lambda s: s != baseline)
        analysis = analyze_subcase(subcases[sub_id], {s: own[s] for s in order}, baseline=baseline)
        refined_rows = difference_rows(analysis, tolerances)
        for row, answer in zip(rows, truncation.explained(rows, roots[sub_id], modal, refined_rows)):
            if answer:
                row[EXPLAINED_BY] = "truncation"
            elif row["quantity"] != "flutter_speed" and truncation.realization_applies(subcases[sub_id]):
                left.setdefault(sub_id, []).append(row)
    if left:
        speeds = {sub_id: sorted({r["speed_kt"] for r in rows}) for sub_id, rows in left.items()}
        fem = refine(truncation.FEM, [truncation.refined_fem(subcases[sub_id], speeds[sub_id]) for sub_id in left])
        for sub_id, rows in left.items():
            fem_rows = _eigen_of(fem, sub_id, truncation.FEM) if not fem.empty else pd.DataFrame()
            for row, answer in zip(rows, truncation.explained_by_realization(rows, roots[sub_id], modal_of[sub_id],
                                                                           fem_rows)):
                if answer:
                    row[EXPLAINED_BY] = "aero_realization"
    _explain_on_the_finest(failing, subcases, roots, refine)


def _explain_on_the_finest(failing: dict[str, list[dict]], subcases: dict, roots: dict, refine: Refine) -> None:
    """The last test (compare.truncation.finest_modal): the root rows the others leave, at their airspeeds."""
    left = {sub_id: [r for r in rows if not r.get(EXPLAINED_BY) and r["quantity"] != "flutter_speed"]
            for sub_id, rows in failing.items()}
    left = {sub_id: rows for sub_id, rows in left.items() if rows}
    if not left:
        return
    finest = {sub_id: truncation.finest_modal(subcases[sub_id], sorted({r["speed_kt"] for r in rows}))
              for sub_id, rows in left.items()}
    eigen = refine(truncation.MODAL, list(finest.values()))
    for sub_id, rows in left.items():
        modal = _eigen_of(eigen, finest[sub_id].id, truncation.MODAL) if not eigen.empty else pd.DataFrame()
        for row, answer in zip(rows, truncation.explained(rows, roots[sub_id], modal, [])):
            if answer:
                row[EXPLAINED_BY] = "truncation"


def _eigen_of(eigen: pd.DataFrame, subcase_id: str, solver: str) -> pd.DataFrame:
    """One solver's rows of one sub-case; the given_mode column only for results that name their modes."""
    rows = eigen[(eigen["subcase_id"] == subcase_id) & (eigen["solver"] == solver)]
    if GIVEN_MODE in rows and rows[GIVEN_MODE].isna().all():
        rows = rows.drop(columns=GIVEN_MODE)
    return rows


DROPPED_COLUMNS = ("subcase_id", "case_id", "solver", "speed_kt", "run_status", "reason")


def dropped_speeds(runs: pd.DataFrame, tables: RunTables, subcases: dict) -> pd.DataFrame:
    """Every airspeed a solver was asked for and has no roots at, with its run status and why (a
    dropped speed is a row, never silence). Skipped tasks and imported tables were not asked to compute anything
    and have none."""
    rows = []
    for run in runs.itertuples():
        if run.status not in (*HAS_RESULTS, "failed"):
            continue
        if IMPORTED_FROM in json.loads(run.settings):  # an imported table was asked for no speeds: it has its own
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


def _followed_results(case: Case, analyses: list[SubcaseAnalysis],
                      solvers: Sequence[str]) -> dict[str, dict[str, FlutterResult | None]]:
    """solver -> sweep member -> followed-mode result, for the paper's relative statements."""
    label = case.reference.followed_mode if case.reference else None
    return {solver: {a.subcase.member: followed_result(a, label, solver) for a in analyses} for solver in solvers}


def _paper(case: Case, member: str, followed: dict, tolerances: Tolerances,
           solvers: Sequence[str]) -> dict[str, PaperComparison] | None:
    ref = reference_for(case.reference, member)
    if ref is None:
        return None
    return {solver: compare_to_paper(ref, followed[solver], tolerances) for solver in solvers}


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
                 paper: dict[str, PaperComparison] | None, solvers: Sequence[str]) -> dict:
    sub = analysis.subcase
    label = case.reference.followed_mode if case.reference else None
    row = {**subcase_ids(sub), "figure": case.info.figure, "followed_mode": label or ""}
    found = {}
    for solver in solvers:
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
    followed_rows = {r["solver"]: r for r in differences
                     if r["mode_label"] == label and r["quantity"] == "flutter_speed"}
    for solver in solvers[1:] if len(solvers) > 2 else ():  # beyond a pair, each solver's own difference too
        row[f"{solver}_flutter_difference_kt"] = followed_rows[solver]["difference"] if solver in followed_rows \
            else np.nan
    # the largest difference from the baseline, and a verdict that passes only if every solver's passes
    largest = max(followed_rows.values(), key=lambda r: np.nan_to_num(abs(r["difference"]), nan=np.inf),
                  default=None)
    row["flutter_difference_kt"] = largest["difference"] if largest else np.nan
    verdicts = [r["verdict"] for r in followed_rows.values()]
    row["flutter_verdict"] = (FAIL if FAIL in verdicts else PASS) if verdicts else NOT_APPLICABLE
    row["failed_comparisons"] = sum(r["verdict"] == FAIL for r in differences)
    row["truncation_explained"] = sum(r["verdict"] == FAIL and r[EXPLAINED_BY] == "truncation" for r in differences)
    row["realization_explained"] = sum(r["verdict"] == FAIL and r[EXPLAINED_BY] == "aero_realization"
                                       for r in differences)
    row["unmatched_low_roots"] = unmatched_low_roots(analysis, analysis.solvers)
    row["known_difference"] = known.cause if (known := KNOWN.get(sub.id)) else ""
    row["parity_verdict"] = _parity(analysis, solvers[0], analysis.solvers, found, label, differences)
    for solver in solvers[1:] if len(solvers) > 2 else ():  # beyond a pair, each solver's own parity with the baseline
        mine = [r for r in differences if r["solver"] == solver]
        row[f"{solver}_parity_verdict"] = _parity(analysis, solvers[0], [solvers[0], solver], found, label, mine)
    row["paper_value"] = paper[solvers[0]].text if paper else ""
    row["paper_band_kt"] = paper[solvers[0]].band_kt if paper else np.nan
    for solver in solvers:
        row[f"paper_verdict_{solver}"] = paper[solver].verdict if paper else NOT_APPLICABLE
    return row


KNOWN = load_known_differences()
"""The parity failures whose cause is found and stated (compare.known_differences): named in the summary's
known_difference column; they still fail."""

LOW_BAND_PER_REV = 2.0
"""The band every solver must resolve alike: below 2/rev lie the airframe modes and the rotor's first flap, lag
and gimbal modes in the fixed frame, which whirl flutter is made of. A root there that one solver has and the
other lacks is a lost or spurious mode, and fails parity (before this rule solver_modal dropped its gimbal
regressive root at delta3 -45 deg unseen; over the 54 paper sub-cases it found one more: Fig. 15 at 975 lb/in, the
98-99 %-damped gimbal regressive, left unpaired while pairing used damped frequencies (compare.matching); none now)."""


def unmatched_low_roots(analysis: SubcaseAnalysis, solvers: Sequence[str]) -> int:
    """Roots below LOW_BAND_PER_REV of a mode only one of ``solvers`` has (solvers whose results only name
    their modes, an imported curve table, are left out: they give a few modes by design)."""
    shaped = [s for s in solvers if s in analysis.solvers and s not in analysis.given_labels]
    if len(shaped) < 2:
        return 0
    limit_hz = LOW_BAND_PER_REV * analysis.subcase.model.operating.rotor_speed_rpm / 60.0
    count = 0
    for mode in analysis.modes:
        have = [s for s in shaped if s in mode.track]
        if len(have) == 1:
            count += int(np.sum(analysis.series(mode, have[0])[1] < limit_hz))
    return count


def _parity(analysis: SubcaseAnalysis, baseline: str, solvers: Sequence[str], found: dict, label: str | None,
            differences: list[dict]) -> str:
    """Parity of ``solvers`` with the baseline: every comparison passes or is explained (compare.truncation), each
    has the followed mode, and below 2/rev no solver has a root the other lacks."""
    present = [s for s in solvers if s in analysis.solvers]
    if analysis.baseline != baseline or len(present) < 2:
        return NOT_APPLICABLE
    if label and any(found[s].status == NOT_FOUND for s in present):
        return FAIL  # the solvers ran, but one of them has no mode by the name the paper follows
    if unmatched_low_roots(analysis, present):
        return FAIL
    return FAIL if any(r["verdict"] == FAIL and not r[EXPLAINED_BY] for r in differences) else PASS


def write_outputs(comparison: Comparison, out_dir: Path) -> None:
    """Every output table as CSV and Parquet in out_dir, with the run's hashes in the Parquet metadata."""
    meta = {**provenance(comparison.runs), "tolerances": comparison.tolerances.__dict__}
    for name in OUTPUT_TABLES:
        write_table(getattr(comparison, name), out_dir, name, meta)


def label_matching_notes(comparison: Comparison) -> list[str]:
    """One line per solver whose results only name their modes: which names met a mode of the baseline (and are
    compared), which did not; the baseline's other modes have nothing to be compared with."""
    notes = []
    base = comparison.solvers[0]
    for solver in comparison.solvers:
        given: dict[str, None] = {}
        met: dict[str, None] = {}
        for analysis in comparison.analyses.values():
            if solver not in analysis.given_labels:
                continue
            for mode in analysis.modes:
                if solver in mode.track:
                    given[mode.label] = None
                    if base in mode.track and base != solver:
                        met[mode.label] = None
        if given:
            alone = [label for label in given if label not in met]
            notes.append(f"{solver} gives {len(given)} named modes ({', '.join(given)}), matched to {base}'s by label: "
                         f"{', '.join(met) or 'none'} compared" + (f"; {', '.join(alone)} has no {base} mode of that "
                         "name" if alone else "") + f"; {base}'s other modes are not compared with {solver}")
    return notes
