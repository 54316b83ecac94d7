"""The report's assumption ranges: for each paper comparison, the flutter speeds the alternative readings span
beside the paper's value and each solver's, and whether the paper's value lies inside."""

from __future__ import annotations

import html
from pathlib import Path

import numpy as np
import pandas as pd

from cases.results import write_table

from .sensitivity import BASELINE, NOT_CACHED, assumption_ranges
from .store import provenance


def paper_rows(flutter: pd.DataFrame) -> pd.DataFrame:
    """One row per sub-case with a paper value: its id, the value as the report words it, and the speed (NaN for
    a relative or categorical statement)."""
    if flutter.empty:
        return pd.DataFrame(columns=["subcase_id", "paper_value", "paper_speed_kt"])
    rows = flutter[flutter["followed"] & (flutter["paper_value"] != "")]
    rows = rows.assign(paper_speed_kt=np.where(rows["paper_kind"] == "absolute", rows["paper_speed_kt"], np.nan))
    return rows.drop_duplicates("subcase_id")[["subcase_id", "paper_value", "paper_speed_kt"]]


def _kt(value: float) -> str:
    return "—" if not np.isfinite(value) else f"{value:.1f}"


def range_section(ranges: pd.DataFrame, solvers: list[str], computed: bool, found: int, needed: int) -> str:
    """The HTML section: a row per paper comparison, per solver 'baseline [low, high]' and the paper inside or not."""
    source = "computed for this report (--sensitivity)" if computed else \
        f"read from the result cache: {found} of {needed} runs are cached (`whirlpair reproduce --sensitivity` " \
        "computes the rest)"
    parts = ["<h2 id='assumptions'>Assumption ranges</h2>",
             f"<p class='note'>For each paper comparison, the flutter speed of the followed mode under the baseline "
             "readings of ASSUMPTIONS.md and the range it spans when each alternative reading "
             f"(cases/data/paper/assumptions.toml) is applied alone; {html.escape(source)}. The per-alternative "
             "values are in sensitivity.csv, the ranges in assumption_ranges.csv.</p>"]
    if ranges.empty or found == 0:
        parts.append("<p class='note'>No assumption range is available: none of the alternative runs is cached.</p>")
        return "\n".join(parts)
    head = "<tr><th>sub-case</th><th>paper</th>" + "".join(
        f"<th>{html.escape(s)}: baseline [range] (kt)</th><th>paper inside ({html.escape(s)})</th>" for s in solvers) \
        + "</tr>"
    body = []
    for row in ranges.to_dict("records"):
        cells = [html.escape(row["subcase_id"]), html.escape(str(row["paper_value"]))]
        for s in solvers:
            cells.append(f"{_kt(row[f'{s}_flutter_speed_kt'])} [{_kt(row[f'{s}_range_low_kt'])}, "
                         f"{_kt(row[f'{s}_range_high_kt'])}] ({row[f'{s}_alternatives']} alternatives with a speed, "
                         f"{row[f'{s}_no_speed']} without)")
            cells.append(row[f"{s}_paper_inside"] or "—")
        body.append("<tr>" + "".join(f"<td>{c}</td>" for c in cells) + "</tr>")
    parts.append(f"<table>{head}{''.join(body)}</table>")
    return "\n".join(parts)


def write_ranges(comparison, sensitivity, out_dir: Path) -> str:
    """Write sensitivity.csv and assumption_ranges.csv (and .parquet) into out_dir; the report's HTML section."""
    solvers = [s for s in comparison.solvers if s in set(sensitivity.table["solver"])]
    ranges = assumption_ranges(sensitivity.table, paper_rows(comparison.flutter), solvers)
    meta = provenance(comparison.runs)
    write_table(sensitivity.table, out_dir, "sensitivity", meta)
    write_table(ranges, out_dir, "assumption_ranges", meta)
    table = sensitivity.table
    alternative_rows = table[(table["assumption"] != BASELINE) & (table["status"] != "skipped")]
    found = int((alternative_rows["status"] != NOT_CACHED).sum())
    return range_section(ranges, solvers, sensitivity.computed, found, len(alternative_rows))
