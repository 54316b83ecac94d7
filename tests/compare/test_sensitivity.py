"""`whirlpair sensitivity` and `reproduce --sensitivity` end to end with solver_modal on Fig. 3 at delta3 = -15 deg
(13 airspeeds, under a second per run): the table's rows, the baseline's zero change, the rotation-reversal
invariance, the inflow's small effect, the tornado, the assumption ranges and bad input."""

from __future__ import annotations

import math

import pandas as pd
import pytest

from cases.assumptions import alternatives, load_assumptions
from cases.catalog import PAPER_DIR
from compare import cli, command_support
from compare.runner import SOLVER_MODULES

SUBCASE = "fig03_single_load_path[delta3_deg=-15]"
RAN = {("baseline", "baseline"), ("A-ROT", "reversed"), ("A-INFLOW", "none"), ("A-PANELS", "cosine"),
       ("A-TWIST", "per_aero_span"), ("A-LINK", "delta3_frozen"), ("A-INERTIA", "off_on_rigid_blades"),
       ("A-SPRINGS", "unstrained_at_trim")}
"""The alternatives that apply to the rigid pylon (no modal airframe, rigid blades), with the baseline."""
ALTERNATIVES = len(RAN) - 1


def _main(*argv):
    return cli.main([str(a) for a in argv])


@pytest.fixture(scope="module")
def cache_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("sensitivity-cache")


@pytest.fixture(scope="module")
def table(tmp_path_factory, cache_dir):
    out = tmp_path_factory.mktemp("sensitivity") / "out"
    status = _main("sensitivity", SUBCASE, "--solvers", "modal", "--out", out, "--workers", 1,
                   "--cache-dir", cache_dir)
    assert status == 0
    assert (out / "tornado_fig03_single_load_path.png").stat().st_size > 0
    return pd.read_csv(out / "sensitivity.csv", keep_default_na=False, na_values=[""])


def test_a_row_for_every_applicable_alternative_and_a_skip_with_reason_for_the_rest(table):
    ran = table[table["status"] != "skipped"]
    assert set(zip(ran["assumption"], ran["alternative"], strict=True)) == RAN
    assert (ran["subcase_id"] == SUBCASE).all() and (ran["solver"] == "modal").all()
    assert (ran["status"] == "crossing").all()
    skipped = table[table["status"] == "skipped"]
    every = {(a.assumption, a.name) for a in alternatives(load_assumptions())}
    assert set(zip(skipped["assumption"], skipped["alternative"], strict=True)) == every - RAN
    assert skipped["reason"].str.len().gt(0).all()
    unavailable = [(a.assumption, a.name) for a in alternatives(load_assumptions()) if not a.available]
    reasons = skipped.set_index(["assumption", "alternative"])["reason"]
    assert all(reasons[label].startswith("not yet available") for label in unavailable)


def _change(table, assumption):
    return table[table["assumption"] == assumption]["change_kt"].iloc[0]


def test_the_baseline_change_is_exactly_zero(table):
    assert _change(table, "baseline") == 0.0
    base = table[table["assumption"] == "baseline"]["flutter_speed_kt"].iloc[0]
    assert (table[table["status"] != "skipped"]["baseline_flutter_speed_kt"] == base).all()


def test_reversing_the_rotation_leaves_the_flutter_speed(table):
    # in axial flow the reversed rotor is the mirror image of the rotor (docs/design.md, A-ROT): the eigenvalues
    # agree to round-off, so the interpolated crossing does too; 1e-6 kt is round-off amplified by the slope of
    # the damping curve (about 1e-3 per kt), far below any printed digit
    assert abs(_change(table, "A-ROT")) < 1e-6


def test_inflow_none_moves_the_flutter_speed_by_a_small_amount(table):
    # measured: -0.091 kt (117.03 -> 116.94 kt). At the zero-torque windmill trim the thrust, and so the uniform
    # momentum inflow, is small: the paper calls uniform and no inflow "essentially identical". Bounds: below
    # 0.5 kt (the paper's precision, read off plotted curves) and above 0.01 kt (the field reaches the solver)
    change = _change(table, "A-INFLOW")
    assert 0.01 < abs(change) < 0.5, change


def _fig03_only(monkeypatch):
    monkeypatch.setattr(command_support, "paper_case_paths", lambda: [PAPER_DIR / "fig03_single_load_path.toml"])


