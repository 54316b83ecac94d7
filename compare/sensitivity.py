"""Assumption sensitivity: each case under every alternative reading of ASSUMPTIONS.md, one at a time, and the change
of its followed mode's flutter speed from the baseline reading.

The alternatives are cases.assumptions records. A case under an alternative is the same case file loaded with the
alternative's field values over its own; its sub-cases run through compare's plan, runner and result cache like
any other (a sub-case id gets the suffix ``@A-ID:name``), and each solver's flutter speed of the followed mode is
found as the comparison finds it (compare.analysis, both solvers tracked and labelled together). An alternative
that cannot change a case (not yet available, a condition the case does not meet, a value the case already has) is
a skipped row with its reason, never silence. Where the case itself sweeps the alternative's field over both
values (Fig. 6's rotor-mass accountings), the alternative's row is the sweep member with its value, its change
measured from the member with the chosen value.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from cases.assumptions import Alternative, Assumption, applicability, apply, changed_subcases, swept_pair
from cases.loader import Case, SubCase

from .analysis import analyze_subcase
from .cache import ResultCache, cache_key
from .flutter import CROSSING
from .runner import HAS_RESULTS, SKIPPED, Outcome, Task, for_subcase, with_speeds
from .study import followed_result

BASELINE = "baseline"
"""The assumption and alternative columns of the rows of the readings as chosen."""

NOT_CACHED = "not_cached"
"""Status of a row whose run is not in the cache (a report that only reads the cache)."""

COLUMNS = ("case_id", "assumption", "alternative", "subcase_id", "member", "solver", "status", "flutter_speed_kt",
           "baseline_flutter_speed_kt", "change_kt", "airspeeds", "reason")


@dataclass(frozen=True, kw_only=True)
class Variant:
    """One case under one reading: the baseline (alternative None) or an alternative, with the sub-cases to run
    as (baseline sub-case, sub-case to run) pairs, or the reason it is skipped."""

    case: Case
    alternative: Alternative | None
    pairs: tuple[tuple[SubCase, SubCase], ...] = ()
    skipped: str = ""

    @property
    def names(self) -> tuple[str, str]:
        alt = self.alternative
        return (BASELINE, BASELINE) if alt is None else (alt.assumption, alt.name)


def tagged(sub: SubCase, alternative: Alternative) -> SubCase:
    """The sub-case under an alternative, with an id that says so."""
    return dataclasses.replace(sub, id=f"{sub.id}@{alternative.label}")


def variants(case: Case, records: Sequence[Assumption], members: Sequence[str] | None = None) -> list[Variant]:
    """The baseline and every alternative of ``records`` for one case, restricted to the sub-cases ``members``
    names (their sub-case ids; None: all)."""
    chosen = [s for s in case.subcases if members is None or s.id in members]
    found = [Variant(case=case, alternative=None, pairs=tuple((s, s) for s in chosen))]
    ids = {s.id for s in chosen}
    for record, alt in ((r, a) for r in records for a in r.alternatives):
        swept = swept_pair(alt, record.chosen, case)
        if swept is not None and swept[0].id in ids:  # the case's own sweep holds the alternative: its member
            found.append(Variant(case=case, alternative=alt, pairs=((swept[0], tagged(swept[1], alt)),)))
            continue
        why = applicability(alt, case)
        if why:
            found.append(Variant(case=case, alternative=alt, skipped=why))
            continue
        pairs = tuple((b, tagged(o, alt)) for b, o in changed_subcases(alt, case, apply(alt, case)) if b.id in ids)
        found.append(Variant(case=case, alternative=alt, pairs=pairs,
                             skipped="" if pairs else "changes none of the sub-cases (they already have this reading "
                             "or do not meet its condition)"))
    return found


WINDOW_SPEEDS = 3
"""Airspeeds an alternative runs on each side of the interval holding the baseline's crossing (up to 8 of a
sweep's 18): its flutter speed is found from the same two bracketing airspeeds as over the whole sweep, and a
crossing that moves to the window's outer intervals or out of it (or a window that starts unstable) is run
again over the whole sweep (``needs_whole_sweep``). Sensitivity only asks for the flutter speed; the alternative
sweeps are its whole cost (each elastic solver_fem sweep about 40 s)."""


def crossing_window(speeds_kt: Sequence[float], flutter_kt: float) -> tuple[float, ...]:
    """The sweep's airspeeds from WINDOW_SPEEDS below the interval holding ``flutter_kt`` to WINDOW_SPEEDS above."""
    k = max(i for i, v in enumerate(speeds_kt) if v <= flutter_kt) if flutter_kt >= speeds_kt[0] else 0
    return tuple(speeds_kt[max(0, k - WINDOW_SPEEDS): k + 2 + WINDOW_SPEEDS])


def windowed(found: Sequence[Variant], solvers: Sequence[str],
             baseline: dict[tuple[str, str], Outcome]) -> list[Variant]:
    """The variants with each alternative sub-case cut to the window about its baseline's crossing (every
    solver's: their union); a sub-case whose baseline has no crossing in some solver keeps its whole sweep."""
    label_of = {v.case.id: v.case.reference.followed_mode if v.case.reference else None for v in found}
    cut = []
    for variant in found:
        if variant.alternative is None or variant.skipped:
            cut.append(variant)
            continue
        pairs = []
        for base, run in variant.pairs:
            states = followed_states(base, label_of[variant.case.id], solvers, baseline).values()
            speeds = tuple(float(v) for v in run.model.operating.speeds_kt)
            if all(status == CROSSING for status, _, _ in states):
                window = [set(crossing_window(speeds, speed)) for _, speed, _ in states]
                speeds = tuple(v for v in speeds if v in set().union(*window))
            pairs.append((base, with_speeds(run, speeds)))
        cut.append(dataclasses.replace(variant, pairs=tuple(pairs)))
    return cut


