"""Run solvers on sub-cases through any concurrent.futures.Executor, with the cache, skip records and a progress bar.

One task per (sub-case, solver). A solver's refusal (cases.UnsupportedFeature)
and a sub-case waiting for airfoil data are recorded as skipped with the
reason; any other exception is recorded as failed with its message. A result
is ok only when every airspeed asked for has roots; partial when some have
none (the reason names each dropped speed with its trim or stability status),
failed when none has. Nothing a solver does ends the run; Ctrl-C does:
pending tasks are cancelled, running ones abandoned (worker processes
terminated, not awaited), and ``Interrupted`` is raised. Cache look-ups happen here, in the submitting
process, so only misses travel to the workers; a Dask cluster is used through
``distributed.Client.get_executor()``, which is a standard Executor.
"""

from __future__ import annotations

import dataclasses
import importlib
import multiprocessing
import os
import signal
import sys
import time
import traceback
import warnings
from collections.abc import Iterable, Mapping, Sequence
from concurrent.futures import Executor, Future, ProcessPoolExecutor, as_completed
from dataclasses import dataclass

from threadpoolctl import threadpool_limits
from tqdm import tqdm

from cases.errors import UnsupportedFeature
from cases.loader import SubCase
from cases.results import Result

from .cache import ResultCache, cache_key
from .solvers import REGISTERED, module_of, solver_info, solver_modules

SOLVER_MODULES = REGISTERED
"""Solvers registered in this process (name -> module with analyze), over the `whirlpair.solvers` entry points:
compare.solvers.register_solver adds one (the tests put their fake solvers here)."""

OK, PARTIAL, FAILED, SKIPPED = "ok", "partial", "failed", "skipped"
STATUSES = (OK, PARTIAL, FAILED, SKIPPED)
HAS_RESULTS = (OK, PARTIAL)
"""Statuses whose eigen rows enter the comparison."""


class Interrupted(KeyboardInterrupt):
    """Ctrl-C during a run: how many tasks had finished (and were cached) when it came."""

    def __init__(self, finished: int, total: int):
        super().__init__(f"{finished} of {total} runs finished")
        self.finished, self.total = finished, total


@dataclass(frozen=True, kw_only=True)
class Task:
    """One solver on one sub-case."""

    subcase: SubCase
    solver: str
    module: str
    numerics_section: str | None = None
    """The case's numerics section the solver reads (compare.solvers.SolverInfo); it keys the cache."""
    version: str | None = None
    """The solver's version, recorded with its result (None: the result's own, whirlpair's)."""


@dataclass(frozen=True, kw_only=True)
class Outcome:
    """What became of one task: a Result, or the reason there is none."""

    subcase_id: str
    solver: str
    status: str
    reason: str = ""
    result: Result | None = None
    cached: bool = False
    wall_time_s: float = 0.0
    warnings: str = ""
    """Numerical warnings the solver raised (counted and recorded here instead of printed to the terminal)."""


def plan(subcases: Iterable[SubCase], solvers: Sequence[str], modules: Mapping[str, str] | None = None) -> list[Task]:
    """One task per (sub-case, solver); ``modules`` (name -> module) defaults to every installed solver."""
    modules = solver_modules() if modules is None else dict(modules)
    infos = {solver: solver_info(solver, module_of(solver, modules)) for solver in solvers}
    return [Task(subcase=s, solver=solver, module=infos[solver].module, numerics_section=infos[solver].numerics_section,
                 version=infos[solver].version) for s in subcases for solver in solvers]


def _warning_summary(caught: list[warnings.WarningMessage]) -> str:
    if not caught:
        return ""
    first = caught[0]
    return f"{len(caught)} {first.category.__name__}s, first: {first.message} ({os.path.basename(first.filename)}" \
           f":{first.lineno})"


def classify(result: Result, subcase: SubCase) -> tuple[str, str]:
    """(status, reason) of a solver's result: ok when every airspeed asked for has roots, partial when some do,
    failed when none does; the reason names each dropped speed with its trim (or stability) status."""
    eigen, trim = result.eigen, result.trim
    computed = set(eigen["speed_kt"].astype(float)) if not eigen.empty and "speed_kt" in eigen else set()
    asked = [float(v) for v in subcase.model.operating.speeds_kt]
    dropped = [v for v in asked if v not in computed]
    if not dropped:
        return OK, ""
    notes = []
    for v in dropped:
        rows = trim[trim["speed_kt"].astype(float) == v] if not trim.empty and "speed_kt" in trim else trim
        notes.append(f"{v:g} kt ({dropped_reason(rows.iloc[0] if not rows.empty else None)})")
    status = FAILED if len(dropped) == len(asked) else PARTIAL
    lead = "no airspeed has roots" if status == FAILED else f"{len(dropped)} of {len(asked)} airspeeds have no roots"
    return status, f"{lead}: " + "; ".join(notes)


