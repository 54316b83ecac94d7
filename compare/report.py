"""The self-contained HTML report: summary of every sub-case, then per case its plots, flutter table, trim and
provenance."""

from __future__ import annotations

import html
import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import pandas as pd

from cases.results import VERSION

from .mode_shapes import rotor_modes, shape_speeds
from .paper import describe
from .plots import (
    assign_styles,
    fan_plot,
    fan_rows,
    followed_mode_plots,
    is_fan,
    mode_plots,
    mode_shape_plot,
    rotor_wing_frequency_plot,
    solver_title,
    style_note,
    trim_plot,
    wing_and_lag_plot,
)
from .store import status_counts
from .study import EXPLAINED_BY, Comparison, label_matching_notes
from .tolerances import FAIL, NOT_APPLICABLE, PASS
from .trends import BEYOND_RANGE, NO_VALUE, NOT_RUN, NOT_STATED

STYLE = """
body { font-family: system-ui, sans-serif; margin: 1.5em; color: #222; }
table { border-collapse: collapse; font-size: 12px; margin: 0.5em 0 1.2em; }
th, td { border: 1px solid #ccc; padding: 2px 6px; text-align: left; vertical-align: top; }
th { background: #f0f0f0; }
td { max-width: 22em; overflow-wrap: anywhere; }
table.summary td { max-width: 11em; }
td.pass { background: #d8f0d8; } td.fail { background: #f6cccc; font-weight: bold; } td.na { color: #888; }
tr.group td { background: #f7f7f7; font-weight: bold; border-top: 2px solid #999; }
td.quote { max-width: 30em; font-size: 11px; color: #444; }
td.skipped { color: #a60; } td.failed { color: #b00; font-weight: bold; }
img { max-width: 100%; } h2 { border-top: 2px solid #888; padding-top: 0.6em; }
.note { color: #555; font-size: 13px; max-width: 70em; }
"""

SHORT_NAME = {"modal": "modal", "fem": "FE"}
"""How the summary heads the two built-in solvers (the paper's 'modal' and 'FE'); any other by its name."""


def short_name(solver: str) -> str:
    return SHORT_NAME.get(solver, solver)


def summary_solvers(summary: pd.DataFrame) -> list[str]:
    """The solvers of a summary table, baseline first (each has a <solver>_run column)."""
    return [c[: -len("_run")] for c in summary.columns if c.endswith("_run")]


def summary_columns(solvers: list[str]) -> dict[str, str]:
    """Summary column -> its heading in the report, for these solvers (the baseline first)."""
    base, others = short_name(solvers[0]), [short_name(s) for s in solvers[1:]]
    difference = f"{others[0]} - {base} (kt)" if len(others) == 1 else f"largest difference from {base} (kt)"
    return {"subcase_id": "sub-case", "followed_mode": "followed mode",
            **{f"{s}_flutter": short_name(s) for s in solvers}, "flutter_difference_kt": difference,
            "flutter_verdict": "flutter", "parity_verdict": "parity (all modes)",
            **{f"{s}_lowest": f"lowest, {short_name(s)}" for s in solvers}, "paper_value": "paper",
            **{f"paper_verdict_{s}": f"paper: {short_name(s)}" for s in solvers}}


def _number(value, digits: int = 1) -> str:
    return "—" if value is None or (isinstance(value, float) and not np.isfinite(value)) else f"{value:.{digits}f}"


def _speed(status: str, speed_kt: float, run: str) -> str:
    """A flutter result as a person reads it: '118.3 kt', 'stable throughout', 'skipped: ...'; a partial run's
    result carries a mark (its dropped airspeeds are listed in the case's section and dropped.csv)."""
    if run.startswith("partial"):
        return _speed(status, speed_kt, "ok") + " (partial: airspeeds dropped)"
    if run != "ok":
        return run
    if status == "crossing":
        return f"{speed_kt:.1f} kt"
    if status == "unstable_at_start" and np.isfinite(speed_kt):
        return f"unstable at start; crosses again at {speed_kt:.1f} kt"
    return status.replace("_", " ")


