"""Solver plug-ins: a third solver installed from a test package through the `whirlpair.solvers` entry points is
listed, run, cached, tracked and reported, and its deliberate perturbation (every frequency 3 % up) is what the
differences show."""

from __future__ import annotations

import dataclasses
import re
import tomllib
from pathlib import Path

import pandas as pd
import pytest

from cases import resolve
from compare import cli
from compare.cache import cache_key
from compare.runner import SOLVER_MODULES, plan
from compare.solvers import ENTRY_POINT_GROUP, solver_modules

REPO = Path(__file__).resolve().parents[2]
PACKAGE = Path(__file__).resolve().parent / "plugin_package"
MEMBER = "fig03_single_load_path[delta3_deg=-15]"
FACTOR = 1.03
"""The test plug-in's frequency factor (plugin_package/whirlpair_perturbed.py)."""


def _main(*argv) -> int:
    return cli.main([str(a) for a in argv])


def install_plugin(site: Path, monkeypatch) -> None:
    """Install the test package as a distribution would: its module on sys.path and a dist-info whose
    entry_points.txt puts it in the group (what `pip install` of a package declaring the entry point writes)."""
    info = site / "whirlpair_perturbed-0.1.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: whirlpair-perturbed\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(f"[{ENTRY_POINT_GROUP}]\nperturbed = whirlpair_perturbed\n")
    monkeypatch.syspath_prepend(str(PACKAGE))
    monkeypatch.syspath_prepend(str(site))


@pytest.fixture
def perturbed(tmp_path, monkeypatch):
    install_plugin(tmp_path / "site", monkeypatch)
    if "modal" not in solver_modules():  # a venv installed from another checkout lacks this branch's entry points
        monkeypatch.setitem(SOLVER_MODULES, "modal", "solver_modal")


def test_the_project_solvers_register_as_entry_points_and_compare_names_no_solver_module():
    group = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]["entry-points"][ENTRY_POINT_GROUP]
    assert group == {"modal": "solver_modal", "fem": "solver_fem"}
    imports = re.compile(r"^\s*(from|import)\s+solver_(modal|fem)\b|['\"]solver_(modal|fem)['\"]", re.MULTILINE)
    offending = [p.name for p in (REPO / "compare").glob("*.py") if imports.search(p.read_text())]
    assert offending == []


def test_installed_entry_points_are_what_compare_finds():
    from importlib import metadata

    if "modal" not in {ep.name for ep in metadata.entry_points(group=ENTRY_POINT_GROUP)}:
        pytest.skip("the installed whirlpair metadata is not this checkout's (pip install -e . writes it)")
    assert {"modal": "solver_modal", "fem": "solver_fem"}.items() <= solver_modules().items()


def test_solvers_lists_the_plugin_with_its_version_and_numerics_section(perturbed, capsys):
    assert _main("solvers") == 0
    line = [row for row in capsys.readouterr().out.splitlines() if row.startswith("perturbed ")]
    assert len(line) == 1 and line[0].split()[:4] == ["perturbed", "0.1-test", "modal", "whirlpair_perturbed"]


def test_an_unknown_solver_is_a_usage_error_naming_the_installed_ones(perturbed, tmp_path, capsys):
    assert _main("compare", MEMBER, "--solvers", "modal,nosuch", "--out", tmp_path / "o", "--no-cache") == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: no solver named 'nosuch'") and "perturbed" in err and len(err.splitlines()) == 1


def test_a_baseline_outside_the_comparison_is_refused_before_computing(perturbed, tmp_path, capsys):
    assert _main("compare", MEMBER, "--solvers", "modal,perturbed", "--baseline", "fem", "--out", tmp_path / "o",
                 "--no-cache") == 2
    assert "--baseline fem: not a solver of this comparison (expected one of modal, perturbed)" \
        in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_a_plugin_reads_the_numerics_section_it_names_and_keys_the_cache_by_it(perturbed):
    (task,) = plan(resolve(MEMBER), ["perturbed"])
    assert task.numerics_section == "modal"
    sub = task.subcase
    modal_changed = dataclasses.replace(sub, numerics=dataclasses.replace(
        sub.numerics, modal=dataclasses.replace(sub.numerics.modal, trim_azimuths=36)))
    fem_changed = dataclasses.replace(sub, numerics=dataclasses.replace(
        sub.numerics, fem=dataclasses.replace(sub.numerics.fem, trim_steps_per_rev=96)))
    key = cache_key(sub, "perturbed", task.module, "modal")
    assert cache_key(modal_changed, "perturbed", task.module, "modal") != key
    assert cache_key(fem_changed, "perturbed", task.module, "modal") == key


