"""`whirlpair sensitivity CASE... --out DIR`: every applicable alternative reading, one at a time, with the solvers.

Writes sensitivity.csv (and .parquet): per (assumption, alternative, sub-case, solver) the flutter speed of the
case's followed mode and its change from the baseline reading, skipped alternatives with their reasons; and
tornado_CASE.png per case. Exit codes as `whirlpair run`: 0 when everything asked for was computed, 1 when a run
failed or dropped airspeeds or nothing was computed, 2 for bad input (before any computing), 130 on Ctrl-C.
"""

from __future__ import annotations

import argparse
import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

import pandas as pd

from cases.assumptions import Assumption, load_assumptions
from cases.loader import Case, SubCase, load_case
from cases.results import write_table

from .cache import ResultCache
from .command_support import (
    DEFAULT_SOLVERS,
    UsageError,
    cache_for,
    computation_status,
    execution_options,
    executor_for,
    publish,
    select,
    solver_names,
    staging_for,
)
from .paper import reference_for
from .runner import Outcome, plan, run
from .sensitivity import (
    BASELINE,
    NOT_CACHED,
    Variant,
    cached_outcomes,
    followed_states,
    needs_whole_sweep,
    sensitivity_table,
    subcases_to_run,
    variants,
    windowed,
)
from .solvers import SolverNotFound

SHOWN = ["assumption", "alternative", "subcase_id", "solver", "status", "flutter_speed_kt", "change_kt"]


def case_variants(subcases: Sequence[SubCase], records: Sequence[Assumption]) -> tuple[list[Case], list[Variant]]:
    """The cases of the selected sub-cases, and their variants restricted to the selected members."""
    by_case: dict[str, list[str]] = {}
    paths = {}
    for sub in subcases:
        by_case.setdefault(sub.case_id, []).append(sub.id)
        paths[sub.case_id] = sub.path
    cases = [load_case(paths[c]) for c in by_case]
    return cases, [v for case in cases for v in variants(case, records, by_case[case.id])]


def sensitivity_outcomes(found: Sequence[Variant], solvers: Sequence[str], cache: ResultCache, *, compute: bool,
                         executor=None, workers: int | None = None) -> tuple[list[Variant], list[Outcome]]:
    """The variants as run and the outcomes of every sub-case they need: run (cached results reused), or only
    those cached. The baselines first, then each alternative over the window about its baseline's crossing
    (compare.sensitivity.windowed), then over the whole sweep where the window does not hold its crossing."""
    def outcomes_of(subcases: list[SubCase]) -> list[Outcome]:
        try:
            tasks = plan(subcases, list(solvers))
        except SolverNotFound as exc:
            raise UsageError(str(exc)) from None
        if compute:
            return run(tasks, executor=executor, workers=workers, cache=cache)
        return [o for o in cached_outcomes(tasks, cache) if o is not None]

    baselines = [v for v in found if v.alternative is None]
    outcomes = outcomes_of(subcases_to_run(baselines))
    by_run = {(o.subcase_id, o.solver): o for o in outcomes}
    cut = windowed(found, solvers, by_run)
    more = outcomes_of(subcases_to_run([v for v in cut if v.alternative is not None]))
    by_run.update({(o.subcase_id, o.solver): o for o in more})
    final = [_whole_where_needed(v, whole, solvers, by_run) for v, whole in zip(cut, found, strict=True)]
    again = [pair for v, c in zip(final, cut, strict=True) for pair, w in zip(v.pairs, c.pairs, strict=True)
             if pair[1] is not w[1]]
    rerun = outcomes_of([r for _, r in again]) if again else []
    by_run.update({(o.subcase_id, o.solver): o for o in rerun})   # a whole sweep replaces its window's outcome
    return final, list(by_run.values())


def _whole_where_needed(variant: Variant, whole: Variant, solvers: Sequence[str],
                        by_run: dict[tuple[str, str], Outcome]) -> Variant:
    """The variant with each windowed sub-case whose crossing the window does not hold back at its whole sweep."""
    if variant.alternative is None or variant.skipped:
        return variant
    label = variant.case.reference.followed_mode if variant.case.reference else None
    pairs = []
    for (base, windowed_run), (_, whole_run) in zip(variant.pairs, whole.pairs, strict=True):
        states = followed_states(windowed_run, label, solvers, by_run).values()
        redo = any(needs_whole_sweep(windowed_run, status, speed, whole_run) for status, speed, _ in states
                   if status != NOT_CACHED)
        pairs.append((base, whole_run if redo else windowed_run))
    return dataclasses.replace(variant, pairs=tuple(pairs))