def _table(frame: pd.DataFrame) -> str:
    """An HTML table with verdict and run-state cells coloured."""
    if frame.empty:
        return "<p class='note'>(none)</p>"
    cells = []
    for _, row in frame.iterrows():
        tds = []
        for value in row:
            text = _number(value, 3) if isinstance(value, float) else html.escape(str(value))
            css = {PASS: "pass", FAIL: "fail", NOT_APPLICABLE: "na"}.get(str(value), "")
            if isinstance(value, str) and value.startswith(("skipped", "failed")):
                css = value.split(":")[0]
            tds.append(f"<td class='{css}'>{text}</td>" if css else f"<td>{text}</td>")
        cells.append("<tr>" + "".join(tds) + "</tr>")
    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in frame.columns)
    return f"<table><tr>{head}</tr>{''.join(cells)}</table>"


def _short_reason(run: str, ids: tuple[str, ...]) -> str:
    """A run state with the sub-case's own ids read as 'this sub-case'."""
    for name in sorted((i for i in ids if i), key=len, reverse=True):
        run = run.replace(f"'{name}'", "this sub-case").replace(name, "this sub-case")
    return run


def _short_run(run: str, notes: dict[str, int] | None, ids: tuple[str, ...] = ()) -> str:
    """A run state for a table cell: 'skipped [1]' with the reason numbered in ``notes``; as is without notes.
    The sub-case's own ids in a reason read 'this sub-case', so one reason for many sub-cases is one note."""
    if notes is None or not run.startswith(("skipped", "failed", "not run")):
        return run
    state, _, reason = run.partition(": ")
    if not reason:
        return state
    reason = _short_reason(reason, ids)
    number = notes.setdefault(reason, len(notes) + 1)
    return f"{state} [{number}]"


def summary_view(summary: pd.DataFrame, notes: dict[str, int] | None = None) -> pd.DataFrame:
    """The summary table as shown at the top of the report. With ``notes`` (a dict filled here), a skipped or
    failed run's reason becomes a number into it, so long reasons leave the cells (the report lists them)."""
    if summary.empty:
        return summary
    view = summary.copy()
    solvers = summary_solvers(summary)
    for solver in solvers:
        view[f"{solver}_flutter"] = [_speed(s, v, _short_run(r, notes, (i, c))) if not r.startswith(("ok", "partial"))
                                     else _speed(s, v, r) for s, v, r, i, c in
                                     zip(view[f"{solver}_status"], view[f"{solver}_flutter_speed_kt"],
                                         view[f"{solver}_run"], view["subcase_id"], view["case_id"])]
        view[f"{solver}_lowest"] = [
            "" if not (r == "ok" or r.startswith("partial")) else (f"{m}: {_speed(s, v, r)}" if m else _speed(s, v, r))
            for m, s, v, r in zip(view[f"{solver}_lowest_mode"], view[f"{solver}_lowest_status"],
                                  view[f"{solver}_lowest_kt"], view[f"{solver}_run"])]
    view["flutter_difference_kt"] = view["flutter_difference_kt"].map(lambda v: _number(v, 1))
    if "truncation_explained" in view:   # how many of the failing comparisons refining a discretization explains
        refined = view["truncation_explained"] + view["realization_explained"]
        view["parity_verdict"] = [f"{v} ({n} refined)" if n else v for v, n in zip(view["parity_verdict"], refined)]
    if "known_difference" in view:       # a failure whose cause is found and stated (known_differences.toml)
        view["parity_verdict"] = [f"{v}, known" if known and v.startswith("fail") else v
                                  for v, known in zip(view["parity_verdict"], view["known_difference"])]
    columns = summary_columns(solvers)
    return view[list(columns)].rename(columns=columns)


def _nothing_ran(summary: pd.DataFrame) -> pd.Series:
    """Sub-cases where no solver has results: they collapse to one line of the summary."""
    ran = [summary[f"{s}_run"].str.startswith(("ok", "partial")) for s in summary_solvers(summary)]
    return ~np.logical_or.reduce(ran)


def _verdict_pair(*verdicts: str) -> str:
    short = {NOT_APPLICABLE: "—"}
    return " / ".join(short.get(v, v) for v in verdicts)


