"""solver_modal's section aerodynamics: C81 tables (interpolant, breakpoint rule, Mach clamping, the linear
model as a table) and the pitching moment's place in the linearized equations."""

from __future__ import annotations

import numpy as np
import pytest
from modal_testing import subcase, variant

import solver_modal
from cases.c81 import CoefficientTable
from cases.catalog import resolve
from solver_modal import linearization as lz
from solver_modal.airfoil import interpolate
from solver_modal.geometry import build_model
from solver_modal.trim import TrimProblem, solve_trim

FIG4 = "fig04_dual_load_path[delta3_deg=-15]"


def kinked_table():
    """cl = 0.1 alpha_deg below 4 deg, 0.05 alpha_deg + 0.2 above (a kink at 4 deg); linear in Mach 0..0.6."""
    alpha = np.array([-20.0, 0.0, 4.0, 20.0])
    mach = np.array([0.0, 0.3, 0.6])
    cl = np.where(alpha <= 4.0, 0.1 * alpha, 0.05 * alpha + 0.2)
    values = cl[:, None] * (1.0 + np.array([0.0, 0.1, 0.3]))[None, :]
    return CoefficientTable(coefficient="lift", mach=mach, alpha_deg=alpha, values=values)


def test_interpolant_slopes_and_the_breakpoint_rule():
    table = kinked_table()
    value, d_alpha, d_mach, clamped = interpolate(table, np.array([2.0, 4.0, 4.0 + 1e-13, 10.0]),
                                                  np.array([0.15, 0.15, 0.15, 0.45]))
    factor_015, factor_045 = 1.05, 1.2
    np.testing.assert_allclose(value, [0.2 * factor_015, 0.4 * factor_015, 0.4 * factor_015, 0.7 * factor_045],
                               rtol=1e-12)
    # inside a cell: the cell's slope; on the 4-deg breakpoint (and within 1e-9 of the cell width of it, which
    # is where a trim tolerance leaves a point meant to sit on it): the mean of 0.1 and 0.05 per deg
    np.testing.assert_allclose(d_alpha, [0.1 * factor_015, 0.075 * factor_015, 0.075 * factor_015,
                                         0.05 * factor_045], rtol=1e-12)
    # Mach: the slope of the column interval, and the mean of both sides on the 0.3 Mach breakpoint
    _, _, d_mach_on, _ = interpolate(table, np.array([2.0]), np.array([0.3]))
    np.testing.assert_allclose(d_mach_on, [0.2 * 0.5 * (0.1 / 0.3 + 0.2 / 0.3)], rtol=1e-12)
    assert not clamped.any()


def test_mach_outside_the_table_is_clamped_with_zero_slope():
    value, _, d_mach, clamped = interpolate(kinked_table(), np.array([2.0, 2.0]), np.array([0.9, 0.6]))
    np.testing.assert_allclose(value, [0.2 * 1.3, 0.2 * 1.3], rtol=1e-12)
    assert list(clamped) == [True, False] and d_mach[0] == 0.0


def stiffness_check(sc, speed_kt=150.0):
    """Largest difference between the linearization's blade stiffness (one azimuth, rotating frame) and the
    central-difference Jacobian of the trim's nonlinear blade residual, relative to the largest entry."""
    sc = variant(sc, speeds_kt=[speed_kt])
    model = build_model(sc)
    if model.beam is not None:
        found = solver_modal._elastic_trim(model, sc, model.speeds_in_per_s[0], [], model.rotor.blade, None)
        model, trim = model.with_blade(found.blade), found.trim
    else:
        trim = solve_trim(model, model.speeds_in_per_s[0], 0, 24, 1e-12, 50)
    lin = lz.blade_linearization(model, trim)
    _, _, K = lz.instant_matrices(model, lin, np.array([0.0]))
    na, n = model.airframe.n_dof, model.rotor.blade.n_dof
    problem = TrimProblem(model, model.speeds_in_per_s[0], 0, 24)
    h = 1e-6
    columns = []
    for j in range(n):
        plus, minus = trim.unknowns.copy(), trim.unknowns.copy()
        plus[j] += h
        minus[j] -= h
        rp, rm = problem.evaluate(plus[None])[0], problem.evaluate(minus[None])[0]
        columns.append(-(rp[0, :n] - rm[0, :n]) * problem.blade_scale / (2 * h))
    return np.max(np.abs(np.array(columns).T - K[0, na + 2:, na + 2:])) / np.max(np.abs(K[0, na + 2:, na + 2:]))


