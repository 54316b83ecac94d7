"""Bad input through the CLI: one-line errors, honest statuses and exit codes,
protected outputs, Ctrl-C. The solvers are the fakes of tests/compare/fakes (known answers, milliseconds)."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from cases import resolve
from compare import cli, command_support
from compare.cache import default_cache_dir
from compare.outputs import MARKER, OutputError, Staging
from compare.runner import FAILED, OK, PARTIAL, SOLVER_MODULES, plan, run
from compare.store import read_run

CASE = "fig03_single_load_path[delta3_deg=-15]"
FAKES = Path(__file__).resolve().parent / "fakes"
REPO = Path(__file__).resolve().parents[2]
DRIVER = """
import signal, sys
signal.signal(signal.SIGINT, signal.default_int_handler)
sys.path.insert(0, {fakes!r})
from compare import cli, runner
runner.SOLVER_MODULES.update(modal="fake_modal", fem="fake_slow")
sys.exit(cli.main(sys.argv[1:]))
"""
"""The CLI in a fresh interpreter, on the fake solvers (a slow FE one), for signals and concurrent runs. It
restores Python's Ctrl-C handler: a shell starts background jobs with SIGINT ignored, which the interpreter
would inherit (the test's SIGINT then never arrives)."""


def _main(*argv) -> int:
    return cli.main([str(a) for a in argv])


def _use(monkeypatch, fake_modules, modal="fake_modal", fem="fake_fem"):
    assert fake_modules  # puts the fakes on sys.path
    monkeypatch.setitem(SOLVER_MODULES, "modal", modal)
    monkeypatch.setitem(SOLVER_MODULES, "fem", fem)


def _one_error_line(capsys, *fragments) -> str:
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: ") and "Traceback" not in err, err
    for fragment in fragments:
        assert fragment in lines[0], (fragment, lines[0])
    return lines[0]


@pytest.fixture
def tripwire(tmp_path, monkeypatch, fake_modules):
    """The modal solver records each call in a file: proves an error came before any computing."""
    path = tmp_path / "solver-calls.txt"
    monkeypatch.setenv("WHIRLPAIR_TEST_TRIPWIRE", str(path))
    _use(monkeypatch, fake_modules, modal="fake_tripwire")
    return path


# --- bad values in a case file: refused at load, exit 2, before any solver runs ---------------------------------

BAD_VALUES = [
    ("operating", "density_slug_per_ft3 = inf", "expected a finite number"),
    ("operating", "rotor_speed_rpm = 1e12", "hover tip Mach 1"),
    ("airframe.rigid_pylon", "pitch_damper_in_lb_s_per_rad = inf", "expected a finite number"),
    ("rotor", "weight_per_length_lb_per_in = inf", "expected a finite number"),
    ("rotor.pitch_link", "horn_chordwise_in = inf", "expected a finite number"),
    ("rotor.single_load_path", "pitch_bearing_station_in = 100", "rotor.radius_in = 48"),
    ("aero", "root_cutout_r_over_R = 1.0", "expected < 1.0"),
    ("operating", "speeds_kt = []", "expected at least 1"),
    ("operating", "speeds_kt = [60, 2000]", "helical tip Mach 1"),
    ("rotor", "precone_deg = inf", "expected a finite number"),
    ("rotor", "undersling_in = 1e308", "expected |value| <= 1e+15"),
    ("rotor", "twist_rate_deg_per_radius = 9223372036854775807", "expected |value| <= 1e+15"),
    ("rotor", "gimbal_spring_in_lb_per_rad = inf", "expected a finite number"),
    ("airframe.rigid_pylon", "pitch_spring_in_lb_per_rad = inf", "expected a finite number"),
]


@pytest.mark.parametrize("section, line, expected", BAD_VALUES, ids=[v[1].split(" =")[0] + "=" + v[1].split("= ")[1]
                                                                      for v in BAD_VALUES])
def test_a_nonsense_value_is_a_one_line_usage_error_before_any_computing(tmp_path, capsys, tripwire, section, line,
                                                                        expected):
    case = tmp_path / "bad.toml"
    case.write_text(f'extends = "paper:fig03_single_load_path"\n[case]\ntitle = "probe"\n[{section}]\n{line}\n')
    assert _main("run", case, "--solver", "modal", "--out", tmp_path / "out", "--workers", 1, "--no-cache") == 2
    key = f"{section}.{line.split(' =')[0]}"
    _one_error_line(capsys, str(case), f"key '{key}'", expected)
    assert not tripwire.exists() and not (tmp_path / "out").exists()


def test_non_utf8_and_binary_case_files_are_one_line_errors(tmp_path, capsys):
    latin = tmp_path / "latin1.toml"
    latin.write_bytes('[case]\ntitle = "caf\xe9"\n'.encode("latin-1"))
    assert _main("run", latin, "--out", tmp_path / "out") == 2
    _one_error_line(capsys, str(latin), "not UTF-8")
    binary = tmp_path / "binary.toml"
    binary.write_bytes(bytes(range(256)) * 4)
    assert _main("compare", binary, "--out", tmp_path / "out") == 2
    _one_error_line(capsys, str(binary))
    assert _main("validate", binary) == 1
    assert "Traceback" not in capsys.readouterr().err


# --- statuses: a result is ok only when it answers every airspeed -------------------------------------------------

def test_a_task_whose_every_trim_failed_is_failed_not_ok(tmp_path, capsys, monkeypatch, fake_modules):
    [outcome] = run(plan(resolve(CASE), ["modal"], {"modal": "fake_failing"}), workers=1)
    assert outcome.status == FAILED and outcome.result is not None
    assert "no airspeed has roots" in outcome.reason and "trim failed: non-finite residual" in outcome.reason
    _use(monkeypatch, fake_modules, modal="fake_failing")
    out = tmp_path / "out"
    assert _main("run", CASE, "--solver", "modal", "--out", out, "--workers", 1, "--no-cache") == 1
    captured = capsys.readouterr()
    assert "runs: 0 ok, 0 partial, 1 failed, 0 skipped" in captured.out and "Traceback" not in captured.err
    assert pd.read_csv(out / "runs.csv")["status"].tolist() == ["failed"]
    assert set(pd.read_csv(out / "trim.csv")["status"]) == {"failed: non-finite residual"}


def test_a_dropped_airspeed_is_a_row_with_its_reason_and_the_run_is_partial(tmp_path, capsys, monkeypatch,
                                                                           fake_modules):
    [outcome] = run(plan(resolve(CASE), ["modal"], {"modal": "fake_dropping"}), workers=1)
    assert outcome.status == PARTIAL and "1 of 13 airspeeds have no roots: 150 kt" in outcome.reason
    _use(monkeypatch, fake_modules, modal="fake_dropping")
    out = tmp_path / "out"
    assert _main("compare", CASE, "--out", out, "--workers", 1, "--no-cache") == 1
    dropped = pd.read_csv(out / "dropped.csv")
    assert dropped[["solver", "speed_kt", "run_status"]].values.tolist() == [["modal", 150.0, "partial"]]
    assert dropped["reason"].iloc[0] == "trim failed: no zero-torque trim"
    html = (out / "report.html").read_text()
    assert "airspeeds asked for have no roots" in html and "no zero-torque trim" in html
    assert "1 partial" in html
    assert "failed or dropped airspeeds" in capsys.readouterr().err


def test_check_fails_when_nothing_was_compared(tmp_path, capsys, monkeypatch, fake_modules):
    # every task skipped: fake_fem refuses the modal airframe of Fig. 6, here in both solvers' place
    _use(monkeypatch, fake_modules, modal="fake_fem", fem="fake_fem")
    sub = "fig06_rigid_rotor_wing[rotor_mass_accounting=add_on_top]"
    assert _main("compare", sub, "--out", tmp_path / "a", "--workers", 1, "--no-cache", "--check") == 1
    err = capsys.readouterr().err
    assert "no parity or paper verdict could be formed" in err and "nothing was computed" in err
    # both solvers ran and produced no roots
    _use(monkeypatch, fake_modules, modal="fake_failing", fem="fake_failing_fem")
    assert _main("compare", CASE, "--out", tmp_path / "b", "--workers", 1, "--no-cache", "--check=parity") == 1
    assert "no parity verdict could be formed" in capsys.readouterr().err
    # the same gate passes when both solvers did answer
    _use(monkeypatch, fake_modules)
    assert _main("compare", CASE, "--out", tmp_path / "c", "--workers", 1, "--no-cache", "--check=parity") == 0


# --- command-line paths that used to end in a traceback ----------------------------------------------------------

def test_out_and_cache_dir_are_checked_before_any_computing(tmp_path, capsys, tripwire):
    a_file = tmp_path / "a_file"
    a_file.write_text("not a directory")
    probes = [
        (["--out", a_file], "is a file"),
        (["--out", "/dev/null/x"], "a part of the path is a file"),
        (["--out", tmp_path / "out", "--cache-dir", a_file], "--cache-dir"),
        (["--out", tmp_path / "out", "--cache-dir", a_file / "sub"], "--cache-dir"),
    ]
    for options, expected in probes:
        assert _main("run", CASE, "--solver", "modal", "--workers", 1, *options) == 2
        _one_error_line(capsys, expected)
    assert not tripwire.exists()


@pytest.mark.parametrize("value", ["-1", "0", "two"])
def test_workers_must_be_a_positive_number(tmp_path, capsys, value):
    with pytest.raises(SystemExit) as exit_info:
        _main("run", CASE, "--out", tmp_path / "out", "--workers", value)
    assert exit_info.value.code == 2
    _one_error_line(capsys, "--workers", "expected a positive whole number", repr(value))


@pytest.mark.parametrize("option, value", [("--frequency-tol-percent", "-5"), ("--damping-tol-percent", "nan"),
                                           ("--flutter-tol-kt", "inf"), ("--paper-band-kt", "-1")])
def test_tolerances_must_be_finite_and_non_negative(tmp_path, capsys, option, value):
    with pytest.raises(SystemExit) as exit_info:
        _main("compare", CASE, "--out", tmp_path / "out", option, value)
    assert exit_info.value.code == 2
    _one_error_line(capsys, option, "expected a finite number >= 0")


def test_an_unreachable_dask_scheduler_is_a_one_line_error(tmp_path, capsys, monkeypatch, tripwire):
    pytest.importorskip("distributed", reason="the dask extra is not installed")
    monkeypatch.setattr(command_support, "DASK_CONNECT_TIMEOUT_S", 2.0)  # the default 10 s, shortened for the test
    started = time.perf_counter()
    # port 9 (discard) on the loopback: nothing listens there, so nothing answers
    assert _main("run", CASE, "--solver", "modal", "--out", tmp_path / "out", "--no-cache",
                 "--dask-scheduler", "tcp://127.0.0.1:9") == 2
    assert time.perf_counter() - started < 20.0
    _one_error_line(capsys, "--dask-scheduler tcp://127.0.0.1:9", "no scheduler answered within 2 s")
    assert not tripwire.exists() and not (tmp_path / "out").exists()


def test_numpy_warnings_are_recorded_not_printed(tmp_path, capfd, monkeypatch, fake_modules):
    _use(monkeypatch, fake_modules, modal="fake_noisy")
    out = tmp_path / "out"
    assert _main("run", CASE, "--solver", "modal", "--out", out, "--workers", 1, "--no-cache") == 0
    captured = capfd.readouterr()
    assert "RuntimeWarning" not in captured.err and "overflow" not in captured.err
    [recorded] = pd.read_csv(out / "runs.csv")["warnings"].tolist()
    assert recorded.startswith("1 RuntimeWarnings, first: overflow encountered in exp")


# --- outputs -----------------------------------------------------------------------------------------------------

def test_a_directory_with_another_runs_output_is_refused_unless_forced(tmp_path, capsys, monkeypatch, fake_modules):
    _use(monkeypatch, fake_modules)
    out = tmp_path / "out"
    assert _main("compare", CASE, "--out", out, "--workers", 1, "--no-cache") == 0
    assert (out / "report.html").is_file() and (out / MARKER).is_file()
    capsys.readouterr()
    # a second run into it, found before computing
    assert _main("run", CASE, "--solver", "modal", "--out", out, "--workers", 1, "--no-cache") == 2
    _one_error_line(capsys, f"--out {out}", "holds the output of another run", "--force")
    # --force replaces the whole directory: no report.html of the old compare beside the new run's tables
    assert _main("run", CASE, "--solver", "modal", "--out", out, "--workers", 1, "--no-cache", "--force") == 0
    assert not (out / "report.html").exists() and set(pd.read_csv(out / "runs.csv")["solver"]) == {"modal"}
    # a directory whirlpair did not write is never replaced
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "thesis.tex").write_text("precious")
    capsys.readouterr()
    assert _main("run", CASE, "--out", mine, "--workers", 1, "--no-cache", "--force") == 2
    _one_error_line(capsys, "did not write")
    assert (mine / "thesis.tex").read_text() == "precious"
    assert not [p for p in tmp_path.iterdir() if ".whirlpair-" in p.name]  # no staging directory left behind


