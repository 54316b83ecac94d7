"""The runner: skip records, failures, process pools, a local Dask cluster, and the cache's hit and miss rules."""

import dataclasses

import numpy as np
import pytest

from cases import resolve
from cases.hashing import model_hash
from compare.cache import ResultCache, source_hash
from compare.runner import FAILED, OK, SKIPPED, Task, plan, run

FIG03 = "fig03_single_load_path"


def test_inline_run_skips_what_a_solver_refuses(fake_modules):
    subcases = resolve(FIG03)[:1] + resolve("fig06_rigid_rotor_wing")[:1]
    outcomes = run(plan(subcases, ["modal", "fem"], fake_modules), workers=1)
    status = {(o.subcase_id.split("[")[0], o.solver): o for o in outcomes}
    assert status[(FIG03, "modal")].status == OK and status[(FIG03, "fem")].status == OK
    refused = status[("fig06_rigid_rotor_wing", "fem")]
    assert refused.status == SKIPPED and "the modal airframe" in refused.reason


def test_real_solvers_never_crash_a_run():
    # whatever the real solvers support today, every task ends as ok, skipped with a reason, or failed with one
    (subcase,) = resolve(FIG03)[:1]
    two_speeds = dataclasses.replace(subcase.model.operating, speeds_kt=(100.0, 120.0))   # the run, not the sweep
    subcase = dataclasses.replace(subcase, model=dataclasses.replace(subcase.model, operating=two_speeds))
    outcomes = run(plan([subcase], ["modal", "fem"]), workers=1)
    assert [o.solver for o in outcomes] == ["modal", "fem"]
    assert all(o.status in (OK, SKIPPED, FAILED) and (o.status == OK or o.reason) for o in outcomes)