def test_compare_runs_tracks_caches_and_reports_the_third_solver(perturbed, tmp_path, capsys):
    out, cache = tmp_path / "out", tmp_path / "cache"
    # 3 % in frequency is beyond the 1 % tolerance: the parity check must fail on the plug-in's frequencies
    assert _main("compare", MEMBER, "--solvers", "modal,perturbed", "--out", out, "--workers", 1,
                 "--cache-dir", cache, "--check=parity") == 1
    runs = pd.read_csv(out / "runs.csv")
    assert runs.set_index("solver")["status"].to_dict() == {"modal": "ok", "perturbed": "ok"}
    assert runs.set_index("solver").loc["perturbed", "solver_version"] == "0.1-test"

    eigen = pd.read_csv(out / "eigen.csv", keep_default_na=False)
    labels = {s: set(g["mode_label"]) for s, g in eigen.groupby("solver")}
    assert labels["perturbed"] == labels["modal"] and "pylon_pitch" in labels["modal"]

    differences = pd.read_csv(out / "differences.csv")
    assert set(differences["solver"]) == {"perturbed"} and set(differences["baseline"]) == {"modal"}
    frequency = differences[(differences["quantity"] == "frequency") & (differences["modal"] > 0)]
    # f' = 1.03 f: the difference is 3 % of the baseline, 3/1.015 % of the pair's mean (round-off only)
    assert len(frequency) > 0
    assert frequency["difference"].to_numpy() == pytest.approx(0.03 * frequency["modal"].to_numpy(), rel=1e-9)
    assert frequency["difference_percent"].to_numpy() == pytest.approx(300 / 101.5, rel=1e-9)
    assert (frequency["verdict"] == "fail").all()
    damping = differences[differences["quantity"] == "damping"]
    assert damping["difference"].abs().max() < 1e-9  # the damping ratio is scale-free: unchanged
    flutter = differences[(differences["quantity"] == "flutter_speed") & (differences["mode_label"] == "pylon_pitch")]
    assert flutter["difference"].iloc[0] == pytest.approx(0.0, abs=1e-9)

    summary = pd.read_csv(out / "summary.csv")
    assert summary.loc[0, "perturbed_run"] == "ok" and summary.loc[0, "parity_verdict"] == "fail"
    assert summary.loc[0, "perturbed_flutter_speed_kt"] == pytest.approx(summary.loc[0, "modal_flutter_speed_kt"])
    campbell = pd.read_csv(out / "campbell.csv", keep_default_na=False)
    shares = campbell.filter(like="participation_")
    assert shares.sum(axis=1).to_numpy() == pytest.approx(1.0, rel=1e-12)  # shares of each row's energy
    pylon = campbell[campbell["mode_label"] == "pylon_pitch"]
    assert set(pylon["solver"]) == {"modal", "perturbed"} and len(pylon) == 2 * 13
    assert (pylon.filter(like="participation_").idxmax(axis=1) == "participation_pylon_pitch").all()
    html = (out / "report.html").read_text()
    assert "whirlpair: solver_modal (CAMRAD II style) vs perturbed" in html and "perturbed dotted" in html

    capsys.readouterr()
    assert _main("compare", MEMBER, "--solvers", "modal,perturbed", "--out", out, "--force", "--workers", 1,
                 "--cache-dir", cache) == 0
    assert pd.read_csv(out / "runs.csv")["cached"].all()  # each solver found its own entry


