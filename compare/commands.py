"""The engine's subcommands of `whirlpair`: run, compare, report and reproduce, with their shared options.

Exit codes: 0 when everything asked for was computed (and, with --check, every verdict asked for was formed and
passed); 1 when a run failed or dropped airspeeds, nothing at all was computed, or a check failed or could not
be formed; 2 for usage errors (bad case, option, output or cache directory), found before any computing;
130 on Ctrl-C.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from cases.loader import SubCase
from cases.results import write_table

from . import truncation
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
from .imported import TableImportError, imported_outcomes
from .outputs import Staging
from .runner import FAILED, HAS_RESULTS, PARTIAL, Outcome, plan, run
from .solvers import SolverNotFound
from .store import outcome_tables, provenance, read_run, status_counts, write_run
from .tolerances import Tolerances


def _imported(args: argparse.Namespace, subcases: list[SubCase]) -> list[tuple[str, list[Outcome]]]:
    """(solver, outcomes) of each --imported table; a bad one is a usage error naming it."""
    found = []
    for path in getattr(args, "imported", None) or []:
        try:
            found.append(imported_outcomes(path, subcases))
        except TableImportError as exc:
            raise UsageError(f"--imported {exc}") from None
    return found


def _run(args: argparse.Namespace, subcases: list[SubCase], solvers: list[str], staging: Staging,
         imported: list[tuple[str, list[Outcome]]] = ()) -> list[Outcome]:
    try:
        tasks = plan(subcases, solvers)
    except SolverNotFound as exc:
        raise UsageError(str(exc)) from None
    cache = cache_for(args)
    with executor_for(args) as executor:
        outcomes = run(tasks, executor=executor, workers=args.workers, cache=cache)
    outcomes += [o for _, more in imported for o in more]
    tables = outcome_tables(outcomes, {s.id: s for s in subcases})
    write_run(staging.path, tables)
    for o in outcomes:
        state = o.status + (" (cached)" if o.cached else "") + (f": {o.reason}" if o.reason else "")
        print(f"{o.subcase_id:<60} {o.solver:<6} {state}")
    print(f"runs: {status_counts(tables.runs)}")
    return outcomes


def _tolerances(args: argparse.Namespace) -> Tolerances:
    return Tolerances(frequency_fraction=args.frequency_tol_percent / 100, frequency_hz=args.frequency_tol_hz,
                      damping_ratio=args.damping_tol_percent / 100, flutter_speed_kt=args.flutter_tol_kt,
                      paper_band_kt=args.paper_band_kt, paper_band_approximate_kt=args.paper_band_approximate_kt)


REFINED_TABLE = "refined"
"""The eigen rows of the refined runs (compare.truncation) in an output directory, both solvers', so that `whirlpair
report` forms the same parity verdicts without running a solver."""


def _refined_runs(args: argparse.Namespace, staging: Staging):
    """compare.study.Refine for compare and reproduce: the refined sub-cases run through the runner and the cache,
    their eigen rows also written to the staging directory."""
    import pandas as pd

    kept = []

    def refine(solver: str, refined: list[SubCase]):
        what = {"modal": "the refined basis and C(k) of solver_modal", "fem": "the refined C(k) of solver_fem"}[solver]
        if all(s.id.endswith(truncation.FINEST_SUFFIX) for s in refined):
            what = "the finest basis and beam mesh of solver_modal, at the airspeeds of the rows left,"
        print(f"discretization check: {what} on {len(refined)} elastic sub-cases with differences outside tolerance")
        with executor_for(args) as executor:
            outcomes = run(plan(refined, [solver]), executor=executor, workers=args.workers, cache=cache_for(args))
        for o in outcomes:
            if o.status not in HAS_RESULTS:
                print(f"warning: refined {solver} run of {o.subcase_id} {o.status}: {o.reason}; its differences "
                      "stay unexplained", file=sys.stderr)
        tables = outcome_tables(outcomes, {s.id: s for s in refined})
        kept.append(tables.eigen)
        write_table(pd.concat(kept, ignore_index=True), staging.path, REFINED_TABLE, provenance(tables.runs))
        return tables.eigen

    return refine


def _stored_refined(run_dir: Path, staging: Staging):
    """compare.study.Refine for `report`: the refined runs the directory holds (none: nothing is explained)."""
    import pandas as pd

    path = Path(run_dir) / f"{REFINED_TABLE}.parquet"
    stored = pd.read_parquet(path) if path.is_file() else pd.DataFrame()
    if not stored.empty:
        write_table(stored, staging.path, REFINED_TABLE)

    def refine(solver: str, refined: list[SubCase]):
        mine = stored[stored["solver"] == solver] if not stored.empty else stored
        missing = [s.id for s in refined if mine.empty or s.id not in set(mine["subcase_id"])]
        if missing:
            print(f"note: {run_dir} holds no refined {solver} run of {len(missing)} sub-cases with differences "
                  f"outside tolerance ({', '.join(missing[:3])}{', ...' if len(missing) > 3 else ''}): their "
                  "differences stay unexplained (`whirlpair compare` runs them)", file=sys.stderr)
        return mine

    return refine


def _report(args: argparse.Namespace, tables, staging: Staging, solvers: list[str] | None = None,
            sensitivity=None, refine=None) -> int:
    """Compare the run's tables, write every table and report.html into the staging directory; the exit status.
    ``sensitivity`` (compare.sensitivity rows, reproduce) adds the assumption ranges of the paper comparisons;
    ``refine`` (compare.study.Refine) tests the elastic sub-cases' differences for modal truncation."""
    from .report import summary_view, write_report  # matplotlib and scipy.optimize: only when reporting
    from .study import compare_run, label_matching_notes, write_outputs

    baseline = getattr(args, "baseline", None)
    _check_baseline(baseline, solvers or list(dict.fromkeys(tables.runs["solver"])))
    comparison = compare_run(tables, _tolerances(args), solvers, baseline, refine)
    write_outputs(comparison, staging.path)
    extra = ()
    if sensitivity is not None:
        from .sensitivity_report import write_ranges

        extra = (write_ranges(comparison, sensitivity, staging.path),)
    write_report(comparison, staging.path, extra, getattr(args, "workers", None))
    view = summary_view(comparison.summary)
    if not view.empty:
        print(view.to_string(index=False, max_colwidth=40))
    for note in label_matching_notes(comparison):
        print(f"note: {note}")
    print(f"report: {staging.out / 'report.html'}")
    status = 0
    broken = comparison.runs[comparison.runs["status"].isin([FAILED, PARTIAL])]
    if not broken.empty:
        print(f"error: {len(broken)} solver runs failed or dropped airspeeds (see runs.csv and dropped.csv)",
              file=sys.stderr)
        status = 1
    elif not comparison.runs["status"].isin(HAS_RESULTS).any():
        print("error: nothing was computed: every solver run was skipped (see runs.csv)", file=sys.stderr)
        status = 1
    if args.check:
        scope = {"all": "parity or paper", "parity": "parity", "paper": "paper"}[args.check]
        failing = comparison.failed_verdicts(args.check)
        missing = comparison.missing_verdicts(args.check)
        if not failing.empty:
            print(f"check: {len(failing)} sub-cases fail their {args.check} verdicts: "
                  + ", ".join(failing["subcase_id"]), file=sys.stderr)
            status = 1
        if comparison.formed_verdicts(args.check) == 0:
            print(f"check: no {scope} verdict could be formed (nothing was compared); that is not a pass",
                  file=sys.stderr)
            status = 1
        elif not missing.empty:
            print(f"check: {len(missing)} sub-cases have no {scope} verdict (a solver has no results there): "
                  + ", ".join(missing["subcase_id"]), file=sys.stderr)
            status = 1
    return status


def _check_baseline(baseline: str | None, solvers: list[str]) -> None:
    if baseline is not None and baseline not in solvers:
        raise UsageError(f"--baseline {baseline}: not a solver of this comparison (expected one of "
                         f"{', '.join(solvers)})")


def _compare(args: argparse.Namespace, subcases: list[SubCase], command: str) -> int:
    imported = _imported(args, subcases)
    solvers = list(dict.fromkeys([*args.solvers, *(name for name, _ in imported)]))
    _check_baseline(args.baseline, solvers)
    staging = staging_for(args, command, args.out)
    try:
        outcomes = _run(args, subcases, [s for s in args.solvers if s not in dict(imported)], staging, imported)
        sensitivity = None
        if command == "reproduce":  # the assumption ranges: computed with --sensitivity, else what is cached
            from .sensitivity_command import reproduce_sensitivity

            sensitivity = reproduce_sensitivity(args, subcases, [s for s in args.solvers if s not in dict(imported)])
            outcomes += sensitivity.outcomes
        status = _report(args, read_run(staging.path), staging, solvers, sensitivity, _refined_runs(args, staging))
        publish(staging, [s.id for s in subcases])
        return max(status, computation_status(outcomes))
    finally:
        staging.discard()


def _cmd_run(args: argparse.Namespace) -> int:
    subcases = select(args.cases, args.all)
    staging = staging_for(args, "run", args.out)
    try:
        outcomes = _run(args, subcases, args.solver, staging)
        _write_tracked(staging, args.solver)
        publish(staging, [s.id for s in subcases])
        return computation_status(outcomes)
    finally:
        staging.discard()


def _write_tracked(staging: Staging, solvers: list[str]) -> None:
    """The labelled eigen table and the flutter table of the solvers run: tracking, labels and flutter speeds
    need no second solver."""
    from .study import compare_run

    tables = read_run(staging.path)
    comparison = compare_run(tables, solvers=solvers)
    meta = provenance(tables.runs)
    write_table(comparison.eigen, staging.path, "eigen", meta)
    write_table(comparison.flutter, staging.path, "flutter", meta)


def _cmd_compare(args: argparse.Namespace) -> int:
    return _compare(args, select(args.cases, args.all), "compare")


def _cmd_reproduce(args: argparse.Namespace) -> int:
    return _compare(args, select([], True), "reproduce")


def _cmd_report(args: argparse.Namespace) -> int:
    try:
        tables = read_run(args.dir)
    except FileNotFoundError as exc:
        raise UsageError(str(exc)) from None
    staging = staging_for(args, "report", args.dir, replaces_itself=True)
    try:
        write_run(staging.path, tables)
        status = _report(args, tables, staging, refine=_stored_refined(args.dir, staging))
        publish(staging, list(dict.fromkeys(tables.runs["subcase_id"])))
        return status
    finally:
        staging.discard()


def tolerance(text: str) -> float:
    """argparse type of the verdict tolerances: a finite number >= 0."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, found {text!r}") from None
    if not math.isfinite(value) or value < 0:
        raise argparse.ArgumentTypeError(f"expected a finite number >= 0, found {text!r}")
    return value


def _comparison_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--solvers", type=solver_names, default=list(DEFAULT_SOLVERS), metavar="NAME,NAME,...",
                   help="the installed solvers to run and compare (default modal,fem; `whirlpair solvers` lists them)")
    p.add_argument("--imported", type=Path, action="append", metavar="FILE",
                   help="results written by `whirlpair import`, compared as one more solver (repeatable)")
    _baseline_option(p)


def _baseline_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--baseline", metavar="NAME", default=None,
                   help="the solver every other is matched to and differenced from (default: the first)")


def _verdict_options(p: argparse.ArgumentParser) -> None:
    defaults = Tolerances()
    p.add_argument("--check", nargs="?", const="all", choices=("all", "parity", "paper"), default=None,
                   help="exit non-zero when a verdict fails (scope 'all' when bare: parity and paper); "
                        "give it after the case names, or as --check=parity")
    p.add_argument("--frequency-tol-percent", type=tolerance, default=100 * defaults.frequency_fraction,
                   help="frequency tolerance, %% of the mean of the two (default %(default)g)")
    p.add_argument("--frequency-tol-hz", type=tolerance, default=defaults.frequency_hz,
                   help="frequency tolerance floor in Hz (default %(default)g)")
    p.add_argument("--damping-tol-percent", type=tolerance, default=100 * defaults.damping_ratio,
                   help="damping tolerance in %% of critical (default %(default)g)")
    p.add_argument("--flutter-tol-kt", type=tolerance, default=defaults.flutter_speed_kt,
                   help="flutter-speed tolerance in kt (default %(default)g)")
    p.add_argument("--paper-band-kt", type=tolerance, default=defaults.paper_band_kt,
                   help="paper band for a stated speed in kt (default %(default)g)")
    p.add_argument("--paper-band-approximate-kt", type=tolerance, default=defaults.paper_band_approximate_kt,
                   help="paper band for an 'about' speed in kt (default %(default)g)")


def add_engine_commands(commands) -> None:
    """Add run, compare, report and reproduce to the `whirlpair` subparsers."""
    case_help = "case ids (fig03_single_load_path), sub-case ids (CASE[param=value]) or .toml paths"
    p = commands.add_parser("run", help="run solvers and store their tables (runs, trim; eigen tracked and labelled; "
                            "flutter)")
    p.add_argument("cases", nargs="*", help=case_help)
    p.add_argument("--all", action="store_true", help="every paper case")
    p.add_argument("--solver", type=solver_names, default=list(DEFAULT_SOLVERS), metavar="NAME[,NAME...]",
                   help="a solver, several separated by commas, or both (modal,fem; the default)")
    execution_options(p)
    p.set_defaults(run=_cmd_run)
    p = commands.add_parser("compare", help="run the solvers, then write every table and report.html")
    p.add_argument("cases", nargs="*", help=case_help)
    p.add_argument("--all", action="store_true", help="every paper case")
    _comparison_options(p)
    execution_options(p)
    _verdict_options(p)
    p.set_defaults(run=_cmd_compare)
    p = commands.add_parser("reproduce", help="compare every paper case the solvers support, then the report")
    p.add_argument("--sensitivity", action="store_true",
                   help="also run every applicable alternative reading of ASSUMPTIONS.md on each sub-case with a "
                        "paper value (costs one more run per alternative and sub-case) and report the range of "
                        "flutter speeds they span; without it the report shows the ranges already cached")
    _comparison_options(p)
    execution_options(p)
    _verdict_options(p)
    p.set_defaults(run=_cmd_reproduce)
    p = commands.add_parser("report", help="remake the tables and report.html of a run directory")
    p.add_argument("dir", type=Path, help="a directory written by `whirlpair run` or `compare`")
    _baseline_option(p)
    _verdict_options(p)
    p.set_defaults(run=_cmd_report)