def _compact(view: pd.DataFrame, solvers: list[str]) -> pd.DataFrame:
    """The summary view for the page (ten columns for two solvers): the parity verdicts (followed mode's flutter
    speed, all modes) in one, the paper verdicts (one per solver) in one; 'not compared' as a dash."""
    columns = summary_columns(solvers)
    paper = [columns[f"paper_verdict_{s}"] for s in solvers]
    out = view.drop(columns=[columns["flutter_verdict"], columns["parity_verdict"], *paper])
    at = list(out.columns).index(columns["flutter_difference_kt"]) + 1
    out.insert(at, "parity: flutter / all modes",
               [_verdict_pair(a, b) for a, b in zip(view[columns["flutter_verdict"]], view[columns["parity_verdict"]])])
    out["paper: " + " / ".join(short_name(s) for s in solvers)] = [
        _verdict_pair(*verdicts) for verdicts in zip(*(view[c] for c in paper))]
    return out


def summary_section(summary: pd.DataFrame, cases: dict | None = None) -> str:
    """The summary as read at 1,400 px: ten columns of at most 11em (verdicts paired), rows grouped by case under
    a heading row, each member by its sweep value only; a skipped or failed run a short mark with its reason
    numbered in a <details> below; sub-cases no solver ran collapsed to one line (ids and reasons in a
    <details>)."""
    if summary.empty:
        return "<p class='note'>(no sub-cases)</p>"
    idle = _nothing_ran(summary)
    notes: dict[str, int] = {}
    shown = summary[~idle]
    view = _compact(summary_view(shown, notes), summary_solvers(summary)) if not shown.empty else shown
    head = "".join(f"<th>{html.escape(c)}</th>" for c in view.columns) if not view.empty else ""
    rows, case_now = [], None
    for (_, source), (_, row) in zip(shown.iterrows(), view.iterrows()):
        if source["case_id"] != case_now:
            case_now = source["case_id"]
            case = (cases or {}).get(case_now)
            title = f"{case.info.figure}: {case.info.title}" if case is not None else case_now
            rows.append(f"<tr class='group'><td colspan='{len(view.columns)}'><a href='#{html.escape(case_now)}'>"
                        f"{html.escape(title)}</a> <span class='note'>({html.escape(case_now)})</span></td></tr>")
        cells = []
        for column, value in row.items():
            if column == "sub-case":
                member = source["sweep_parameter"] and f"{source['sweep_parameter']}={source['sweep_value']}"
                value = member or "(unswept)"
            text = _number(value, 3) if isinstance(value, float) else html.escape(str(value))
            css = {PASS: "pass", FAIL: "fail", NOT_APPLICABLE: "na", "—": "na"}.get(str(value), "")
            if isinstance(value, str) and " / " in value:   # a pair of verdicts: the worse one colours it
                pair = value.split(" / ")
                css = "fail" if FAIL in pair else "pass" if PASS in pair else "na"
            if isinstance(value, str) and value.startswith(("skipped", "failed")):
                css = value.split(" ")[0].split(":")[0]
            cells.append(f"<td class='{css}'>{text}</td>" if css else f"<td>{text}</td>")
        rows.append("<tr>" + "".join(cells) + "</tr>")
    parts = [f"<table class='summary'><tr>{head}</tr>{''.join(rows)}</table>"] if rows else []
    if idle.any():
        gone = summary[idle]
        why: dict[str, list[str]] = {}
        for _, row in gone.iterrows():
            for solver in summary_solvers(summary):
                reason = _short_reason(row[f"{solver}_run"], (row["subcase_id"], row["case_id"]))
                why.setdefault(f"{solver}: {reason}", []).append(row["subcase_id"])
        parts.append(f"<p class='note'><b>{int(idle.sum())} sub-cases ran in no solver</b> "
                     f"({len(gone['case_id'].unique())} cases: {html.escape(', '.join(gone['case_id'].unique()))}). "
                     "<details><summary>which, and why</summary><ul>"
                     + "".join(f"<li>{html.escape(r)}: {html.escape(', '.join(dict.fromkeys(ids)))}</li>"
                               for r, ids in why.items()) + "</ul></details></p>")
    if notes:
        parts.append("<details><summary>reasons of the runs marked skipped or failed [n]</summary><ol>"
                     + "".join(f"<li>{html.escape(reason)}</li>" for reason in notes) + "</ol></details>")
    return "\n".join(parts)