def test_a_solver_exception_is_recorded_as_failed(tmp_path, monkeypatch, fake_modules):
    (tmp_path / "broken_solver.py").write_text("def analyze(subcase):\n    raise ZeroDivisionError('oops')\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    [outcome] = run([Task(subcase=resolve(FIG03)[0], solver="modal", module="broken_solver")], workers=1)
    assert outcome.status == FAILED and "ZeroDivisionError: oops" in outcome.reason


def test_waiting_for_airfoil_data_is_skipped_without_calling_the_solver(tmp_path, fake_modules):
    subcase = resolve("fig10_xv15_airfoils")[0]
    gone = [dataclasses.replace(r, table=str(tmp_path / f"missing_{i}.c81"))
            for i, r in enumerate(subcase.model.aero.airfoils)]
    model = dataclasses.replace(subcase.model, aero=dataclasses.replace(subcase.model.aero, airfoils=tuple(gone)))
    waiting = dataclasses.replace(subcase, model=model)
    assert waiting.status == "waiting_for_airfoil_data"
    [outcome] = run(plan([waiting], ["modal"], fake_modules), workers=1)
    assert outcome.status == SKIPPED and outcome.reason.startswith("waiting_for_airfoil_data: missing_0.c81")


def test_process_pool_gives_the_inline_answers_in_task_order(fake_modules):
    tasks = plan(resolve(FIG03), ["modal", "fem"], fake_modules)
    pooled = run(tasks, workers=2, progress=False)
    inline = run(tasks, workers=1)
    assert [(o.subcase_id, o.solver) for o in pooled] == [(t.subcase.id, t.solver) for t in tasks]
    for a, b in zip(pooled, inline):
        assert a.result.eigen.equals(b.result.eigen)


def test_dask_local_cluster_runs_the_same_tasks(fake_modules):
    distributed = pytest.importorskip("distributed", reason="the dask extra is not installed")
    tasks = plan(resolve(FIG03)[:2], ["modal", "fem"], fake_modules)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        outcomes = run(tasks, executor=client.get_executor(), progress=False)
    assert [o.status for o in outcomes] == [OK] * 4
    inline = run(tasks, workers=1)
    for a, b in zip(outcomes, inline):
        assert a.result.eigen.equals(b.result.eigen)


def _with_modal_tolerance(subcase, tolerance):
    numerics = dataclasses.replace(subcase.numerics,
                                   modal=dataclasses.replace(subcase.numerics.modal, trim_tolerance=tolerance))
    return dataclasses.replace(subcase, numerics=numerics)


def test_cache_hits_on_repeat_and_misses_only_for_the_changed_solver(tmp_path, fake_modules):
    cache = ResultCache(tmp_path / "cache")
    subcase = resolve(FIG03)[0]
    first = run(plan([subcase], ["modal", "fem"], fake_modules), workers=1, cache=cache)
    assert [o.cached for o in first] == [False, False]
    again = run(plan([subcase], ["modal", "fem"], fake_modules), workers=1, cache=cache)
    assert [o.cached for o in again] == [True, True]
    assert again[0].result.eigen.equals(first[0].result.eigen)
    changed = _with_modal_tolerance(subcase, 1e-12)
    after = run(plan([changed], ["modal", "fem"], fake_modules), workers=1, cache=cache)
    assert [o.cached for o in after] == [False, True], "a modal numerics change re-runs the modal solver only"


def test_cache_misses_after_the_solver_source_changes(tmp_path, monkeypatch, fake_modules):
    code = tmp_path / "code"
    code.mkdir()
    solver = code / "edited_solver.py"
    solver.write_text("from fake_modal import analyze\n")
    monkeypatch.syspath_prepend(str(code))
    cache = ResultCache(tmp_path / "cache")
    tasks = [Task(subcase=resolve(FIG03)[0], solver="modal", module="edited_solver"),
             Task(subcase=resolve(FIG03)[0], solver="fem", module="fake_fem")]
    assert [o.cached for o in run(tasks, workers=1, cache=cache)] == [False, False]
    assert [o.cached for o in run(tasks, workers=1, cache=cache)] == [True, True]
    solver.write_text("from fake_modal import analyze  # edited\n")
    source_hash.cache_clear()  # a real process hashes the source once; this one edits it mid-run
    assert [o.cached for o in run(tasks, workers=1, cache=cache)] == [False, True]


def test_one_physical_model_under_two_ids_runs_once_and_is_stamped_with_each_id(tmp_path, fake_modules):
    # Fig. 4 at delta3 = -15 deg and the Fig. 5 baseline are the same model and numerics: one cache key
    fig04 = resolve("fig04_dual_load_path[delta3_deg=-15]")[0]
    fig05 = resolve("fig05_pylon_stiffness[pitch_spring_in_lb_per_rad=84000]")[0]
    cache = ResultCache(tmp_path / "cache")
    first = run(plan([fig04, fig05], ["modal"], fake_modules), workers=1, cache=cache)
    assert [o.cached for o in first] == [False, False]
    assert len(list((tmp_path / "cache").rglob("*.pkl"))) == 1
    again = run(plan([fig05], ["modal"], fake_modules), workers=1, cache=cache)
    for outcome, subcase in ((first[0], fig04), (first[1], fig05), (again[0], fig05)):
        assert outcome.subcase_id == outcome.result.subcase_id == subcase.id
        assert set(outcome.result.eigen["subcase_id"]) == {subcase.id}
        assert set(outcome.result.trim["case_id"]) == {subcase.case_id}
    assert again[0].cached


def _at_speeds(subcase, speeds_kt):
    operating = dataclasses.replace(subcase.model.operating, speeds_kt=tuple(speeds_kt))
    return dataclasses.replace(subcase, model=dataclasses.replace(subcase.model, operating=operating))


def test_a_sweep_that_begins_a_longer_one_of_the_same_model_is_cut_from_it(tmp_path, monkeypatch, fake_modules):
    # as Fig. 18's sweeps to 200 kt begin Fig. 19's to 300 kt: the longer one runs, the shorter is its first rows
    import fake_modal

    calls = []
    monkeypatch.setattr(fake_modal, "analyze", lambda s, _analyze=fake_modal.analyze: calls.append(s) or _analyze(s))
    base = resolve(FIG03)[0]
    short, long = _at_speeds(base, (100.0, 110.0)), _at_speeds(base, (100.0, 110.0, 120.0))
    other = _at_speeds(base, (110.0, 120.0))        # not a beginning of the long sweep: runs on its own
    cache = ResultCache(tmp_path / "cache")
    outcomes = run(plan([short, long, other], ["modal"], fake_modules), workers=1, cache=cache)
    assert [tuple(s.model.operating.speeds_kt) for s in calls] == [(100.0, 110.0, 120.0), (110.0, 120.0)]
    cut, full = outcomes[0], outcomes[1]
    assert cut.status == OK and "the first 2 airspeeds of" in cut.reason
    assert list(cut.result.eigen["speed_kt"].unique()) == [100.0, 110.0]
    columns = [c for c in cut.result.eigen.columns if c not in ("model_hash", "solver_hash")]
    first_rows = full.result.eigen[full.result.eigen["speed_kt"] <= 110.0].reset_index(drop=True)
    assert cut.result.eigen[columns].equals(first_rows[columns])
    assert set(cut.result.eigen["model_hash"]) == {model_hash(short)} != {model_hash(long)}
    again = run(plan([short], ["modal"], fake_modules), workers=1, cache=cache)   # cached under its own key
    assert again[0].cached and again[0].result.eigen.equals(cut.result.eigen) and len(calls) == 2


def test_the_real_solvers_compute_a_sweeps_first_airspeeds_as_the_shorter_sweep_does():
    # the premise of cutting a sweep from a longer one (compare.runner.leading_speeds): each airspeed depends
    # only on those before it. Relative to each root's magnitude, solver_modal repeats to 1e-14 (measured);
    # solver_fem to its run-to-run noise, which is not zero: two runs of the same sweep in one process differ by
    # up to 1.8e-7 on the ~940 Hz flap roots now and then (on two of six tries), so it is held to 1e-6
    elastic = resolve("fig07_elastic_rotor")[0]
    short, long = _at_speeds(elastic, (170.0,)), _at_speeds(elastic, (170.0, 180.0))
    for solver, tolerance in (("modal", 1e-10), ("fem", 1e-6)):
        (alone,), (full,) = (run(plan([s], [solver]), workers=1) for s in (short, long))   # two separate runs
        first = full.result.eigen[full.result.eigen["speed_kt"] == 170.0]
        roots = [t["real_per_s"].to_numpy() + 1j * t["imag_rad_per_s"].to_numpy() for t in (alone.result.eigen, first)]
        assert np.max(np.abs(roots[0] - roots[1]) / np.abs(roots[0])) <= tolerance, solver
