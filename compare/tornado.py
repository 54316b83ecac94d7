"""The tornado chart of one case's assumption sensitivity: each alternative's flutter-speed change, largest first."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # made headless, like every report plot
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from .sensitivity import BASELINE  # noqa: E402


def tornado_rows(table: pd.DataFrame, case_id: str) -> pd.DataFrame:
    """The rows of one case the chart draws: alternatives (not the baseline) with a finite change, one bar label
    per (alternative, sub-case: its sweep value in brackets), ordered by the largest |change| over the solvers,
    largest at the top."""
    rows = table[(table["case_id"] == case_id) & (table["assumption"] != BASELINE) & table["change_kt"].notna()]
    if rows.empty:
        return rows
    several = rows["subcase_id"].nunique() > 1
    rows = rows.assign(bar=[f"{a} {n}" + (f" [{m.partition('=')[2]}]" if several and m else "")
                            for a, n, m in zip(rows["assumption"], rows["alternative"], rows["member"], strict=True)])
    order = rows.groupby("bar")["change_kt"].apply(lambda c: float(np.max(np.abs(c)))).sort_values()
    return rows.assign(rank=rows["bar"].map({bar: i for i, bar in enumerate(order.index)})).sort_values("rank")


def tornado_chart(table: pd.DataFrame, case_id: str, solvers: list[str], path: Path) -> Path | None:
    """A PNG of one case's tornado (one bar per solver and alternative); None when no alternative has a change."""
    rows = tornado_rows(table, case_id)
    if rows.empty:
        return None
    bars = list(dict.fromkeys(rows["bar"]))
    height = 0.8 / max(len(solvers), 1)
    fig, ax = plt.subplots(figsize=(8.0, 1.2 + 0.35 * len(bars) * max(len(solvers), 1)))
    for k, solver in enumerate(solvers):
        mine = rows[rows["solver"] == solver].set_index("bar")["change_kt"]
        y = np.arange(len(bars)) + (k - (len(solvers) - 1) / 2) * height
        ax.barh(y, [mine.get(b, np.nan) for b in bars], height=height, label=solver)
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_yticks(np.arange(len(bars)), bars, fontsize=8)
    ax.set_xlabel("flutter speed change from the baseline reading (kt)")
    ax.set_title(f"{case_id}\nassumption sensitivity of the followed mode's flutter speed", fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