def needs_whole_sweep(run: SubCase, status: str, flutter_kt: float, whole: SubCase) -> bool:
    """Whether a windowed alternative run must be repeated over the whole sweep: no crossing inside its window,
    or one in the window's first or last interval (the window may have cut off the mode's way there)."""
    speeds = run.model.operating.speeds_kt
    if tuple(speeds) == tuple(whole.model.operating.speeds_kt):
        return False
    return status != CROSSING or not (speeds[1] <= flutter_kt <= speeds[-2])


def subcases_to_run(found: Sequence[Variant]) -> list[SubCase]:
    """Every sub-case the variants run, each once."""
    return list({run.id: run for v in found for _, run in v.pairs}.values())


def cached_outcomes(tasks: Sequence[Task], cache: ResultCache) -> list[Outcome | None]:
    """The cached outcome of each task, None where the cache has none: what a report shows without running."""
    found = []
    for task in tasks:
        hit = cache.get(cache_key(task.subcase, task.solver, task.module, task.numerics_section))
        found.append(None if hit is None else dataclasses.replace(for_subcase(hit, task.subcase), cached=True))
    return found


def followed_states(run: SubCase, label: str | None, solvers: Sequence[str],
              outcomes: dict[tuple[str, str], Outcome]) -> dict[str, tuple[str, float, str]]:
    """solver -> (status, flutter speed, reason) of the followed mode in one sub-case."""
    eigen = {s: outcomes[(run.id, s)].result.eigen for s in solvers
             if (run.id, s) in outcomes and outcomes[(run.id, s)].status in HAS_RESULTS}
    analysis = analyze_subcase(run, eigen, baseline=solvers[0]) if eigen else None
    found = {}
    for solver in solvers:
        outcome = outcomes.get((run.id, solver))
        if outcome is None:
            found[solver] = (NOT_CACHED, np.nan, "no result in the cache (run `whirlpair sensitivity`)")
        elif solver not in eigen:
            found[solver] = (outcome.status, np.nan, outcome.reason)
        else:
            result = followed_result(analysis, label, solver)
            found[solver] = (result.status, result.flutter_speed_kt, outcome.reason)
    return found


def sensitivity_table(found: Sequence[Variant], solvers: Sequence[str],
                      outcomes: dict[tuple[str, str], Outcome]) -> pd.DataFrame:
    """One row per (variant, sub-case, solver), and one per skipped variant; ``outcomes`` by (sub-case id, solver).

    change_kt is the flutter speed minus the baseline reading's, for the same sub-case and solver (exactly 0 on
    the baseline rows); NaN where either has no crossing."""
    rows, baseline = [], {}
    for variant in found:
        assumption, alternative = variant.names
        case = variant.case
        if variant.skipped:
            rows.append({"case_id": case.id, "assumption": assumption, "alternative": alternative,
                         "subcase_id": "", "member": "", "solver": "", "status": SKIPPED,
                         "flutter_speed_kt": np.nan, "baseline_flutter_speed_kt": np.nan, "change_kt": np.nan,
                         "airspeeds": 0, "reason": variant.skipped})
            continue
        label = case.reference.followed_mode if case.reference else None
        for base, run in variant.pairs:
            for solver, (status, speed, reason) in followed_states(run, label, solvers, outcomes).items():
                if variant.alternative is None:
                    baseline[(base.id, solver)] = speed
                reference = baseline.get((base.id, solver), np.nan)
                rows.append({"case_id": case.id, "assumption": assumption, "alternative": alternative,
                             "subcase_id": base.id, "member": base.member, "solver": solver, "status": status,
                             "flutter_speed_kt": speed, "baseline_flutter_speed_kt": reference,
                             "change_kt": speed - reference, "airspeeds": len(run.model.operating.speeds_kt),
                             "reason": reason})
    return pd.DataFrame(rows, columns=list(COLUMNS))


def assumption_ranges(table: pd.DataFrame, paper: pd.DataFrame, solvers: Sequence[str]) -> pd.DataFrame:
    """Per paper comparison (rows of ``paper``: subcase_id, paper_value, paper_speed_kt), each solver's baseline
    flutter speed and the range the baseline and the alternatives span, and whether the paper's speed (absolute
    statements only) lies inside; with how many alternative rows have a speed and how many have none (no crossing,
    no result, not cached)."""
    rows = []
    for ref in paper.itertuples():
        row = {"subcase_id": ref.subcase_id, "paper_value": ref.paper_value, "paper_speed_kt": ref.paper_speed_kt}
        for solver in solvers:
            mine = table[(table["subcase_id"] == ref.subcase_id) & (table["solver"] == solver)]
            base = mine[mine["assumption"] == BASELINE]["flutter_speed_kt"]
            speeds = mine["flutter_speed_kt"].dropna()
            alts = mine[mine["assumption"] != BASELINE]
            low, high = (speeds.min(), speeds.max()) if not speeds.empty else (np.nan, np.nan)
            inside = "" if not np.isfinite(ref.paper_speed_kt) or speeds.empty \
                else ("yes" if low <= ref.paper_speed_kt <= high else "no")
            row.update({f"{solver}_flutter_speed_kt": base.iloc[0] if not base.empty else np.nan,
                        f"{solver}_range_low_kt": low, f"{solver}_range_high_kt": high,
                        f"{solver}_paper_inside": inside,
                        f"{solver}_alternatives": int(alts["flutter_speed_kt"].notna().sum()),
                        f"{solver}_no_speed": int(alts["flutter_speed_kt"].isna().sum())})
        rows.append(row)
    return pd.DataFrame(rows)
