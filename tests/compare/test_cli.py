"""The engine commands end to end on the fake solvers: tables, report, --check, one-solver runs, bad ids."""

import pandas as pd
import pytest

from compare import cli
from compare.runner import SOLVER_MODULES

CASE = "fig03_single_load_path"


@pytest.fixture
def fakes(monkeypatch, fake_modules):
    for solver, module in fake_modules.items():
        monkeypatch.setitem(SOLVER_MODULES, solver, module)


def _main(*argv):
    return cli.main([str(a) for a in argv])


def test_compare_writes_every_table_and_the_report(tmp_path, fakes, capsys):
    out = tmp_path / "out"
    assert _main("compare", CASE, "--out", out, "--workers", 1, "--cache-dir", tmp_path / "cache", "--check") == 0
    for name in ("runs", "eigen", "trim", "flutter", "differences", "summary"):
        assert (out / f"{name}.csv").is_file() and (out / f"{name}.parquet").is_file()
    eigen = pd.read_parquet(out / "eigen.parquet")
    assert {"subcase_id", "sweep_parameter", "sweep_value", "solver", "speed_kt", "mode_label", "frequency_hz",
            "damping_ratio"} <= set(eigen.columns)
    assert set(eigen["solver"]) == {"modal", "fem"} and (eigen["mode_label"] != "").all()
    flutter = pd.read_csv(out / "flutter.csv")
    row = flutter[(flutter["subcase_id"] == f"{CASE}[delta3_deg=-15]") & flutter["followed"]
                  & (flutter["solver"] == "fem")].iloc[0]
    # the fake FE solver flutters 0.5 kt after the modal one's 120 kt; interpolation is exact for its linear damping
    assert row["flutter_speed_kt"] == pytest.approx(120.5, abs=1e-9)
    assert row["paper_value"] == "120 kt (about)" and row["paper_verdict"] == "pass"
    html = (out / "report.html").read_text()
    assert "data:image/png;base64," in html and "Summary" in html and f"{CASE}[delta3_deg=-45]" in html


def test_check_fails_when_a_tolerance_is_tightened(tmp_path, fakes):
    out = tmp_path / "out"
    assert _main("compare", f"{CASE}[delta3_deg=-15]", "--out", out, "--workers", 1, "--no-cache") == 0
    # the fakes differ by 0.5 kt in flutter speed: a 0.1 kt tolerance must fail the parity check
    assert _main("report", out, "--flutter-tol-kt", 0.1, "--check", "parity") == 1
    assert _main("report", out, "--check", "parity") == 0  # remaking the report is repeatable


def test_one_solver_only_marks_the_other_as_not_run(tmp_path, fakes):
    out = tmp_path / "out"
    assert _main("run", CASE, "--solver", "modal", "--out", out, "--workers", 1, "--no-cache") == 0
    # one solver forms no parity verdict: a check that asks for one fails (nothing compared is no pass);
    # the paper verdicts of the solver that ran are formed, so a paper check passes
    assert _main("report", out, "--check") == 1
    assert _main("report", out, "--check", "paper") == 0
    summary = pd.read_csv(out / "summary.csv")
    assert (summary["fem_run"] == "not run").all() and (summary["parity_verdict"] == "not_compared").all()
    assert "not run" in (out / "report.html").read_text()


def test_skipped_solver_is_reported_with_its_reason(tmp_path, fakes):
    out = tmp_path / "out"
    assert _main("compare", "fig06_rigid_rotor_wing", "--out", out, "--workers", 1, "--no-cache") == 0
    summary = pd.read_csv(out / "summary.csv")
    assert summary["fem_run"].str.contains("the modal airframe").all()


def test_bad_case_id_is_a_one_line_error(tmp_path, capsys):
    assert _main("compare", "fig99_nothing", "--out", tmp_path) == 2
    assert _main("run", f"{CASE}[delta3_deg=7]", "--out", tmp_path) == 2
    errors = capsys.readouterr().err.strip().splitlines()
    assert len(errors) == 2 and all(e.startswith("error: ") for e in errors)
    assert "no case 'fig99_nothing'" in errors[0] and "delta3_deg=7" in errors[1]


def test_report_of_a_directory_without_a_run(tmp_path, capsys):
    assert _main("report", tmp_path) == 2
    assert "not a whirlpair run directory" in capsys.readouterr().err


def test_run_on_a_dask_scheduler(tmp_path, fakes):
    distributed = pytest.importorskip("distributed", reason="the dask extra is not installed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as cluster:
        out = tmp_path / "out"
        assert _main("run", f"{CASE}[delta3_deg=-15]", "--out", out, "--no-cache",
                     "--dask-scheduler", cluster.scheduler_address) == 0
    assert set(pd.read_csv(out / "runs.csv")["status"]) == {"ok"}