VERDICT_CSS = {PASS: "pass", FAIL: "fail", NOT_STATED: "na", NOT_RUN: "skipped", NO_VALUE: "na", BEYOND_RANGE: "na"}


def trend_section(trends: pd.DataFrame) -> str:
    """The paper-trend table: per stated effect the paper's value, each solver's baseline -> member and change,
    and the verdicts on sign and size; the quotation and its place in a cell of its own."""
    if trends.empty:
        return "<p class='note'>(no stated effect of the paper concerns the sub-cases of this run)</p>"
    solvers = [c[: -len("_sign")] for c in trends.columns if c.endswith("_sign")]
    head = ["figure", "effect (sub-case: baseline → member)", "quantity", "paper", "size asked",
            *(h for s in solvers for h in (short_name(s), "sign", "size")), "the paper's words"]
    rows = []
    for _, t in trends.iterrows():
        members = t['member'].split(" | ")
        one_case = len({sub.split("[")[0] for sub in [t['baseline'], *members]}) == 1

        def member(sub: str, one_case: bool = one_case) -> str:   # the sweep value in one case; else the whole id
            return sub.split("[", 1)[1].rstrip("]") if one_case and "[" in sub else sub
        what = f"{member(t['baseline'])} → {' | '.join(member(m) for m in members)}"
        at_speed = f" at {t['speed_kt']:g} kt" if np.isfinite(t['speed_kt']) else ""
        quantity = t['quantity'].replace("_", " ") + at_speed + f" ({t['mode']})"
        cells = [html.escape(t['figure']), html.escape(what), html.escape(quantity), html.escape(t['paper']),
                 html.escape(t['size_rule'])]
        for solver in solvers:
            change = t[f"{solver}_change"]
            note = t[f"{solver}_note"]
            text = f"{t[f'{solver}_baseline']} → {t[f'{solver}_member']}"
            if np.isfinite(change):
                text += f" ({change:+.3g} {t['unit']})" if t['unit'] == "Hz" else f" ({change:+.1f} {t['unit']})"
            if note:
                text += f" [{note}]"
            cells.append(html.escape(text))
            for verdict in (t[f"{solver}_sign"], t[f"{solver}_size"]):
                css = VERDICT_CSS.get(verdict, "")
                cells.append(f"<span class='{css}'>{html.escape(verdict.replace('_', ' '))}</span>" if css else
                             html.escape(verdict))
        quote = f"“{html.escape(t['quote'])}” ({html.escape(t['location'])})"
        tds = []
        for cell in cells:
            css = ""
            if cell.startswith("<span class='"):
                css = cell.split("'")[1]
                cell = cell.split(">", 1)[1].rsplit("<", 1)[0]
            tds.append(f"<td class='{css}'>{cell}</td>" if css else f"<td>{cell}</td>")
        tds.append(f"<td class='quote'>{quote}</td>")
        rows.append("<tr>" + "".join(tds) + "</tr>")
    counts = {}
    for solver in solvers:
        for kind in ("sign", "size"):
            column = trends[f"{solver}_{kind}"]
            counts[(solver, kind)] = f"{int((column == PASS).sum())} of {int(column.isin([PASS, FAIL]).sum())}"
    lead = ("<p class='note'>Each effect the paper states in its text (cases/data/paper/trends.toml), its value "
            "beside each solver's, computed from the flutter and eigen tables. <b>sign</b>: our change has the "
            "paper's direction (unstable throughout counts below every crossing, stable throughout above); "
            "<b>size</b>: within the band shown (half the paper's change, at least the resolution of its numbers: "
            "5 kt, 0.5 % critical, 0.02 Hz, 1 %), or the member's stated status; <i>not stated</i>: the paper gives "
            "no sign or no size; <i>beyond range</i>: our member is stable (unstable) over the whole range and the "
            "paper's band reaches past that end; <i>not run</i>: a solver has no results for a sub-case (never a "
            "pass). Passing: "
            + "; ".join(f"{short_name(s)} {k} {v}" for (s, k), v in counts.items()) + ".</p>")
    return lead + "<table><tr>" + "".join(f"<th>{h}</th>" for h in head) + "</tr>" + "".join(rows) + "</table>"


def _elastic(analysis) -> bool:
    return analysis.subcase.model.rotor.blade_model == "elastic"


