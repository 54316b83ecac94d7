"""solver_modal with the section inertias off on the rigid blades (assumption A-INERTIA, off_on_rigid_blades): the
feathering is massless and is condensed (eigen.condensed); the vacuum set-ups meet the point-mass closed forms of
tests/helpers/massless_feathering.py, and the inertias' own contribution moves them off."""

from __future__ import annotations

import math

import numpy as np
import pytest
from massless_feathering import gimbal_frequencies_hz, pylon_root, without_section_inertias
from modal_testing import subcase, variant
from tolerance import assert_near_equal

import solver_modal
from solver_modal.eigen import eigen

FIG3 = "fig03_single_load_path[delta3_deg={}]"

EXACT = 1e-7
"""As in test_modal_ladder: the rigid-body inertias are exact quadratures and the only approximate derivatives are
central differences of complex-step gradients (~1e-10 relative); a modelling slip would show at 1e-4 or more."""

INERTIA_SHIFT = 1e-4
"""The least relative shift the section inertias (Table 4) make in these set-ups, so the tests can fail: measured
1.5e-3 and 2.1e-4 on the gimbal modes and 3.9e-4 on the pylon root at delta3 = -15 deg (more at -45)."""


def vacuum(delta3: str, rotor: dict, inertias: bool, **sections):
    changes = rotor if inertias else without_section_inertias(rotor)
    return variant(subcase(FIG3.format(delta3)), speeds_kt=[0.0], rotor=dict(structural_damping_ratio=0.0, **changes),
                   aero=dict(loads="none"), **sections)


def roots(result) -> np.ndarray:
    e = result.eigen
    return (e["real_per_s"] + 1j * e["imag_rad_per_s"]).to_numpy()


@pytest.mark.parametrize("delta3", ["-15", "-45"])
def test_gimbal_modes_on_a_held_shaft_sit_at_the_point_mass_closed_form(delta3):
    """nu^2 = 1 + (K_G + K_link) / (I_G Omega^2): the feathering follows the tilt statically through the link."""
    spring = dict(gimbal_spring_in_lb_per_rad=36000.0)          # nu about 1.3
    sc = vacuum(delta3, spring, inertias=False, airframe=dict(model="fixed"))
    expected = gimbal_frequencies_hz(sc)
    result = solver_modal.analyze(sc)
    assert len(result.eigen) == 2                                 # the feathering takes no root of its own
    got = np.sort(result.eigen["frequency_hz"].to_numpy())
    assert_near_equal(got, expected, EXACT, "exact quadratures and complex-step derivatives (EXACT)")
    assert_near_equal(result.eigen["damping_ratio"].to_numpy(), np.zeros(2), 1e-9,
                      "undamped: zero to round-off", absolute=True)
    with_inertias = solver_modal.analyze(vacuum(delta3, spring, inertias=True, airframe=dict(model="fixed"))).eigen
    shifted = np.sort(with_inertias["frequency_hz"].to_numpy())[:2]
    assert np.all(np.abs(shifted / expected - 1) > INERTIA_SHIFT)


@pytest.mark.parametrize("delta3", ["-15", "-45"])
def test_rigid_pylon_vacuum_root_is_the_point_mass_value(delta3):
    """Free gimbal on the rigid pylon: the 3-dof model (pylon, disk tilt, gimbal spring K_link) of the helper."""
    free = dict(gimbal_spring_in_lb_per_rad=0.0)
    sc = vacuum(delta3, free, inertias=False)
    expected = pylon_root(sc)
    assert expected.imag / (2 * math.pi) == pytest.approx(6.37, abs=0.01)    # docs/design.md ladder: 6.37 Hz
    got = roots(solver_modal.analyze(sc))
    assert_near_equal(got[np.argmin(np.abs(got - expected))], expected, EXACT,
                      "exact quadratures and complex-step derivatives (EXACT)")
    with_inertias = roots(solver_modal.analyze(vacuum(delta3, free, inertias=True)))
    assert np.abs(with_inertias - expected).min() > INERTIA_SHIFT * abs(expected)


def test_a_massless_coordinate_is_condensed_statically():
    """Mass m on spring k1 in series with spring k2 through a massless node x_0: omega^2 = k1 k2 / ((k1 + k2) m),
    the node at k1 / (k1 + k2) of the mass's motion; two roots, not four."""
    m, k1, k2 = 2.0, 300.0, 600.0
    M = np.diag([m, 0.0])
    K = np.array([[k1, -k1], [-k1, k1 + k2]])
    lam, vec = eigen(M, np.zeros((2, 2)), K)
    assert_near_equal(np.sort(lam.imag), math.sqrt(k1 * k2 / ((k1 + k2) * m)) * np.array([-1.0, 1.0]), 1e-14,
                      "a 1-dof eigenproblem: round-off")
    assert_near_equal(vec[1] / vec[0], np.full(2, k1 / (k1 + k2)), 1e-14, "the static condensation: round-off")


def test_a_massless_coordinate_whose_rate_enters_is_refused():
    """A damper on the massless node makes its equation first-order: not condensed, an error (a stability status)."""
    M = np.diag([2.0, 0.0])
    K = np.array([[300.0, -300.0], [-300.0, 900.0]])
    C = np.diag([0.0, 1.0])
    with pytest.raises(ArithmeticError, match="massless"):
        eigen(M, C, K)


def test_the_alternative_runs_with_air_loads_and_drops_only_the_feathering_roots():
    """Fig. 3 at 100 kt: the three feathering roots (110-135 Hz with the inertias) leave the table; the rest stay."""
    sc = variant(subcase(FIG3.format("-15")), speeds_kt=[100.0])
    baseline = solver_modal.analyze(sc)
    off = solver_modal.analyze(variant(sc, rotor=without_section_inertias()))
    assert (off.trim["status"] == "converged").all() and (off.trim["stability_status"] == "computed").all()
    assert len(baseline.eigen) - len(off.eigen) == 3
    assert baseline.eigen["frequency_hz"].iloc[3:].min() > 100.0
