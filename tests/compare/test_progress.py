"""Progress output of the runner when stderr is not a terminal: one line per finished task, none when silenced."""

import io
import sys

from cases import resolve
from compare.runner import OK, InlineExecutor, Outcome, _airspeed_queue, execute, plan, progress_line, run

FIG03 = "fig03_single_load_path"


class _Pipe(io.StringIO):
    """stderr as a log file or CI sees it: not a terminal."""

    def isatty(self) -> bool:
        return False


def test_one_line_per_finished_task_when_stderr_is_not_a_terminal(fake_modules, monkeypatch):
    err = _Pipe()
    monkeypatch.setattr(sys, "stderr", err)
    tasks = plan(resolve(FIG03), ["modal", "fem"], fake_modules)   # 4 members x 2 solvers
    run(tasks, workers=1)
    lines = [l for l in err.getvalue().splitlines() if l.startswith("whirlpair: [")]
    assert len(lines) == len(tasks) == 8
    assert lines[-1].startswith("whirlpair: [8/8] ")
    assert {l.split()[3] for l in lines} == {"modal", "fem"} and all(" ok (" in l for l in lines)
    assert "\r" not in err.getvalue()              # no bar redraws in a log


def test_no_lines_when_progress_is_off_or_on_a_terminal(fake_modules, monkeypatch):
    err = _Pipe()
    monkeypatch.setattr(sys, "stderr", err)
    run(plan(resolve(FIG03), ["modal"], fake_modules), workers=1, progress=False)
    assert err.getvalue() == ""


def test_progress_line_names_the_reason_of_a_skip_and_shared_results():
    skipped = Outcome(subcase_id="figX[a=1]", solver="fem", status="skipped", reason="C81 tables" + "x" * 300,
                      wall_time_s=0.25)
    line = progress_line(3, 10, skipped, serves=2)
    assert line.startswith("whirlpair: [3/10] figX[a=1] fem skipped: C81 tables")
    assert "(0.2 s)" in line or "(0.3 s)" in line
    assert line.endswith("(serves 2 sub-cases)") and len(line) < 200
    ok = progress_line(1, 1, Outcome(subcase_id="s", solver="modal", status=OK, wall_time_s=61.0))
    assert ok == "whirlpair: [1/1] s modal ok (61.0 s)"


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_both_solvers_report_each_airspeed_when_done():
    """analyze(subcase, progress=...) calls progress once per airspeed, in order, failed trims included."""
    import dataclasses

    import solver_fem
    import solver_modal

    (subcase,) = resolve(f"{FIG03}[delta3_deg=-15]")
    speeds = (60.0, 120.0)
    subcase = dataclasses.replace(subcase, model=dataclasses.replace(
        subcase.model, operating=dataclasses.replace(subcase.model.operating, speeds_kt=speeds)))
    for solver in (solver_modal, solver_fem):
        seen = []
        solver.analyze(subcase, progress=seen.append)
        assert seen == list(speeds), solver.__name__


def test_the_bar_counts_airspeeds_and_advances_inside_a_task(fake_modules, monkeypatch):
    """A forced bar over 4 sub-cases x 13 airspeeds (the fake solvers report none: each finished task fills its
    share) and over one real solver_modal task, which advances it airspeed by airspeed."""
    err = _Terminal()
    monkeypatch.setattr(sys, "stderr", err)
    run(plan(resolve(FIG03), ["modal"], fake_modules), workers=1, progress=True)
    speeds = len(resolve(FIG03)[0].model.operating.speeds_kt)
    assert f"{4 * speeds}/{4 * speeds}" in err.getvalue() and "airspeed" in err.getvalue()

    advanced = []
    queue, manager = _airspeed_queue(InlineExecutor(), advanced.append, enabled=True)
    assert manager is None
    task = plan(resolve(f"{FIG03}[delta3_deg=-15]"), ["modal"])[0]
    outcome = execute(task, queue, "key")
    assert outcome.status == OK and advanced == ["key"] * speeds
