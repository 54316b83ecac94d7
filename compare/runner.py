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
import inspect
import multiprocessing
import os
import signal
import sys
import time
import traceback
import warnings
from collections.abc import Iterable, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, Executor, Future, ProcessPoolExecutor, wait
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


def reports_airspeeds(analyze) -> bool:
    """Whether a solver's analyze takes ``progress`` (cases.results.AirspeedProgress); a plug-in need not."""
    try:
        return "progress" in inspect.signature(analyze).parameters
    except (TypeError, ValueError):
        return False


def execute(task: Task, airspeeds=None, tag=None) -> Outcome:
    """Run one task (in a worker process): the solver's Result, or a skip or failure record. ``airspeeds``, a
    queue (``put``), receives ``tag`` each time the solver is done with an airspeed, if the solver reports them.

    BLAS runs on one thread: the solvers' matrices are small (tens to hundreds of rows), where a threaded BLAS
    only contends with the other workers (measured 3x slower for solver_modal on two busy cores)."""
    start = time.perf_counter()
    base = dict(subcase_id=task.subcase.id, solver=task.solver)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", RuntimeWarning)
        try:
            analyze = importlib.import_module(task.module).analyze
            options = {}
            if airspeeds is not None and reports_airspeeds(analyze):
                options["progress"] = lambda _speed_kt: airspeeds.put(tag)
            with threadpool_limits(limits=1):
                result = analyze(task.subcase, **options)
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


def with_speeds(subcase: SubCase, speeds_kt: Sequence[float]) -> SubCase:
    """The sub-case at other airspeeds (the same model and numerics otherwise)."""
    operating = dataclasses.replace(subcase.model.operating, speeds_kt=tuple(speeds_kt))
    return dataclasses.replace(subcase, model=dataclasses.replace(subcase.model, operating=operating))


def leading_speeds(outcome: Outcome, subcase: SubCase, numerics_section: str | None = None) -> Outcome:
    """The outcome of a longer sweep cut to ``subcase``'s airspeeds, which are its first ones.

    A solver analyses the airspeeds of a sweep in order, each from the ones before it (a predictor, a warm
    start) and never from later ones, so the first rows of a sweep are what the shorter sweep computes: solver_fem
    bit for bit, solver_modal to 1e-10 (tests/compare/test_runner.py measures both). Fig. 19's sweeps to 300 kt
    begin with Fig. 18's to 200 kt."""
    source, outcome = outcome.subcase_id, for_subcase(outcome, subcase)
    if outcome.result is None:
        return outcome
    from cases.hashing import model_hash, solver_hash

    speeds = [float(v) for v in subcase.model.operating.speeds_kt]
    stamp = {"model_hash": model_hash(subcase), "solver_hash": solver_hash(subcase, outcome.solver, numerics_section)}
    cut = {name: table[table["speed_kt"].astype(float).isin(speeds)].assign(**stamp).reset_index(drop=True)
           if "speed_kt" in table else table for name, table in (("eigen", outcome.result.eigen),
                                                                 ("trim", outcome.result.trim))}
    result = dataclasses.replace(outcome.result, **cut, **stamp, run_time_s=0.0)  # the time is the longer run's
    status, reason = classify(result, subcase)
    served = f"the first {len(speeds)} airspeeds of {source}'s sweep"
    return dataclasses.replace(outcome, result=result, status=status, wall_time_s=0.0,
                               reason=f"{reason}; {served}" if reason else served)


def _longest_sweeps(tasks: Sequence[Task], keys: Mapping[int, str]) -> dict[int, int]:
    """For each task (index) whose airspeeds begin another task's longer sweep of the same model, solver and
    numerics, the index of the longest such task: its run answers both (``leading_speeds``)."""
    groups: dict[str, list[int]] = {}
    for i in keys:
        task = tasks[i]
        groups.setdefault(cache_key(with_speeds(task.subcase, ()), task.solver, task.module, task.numerics_section),
                          []).append(i)
    longest = {}
    for members in groups.values():
        by_length = sorted(members, key=lambda i: -len(tasks[i].subcase.model.operating.speeds_kt))
        for i in by_length:
            speeds = tuple(tasks[i].subcase.model.operating.speeds_kt)
            for j in by_length:
                other = tuple(tasks[j].subcase.model.operating.speeds_kt)
                if len(other) > len(speeds) and other[:len(speeds)] == speeds:
                    longest[i] = j
                    break
    return longest


def progress_line(finished: int, total: int, outcome: Outcome, serves: int = 1) -> str:
    """The line a non-terminal run prints when a task finishes: count, sub-case, solver, status, wall time, and
    the reason's first 100 characters for anything but ok (the full reason is in runs.csv)."""
    reason = f": {outcome.reason[:100]}" if outcome.reason and outcome.status != OK else ""
    shared = f" (serves {serves} sub-cases)" if serves > 1 else ""
    return (f"whirlpair: [{finished}/{total}] {outcome.subcase_id} {outcome.solver} {outcome.status}{reason} "
            f"({outcome.wall_time_s:.1f} s){shared}")


class _Advance:
    """The airspeed queue of an inline run: the solver runs in this process, so a report advances the bar now."""

    def __init__(self, advance):
        self.put = advance


