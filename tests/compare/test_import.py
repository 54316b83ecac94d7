"""External results: `whirlpair import` turns an eigen table or named-mode curves into a solver compare compares;
bad tables are one-line errors naming the file, the column and the problem."""

from __future__ import annotations

import pandas as pd
import pytest

from cases.constants import FT_PER_S_PER_KT
from compare import cli
from compare.runner import SOLVER_MODULES
from compare.solvers import solver_modules

MEMBER = "fig03_single_load_path[delta3_deg=-15]"
DAMPING_SHIFT_PERCENT = 0.5
"""What the curves add to solver_modal's pylon-mode damping (% critical): the difference compare must find."""


def _main(*argv) -> int:
    return cli.main([str(a) for a in argv])


@pytest.fixture(scope="module")
def modal_run(tmp_path_factory):
    """solver_modal alone on one Fig. 3 member: its tracked, labelled eigen table (about a second)."""
    out = tmp_path_factory.mktemp("modal") / "run"
    with pytest.MonkeyPatch.context() as patch:
        if "modal" not in solver_modules():  # a venv installed from another checkout lacks the entry points
            patch.setitem(SOLVER_MODULES, "modal", "solver_modal")
        assert _main("run", MEMBER, "--solver", "modal", "--out", out, "--workers", 1, "--no-cache") == 0
    return pd.read_csv(out / "eigen.csv", keep_default_na=False)


@pytest.fixture
def modal(monkeypatch):
    if "modal" not in solver_modules():
        monkeypatch.setitem(SOLVER_MODULES, "modal", "solver_modal")


def pylon_curves(eigen: pd.DataFrame) -> pd.DataFrame:
    """The pylon mode as another code would export it: speed in ft/s, damping in % critical, shifted."""
    pylon = eigen[eigen["mode_label"] == "pylon_pitch"]
    return pd.DataFrame({"mode": "pylon_pitch", "speed_ft_per_s": pylon["speed_kt"] * FT_PER_S_PER_KT,
                         "frequency_hz": pylon["frequency_hz"],
                         "damping_percent_critical": 100 * pylon["damping_ratio"] + DAMPING_SHIFT_PERCENT})


def test_curves_of_one_mode_are_compared_by_label_and_say_so(modal_run, modal, tmp_path, capsys):
    curves = tmp_path / "other_code.csv"
    pylon_curves(modal_run).to_csv(curves, index=False)
    imported = tmp_path / "other.parquet"
    assert _main("import", curves, "--case", MEMBER, "--solver", "other", "--out", imported) == 0
    assert "named modes: pylon_pitch" in capsys.readouterr().out

    out = tmp_path / "out"
    assert _main("compare", MEMBER, "--solvers", "modal", "--imported", imported, "--out", out, "--no-cache",
                 "--workers", 1) == 0
    printed = capsys.readouterr().out
    assert "note: other gives 1 named modes (pylon_pitch), matched to modal's by label: pylon_pitch compared" \
        in printed
    differences = pd.read_csv(out / "differences.csv")
    assert set(differences["mode_label"]) == {"pylon_pitch"} and set(differences["solver"]) == {"other"}
    damping = differences[differences["quantity"] == "damping"]
    assert len(damping) == 13  # every one of the case's 13 speeds, converted back from ft/s onto the knot values
    # the shift, to CSV round-off (pandas writes 17 significant digits)
    assert damping["difference"].to_numpy() == pytest.approx(DAMPING_SHIFT_PERCENT, abs=1e-9)
    frequency = differences[differences["quantity"] == "frequency"]
    assert frequency["difference"].abs().max() < 1e-9
    flutter = differences[differences["quantity"] == "flutter_speed"].iloc[0]
    assert flutter["difference"] > 0  # more damping: the pylon mode goes unstable later
    html = (out / "report.html").read_text()
    assert "matched to modal&#x27;s by label" in html and "other" in html