def _paper_plots(case, have_results: list) -> list[str]:
    """The paper's Fig. 8 (rotor and wing frequencies) for an unswept elastic case, and its Fig. 14 (the wing beam
    beside the regressive lag mode over the sweep) for a swept elastic one, both solvers."""
    elastic = [a for a in have_results if _elastic(a)]
    if not elastic:
        return []
    if len(case.subcases) == 1:
        figure = "the paper's Fig. 8" if "8" in case.info.figure.replace(",", " ").split() else "as the paper's Fig. 8"
        title = f"{case.id}: rotor and wing modes ({figure}); wing/pylon modes thick"
        plot = rotor_wing_frequency_plot(elastic[0], title=title)
        return [f"<img alt='rotor and wing mode frequencies' src='{plot}'>"]
    figure = "the paper's Fig. 14, " if "14" in case.info.figure else ""
    title = (f"{case.id}: wing beam and regressive lag mode across the sweep ({figure}both solvers); at a soft "
             "in-plane member (lag below 1/rev) the regressive lag is 1/rev - nu")
    return [f"<img alt='wing beam and regressive lag' src='{wing_and_lag_plot(elastic, title=title)}'>"]


def shape_subcases(comparison: Comparison) -> dict[str, str]:
    """Sub-case id -> '' for the sub-cases whose mode shapes the report draws, or -> the id of the sub-case with
    the same model whose shapes stand for it. Drawn: unswept cases, every trend's baseline, and every sub-case
    of a trend that reads a mode other than its case's followed one (the regressive lag of Figs. 14 and 17);
    each model once (the parametric baseline recurs in Figs. 13 and 15-18). A figure costs seconds, so not
    every member of every sweep gets one; the eigen table has every shape."""
    wanted = [c.subcases[0].id for c in comparison.cases.values() if len(c.subcases) == 1]
    for t in comparison.trends.itertuples() if not comparison.trends.empty else []:
        wanted.append(t.baseline)
        case = comparison.cases.get(t.baseline.split("[")[0])
        followed = case.reference.followed_mode if case is not None and case.reference else None
        if t.mode != followed:
            wanted += [t.baseline, *t.member.split(" | ")]
    hashes = {}
    runs = comparison.runs
    if not runs.empty and "model_hash" in runs:
        hashes = dict(zip(runs["subcase_id"], runs["model_hash"]))
    chosen: dict[str, str] = {}
    first_of: dict[str, str] = {}
    order = [s.id for c in comparison.cases.values() for s in c.subcases]
    for subcase_id in sorted(set(wanted) & set(order), key=order.index):
        model = hashes.get(subcase_id, subcase_id)
        chosen[subcase_id] = first_of.setdefault(model, subcase_id) if model in first_of else ""
    return chosen


def _mode_shapes(analysis, followed: str | None, shapes: dict[str, str]) -> str:
    """Span-wise blade shapes of the rotor modes (and the followed mode) at the lowest speed and near flutter,
    collapsed in a <details>, for the sub-cases of ``shapes`` (see shape_subcases)."""
    if not _elastic(analysis) or analysis.subcase.id not in shapes:
        return ""
    same = shapes[analysis.subcase.id]
    if same:
        return (f"<p class='note'>mode shapes: the same model as <a href='#{html.escape(same)}'>"
                f"{html.escape(same)}</a>, drawn there</p>")
    modes = rotor_modes(analysis, followed=followed)
    if not modes:
        return ""
    speeds = shape_speeds(analysis, followed)
    return (f"<details><summary>mode shapes: {len(modes)} rotor modes (and the followed mode) at "
            f"{', '.join(f'{v:g}' for v in speeds)} kt</summary>"
            f"<img alt='mode shapes' src='{mode_shape_plot(analysis, modes, speeds)}'></details>")


