"""The paper-trend table: verdicts on sign and size computed from synthetic flutter and eigen tables with known
trends, solvers that did not run, and the trends file itself."""

import math

import pandas as pd
import pytest

from cases.catalog import paper_cases
from compare.tolerances import FAIL, PASS
from compare.trends import (
    BEYOND_RANGE,
    NO_VALUE,
    NOT_RUN,
    NOT_STATED,
    TRENDS_FILE,
    Trend,
    TrendError,
    load_trends,
    trend_table,
)

BASE, PLUS, MINUS = "figT[p=1.0]", "figT[p=1.2]", "figT[p=0.8]"


def _flutter(rows):
    """rows: (subcase, solver, status, speed) of the followed mode wing_beam."""
    return pd.DataFrame([{"subcase_id": s, "solver": solver, "mode_label": "wing_beam", "followed": True,
                          "status": status, "flutter_speed_kt": speed} for s, solver, status, speed in rows])


def _eigen(rows):
    """rows: (subcase, solver, mode, speed, frequency Hz, damping ratio)."""
    return pd.DataFrame([{"subcase_id": s, "solver": solver, "mode_label": m, "speed_kt": v, "frequency_hz": f,
                          "damping_ratio": d} for s, solver, m, v, f, d in rows])


def _runs(subcases, fem_status="ok"):
    rows = [{"subcase_id": s, "solver": "modal", "status": "ok", "reason": ""} for s in subcases]
    rows += [{"subcase_id": s, "solver": "fem", "status": fem_status,
              "reason": "" if fem_status == "ok" else "C81 airfoil tables are not supported"} for s in subcases]
    return pd.DataFrame(rows)


def _trend(**kw):
    base = dict(id="t", figure="Fig. T", baseline=BASE, members=(PLUS,), quantity="flutter_speed", quote="q",
                location="here")
    return Trend(**{**base, **kw})


def _row(trend, flutter, eigen=None, runs=None):
    table = trend_table([trend], flutter, eigen if eigen is not None else _eigen([]),
                        runs if runs is not None else _runs([BASE, PLUS, MINUS]))
    assert len(table) == 1
    return table.iloc[0]


def test_a_stated_rise_in_flutter_speed_passes_on_sign_and_size_and_a_fall_fails_both():
    trend = _trend(paper_baseline=174, paper_member=183)   # +9 kt; band max(4.5, 5) = 5 kt
    flutter = _flutter([(BASE, "modal", "crossing", 170.0), (PLUS, "modal", "crossing", 181.0),   # +11: in band
                        (BASE, "fem", "crossing", 170.0), (PLUS, "fem", "crossing", 160.0)])      # -10: wrong way
    row = _row(trend, flutter)
    assert row["modal_change"] == pytest.approx(11.0) and row["modal_sign"] == PASS and row["modal_size"] == PASS
    assert row["fem_change"] == pytest.approx(-10.0) and row["fem_sign"] == FAIL and row["fem_size"] == FAIL
    assert row["paper"] == "174 → 183 kt (+9)" and row["modal_member"] == "181.0 kt"
    too_big = _row(trend, _flutter([(BASE, "modal", "crossing", 170.0), (PLUS, "modal", "crossing", 185.0)]))
    assert too_big["modal_sign"] == PASS and too_big["modal_size"] == FAIL     # +15 is more than 9 +/- 5


def test_a_solver_that_skipped_a_subcase_says_so_and_is_no_pass():
    trend = _trend(paper_baseline=174, paper_member=183)
    flutter = _flutter([(BASE, "modal", "crossing", 170.0), (PLUS, "modal", "crossing", 181.0)])
    row = _row(trend, flutter, runs=_runs([BASE, PLUS], fem_status="skipped"))
    assert row["fem_sign"] == NOT_RUN and row["fem_size"] == NOT_RUN
    assert row["fem_note"] == "baseline: skipped" and math.isnan(row["fem_change"])
    asked_for_modal_only = _runs([BASE, PLUS])
    asked_for_modal_only = asked_for_modal_only[asked_for_modal_only["solver"] == "modal"]
    row = _row(trend, flutter, runs=asked_for_modal_only)
    assert row["fem_sign"] == NOT_RUN and "not run" in row["fem_note"]