def test_a_plugin_returning_another_solvers_name_fails_with_the_reason(perturbed, monkeypatch, tmp_path):
    monkeypatch.setitem(SOLVER_MODULES, "other", "whirlpair_perturbed")  # installed under a name it does not use
    assert _main("run", MEMBER, "--solver", "other", "--out", tmp_path / "o", "--workers", 1, "--no-cache") == 1
    reason = pd.read_csv(tmp_path / "o" / "runs.csv").loc[0, "reason"]
    assert "returned results of solver 'perturbed'; expected 'other'" in reason


def test_run_with_one_solver_writes_its_tracked_labelled_eigen_and_flutter_tables(perturbed, tmp_path):
    out = tmp_path / "modal"
    assert _main("run", MEMBER, "--solver", "modal", "--out", out, "--workers", 1, "--no-cache") == 0
    eigen = pd.read_csv(out / "eigen.csv", keep_default_na=False)
    assert (eigen["mode_label"] != "").all() and set(eigen["solver"]) == {"modal"}
    flutter = pd.read_csv(out / "flutter.csv")
    followed = flutter[flutter["followed"]]
    assert list(followed["mode_label"]) == ["pylon_pitch"] and list(followed["solver"]) == ["modal"]
    # solver_modal's Fig. 3 pylon mode at delta3 = -15 deg crosses in range (README status: the paper has 120 kt)
    assert followed["status"].iloc[0] == "crossing" and 100 < followed["flutter_speed_kt"].iloc[0] < 140


def test_the_baseline_is_the_solver_every_difference_is_taken_from(perturbed, tmp_path):
    out = tmp_path / "out"
    assert _main("compare", MEMBER, "--solvers", "modal,perturbed", "--baseline", "perturbed", "--out", out,
                 "--workers", 1, "--no-cache") == 0
    differences = pd.read_csv(out / "differences.csv")
    assert set(differences["solver"]) == {"modal"} and set(differences["baseline"]) == {"perturbed"}
    frequency = differences[(differences["quantity"] == "frequency") & (differences["modal"] > 0)]
    # modal - perturbed = f - 1.03 f, as a fraction of the baseline's 1.03 f: -0.03/1.03 (round-off only)
    assert (frequency["difference"] / frequency["perturbed"]).to_numpy() == pytest.approx(-0.03 / 1.03, rel=1e-9)
    summary = pd.read_csv(out / "summary.csv")
    assert list(summary.columns[summary.columns.str.endswith("_run")]) == ["perturbed_run", "modal_run"]


def test_three_solvers_each_against_the_baseline_with_a_parity_verdict_of_its_own(perturbed, tmp_path, capsys):
    # the third is solver_modal's own eigen table imported back: identical to the baseline, so it must pass
    assert _main("run", MEMBER, "--solver", "modal", "--out", tmp_path / "modal", "--workers", 1, "--no-cache") == 0
    eigen = pd.read_csv(tmp_path / "modal" / "eigen.csv", keep_default_na=False)
    eigen.drop(columns=["solver", "mode_label", "matched"]).to_csv(tmp_path / "copy.csv", index=False)
    assert _main("import", tmp_path / "copy.csv", "--case", MEMBER, "--solver", "copy", "--out",
                 tmp_path / "copy.parquet") == 0
    out = tmp_path / "three"
    assert _main("compare", MEMBER, "--solvers", "modal,perturbed", "--imported", tmp_path / "copy.parquet",
                 "--out", out, "--workers", 1, "--no-cache") == 0
    summary = pd.read_csv(out / "summary.csv").iloc[0]
    assert (summary["perturbed_parity_verdict"], summary["copy_parity_verdict"]) == ("fail", "pass")
    assert summary["parity_verdict"] == "fail"  # all of them together
    differences = pd.read_csv(out / "differences.csv")
    assert set(differences["solver"]) == {"perturbed", "copy"} and set(differences["baseline"]) == {"modal"}
    assert differences[differences["solver"] == "copy"]["difference"].abs().max() < 1e-9
    html = (out / "report.html").read_text()
    assert "paper: modal / perturbed / copy" in html and "copy dash-dotted" in html