@dataclass(frozen=True, kw_only=True)
class ReproduceSensitivity:
    """What `reproduce` reports of the assumption sensitivity: the table, the outcomes it rests on, whether they
    were computed (--sensitivity) or only read from the cache, and how many runs it needed."""

    table: pd.DataFrame
    outcomes: list[Outcome]
    computed: bool
    needed: int


def reproduce_sensitivity(args: argparse.Namespace, subcases: Sequence[SubCase],
                          solvers: Sequence[str]) -> ReproduceSensitivity:
    """The sensitivity of every sub-case with a paper value: run with --sensitivity, else read from the cache."""
    loaded = {path: load_case(path) for path in dict.fromkeys(s.path for s in subcases)}
    referenced = [s for s in subcases if reference_for(loaded[s.path].reference, s.member) is not None]
    cases, found = case_variants(referenced, load_assumptions())
    needed = len(subcases_to_run(found)) * len(solvers)
    if args.sensitivity:
        print(_cost_line(cases, found, solvers))
    cache = cache_for(args)
    with executor_for(args) as executor:
        found, outcomes = sensitivity_outcomes(found, solvers, cache, compute=args.sensitivity, executor=executor,
                                               workers=args.workers)
    table = sensitivity_table(found, solvers, {(o.subcase_id, o.solver): o for o in outcomes})
    if not args.sensitivity:
        print(f"assumption ranges: {len(outcomes)} of {needed} runs are in the cache (--sensitivity computes them)")
    return ReproduceSensitivity(table=table, outcomes=list(outcomes) if args.sensitivity else [],
                                computed=args.sensitivity, needed=needed)


def _cost_line(cases: list[Case], found: list[Variant], solvers: Sequence[str]) -> str:
    applied = [v for v in found if v.alternative is not None and not v.skipped]
    skipped = [v for v in found if v.skipped]
    runs = len(subcases_to_run(found)) * len(solvers)
    return (f"sensitivity: {len(cases)} cases, {len(applied)} alternatives apply, {len(skipped)} skipped; "
            f"{runs} solver runs, baseline included (a run already cached, or identical to another, is not repeated)")


def _cmd_sensitivity(args: argparse.Namespace) -> int:
    records = load_assumptions()
    subcases = select(args.cases, False)
    cases, found = case_variants(subcases, records)
    print(_cost_line(cases, found, args.solvers))
    cache = cache_for(args)
    staging = staging_for(args, "sensitivity", args.out)
    try:
        with executor_for(args) as executor:
            found, outcomes = sensitivity_outcomes(found, args.solvers, cache, compute=True, executor=executor,
                                                   workers=args.workers)
        table = sensitivity_table(found, args.solvers, {(o.subcase_id, o.solver): o for o in outcomes})
        write_table(table, staging.path, "sensitivity")
        from .tornado import tornado_chart  # matplotlib: only when charting

        charts = [tornado_chart(table, c.id, list(args.solvers), staging.path / f"tornado_{c.id}.png")
                  for c in cases]
        _print_table(table)
        for case, chart in zip(cases, charts, strict=True):
            print(f"tornado: {args.out / chart.name}" if chart else f"tornado: none for {case.id} (no alternative "
                  "has a flutter-speed change)")
        print(f"table: {args.out / 'sensitivity.csv'}")
        publish(staging, [s.id for s in subcases])
        return computation_status(outcomes)
    finally:
        staging.discard()


def _print_table(table: pd.DataFrame) -> None:
    ran = table[table["status"] != "skipped"]
    if not ran.empty:
        print(ran[SHOWN].to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    skipped = table[(table["status"] == "skipped") & (table["assumption"] != BASELINE)]
    for (assumption, alternative, reason), rows in skipped.groupby(["assumption", "alternative", "reason"],
                                                                    sort=False):
        print(f"skipped {assumption} {alternative} ({', '.join(rows['case_id'])}): {reason}")


def add_sensitivity_command(commands) -> None:
    p = commands.add_parser("sensitivity", help="run every applicable alternative reading of ASSUMPTIONS.md, one "
                            "at a time; write the flutter-speed changes (sensitivity.csv) and a tornado per case")
    p.add_argument("cases", nargs="+", help="case ids (fig03_single_load_path), sub-case ids (CASE[param=value]) "
                   "or .toml paths")
    p.add_argument("--solvers", type=solver_names, default=list(DEFAULT_SOLVERS), metavar="NAME,NAME,...",
                   help="the installed solvers to run (default modal,fem; `whirlpair solvers` lists them)")
    execution_options(p)
    p.set_defaults(run=_cmd_sensitivity)
