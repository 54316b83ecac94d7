"""The self-contained HTML report: summary of every sub-case, then per case its plots, flutter table, trim and provenance."""

from __future__ import annotations

import html
from datetime import datetime, timezone
from pathlib import Path

import numpy as np
import pandas as pd

from cases.results import VERSION

from .paper import describe
from .plots import fan_plot, fan_rows, followed_mode_plots, is_fan, mode_plots, trim_plot
from .store import status_counts
from .study import Comparison
from .tolerances import FAIL, NOT_APPLICABLE, PASS

STYLE = """
body { font-family: system-ui, sans-serif; margin: 1.5em; color: #222; }
table { border-collapse: collapse; font-size: 12px; margin: 0.5em 0 1.2em; }
th, td { border: 1px solid #ccc; padding: 2px 6px; text-align: left; vertical-align: top; }
th { background: #f0f0f0; }
td.pass { background: #d8f0d8; } td.fail { background: #f6cccc; font-weight: bold; } td.na { color: #888; }
td.skipped { color: #a60; } td.failed { color: #b00; font-weight: bold; }
img { max-width: 100%; } h2 { border-top: 2px solid #888; padding-top: 0.6em; }
.note { color: #555; font-size: 13px; max-width: 70em; }
"""

SUMMARY_COLUMNS = {
    "subcase_id": "sub-case", "followed_mode": "followed mode",
    "modal_flutter": "modal", "fem_flutter": "FE", "flutter_difference_kt": "FE - modal (kt)",
    "flutter_verdict": "flutter", "parity_verdict": "parity (all modes)", "modal_lowest": "lowest, modal",
    "fem_lowest": "lowest, FE", "paper_value": "paper", "paper_verdict_modal": "paper: modal",
    "paper_verdict_fem": "paper: FE",
}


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


def summary_view(summary: pd.DataFrame) -> pd.DataFrame:
    """The summary table as shown at the top of the report."""
    if summary.empty:
        return summary
    view = summary.copy()
    for solver in ("modal", "fem"):
        view[f"{solver}_flutter"] = [_speed(s, v, r) for s, v, r in
                                     zip(view[f"{solver}_status"], view[f"{solver}_flutter_speed_kt"], view[f"{solver}_run"])]
        view[f"{solver}_lowest"] = [
            "" if not (r == "ok" or r.startswith("partial")) else (f"{m}: {_speed(s, v, r)}" if m else _speed(s, v, r))
            for m, s, v, r in zip(view[f"{solver}_lowest_mode"], view[f"{solver}_lowest_status"],
                                  view[f"{solver}_lowest_kt"], view[f"{solver}_run"])]
    view["flutter_difference_kt"] = view["flutter_difference_kt"].map(lambda v: _number(v, 1))
    return view[list(SUMMARY_COLUMNS)].rename(columns=SUMMARY_COLUMNS)


def _case_section(comparison: Comparison, case_id: str) -> str:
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
    if is_fan(have_results):
        parts.append(_fan_section(have_results))
        have_results = []             # one airspeed per member: the fan says it all; the tables hold the rest
    for analysis in have_results:
        parts.append(f"<h3>{html.escape(analysis.subcase.id)}</h3>")
        parts.append(f"<img alt='modes' src='{mode_plots(analysis, paper_kt.get(analysis.subcase.member))}'>")
        flutter = comparison.flutter[comparison.flutter["subcase_id"] == analysis.subcase.id]
        if not flutter.empty:
            wide = flutter.pivot_table(index="mode_label", columns="solver", values=["status", "flutter_speed_kt"],
                                       aggfunc="first", sort=False)
            wide.columns = [f"{solver} {what}" for what, solver in wide.columns]
            parts.append(_table(wide.reset_index()))
        failing = comparison.differences
        if not failing.empty:
            failing = failing[(failing["subcase_id"] == analysis.subcase.id) & (failing["verdict"] == FAIL)]
            if not failing.empty:
                parts.append(f"<p class='note'>{len(failing)} comparisons outside tolerance (first 15; all in "
                             "differences.csv):</p>")
                parts.append(_table(failing[["mode_label", "speed_kt", "quantity", "modal", "fem", "difference",
                                             "tolerance", "verdict"]].head(15)))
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


def _fan_section(analyses) -> str:
    rows = fan_rows(analyses)
    parts = [f"<img alt='fan diagram' src='{fan_plot(analyses)}'>"]
    if not rows.empty:
        wide = rows.pivot_table(index=["rotor_speed_rpm", "mode_label"], columns="solver", values="frequency_hz",
                                aggfunc="first").reset_index()
        if {"modal", "fem"} <= set(wide.columns):
            wide["fem - modal (%)"] = 100 * (wide["fem"] - wide["modal"]) / wide["modal"]
        parts.append("<details><summary>collective-mode frequencies (Hz) at every rotor speed</summary>"
                     + _table(wide) + "</details>")
    return "\n".join(parts)


def write_report(comparison: Comparison, out_dir: Path) -> Path:
    """report.html in out_dir; returns its path."""
    out = Path(out_dir) / "report.html"
    tol = comparison.tolerances
    counts = status_counts(comparison.runs)
    index = " · ".join(f"<a href='#{html.escape(c)}'>{html.escape(comparison.cases[c].info.figure or c)}</a>"
                       for c in comparison.cases)
    body = [
        "<h1>whirlpair: solver_modal vs solver_fem</h1>",
        f"<p class='note'>whirlpair {html.escape(VERSION)}, made {datetime.now(timezone.utc):%Y-%m-%d %H:%M UTC}. "
        f"Runs: {html.escape(counts)}. Tolerances: frequency max({100 * tol.frequency_fraction:g} %, "
        f"{tol.frequency_hz:g} Hz), damping {100 * tol.damping_ratio:g} % critical, flutter speed "
        f"{tol.flutter_speed_kt:g} kt; paper band {tol.paper_band_kt:g} kt ({tol.paper_band_approximate_kt:g} kt "
        "for the paper's 'about' values). Modal solver solid lines, FE solver dashed. Flutter speed: the lowest "
        "airspeed where the mode's damping goes from non-negative to negative, linearly interpolated.</p>",
        f"<p>{index}</p>",
        "<h2>Summary</h2>", _table(summary_view(comparison.summary)),
        *(_case_section(comparison, c) for c in comparison.cases),
    ]
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("<!doctype html><html><head><meta charset='utf-8'><title>whirlpair report</title>"
                   f"<style>{STYLE}</style></head><body>" + "\n".join(body) + "</body></html>", encoding="utf-8")
    return out