def _case_section(comparison: Comparison, case_id: str, shapes: dict[str, str]) -> str:
    case = comparison.cases[case_id]
    analyses = [comparison.analyses[s.id] for s in case.subcases if s.id in comparison.analyses]
    label = case.reference.followed_mode if case.reference else None
    paper_kt = {r.member: r.speed_kt for r in (case.reference.flutter if case.reference else ())
                if r.kind == "absolute"}
    parts = [f"<h2 id='{html.escape(case.id)}'>{html.escape(case.info.figure)}: {html.escape(case.info.title)}</h2>",
             f"<p class='note'>case <code>{html.escape(case.id)}</code>; {html.escape(case.info.description)}"
             f"{'; followed mode: <b>' + html.escape(label) + '</b>' if label else ''}</p>"]
    if case.reference and case.reference.flutter:
        parts.append("<p class='note'>Paper: " + "; ".join(
            html.escape(f"{r.member or case.id}: {describe(r)} ({r.source})") for r in case.reference.flutter) + "</p>")
    have_results = [a for a in analyses if a.solvers]
    if label and have_results:
        parts.append(f"<img alt='followed mode' src='{followed_mode_plots(have_results, label, paper_kt)}'>")
    parts += _paper_plots(case, have_results)
    if is_fan(have_results):
        parts.append(_fan_section(have_results, comparison.solvers))
        have_results = []             # one airspeed per member: the fan says it all; the tables hold the rest
    for analysis in have_results:
        parts.append(f"<h3 id='{html.escape(analysis.subcase.id)}'>{html.escape(analysis.subcase.id)}</h3>")
        parts.append(f"<img alt='modes' src='{mode_plots(analysis, paper_kt.get(analysis.subcase.member))}'>")
        parts.append(_mode_shapes(analysis, label, shapes))
        flutter = comparison.flutter[comparison.flutter["subcase_id"] == analysis.subcase.id]
        if not flutter.empty:
            wide = flutter.pivot_table(index="mode_label", columns="solver", values=["status", "flutter_speed_kt"],
                                       aggfunc="first", sort=False)
            wide.columns = [f"{solver} {what}" for what, solver in wide.columns]
            parts.append(_table(wide.reset_index()))
        parts += _failing_comparisons(comparison, analysis.subcase.id)
    members = [(a.subcase.id, a.subcase.member or a.subcase.id) for a in have_results]
    if members and not comparison.trim.empty:
        parts.append(f"<img alt='trim' src='{trim_plot(comparison.trim, members)}'>")
    dropped = comparison.dropped[comparison.dropped["case_id"] == case.id]
    if not dropped.empty:
        parts.append(f"<p class='note'>{len(dropped)} airspeeds asked for have no roots (all in dropped.csv):</p>")
        parts.append(_table(dropped[["subcase_id", "solver", "speed_kt", "run_status", "reason"]]))
    runs = comparison.runs[comparison.runs["case_id"] == case.id]
    provenance = runs[["subcase_id", "solver", "status", "reason", "cached", "run_time_s", "wall_time_s",
                       "model_hash", "solver_hash", "solver_version", "settings"]]
    parts.append("<details><summary>provenance</summary>" + _table(provenance) + "</details>")
    return "\n".join(parts)


def _failing_comparisons(comparison: Comparison, subcase_id: str) -> list[str]:
    """The sub-case's comparisons outside tolerance, those no refinement explains first, and its known difference."""
    parts = []
    failing = comparison.differences
    if not failing.empty:
        failing = failing[(failing["subcase_id"] == subcase_id) & (failing["verdict"] == FAIL)]
    if not failing.empty:
        left = failing[failing[EXPLAINED_BY] == ""]
        parts.append(f"<p class='note'>{len(failing)} comparisons outside tolerance, {len(failing) - len(left)} of "
                     "them explained by refining the discretizations (explained_by; docs/compare.md); first 15, "
                     "unexplained first (all in differences.csv):</p>")
        values = [s for s in comparison.solvers if s in failing.columns]
        shown = pd.concat([left, failing[failing[EXPLAINED_BY] != ""]]).head(15)
        parts.append(_table(shown[["mode_label", "speed_kt", "quantity", *values, "difference", "tolerance",
                                   "verdict", EXPLAINED_BY]]))
    row = comparison.summary[comparison.summary["subcase_id"] == subcase_id] if not comparison.summary.empty \
        else comparison.summary
    if not row.empty and row.iloc[0].get("known_difference"):
        parts.append(f"<p class='note'><b>Known difference</b> (cases/data/paper/known_differences.toml): "
                     f"{html.escape(row.iloc[0]['known_difference'])}</p>")
    return parts