def dropped_reason(trim_row) -> str:
    """Why an airspeed has no roots, from its trim row (None: the solver wrote no row for it)."""
    if trim_row is None:
        return "no trim row"
    status = str(trim_row.get("status", ""))
    if status != "converged":
        return f"trim {status}" if status else "trim status missing"
    stability = trim_row.get("stability_status")
    if isinstance(stability, str) and stability not in ("computed", ""):
        return f"stability {stability}"
    return "trim converged but no roots"


def execute(task: Task) -> Outcome:
    """Run one task (in a worker process): the solver's Result, or a skip or failure record.

    BLAS runs on one thread: the solvers' matrices are small (tens to hundreds of rows), where a threaded BLAS
    only contends with the other workers (measured 3x slower for solver_modal on two busy cores)."""
    start = time.perf_counter()
    base = dict(subcase_id=task.subcase.id, solver=task.solver)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", RuntimeWarning)
        try:
            analyze = importlib.import_module(task.module).analyze
            with threadpool_limits(limits=1):
                result = analyze(task.subcase)
        except UnsupportedFeature as exc:
            return Outcome(**base, status=SKIPPED, reason=str(exc), wall_time_s=time.perf_counter() - start,
                           warnings=_warning_summary(caught))
        except Exception as exc:  # a solver bug must not end a sweep: record it and go on
            where = traceback.extract_tb(exc.__traceback__)[-1]
            reason = f"{type(exc).__name__}: {exc} ({os.path.basename(where.filename)}:{where.lineno})"
            return Outcome(**base, status=FAILED, reason=reason, wall_time_s=time.perf_counter() - start,
                           warnings=_warning_summary(caught))
    if result.solver != task.solver:  # every table keys rows by the name the solver was asked for by
        return Outcome(**base, status=FAILED, reason=f"{task.module}.analyze returned results of solver "
                       f"'{result.solver}'; expected '{task.solver}', the name it is installed as",
                       wall_time_s=time.perf_counter() - start, warnings=_warning_summary(caught))
    if task.version is not None:
        result = dataclasses.replace(result, version=task.version)
    status, reason = classify(result, task.subcase)
    return Outcome(**base, status=status, reason=reason, result=result, wall_time_s=time.perf_counter() - start,
                   warnings=_warning_summary(caught))


class InlineExecutor(Executor):
    """An Executor that runs each call at submit, in this process (one worker, no pickling).

    Ctrl-C (KeyboardInterrupt) is not kept in a future: it propagates from submit, so no later task starts."""

    def submit(self, fn, /, *args, **kwargs) -> Future:
        future: Future = Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except Exception as exc:
            future.set_exception(exc)
        return future


def _ignore_interrupts() -> None:
    """Worker initializer: Ctrl-C reaches the whole process group; only the parent acts on it (it terminates the
    workers), so a worker neither prints a traceback nor goes on to the next queued task."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def default_executor(workers: int | None) -> Executor:
    """Inline for one worker, else a process pool (spawned, so workers start clean on every platform)."""
    if workers is not None and workers < 1:
        raise ValueError(f"workers must be a positive number, found {workers}")
    workers = workers or os.cpu_count() or 1
    if workers == 1:
        return InlineExecutor()
    return ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
                               initializer=_ignore_interrupts)


def abandon(pool: Executor, futures) -> None:
    """Cancel what has not started and stop what has, without waiting for it (Ctrl-C)."""
    for future in futures:
        future.cancel()
    if isinstance(pool, ProcessPoolExecutor):
        processes = list((getattr(pool, "_processes", None) or {}).values())  # no public handle before 3.14
        for process in processes:
            if process.is_alive():
                process.terminate()
        pool.shutdown(wait=False, cancel_futures=True)
        for process in processes:
            process.join(timeout=2.0)
    else:
        pool.shutdown(wait=False)


def for_subcase(outcome: Outcome, subcase: SubCase) -> Outcome:
    """The outcome stamped with another sub-case's ids: sub-cases with one cache key are the same physical model
    and numerics (e.g. the Fig. 4 member at delta3 = -15 deg and the Fig. 5 baseline), so one result serves all."""
    ids = {"subcase_id": subcase.id, "case_id": subcase.case_id, "sweep_parameter": subcase.sweep_parameter,
           "sweep_value": subcase.sweep_value}
    result = outcome.result
    if result is not None and result.subcase_id != subcase.id:
        result = dataclasses.replace(result, subcase_id=subcase.id, eigen=result.eigen.assign(**ids),
                                     trim=result.trim.assign(**ids))
    reason = outcome.reason.replace(outcome.subcase_id, subcase.id)
    return dataclasses.replace(outcome, subcase_id=subcase.id, result=result, reason=reason)


def progress_line(finished: int, total: int, outcome: Outcome, serves: int = 1) -> str:
    """The line a non-terminal run prints when a task finishes: count, sub-case, solver, status, wall time, and
    the reason's first 100 characters for anything but ok (the full reason is in runs.csv)."""
    reason = f": {outcome.reason[:100]}" if outcome.reason and outcome.status != OK else ""
    shared = f" (serves {serves} sub-cases)" if serves > 1 else ""
    return (f"whirlpair: [{finished}/{total}] {outcome.subcase_id} {outcome.solver} {outcome.status}{reason} "
            f"({outcome.wall_time_s:.1f} s){shared}")


