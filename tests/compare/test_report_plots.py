"""The report's new figures and tables on synthetic sub-cases: the Fig. 8 and Fig. 14 plots and the mode shapes
have the series they should (checked on the figures' lines, and the PNG written), and the summary reads at
1,400 px with skipped runs collapsed."""

import base64
import math
import re

import numpy as np
import pandas as pd
import pytest

from cases import resolve
from compare.analysis import analyze_subcase
from compare.mode_shapes import rotor_modes, shape_speeds, span_shape
from compare.plots import mode_shape_figure, rotor_wing_frequency_figure, to_png, wing_and_lag_figure, wing_and_lag_plot
from compare.report import summary_section, trend_section

FIG07 = "fig07_elastic_rotor"
FIG13 = "fig13_yoke_chord_stiffness"
SPEEDS = [30.0, 80.0, 130.0, 180.0]


def _elastic_modes(mode_factory, subcase, lag_scale=1.0):
    """Wing beam going unstable near 150 kt, a regressive lag whirl (lag_1c, lag_1s a quarter period apart,
    mid-span 0.45 of the tip), a collective flap mode bending more at the tip, and a wing chord mode."""
    rev = subcase.model.operating.rotor_speed_rpm / 60.0
    return [
        mode_factory(lambda v: 3.4 - 0.002 * v, lambda v: 0.03 - 0.0002 * v,
                     lambda v: {"wing_beam": 1.0, "lag_1c": 0.1, "lag_1s": 0.1j}),
        mode_factory(lambda v, s=lag_scale: s * 0.3 * rev - 0.004 * v, lambda v: 0.05,
                     lambda v: {"lag_1c": 1.0, "lag_1s": 1.0j, "lag_mid_1c": 0.45, "lag_mid_1s": 0.45j,
                                "wing_beam": 0.05}),
        mode_factory(lambda v: 1.3 * rev, lambda v: 0.15,
                     lambda v: {"flap_0": 1.0, "flap_mid_0": 0.3, "twist_0": -0.02}),
        mode_factory(lambda v: 6.8, lambda v: 0.03, lambda v: {"wing_chord": 1.0, "lag_1c": 0.05}),
    ]


def _with_real_root(eigen):
    """A non-oscillating root at every speed (0 Hz, real -5/s) carrying lag_0 and wing_beam, as the solvers give."""
    extra = eigen.drop_duplicates("speed_kt").copy()
    shapes = [c for c in eigen.columns if c.startswith("shape_")]
    extra[shapes] = 0.0
    extra[["shape_lag_0_re", "shape_wing_beam_re"]] = [30.0, 0.9]   # weighted, lag_0 leads: lag_collective
    extra[["frequency_hz", "damping_ratio", "real_per_s", "imag_rad_per_s", "root"]] = [0.0, 1.0, -5.0, 0.0, 99]
    return pd.concat([eigen, extra], ignore_index=True)


def _analysis(subcase_id, mode_factory, make_eigen, **kw):
    subcase = resolve(subcase_id)[0]
    modes = _elastic_modes(mode_factory, subcase, **kw)
    eigen = {s: _with_real_root(make_eigen(subcase, modes, SPEEDS, solver=s)) for s in ("modal", "fem")}
    return analyze_subcase(subcase, eigen)


def _png_bytes(uri: str) -> bytes:
    assert uri.startswith("data:image/png;base64,")
    return base64.b64decode(uri.split(",", 1)[1])


def test_fig8_plot_has_every_mode_in_both_solvers(mode_factory, make_eigen):
    analysis = _analysis(FIG07, mode_factory, make_eigen)
    labels = {m.label for m in analysis.modes}
    assert {"wing_beam", "lag_regressive", "flap_collective", "wing_chord"} <= labels
    figure = rotor_wing_frequency_figure(analysis)
    lines = {l.get_label(): l for l in figure.axes[0].get_lines() if not l.get_label().startswith("_")}
    for label in ("wing_beam", "lag_regressive", "flap_collective", "wing_chord"):
        for solver, style in (("modal", "-"), ("fem", "--")):
            line = lines[f"{label} {solver}"]
            assert line.get_linestyle() == style and list(line.get_xdata()) == SPEEDS
    assert lines["wing_beam modal"].get_linewidth() > lines["lag_regressive modal"].get_linewidth()  # wing thick
    real = [m.label for m in analysis.modes if m.character.mean_frequency_hz == 0.0]
    assert real and not any(name.startswith(tuple(real)) for name in lines)                     # no real roots
    assert _png_bytes(to_png(figure))[:8] == b"\x89PNG\r\n\x1a\n"