def _fan_section(analyses, solvers: tuple[str, ...]) -> str:
    rows = fan_rows(analyses)
    parts = [f"<img alt='fan diagram' src='{fan_plot(analyses)}'>"]
    if not rows.empty:
        wide = rows.pivot_table(index=["rotor_speed_rpm", "mode_label"], columns="solver", values="frequency_hz",
                                aggfunc="first").reset_index()
        base = solvers[0]
        for other in (s for s in solvers[1:] if {base, s} <= set(wide.columns)):
            wide[f"{other} - {base} (%)"] = 100 * (wide[other] - wide[base]) / wide[base]
        parts.append("<details><summary>collective-mode frequencies (Hz) at every rotor speed</summary>"
                     + _table(wide) + "</details>")
    return "\n".join(parts)


_FORKED: tuple[Comparison, dict[str, str]] | None = None
"""The comparison and shape choices a forked section worker inherited (_case_sections)."""


def _inherit(comparison: Comparison, shapes: dict[str, str]) -> None:
    global _FORKED
    _FORKED = (comparison, shapes)


def _forked_case_section(case_id: str) -> str:
    comparison, shapes = _FORKED
    return _case_section(comparison, case_id, shapes)


def _case_sections(comparison: Comparison, shapes: dict[str, str], workers: int | None) -> list[str]:
    """Every case's section, drawn in ``workers`` forked processes (default one per CPU): the plots are most of a
    report's cost (the whole paper: 112 PNGs, ~110 s of CPU). Forked, so the workers share the comparison's tables
    instead of pickling them; where fork is not available, in this process."""
    ids = list(comparison.cases)
    workers = min(workers or os.cpu_count() or 1, len(ids))
    if workers < 2 or "fork" not in multiprocessing.get_all_start_methods():
        return [_case_section(comparison, c, shapes) for c in ids]
    with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("fork"), initializer=_inherit,
                             initargs=(comparison, shapes)) as pool:
        return list(pool.map(_forked_case_section, ids))


def write_report(comparison: Comparison, out_dir: Path, extra_sections: tuple[str, ...] = (),
                 workers: int | None = None) -> Path:
    """report.html in out_dir; returns its path. ``extra_sections`` (HTML) follow the paper trends; ``workers``:
    processes drawing the case sections (default one per CPU)."""
    out = Path(out_dir) / "report.html"
    assign_styles(comparison.solvers)
    tol = comparison.tolerances
    counts = status_counts(comparison.runs)
    shapes = shape_subcases(comparison)
    index = " · ".join(f"<a href='#{html.escape(c)}'>{html.escape(comparison.cases[c].info.figure or c)}</a>"
                       for c in comparison.cases)
    body = [
        f"<h1>whirlpair: {html.escape(' vs '.join(solver_title(s) for s in comparison.solvers))}</h1>",
        f"<p class='note'>whirlpair {html.escape(VERSION)}, made {datetime.now(UTC):%Y-%m-%d %H:%M UTC}. "
        f"Runs: {html.escape(counts)}. Tolerances: frequency max({100 * tol.frequency_fraction:g} %, "
        f"{tol.frequency_hz:g} Hz), damping {100 * tol.damping_ratio:g} % critical, flutter speed "
        f"{tol.flutter_speed_kt:g} kt; paper band {tol.paper_band_kt:g} kt ({tol.paper_band_approximate_kt:g} kt "
        f"for the paper's 'about' values). {html.escape(style_note(comparison.solvers))}. Differences are each solver "
        f"minus {html.escape(comparison.solvers[0])}. Flutter speed: the lowest "
        "airspeed where the mode's damping goes from non-negative to negative, linearly interpolated.</p>",
        f"<p>{index} · <a href='#trends'>paper trends</a></p>",
        "<h2>Summary</h2>",
        *(f"<p class='note'>{html.escape(note)}</p>" for note in label_matching_notes(comparison)),
        summary_section(comparison.summary, comparison.cases),
        "<h2 id='trends'>The paper's stated effects</h2>", trend_section(comparison.trends), *extra_sections,
        *_case_sections(comparison, shapes, workers),
    ]
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("<!doctype html><html><head><meta charset='utf-8'><title>whirlpair report</title>"
                   f"<style>{STYLE}</style></head><body>" + "\n".join(body) + "</body></html>", encoding="utf-8")
    return out