def run(tasks: Sequence[Task], executor: Executor | None = None, workers: int | None = None,
        cache: ResultCache = ResultCache(None), progress: bool | None = None) -> list[Outcome]:
    """Outcomes of ``tasks``, in task order. An executor passed in is used and left open; one made here is shut down.

    Tasks with the same cache key run once. ``progress=None`` shows the bar on a terminal when more than one
    task has to run, and otherwise (a log file, CI, a pipe: where a bar's carriage returns would be one
    unreadable line) prints one line per finished task to stderr (``progress_line``); ``True`` forces the
    bar, ``False`` silences both. Ctrl-C raises ``Interrupted`` once pending work is cancelled and running
    work abandoned; what finished before it is in the cache.
    """
    outcomes: list[Outcome | None] = [None] * len(tasks)
    pending: dict[str, list[int]] = {}  # cache key -> the tasks it answers
    for i, task in enumerate(tasks):
        if task.subcase.status != "ready":
            missing = ", ".join(os.path.basename(t) for t in task.subcase.missing_airfoil_tables)
            outcomes[i] = Outcome(subcase_id=task.subcase.id, solver=task.solver, status=SKIPPED,
                                  reason=f"{task.subcase.status}: {missing}")
            continue
        key = cache_key(task.subcase, task.solver, task.module, task.numerics_section)
        hit = None if key in pending else cache.get(key)
        if hit is not None:
            outcomes[i] = dataclasses.replace(for_subcase(hit, task.subcase), cached=True)
        else:
            pending.setdefault(key, []).append(i)
    if pending:
        own = executor is None
        pool = default_executor(workers) if own else executor
        terminal = sys.stderr.isatty()
        disable = (not (terminal and len(pending) > 1)) if progress is None else not progress
        lines = progress is None and not terminal
        futures: dict[Future, str] = {}
        finished = 0
        try:
            for key, indices in pending.items():
                futures[pool.submit(execute, tasks[indices[0]])] = key
                if isinstance(pool, InlineExecutor):
                    finished += 1
            finished = 0
            with tqdm(total=len(futures), desc="whirlpair", unit="run", file=sys.stderr, disable=disable) as bar:
                for future in as_completed(futures):
                    key = futures[future]
                    first = tasks[pending[key][0]]
                    try:
                        outcome = future.result()
                    except Exception as exc:  # the worker itself died (out of memory, killed): record it
                        outcome = Outcome(subcase_id=first.subcase.id, solver=first.solver, status=FAILED,
                                          reason=f"worker lost: {type(exc).__name__}: {exc}")
                    if outcome.status != FAILED:  # a failure may be transient (a killed worker): retry next time
                        cache.put(key, outcome)
                    for i in pending[key]:
                        outcomes[i] = for_subcase(outcome, tasks[i].subcase)
                    finished += 1
                    bar.set_postfix_str(f"{outcome.subcase_id} {outcome.solver}", refresh=False)
                    bar.update()
                    if lines:
                        print(progress_line(finished, len(futures), outcome, len(pending[key])), file=sys.stderr,
                              flush=True)
        except KeyboardInterrupt:
            if own:
                abandon(pool, futures)
                own = False
            else:
                for future in futures:
                    future.cancel()
            raise Interrupted(finished + (len(tasks) - sum(map(len, pending.values()))), len(tasks)) from None
        finally:
            if own:
                pool.shutdown()
    return outcomes