def test_fig14_plot_has_wing_beam_and_regressive_lag_of_each_member(mode_factory, make_eigen):
    members = [_analysis(f"{FIG13}[chord_stiffness_lb_in2_scale={s}]", mode_factory, make_eigen, lag_scale=k)
               for s, k in (("0.4", 0.15), ("1.0", 1.0))]
    figure = wing_and_lag_figure(members)
    ax_f, ax_d = figure.axes[:2]
    names = {l.get_label() for l in ax_f.get_lines()}
    for member in ("chord_stiffness_lb_in2_scale=0.4", "chord_stiffness_lb_in2_scale=1.0"):
        for mode in ("wing_beam", "lag_regressive"):
            assert {f"{member} {mode} modal", f"{member} {mode} fem"} <= names
    damping = {l.get_label(): l for l in ax_d.get_lines()}
    wing = damping["chord_stiffness_lb_in2_scale=1.0 wing_beam modal"].get_ydata()
    assert np.allclose(wing, [100 * (0.03 - 0.0002 * v) for v in SPEEDS], atol=1e-6)   # % critical
    assert len(_png_bytes(wing_and_lag_plot(members))) > 10_000


def test_mode_shapes_show_the_span_wise_motion_of_each_rotor_mode(mode_factory, make_eigen):
    analysis = _analysis(FIG07, mode_factory, make_eigen)
    modes = rotor_modes(analysis, followed="wing_beam")
    assert [m.label for m in modes] == ["wing_beam", "lag_regressive", "flap_collective"]  # by frequency
    # airframe modes other than the followed one (wing_chord) are left out
    lag = analysis.mode("lag_regressive")
    shape = span_shape(analysis, lag, "modal", 80.0)
    assert shape.speed_kt == 80.0 and list(shape.stations["lag"]) == [0.0, 0.5, 1.0]
    assert shape.values["lag"] == pytest.approx([0.0, 0.45, 1.0], abs=1e-6)   # tip largest, mid 0.45 of it
    assert np.abs(shape.values["flap"]).max() < 1e-9
    flap = span_shape(analysis, analysis.mode("flap_collective"), "fem", 30.0)
    assert flap.values["flap"] == pytest.approx([0.0, 0.3, 1.0], abs=1e-6)
    assert flap.values["feathering"][1] < 0                       # tip twist nose down in this mode
    assert shape_speeds(analysis, "wing_beam") == [30.0, 130.0]    # lowest, and nearest the crossing at 150 kt
    figure = mode_shape_figure(analysis, modes, [30.0, 130.0])
    row = figure.axes[4]                                           # lag_regressive (row 2), lag panel
    names = {l.get_label() for l in row.get_lines()}
    assert {"lag_regressive lag modal 30", "lag_regressive lag fem 30", "lag_regressive lag modal 130"} <= names
    assert len(figure.axes) == 3 * len(modes)
    assert _png_bytes(to_png(figure))[:4] == b"\x89PNG"


def test_rigid_blades_have_no_span_wise_shape(mode_factory, make_eigen, pylon_subcase):
    rev = pylon_subcase.model.operating.rotor_speed_rpm / 60.0
    modes = [mode_factory(lambda v: 0.3 * rev, lambda v: 0.05, lambda v: {"lag_1c": 1.0, "lag_1s": 1.0j})]
    analysis = analyze_subcase(pylon_subcase, {"modal": make_eigen(pylon_subcase, modes, SPEEDS)})
    assert span_shape(analysis, analysis.modes[0], "modal", 30.0) is None


def _summary(rows):
    base = {"followed_mode": "wing_beam", "modal_status": "crossing", "modal_flutter_speed_kt": 176.0,
            "fem_status": "no_data", "fem_flutter_speed_kt": math.nan, "flutter_difference_kt": math.nan,
            "flutter_verdict": "not_compared", "parity_verdict": "not_compared", "modal_lowest_mode": "wing_beam",
            "modal_lowest_status": "crossing", "modal_lowest_kt": 176.0, "fem_lowest_mode": "",
            "fem_lowest_status": "no_data", "fem_lowest_kt": math.nan, "paper_value": "176 kt",
            "paper_verdict_modal": "pass", "paper_verdict_fem": "not_compared"}
    return pd.DataFrame([{**base, **r} for r in rows])


LONG = ("solver_fem cannot analyze case '{}': aero.unsteady_model = 'thin_airfoil' (unsteady aerodynamics); "
        "aero.section_model = 'c81' (C81 airfoil tables) is not supported yet")


def test_summary_collapses_skips_and_keeps_cells_short():
    rows = [{"subcase_id": f"fig15_yoke_flap_and_pitch_link[flap_stiffness_lb_in2_scale={s}]",
             "case_id": "fig15_yoke_flap_and_pitch_link", "sweep_parameter": "flap_stiffness_lb_in2_scale",
             "sweep_value": s, "modal_run": "ok",
             "fem_run": "skipped: " + LONG.format(f"fig15_yoke_flap_and_pitch_link[flap_stiffness_lb_in2_scale={s}]")}
            for s in ("0.8", "1.0", "1.2")]
    rows.append({"subcase_id": "fig99_nothing", "case_id": "fig99_nothing", "sweep_parameter": None,
                 "sweep_value": None, "modal_run": "skipped: waiting_for_airfoil_data: a.c81",
                 "fem_run": "skipped: waiting_for_airfoil_data: a.c81"})
    page = summary_section(_summary(rows))
    table, rest = page.split("</table>", 1)
    cells = re.findall(r"<td[^>]*>(.*?)</td>", table)
    assert "skipped [1]" in cells and "cannot analyze" not in table
    assert max(len(c) for c in cells if "colspan" not in c and "<a " not in c) <= 40
    assert "flap_stiffness_lb_in2_scale=0.8" in cells                # the member, not the whole id
    heads = re.findall(r"<th>(.*?)</th>", table)
    assert len(heads) == 10 and "paper: modal / FE" in heads     # verdicts paired: ten columns of <= 11em
    assert "pass / —" in cells and "<td class='pass'>pass / —</td>" in table
    assert "fig99_nothing" not in table                              # ran in no solver: out of the table...
    assert "1 sub-cases ran in no solver" in rest and "fig99_nothing" in rest   # ...into one line and a detail
    assert "<details>" in rest
    # one reason for the three members (each names its own sub-case): one note, the id read as 'this sub-case'
    assert "[2]" not in table and rest.count("solver_fem cannot analyze case this sub-case: aero.unsteady") == 1