@pytest.mark.parametrize("name,changes", [
    (FIG4, dict(moment_coefficient=-0.05)),
    ("fig07_elastic_rotor", dict(moment_coefficient=-0.05)),
    ("fig07_elastic_rotor", dict(section_model="c81", airfoils=resolve("fig10_xv15_airfoils")[0].model.aero.airfoils,
                                 unsteady_model="quasi_steady")),
])
def test_linearized_stiffness_is_the_jacobian_of_the_trim_residual(name, changes):
    """The linearization writes the aerodynamic force and pitching-moment derivatives analytically; the trim
    evaluates the same loads in full nonlinear form. Central differences (step 1e-6) of the latter carry
    ~1e-10 of the largest entry; a missing or wrong moment term shows at 1e-4 or more."""
    assert stiffness_check(variant(subcase(name), aero=changes)) < 1e-8


def roots(result):
    e = result.eigen.sort_values(["speed_kt", "root"])
    return e["real_per_s"].to_numpy() + 1j * e["imag_rad_per_s"].to_numpy()


def test_the_linear_model_as_a_c81_table_reproduces_linear_aerodynamics():
    speeds = [60.0, 180.0]
    (table_case,) = resolve("fig07_linear_c81")
    linear = solver_modal.analyze(variant(subcase("fig07_elastic_rotor"), speeds_kt=speeds))
    tabled = solver_modal.analyze(variant(table_case, speeds_kt=speeds))
    assert list(tabled.trim["mach_clamped_panels"]) == [0.0, 0.0]
    # the table holds cl = 5.7 alpha exactly (the whitespace layout keeps every digit) and is flat in Mach, so
    # only round-off separates the two paths; the required bound is 1e-6 relative
    np.testing.assert_allclose(tabled.trim["commanded_collective_deg"], linear.trim["commanded_collective_deg"],
                               rtol=1e-9)
    lam = roots(linear)
    np.testing.assert_allclose(roots(tabled), lam, rtol=0, atol=1e-6 * np.max(np.abs(lam)))


def test_tables_past_their_mach_range_are_counted_in_the_trim():
    (sc,) = resolve("fig10_xv15_airfoils")
    sc = variant(sc, speeds_kt=[200.0], aero=dict(unsteady_model="quasi_steady"),
                 operating=dict(speed_of_sound_ft_per_s=500.0))      # tip Mach about 0.9, the tables stop at 0.8
    res = solver_modal.analyze(sc)
    row = res.trim.iloc[0]
    assert row["status"] == "converged" and 0 < row["mach_clamped_panels"] <= 17


def test_a_large_speed_step_starts_the_trim_cold_and_stays_on_the_windmill_branch():
    """With airfoil tables a zero-torque trim also exists on a stalled branch (measured at 180 kt: -31.6 deg
    collective, -1081 lb); continuing from 30 kt straight to 180 kt used to land there. Beyond CONTINUATION_KT the
    trim starts cold, so the answer at 180 kt cannot depend on which speed came before."""
    sc = subcase("fig10_xv15_airfoils")
    alone = solver_modal.analyze(variant(sc, speeds_kt=[180.0])).trim.iloc[0]
    after = solver_modal.analyze(variant(sc, speeds_kt=[30.0, 180.0])).trim.iloc[1]
    for column in ("commanded_collective_deg", "thrust_lb", "coning_deg"):
        assert after[column] == pytest.approx(alone[column], rel=1e-8, abs=1e-8), column
    assert abs(alone["thrust_lb"]) < 20.0          # the lightly loaded windmill, not the stalled branch
