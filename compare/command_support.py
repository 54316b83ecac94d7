"""What every `whirlpair` subcommand that runs solvers shares: usage errors, case selection, the executor, the
result cache, the staged output directory, the exit status of a computation and the execution options."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterator
from concurrent.futures import Executor
from contextlib import contextmanager
from pathlib import Path

from cases.catalog import paper_case_paths, resolve
from cases.loader import SubCase

from .cache import CacheDirError, ResultCache, default_cache_dir
from .outputs import OutputError, Staging
from .runner import FAILED, HAS_RESULTS, PARTIAL, SKIPPED, Outcome

DEFAULT_SOLVERS = ("modal", "fem")
"""What `run` and `compare` run without --solver(s): the project's own pair."""


class UsageError(Exception):
    """Bad command-line input (exit status 2): a one-line message naming the option or value and what was
    expected."""


DASK_CONNECT_TIMEOUT_S = 10.0
"""How long --dask-scheduler waits for the scheduler to answer before the run is refused (distributed's own
default is 30 s); a scheduler on a reachable host answers in well under a second."""


def select(names: list[str], everything: bool) -> list[SubCase]:
    """Sub-cases named on the command line (CASE or CASE[param=value]), or every paper sub-case; no repeats.

    A case's id is its file name, so two different files with one name (a/same.toml and b/same.toml, or a user
    file named like a paper case) would give one id to two models: refused, naming both."""
    names = [p.stem for p in paper_case_paths()] if everything else names
    if not names:
        raise UsageError("name at least one case (e.g. fig03_single_load_path), or give --all")
    chosen: dict[str, SubCase] = {}
    files: dict[str, Path] = {}
    for name in names:
        for sub in resolve(name):
            first = files.setdefault(sub.case_id, sub.path)
            if first != sub.path:
                raise UsageError(f"{first} and {sub.path} both have the case id '{sub.case_id}' (a case's id is its "
                                 "file name); rename one of them")
            chosen.setdefault(sub.id, sub)
    return list(chosen.values())


@contextmanager
def executor_for(args: argparse.Namespace) -> Iterator[Executor | None]:
    """A Dask cluster's executor for --dask-scheduler (the client closed afterwards), else None (local default)."""
    if not args.dask_scheduler:
        yield None
        return
    try:
        from distributed import Client
    except ImportError:
        raise UsageError("--dask-scheduler needs the dask extra: pip install 'whirlpair[dask]'") from None
    try:
        client = Client(args.dask_scheduler, timeout=DASK_CONNECT_TIMEOUT_S)
    except (OSError, TimeoutError, ValueError, TypeError) as exc:
        raise UsageError(f"--dask-scheduler {args.dask_scheduler}: no scheduler answered within "
                         f"{DASK_CONNECT_TIMEOUT_S:g} s ({type(exc).__name__}); expected the address of a running "
                         "Dask scheduler, e.g. tcp://127.0.0.1:8786") from None
    with client:
        yield client.get_executor()


def cache_for(args: argparse.Namespace) -> ResultCache:
    cache = ResultCache(None if args.no_cache else args.cache_dir)
    try:
        cache.check()
    except CacheDirError as exc:
        raise UsageError(f"--cache-dir {exc}") from None
    return cache


def staging_for(args: argparse.Namespace, command: str, out: Path, replaces_itself: bool = False) -> Staging:
    try:
        return Staging(out, force=getattr(args, "force", False), command=command, replaces_itself=replaces_itself)
    except OutputError as exc:
        raise UsageError(str(exc)) from None


def solver_names(text: str) -> list[str]:
    """argparse type of --solver(s): 'both' (modal,fem) or comma-separated solver names, each once."""
    names = list(DEFAULT_SOLVERS) if text == "both" else [n.strip() for n in text.split(",") if n.strip()]
    if not names or len(set(names)) != len(names):
        raise argparse.ArgumentTypeError(f"expected solver names separated by commas, each once, found {text!r}")
    return names


def computation_status(outcomes: list[Outcome]) -> int:
    """1 (with a line on stderr) when a run failed or dropped airspeeds, or when nothing at all was computed."""
    broken = [o for o in outcomes if o.status in (FAILED, PARTIAL)]
    if broken:
        print(f"error: {len(broken)} solver runs failed or dropped airspeeds (see runs.csv and dropped.csv)",
              file=sys.stderr)
        return 1
    if not any(o.status in HAS_RESULTS for o in outcomes):
        skipped = sum(o.status == SKIPPED for o in outcomes)
        print(f"error: nothing was computed: all {skipped} solver runs were skipped (see runs.csv)", file=sys.stderr)
        return 1
    return 0


def publish(staging: Staging, subcase_ids: list[str]) -> None:
    try:
        staging.publish(subcase_ids)
    except OutputError as exc:
        raise UsageError(str(exc)) from None


def positive_int(text: str) -> int:
    """argparse type of --workers: a whole number >= 1 (0 and negatives are refused, not read as 'all CPUs')."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive whole number, found {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive whole number, found {text!r} "
                                         "(leave the option out for one worker per CPU)")
    return value


def execution_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", type=Path, required=True, help="output directory for the tables and report.html (new, "
                   "empty, or an earlier whirlpair output with --force)")
    p.add_argument("--force", action="store_true", help="replace an --out directory that holds another run's output")
    p.add_argument("--workers", type=positive_int, default=None,
                   help="worker processes (default: one per CPU; 1 runs inline)")
    p.add_argument("--no-cache", action="store_true", help="recompute everything and store nothing")
    p.add_argument("--cache-dir", type=Path, default=default_cache_dir(),
                   help="result cache directory (default: $WHIRLPAIR_CACHE_DIR, else $XDG_CACHE_HOME/whirlpair, else "
                        f"~/.cache/whirlpair; here {default_cache_dir()})")
    p.add_argument("--dask-scheduler", metavar="ADDRESS", default=None,
                   help="run the tasks on a Dask cluster (e.g. tcp://127.0.0.1:8786) instead of local processes")