def test_reproduce_shows_the_ranges_already_cached(table, tmp_path, cache_dir, monkeypatch):
    # reproduce limited to Fig. 3, on the cache the sensitivity command filled for delta3 = -15 deg only
    _fig03_only(monkeypatch)
    out = tmp_path / "cached"
    assert _main("reproduce", "--solvers", "modal", "--out", out, "--workers", 1, "--cache-dir", cache_dir) == 0
    ranges = pd.read_csv(out / "assumption_ranges.csv", keep_default_na=False, na_values=[""]).set_index(
        "subcase_id")
    minus15 = ranges.loc[SUBCASE]
    assert minus15["modal_alternatives"] == ALTERNATIVES and minus15["modal_no_speed"] == 0  # all cached
    speeds = table[table["status"] != "skipped"]["flutter_speed_kt"]
    assert minus15["modal_range_low_kt"] == speeds.min() and minus15["modal_range_high_kt"] == speeds.max()
    assert minus15["modal_paper_inside"] == ("yes" if speeds.min() <= 120.0 <= speeds.max() else "no")
    minus45 = ranges.loc["fig03_single_load_path[delta3_deg=-45]"]
    assert minus45["modal_alternatives"] == 0 and minus45["modal_no_speed"] == ALTERNATIVES  # not cached: not run
    html = (out / "report.html").read_text()
    assert "Assumption ranges" in html and f"{ALTERNATIVES} of {2 * ALTERNATIVES} runs are cached" in html


def test_the_report_says_when_no_range_is_cached():
    from compare.sensitivity_report import range_section

    text = range_section(pd.DataFrame(), ["modal"], computed=False, found=0, needed=8)
    assert "0 of 8 runs are cached" in text and "No assumption range is available" in text


@pytest.mark.slow
def test_reproduce_sensitivity_computes_every_range(tmp_path, cache_dir, monkeypatch):
    # the opt-in run: every sub-case with a paper value gets its alternatives (about 10 s more)
    _fig03_only(monkeypatch)
    out = tmp_path / "computed"
    assert _main("reproduce", "--sensitivity", "--solvers", "modal", "--out", out, "--workers", 1,
                 "--cache-dir", cache_dir) == 0
    ranges = pd.read_csv(out / "assumption_ranges.csv").set_index("subcase_id")
    assert len(ranges) == 2  # the paper's -15 and -45 deg values
    for sub, row in ranges.iterrows():
        assert row["modal_alternatives"] == ALTERNATIVES, sub
        assert row["modal_range_low_kt"] <= row["modal_flutter_speed_kt"] <= row["modal_range_high_kt"]
        inside = row["modal_range_low_kt"] <= row["paper_speed_kt"] <= row["modal_range_high_kt"]
        assert row["modal_paper_inside"] == ("yes" if inside else "no")
    assert math.isclose(ranges.loc[SUBCASE, "paper_speed_kt"], 120.0)


@pytest.fixture
def fakes(monkeypatch, fake_modules):
    for solver, module in fake_modules.items():
        monkeypatch.setitem(SOLVER_MODULES, solver, module)


def test_bad_input_is_a_usage_error_before_any_computing(tmp_path, fakes, capsys):
    out = tmp_path / "out"
    assert _main("sensitivity", "fig99_nothing", "--out", out, "--workers", 1, "--no-cache") == 2
    assert "no case 'fig99_nothing'" in capsys.readouterr().err
    assert _main("sensitivity", SUBCASE, "--solvers", "nosuch", "--out", out, "--workers", 1, "--no-cache") == 2
    assert "no solver named 'nosuch'" in capsys.readouterr().err
    (tmp_path / "file").write_text("x")
    assert _main("sensitivity", SUBCASE, "--out", tmp_path / "file", "--workers", 1, "--no-cache") == 2
    assert "is a file" in capsys.readouterr().err
    assert not out.exists()
    with pytest.raises(SystemExit) as caught:  # no case named: argparse's one-line usage error
        _main("sensitivity", "--out", out)
    assert caught.value.code == 2


def test_the_fake_solvers_run_through_the_same_machinery(tmp_path, fakes):
    # the fakes ignore the model, so every alternative's change is exactly zero and nothing is skipped wrongly
    out = tmp_path / "out"
    assert _main("sensitivity", SUBCASE, "--out", out, "--workers", 1, "--no-cache") == 0
    table = pd.read_csv(out / "sensitivity.csv", keep_default_na=False, na_values=[""])
    ran = table[table["status"] != "skipped"]
    assert set(ran["solver"]) == {"modal", "fem"} and len(ran) == 2 * len(RAN)
    assert (ran["change_kt"] == 0.0).all()