def test_trend_section_colours_verdicts_and_quotes_the_paper():
    trends = pd.DataFrame([{
        "id": "t", "figure": "Fig. 11", "quantity": "flutter_speed", "mode": "wing_beam", "speed_kt": math.nan,
        "baseline": "fig11_undersling[undersling_in=0.0]", "member": "fig11_undersling[undersling_in=-0.96]",
        "paper": "174 → 183 kt (+9)", "size_rule": "change within ±5 kt of +9", "modal_baseline": "184.0 kt",
        "modal_member": "196.3 kt", "modal_change": 12.3, "modal_sign": "pass", "modal_size": "pass",
        "modal_note": "", "fem_baseline": "skipped", "fem_member": "skipped", "fem_change": math.nan,
        "fem_sign": "not_run", "fem_size": "not_run", "fem_note": "baseline: skipped", "unit": "kt",
        "quote": "Whirl flutter speed is increased from 174 to 183 kt", "location": "text on Fig. 11"}])
    page = trend_section(trends)
    assert "undersling_in=0.0 → undersling_in=-0.96" in page
    assert "<td class='pass'>pass</td>" in page and "<td class='skipped'>not run</td>" in page
    assert "184.0 kt → 196.3 kt (+12.3 kt)" in page and "increased from 174 to 183 kt" in page
    assert "modal sign 1 of 1" in page and "FE sign 0 of 0" in page
    across = trends.assign(baseline="fig03_single_load_path[delta3_deg=-15]",
                           member="fig04_dual_load_path[delta3_deg=-15]")
    assert "fig03_single_load_path[delta3_deg=-15] → fig04_dual_load_path[delta3_deg=-15]" in trend_section(across)


def test_compare_end_to_end_writes_the_trend_table_from_the_fake_solvers(tmp_path, fake_modules, monkeypatch):
    # the fake solvers flutter at 120 - 2.3 (-15 - delta3) kt (FE 0.5 kt later): delta3 -15 -> -45 is -69 kt
    from compare import cli
    from compare.runner import SOLVER_MODULES

    for solver, module in fake_modules.items():
        monkeypatch.setitem(SOLVER_MODULES, solver, module)
    out = tmp_path / "out"
    assert cli.main(["compare", "fig03_single_load_path", "--out", str(out), "--workers", "1",
                     "--cache-dir", str(tmp_path / "cache")]) == 0
    trends = pd.read_csv(out / "trends.csv").set_index("id")
    row = trends.loc["fig03_delta3"]
    assert row["modal_change"] == pytest.approx(-69.0, abs=1e-6) and row["fem_change"] == pytest.approx(-69.0, abs=1e-6)
    assert (row["modal_sign"], row["modal_size"], row["fem_sign"], row["fem_size"]) == ("pass",) * 4
    dual = trends.loc["fig04_dual_load_path"]          # its member (Fig. 4) was not in this run
    assert dual["modal_sign"] == "not_run" and dual["modal_size"] == "not_run" and "not run" in dual["modal_note"]
    assert "fig11_undersling_2" not in trends.index    # no sub-case of it in the run
    page = (out / "report.html").read_text()
    assert "The paper's stated effects" in page and "120.0 kt → 51.0 kt (-69.0 kt)" in page


def test_case_sections_drawn_in_worker_processes_are_those_drawn_inline(tmp_path, fake_modules, monkeypatch):
    # the report draws its case sections in forked workers (compare.report._case_sections): the same page
    from compare import cli
    from compare.report import write_report
    from compare.runner import SOLVER_MODULES
    from compare.store import read_run
    from compare.study import compare_run
    from compare.tolerances import Tolerances

    for solver, module in fake_modules.items():
        monkeypatch.setitem(SOLVER_MODULES, solver, module)
    run_dir = tmp_path / "run"
    assert cli.main(["compare", "fig03_single_load_path", "fig04_dual_load_path", "--out", str(run_dir),
                     "--workers", "1", "--no-cache"]) == 0
    comparison = compare_run(read_run(run_dir), Tolerances())
    pages = [re.sub(r"made \S+ \S+ UTC", "", write_report(comparison, tmp_path / f"w{n}", workers=n).read_text())
             for n in (1, 2)]
    assert pages[0].count("<h2 id='fig0") == 2 and pages[0] == pages[1]