def test_two_runs_finishing_into_one_directory_cannot_mix(tmp_path):
    out = tmp_path / "out"
    first = Staging(out, force=False, command="run")
    second = Staging(out, force=False, command="run")     # both started before either finished
    (first.path / "runs.csv").write_text("first\n")
    (second.path / "runs.csv").write_text("second\n")
    first.publish(["a"])
    with pytest.raises(OutputError, match="written by another run while this one computed"):
        second.publish(["b"])
    assert (out / "runs.csv").read_text() == "first\n" and (second.path / "runs.csv").read_text() == "second\n"
    forced = Staging(out, force=True, command="run")
    (forced.path / "runs.csv").write_text("forced\n")
    forced.publish(["c"])
    assert sorted(p.name for p in out.iterdir()) == sorted([MARKER, "runs.csv"])
    assert (out / "runs.csv").read_text() == "forced\n"


def test_concurrent_forced_runs_into_one_directory_leave_one_whole_run(tmp_path):
    out = tmp_path / "out"
    members = ["fig03_single_load_path[delta3_deg=-15]", "fig03_single_load_path[delta3_deg=-45]"]
    env = {**os.environ, "PYTHONPATH": str(REPO), "OPENBLAS_NUM_THREADS": "1"}
    driver = DRIVER.format(fakes=str(FAKES)).replace('fem="fake_slow"', 'fem="fake_fem"')
    procs = [subprocess.Popen([sys.executable, "-c", driver, "run", member, "--solver", "modal", "--out", str(out),
                               "--workers", "1", "--no-cache", "--force"], env=env, stdout=subprocess.DEVNULL,
                              stderr=subprocess.PIPE, text=True) for member in members]
    errors = [proc.communicate(timeout=120)[1] for proc in procs]
    assert all(proc.returncode in (0, 2) for proc in procs) and not any("Traceback" in e for e in errors), errors
    tables = read_run(out)   # a readable run directory holding one whole run, never a mix of the two
    [subcase] = set(tables.runs["subcase_id"])
    assert subcase in members and set(tables.eigen["subcase_id"]) == {subcase} == set(tables.trim["subcase_id"])
    assert not [p for p in tmp_path.iterdir() if ".whirlpair-" in p.name or ".replaced-" in p.name]