def test_a_sweep_holding_the_alternative_gives_its_row_from_the_member(tmp_path, fakes):
    # Fig. 6 sweeps the rotor-mass accounting (A-MASS) over both readings: the counted-twice row is the add_on_top
    # member, measured from the remove_lumped_mass member, with no extra run
    out = tmp_path / "out"
    base = "fig06_rigid_rotor_wing[rotor_mass_accounting=remove_lumped_mass]"
    assert _main("sensitivity", base, "--solvers", "modal", "--out", out, "--workers", 1, "--no-cache") == 0
    table = pd.read_csv(out / "sensitivity.csv", keep_default_na=False, na_values=[""])
    mass = table[table["assumption"] == "A-MASS"]
    assert len(mass) == 1 and mass["subcase_id"].iloc[0] == base and mass["status"].iloc[0] != "skipped"


@pytest.mark.slow
def test_both_solvers_implement_every_alternative_alike(tmp_path):
    # parity under each alternative as under the baseline readings: on Fig. 3 (-15 deg) the baseline solvers agree
    # to 0.004 kt (README "Status"); 0.05 kt leaves ten times that, still 40 times inside the 2 kt parity tolerance,
    # so an alternative implemented differently in one solver (a panel layout, an inflow switch) shows. About
    # 2 min: solver_fem takes about 20 s per run here.
    out = tmp_path / "out"
    assert _main("sensitivity", SUBCASE, "--out", out, "--workers", 2, "--cache-dir", tmp_path / "cache") == 0
    table = pd.read_csv(out / "sensitivity.csv", keep_default_na=False, na_values=[""])
    ran = table[table["status"] != "skipped"].pivot_table(index=["assumption", "alternative"], columns="solver",
                                                          values=["flutter_speed_kt", "change_kt"])
    assert len(ran) == len(RAN)
    gap = (ran[("flutter_speed_kt", "fem")] - ran[("flutter_speed_kt", "modal")]).abs()
    assert (gap < 0.05).all(), gap
    assert ((ran[("change_kt", "fem")] - ran[("change_kt", "modal")]).abs() < 0.05).all()


def test_an_alternative_over_the_window_about_the_baseline_crossing_has_the_whole_sweeps_flutter_speed():
    # the alternatives run over up to 8 airspeeds about the baseline's crossing (compare.sensitivity.windowed):
    # the crossing is interpolated between the same two airspeeds as over the whole sweep; the window's first
    # trim starts afresh instead of from the airspeed below, so the trims agree to their Newton tolerance (1e-10)
    # and the flutter speeds to 3.2e-8 kt (measured; 1e-6 kt allowed)
    from cases import resolve
    from compare.cache import ResultCache
    from compare.runner import plan, run
    from compare.sensitivity import sensitivity_table, subcases_to_run
    from compare.sensitivity_command import case_variants, sensitivity_outcomes

    _, found = case_variants(resolve(SUBCASE), load_assumptions())
    final, outcomes = sensitivity_outcomes(found, ["modal"], ResultCache(None), compute=True, workers=1)
    runs = {r.id: r for _, r in (p for v in final if v.alternative for p in v.pairs)}
    assert runs and all(len(r.model.operating.speeds_kt) <= 8 for r in runs.values())
    whole = run(plan(subcases_to_run(found), ["modal"]), workers=1)
    tables = [sensitivity_table(variants_, ["modal"], {(o.subcase_id, o.solver): o for o in outs})
              for variants_, outs in ((final, outcomes), (found, whole))]
    speeds = [t.set_index(["assumption", "alternative"])["flutter_speed_kt"].dropna() for t in tables]
    assert len(speeds[0]) == len(RAN) and (speeds[0] - speeds[1]).abs().max() < 1e-6


def test_a_window_that_does_not_hold_the_crossing_falls_back_to_the_whole_sweep():
    from cases import resolve
    from compare.runner import with_speeds
    from compare.sensitivity import crossing_window, needs_whole_sweep

    whole = resolve(SUBCASE)[0]
    speeds = tuple(whole.model.operating.speeds_kt)
    window = crossing_window(speeds, 117.0)
    assert len(window) == 8 and window[3] <= 117.0 <= window[4]
    cut = with_speeds(whole, window)
    assert not needs_whole_sweep(cut, "crossing", 117.0, whole)
    assert needs_whole_sweep(cut, "crossing", window[0] + 1.0, whole)       # in the first interval
    assert needs_whole_sweep(cut, "stable_throughout", math.nan, whole)
    assert needs_whole_sweep(cut, "unstable_at_start", math.nan, whole)
    assert not needs_whole_sweep(whole, "stable_throughout", math.nan, whole)