def test_categorical_members_order_with_the_speeds():
    unstable = _trend(paper_baseline=176, paper_member_status="unstable_throughout", members=(MINUS,))
    flutter = _flutter([(BASE, "modal", "crossing", 176.0), (MINUS, "modal", "unstable_throughout", math.nan),
                        (BASE, "fem", "crossing", 176.0), (MINUS, "fem", "crossing", 120.0)])
    row = _row(unstable, flutter)
    assert row["modal_sign"] == PASS and row["modal_size"] == PASS and row["modal_member"] == "unstable throughout"
    assert row["fem_sign"] == PASS and row["fem_size"] == FAIL   # lower, but not unstable throughout
    stable = _trend(paper_baseline=176, paper_member_status="stable_throughout")
    flutter = _flutter([(BASE, "modal", "crossing", 176.0), (PLUS, "modal", "stable_throughout", math.nan),
                        (BASE, "fem", "stable_throughout", math.nan), (PLUS, "fem", "stable_throughout", math.nan)])
    row = _row(stable, flutter)
    assert row["modal_sign"] == PASS and row["modal_size"] == PASS
    assert row["fem_sign"] == FAIL and row["fem_size"] == PASS    # no direction when both lie beyond the range


def _range(subcase, solver, speeds=(30.0, 200.0)):
    return [(subcase, solver, "wing_beam", v, 3.0, 0.01) for v in speeds]


def test_a_number_against_a_result_beyond_the_range_fails_on_size_only_when_the_band_cannot_reach():
    # paper 176 -> 120 kt (band -56 +/- 28); ours unstable from 30 kt on: change below 30 - 176 = -146: fail
    trend = _trend(paper_baseline=176, paper_member=120, members=(MINUS,))
    flutter = _flutter([(BASE, "modal", "crossing", 176.0), (MINUS, "modal", "unstable_throughout", math.nan)])
    row = _row(trend, flutter, _eigen(_range(MINUS, "modal")))
    assert row["modal_sign"] == PASS and row["modal_size"] == FAIL
    # paper 176 -> 68 kt (band -108 +/- 54 reaches -162): below -146 may be in it: undecided
    row = _row(_trend(paper_baseline=176, paper_member=68, members=(MINUS,)), flutter, _eigen(_range(MINUS, "modal")))
    assert row["modal_size"] == BEYOND_RANGE
    # paper 176 -> 183 (band +7 +/- 5 = 2..12); ours stable to 200 kt from 188.5: change >= 11.5: undecided
    rise = _trend(paper_baseline=176, paper_member=183)
    flutter = _flutter([(BASE, "modal", "crossing", 188.5), (PLUS, "modal", "stable_throughout", math.nan),
                        (BASE, "fem", "crossing", 180.0), (PLUS, "fem", "stable_throughout", math.nan)])
    eigen = _eigen(_range(PLUS, "modal") + _range(PLUS, "fem"))
    row = _row(rise, flutter, eigen)
    assert row["modal_sign"] == PASS and row["modal_size"] == BEYOND_RANGE
    assert row["fem_size"] == FAIL          # from 180 kt, stable to 200 kt is at least +20: past 12


def test_damping_and_frequency_readings_from_the_eigen_table():
    damping = _trend(quantity="damping", speed_kt=150, paper_sign="+")
    eigen = _eigen([(BASE, "modal", "wing_beam", 150.0, 3.4, 0.010), (PLUS, "modal", "wing_beam", 150.0, 3.4, 0.025),
                    (BASE, "fem", "wing_beam", 150.0, 3.4, 0.010), (PLUS, "fem", "wing_beam", 140.0, 3.4, 0.030)])
    flutter = _flutter([(BASE, "modal", "crossing", 176.0), (BASE, "fem", "crossing", 176.0)])
    row = _row(damping, flutter, eigen)
    assert row["modal_change"] == pytest.approx(1.5) and row["modal_sign"] == PASS and row["modal_size"] == NOT_STATED
    assert row["fem_sign"] == NO_VALUE and "no wing_beam root at 150 kt" in row["fem_note"]
    lag = _trend(quantity="frequency", speed_kt=30, mode="lag_regressive", paper_sign="-")
    eigen = _eigen([(BASE, "modal", "lag_regressive", 30.0, 5.0, 0.02),
                    (PLUS, "modal", "lag_regressive", 30.0, 5.5, 0.02)])
    row = _row(lag, flutter, eigen)
    assert row["modal_change"] == pytest.approx(0.5) and row["modal_sign"] == FAIL and row["mode"] == "lag_regressive"