def _airspeed_queue(pool: Executor, advance, enabled: bool):
    """(queue for the solvers' airspeed reports, the manager serving it or None): a bar advancing per airspeed
    inline or in a local process pool (through a manager's queue, which pickles into the workers); none on other
    executors (a Dask cluster's workers cannot reach this process's manager) or when no bar is shown."""
    if not enabled:
        return None, None
    if isinstance(pool, InlineExecutor):
        return _Advance(advance), None
    if isinstance(pool, ProcessPoolExecutor):
        manager = multiprocessing.get_context("spawn").Manager()
        return manager.Queue(), manager
    return None, None


def _drain(queue, advance) -> None:
    if queue is None or isinstance(queue, _Advance):
        return
    while not queue.empty():
        advance(queue.get_nowait())


def run(tasks: Sequence[Task], executor: Executor | None = None, workers: int | None = None,
        cache: ResultCache = ResultCache(None), progress: bool | None = None) -> list[Outcome]:
    """Outcomes of ``tasks``, in task order. An executor passed in is used and left open; one made here is shut down.

    Tasks with the same cache key run once, and a task whose airspeeds are the first ones of a longer sweep of
    the same model takes them from that sweep (``leading_speeds``). ``progress=None`` shows the bar on a
    terminal when more than one task has to run (it counts airspeeds, and advances while a task runs when the
    solver reports them and the tasks run inline or in a local process pool), and otherwise (a log file, CI, a
    pipe: where a bar's carriage returns would be one unreadable line) prints one line per finished task to
    stderr (``progress_line``); ``True`` forces the bar, ``False`` silences both. Ctrl-C raises ``Interrupted``
    once pending work is cancelled and running work abandoned; what finished before it is in the cache.
    """
    outcomes: list[Outcome | None] = [None] * len(tasks)
    keys: dict[int, str] = {}
    for i, task in enumerate(tasks):
        if task.subcase.status != "ready":
            missing = ", ".join(os.path.basename(t) for t in task.subcase.missing_airfoil_tables)
            outcomes[i] = Outcome(subcase_id=task.subcase.id, solver=task.solver, status=SKIPPED,
                                  reason=f"{task.subcase.status}: {missing}")
        else:
            keys[i] = cache_key(task.subcase, task.solver, task.module, task.numerics_section)
    hits = {key: cache.get(key) for key in set(keys.values())}
    for i, key in keys.items():
        if hits[key] is not None:
            outcomes[i] = dataclasses.replace(for_subcase(hits[key], tasks[i].subcase), cached=True)
    longest = _longest_sweeps(tasks, keys)
    pending: dict[str, list[int]] = {}  # cache key -> the tasks it answers
    cut: dict[str, list[int]] = {}  # cache key -> the tasks whose sweeps begin its sweep
    for i, key in keys.items():
        if hits[key] is not None:
            continue
        if i not in longest:
            pending.setdefault(key, []).append(i)
        elif hits[keys[longest[i]]] is not None:
            outcomes[i] = dataclasses.replace(leading_speeds(hits[keys[longest[i]]], tasks[i].subcase,
                                                                       tasks[i].numerics_section), cached=True)
        else:
            cut.setdefault(keys[longest[i]], []).append(i)
    if pending:
        own = executor is None
        pool = default_executor(workers) if own else executor
        terminal = sys.stderr.isatty()
        disable = (not (terminal and len(pending) > 1)) if progress is None else not progress
        lines = progress is None and not terminal
        airspeeds = {key: len(tasks[indices[0]].subcase.model.operating.speeds_kt) for key, indices in pending.items()}
        futures: dict[Future, str] = {}
        finished = 0
        bar = tqdm(total=sum(airspeeds.values()), desc="whirlpair", unit="airspeed", file=sys.stderr,
                   disable=disable)
        reported = dict.fromkeys(pending, 0)

        def advance(key: str) -> None:           # one airspeed of a task done
            if reported[key] < airspeeds[key]:
                reported[key] += 1
                bar.update()

        queue, manager = _airspeed_queue(pool, advance, enabled=not disable)
        try:
            for key, indices in pending.items():
                futures[pool.submit(execute, tasks[indices[0]], queue, key)] = key
                if isinstance(pool, InlineExecutor):     # it ran at submit: count it should Ctrl-C come now
                    finished += 1
            finished = 0
            remaining = set(futures)
            while remaining:
                done, remaining = wait(remaining, timeout=0.25, return_when=FIRST_COMPLETED)
                _drain(queue, advance)
                for future in done:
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
                    for i in cut.get(key, ()):
                        outcomes[i] = leading_speeds(outcome, tasks[i].subcase, tasks[i].numerics_section)
                        if outcome.status != FAILED:
                            cache.put(keys[i], outcomes[i])
                    finished += 1
                    bar.set_postfix_str(f"{finished}/{len(futures)} runs; {outcome.subcase_id} {outcome.solver}",
                                        refresh=False)
                    bar.update(airspeeds[key] - reported[key])      # a solver that reports none, or stopped early
                    reported[key] = airspeeds[key]
                    if lines:
                        print(progress_line(finished, len(futures), outcome,
                                                       len(pending[key]) + len(cut.get(key, ()))), file=sys.stderr,
                              flush=True)
        except KeyboardInterrupt:
            if own:
                abandon(pool, futures)
                own = False
            else:
                for future in futures:
                    future.cancel()
            waiting = sum(map(len, pending.values())) + sum(map(len, cut.values()))
            raise Interrupted(finished + len(tasks) - waiting, len(tasks)) from None
        finally:
            bar.close()
            if manager is not None:
                manager.shutdown()
            if own:
                pool.shutdown()
    return outcomes