def test_case_files_with_one_name_in_two_folders_are_refused(tmp_path, capsys):
    for folder in ("a", "b"):
        (tmp_path / folder).mkdir()
        (tmp_path / folder / "same.toml").write_text('extends = "paper:fig03_single_load_path"\n'
                                                    f'[case]\ntitle = "{folder}"\n')
    assert _main("run", tmp_path / "a" / "same.toml", tmp_path / "b" / "same.toml", "--out", tmp_path / "out") == 2
    _one_error_line(capsys, "a/same.toml", "b/same.toml", "case id 'same'", "rename one")


def test_the_default_cache_is_per_user_not_per_working_directory(monkeypatch, tmp_path):
    monkeypatch.delenv("WHIRLPAIR_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    monkeypatch.chdir(tmp_path)
    assert default_cache_dir() == tmp_path / "xdg" / "whirlpair" and default_cache_dir().is_absolute()
    monkeypatch.setenv("WHIRLPAIR_CACHE_DIR", str(tmp_path / "mine"))
    assert default_cache_dir() == tmp_path / "mine"


# --- Ctrl-C ------------------------------------------------------------------------------------------------------



def test_ctrl_c_cancels_pending_work_and_exits_130_within_5_s(tmp_path):
    started = tmp_path / "started"
    started.mkdir()
    cache, out = tmp_path / "cache", tmp_path / "out"
    env = {**os.environ, "WHIRLPAIR_TEST_STARTED": str(started), "PYTHONPATH": str(REPO),
           "OPENBLAS_NUM_THREADS": "1"}
    # 4 sub-cases x 2 solvers on 2 workers: the fast modal runs finish and are cached, the slow FE runs
    # (2 minutes each) fill both workers, the rest wait in the queue
    proc = subprocess.Popen([sys.executable, "-c", DRIVER.format(fakes=str(FAKES)), "run",
                             "fig03_single_load_path", "--out", str(out), "--cache-dir", str(cache), "--workers", "2"],
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 120.0  # spawning two workers that import numpy and pandas on busy cores
        while len(list(started.glob("*.pid"))) < 2 and time.monotonic() < deadline:
            time.sleep(0.2)
        assert len(list(started.glob("*.pid"))) == 2, "the slow runs never started"
        sent = time.monotonic()
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=30)
        elapsed = time.monotonic() - sent
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130 and elapsed < 5.0, (proc.returncode, elapsed, err)
    lines = [line for line in err.splitlines() if line.strip() and not line.startswith("whirlpair:")]  # tqdm bar
    assert len(lines) == 1 and lines[0].startswith("interrupted: ") and "Traceback" not in err, err
    # the slow runs were abandoned (their workers are gone), the queued ones never started
    time.sleep(0.5)
    for pid_file in started.glob("*.pid"):
        with pytest.raises(ProcessLookupError):
            os.kill(int(pid_file.stem), 0)
    assert len(list(started.glob("*.pid"))) == 2
    # the cache holds whole entries only (no temporaries), nothing reached --out
    entries = list(cache.rglob("*"))
    assert not [p for p in entries if p.suffix == ".tmp"]
    import pickle
    pickles = [p for p in entries if p.suffix == ".pkl"]
    assert all(pickle.loads(p.read_bytes()).status == OK for p in pickles)
    assert not out.exists() and not [p for p in tmp_path.iterdir() if ".whirlpair-" in p.name]