def test_peak_damping_at_least_and_no_change_statements():
    peak = _trend(quantity="peak_damping", paper_sign="+", paper_member_at_least=4.0)
    eigen = _eigen([(BASE, "modal", "wing_beam", v, 3.4, d) for v, d in ((100.0, 0.02), (150.0, 0.03))]
                   + [(PLUS, "modal", "wing_beam", v, 3.4, d) for v, d in ((100.0, 0.03), (150.0, 0.045))])
    row = _row(peak, _flutter([(BASE, "modal", "crossing", 176.0)]), eigen)
    assert row["modal_change"] == pytest.approx(1.5) and row["modal_sign"] == PASS and row["modal_size"] == PASS
    same = _trend(paper_sign="0")                                   # 'very small influence': within 5 kt
    row = _row(same, _flutter([(BASE, "modal", "crossing", 176.0), (PLUS, "modal", "crossing", 179.0),
                               (BASE, "fem", "crossing", 176.0), (PLUS, "fem", "crossing", 190.0)]))
    assert row["modal_sign"] == NOT_STATED and row["modal_size"] == PASS and row["fem_size"] == FAIL


def test_a_size_over_several_members_takes_the_largest_change_and_ignores_its_sign():
    trend = _trend(quantity="frequency", speed_kt=30, relative=True, paper_change=11, sign_stated=False,
                   members=(MINUS, PLUS))
    eigen = _eigen([(BASE, "modal", "wing_beam", 30.0, 6.0, 0.02), (PLUS, "modal", "wing_beam", 30.0, 6.5, 0.02),
                    (MINUS, "modal", "wing_beam", 30.0, 5.34, 0.02)])
    row = _row(trend, _flutter([(BASE, "modal", "crossing", 100.0)]), eigen)
    assert row["modal_change"] == pytest.approx(-11.0) and row["modal_note"] == "p=0.8"
    assert row["modal_sign"] == NOT_STATED and row["modal_size"] == PASS
    assert row["unit"] == "%" and row["paper"] == "±11 %"


def test_trends_outside_the_run_are_left_out():
    trend = _trend(paper_baseline=174, paper_member=183)
    table = trend_table([trend], _flutter([]), _eigen([]), _runs(["other[x=1]"]))
    assert table.empty


def test_the_paper_trends_file_names_real_subcases_and_every_row_states_something():
    known = {s.id for case in paper_cases() for s in case.subcases}
    trends = load_trends(TRENDS_FILE, known_subcases=known)
    assert len(trends) >= 40
    figures = {t.figure for t in trends}
    assert {"Fig. 3", "Fig. 5", *(f"Fig. {n}" for n in range(11, 20))} <= figures
    assert all(t.quote and t.location for t in trends)
    undersling = next(t for t in trends if t.id == "fig11_undersling_2")
    assert (undersling.paper_baseline, undersling.paper_member, undersling.sign) == (174, 183, "+")


@pytest.mark.parametrize("text, message", [
    ('id="a"\nfigure="F"\nbaseline="b"\nmember="m"\nquantity="flutter_speed"\nquote="q"\nlocation="l"\npaper_sign="+"\ncolour=1',
     "unknown field"),
    ('id="a"\nfigure="F"\nbaseline="b"\nmember="m"\nquantity="damping"\nquote="q"\nlocation="l"\npaper_sign="+"',
     "needs speed_kt"),
    ('id="a"\nfigure="F"\nbaseline="b"\nmember="m"\nquantity="flutter_speed"\nquote="q"\nlocation="l"',
     "neither a sign nor a size"),
    ('id="a"\nfigure="F"\nbaseline="b"\nmember="m"\nquantity="flutter_speed"\nquote="q"\nlocation="l"\npaper_change=3\nband=1',
     "band_reason"),
])
def test_a_malformed_trend_is_refused_by_name(tmp_path, text, message):
    path = tmp_path / "trends.toml"
    path.write_text("[[trend]]\n" + text + "\n")
    with pytest.raises(TrendError, match=message):
        load_trends(path)