def test_curves_between_the_baselines_speeds_meet_its_interpolated_values(modal_run, modal, tmp_path):
    curves = pylon_curves(modal_run)
    speeds_kt = curves["speed_ft_per_s"] / FT_PER_S_PER_KT
    # digitized points fall between the computed speeds: 5 kt past each, frequency and damping interpolated
    shifted = curves.iloc[:-1].copy()
    shifted["speed_ft_per_s"] = (speeds_kt.iloc[:-1] + 5.0) * FT_PER_S_PER_KT
    nxt = curves.iloc[1:].reset_index(drop=True)
    shifted = shifted.reset_index(drop=True)
    for column in ("frequency_hz", "damping_percent_critical"):
        shifted[column] = 0.5 * (shifted[column] + nxt[column])
    path = tmp_path / "digitized.csv"
    shifted.to_csv(path, index=False)
    assert _main("import", path, "--case", MEMBER, "--solver", "digitized", "--out", tmp_path / "d.parquet") == 0
    out = tmp_path / "out"
    assert _main("compare", MEMBER, "--solvers", "modal", "--imported", tmp_path / "d.parquet", "--out", out,
                 "--no-cache", "--workers", 1) == 0
    differences = pd.read_csv(out / "differences.csv")
    frequency = differences[differences["quantity"] == "frequency"]
    assert sorted(frequency["speed_kt"]) == pytest.approx([35.0 + 10 * k for k in range(12)])
    # midpoints of the baseline's own points: linear interpolation meets them exactly (round-off only)
    assert frequency["difference"].abs().max() < 1e-9
    damping = differences[differences["quantity"] == "damping"]
    assert damping["difference"].to_numpy() == pytest.approx(DAMPING_SHIFT_PERCENT, abs=1e-9)
    # none of the case's speeds is among the curves', and that is no dropped speed: nobody asked for them
    assert pd.read_csv(out / "dropped.csv").empty


def test_an_eigen_table_in_the_project_schema_is_tracked_like_a_solver(modal_run, modal, tmp_path):
    table = tmp_path / "copy.csv"
    modal_run.drop(columns=["solver", "mode_label", "matched"]).to_csv(table, index=False)
    assert _main("import", table, "--case", MEMBER, "--solver", "copy", "--out", tmp_path / "copy.parquet") == 0
    out = tmp_path / "out"
    assert _main("compare", MEMBER, "--solvers", "modal", "--imported", tmp_path / "copy.parquet", "--out", out,
                 "--no-cache", "--workers", 1, "--check=parity") == 0
    differences = pd.read_csv(out / "differences.csv")
    assert len(differences) > 0 and differences["difference"].abs().max() < 1e-9
    eigen = pd.read_csv(out / "eigen.csv", keep_default_na=False)
    labels = {s: set(g["mode_label"]) for s, g in eigen.groupby("solver")}
    assert labels["copy"] == labels["modal"]


def _one_error(capsys, *fragments) -> str:
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("error: "), err
    for fragment in fragments:
        assert fragment in err, (fragment, err)
    return err


@pytest.mark.parametrize("change, fragments", [
    (lambda t: t.drop(columns="damping_percent_critical"),
     ("no damping column", "expected one of damping_ratio, damping_percent_critical, damping_g")),
    (lambda t: t.rename(columns={"speed_ft_per_s": "speed_mph"}),
     ("column 'speed_mph' has the unit 'mph'", "speed_kt")),
    (lambda t: t.rename(columns={"frequency_hz": "frequency"}), ("column 'frequency' names no unit",)),
    (lambda t: t.assign(mode="wing_beam"), ("column 'mode' has 'wing_beam', not a mode label of", "pylon_pitch")),
    (lambda t: t.assign(damping_percent_critical=150.0), ("at or beyond critical damping; check the unit",)),
    (lambda t: t.assign(frequency_hz=[*t["frequency_hz"][:3], 0.0, *t["frequency_hz"][4:]]),
     ("column 'frequency_hz' data row 4 is not positive",)),
    (lambda t: pd.concat([t, t.iloc[[2]]]), ("mode 'pylon_pitch' is given twice at 50 kt (data row 14)",)),
    (lambda t: t.drop(columns="mode"), ("no column 'speed_kt' (an eigen table of",)),  # no mode: the eigen schema
])
def test_a_bad_table_is_one_line_naming_the_file_the_column_and_the_problem(modal_run, tmp_path, capsys, change,
                                                                          fragments):
    path = tmp_path / "bad.csv"
    change(pylon_curves(modal_run)).to_csv(path, index=False)
    assert _main("import", path, "--case", MEMBER, "--solver", "x", "--out", tmp_path / "x.parquet") == 2
    _one_error(capsys, str(path), *fragments)


def test_a_table_without_subcase_ids_for_a_swept_case_is_refused(modal_run, tmp_path, capsys):
    path = tmp_path / "curves.csv"
    pylon_curves(modal_run).to_csv(path, index=False)
    assert _main("import", path, "--case", "fig03_single_load_path", "--solver", "x", "--out", tmp_path / "x") == 2
    _one_error(capsys, "no column 'subcase_id'", "names 4 sub-cases")
