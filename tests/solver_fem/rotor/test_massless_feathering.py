"""solver_fem with the section inertias off on the rigid blades (assumption A-INERTIA, off_on_rigid_blades): the
cuff/blade bodies have no inertia about the pitch axis, the assembled mass is singular (to round-off) there, and the
structural damping condenses that direction (damping.modal_damping) while the eigen-analysis drops its infinite roots
(stability.descriptor_roots). The vacuum set-ups meet the point-mass closed forms of
tests/helpers/massless_feathering.py; the inertias' own contribution moves them off."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from massless_feathering import gimbal_frequencies_hz, pylon_root, without_section_inertias
from rotor_testing import variant
from tolerance import assert_near_equal

import solver_fem
from solver_fem.damping import modal_damping
from solver_fem.stability import descriptor_roots

FIG3 = "fig03_single_load_path[delta3_deg=-15]"

LINEARIZATION = 1e-7
"""As in test_ladder: the constant-coefficient system is exact here, and only the central-difference linearization
(~1e-9 relative; measured 1.6e-9 on the gimbal modes, 2.8e-9 on the pylon root) separates the numbers."""

INERTIA_SHIFT = 1e-4
"""The least relative shift the section inertias (Table 4) make in these set-ups, so the tests can fail: measured
1.5e-3 and 2.1e-4 on the gimbal modes, 3.9e-4 on the pylon root."""


def vacuum(rotor: dict, inertias: bool, airframe: str | None = None):
    sc = variant(FIG3, speeds=[0.0], rotor=dict(structural_damping_ratio=0.0,
                                                **(rotor if inertias else without_section_inertias(rotor))))
    m = sc.model
    model = dataclasses.replace(m, aero=dataclasses.replace(m.aero, loads="none"))
    if airframe:
        model = dataclasses.replace(model, airframe=dataclasses.replace(model.airframe, model=airframe))
    return dataclasses.replace(sc, model=model)


def roots(result) -> np.ndarray:
    e = result.eigen
    return (e["real_per_s"] + 1j * e["imag_rad_per_s"]).to_numpy()


def test_gimbal_modes_on_a_held_shaft_sit_at_the_point_mass_closed_form():
    """nu^2 = 1 + (K_G + K_link) / (I_G Omega^2): the feathering follows the tilt statically through the link."""
    spring = dict(gimbal_spring_in_lb_per_rad=36000.0)          # nu about 1.3
    sc = vacuum(spring, inertias=False, airframe="fixed")
    expected = gimbal_frequencies_hz(sc)
    result = solver_fem.analyze(sc)
    assert len(result.eigen) == 2                                 # no root of the massless feathering
    assert_near_equal(np.sort(result.eigen["frequency_hz"].to_numpy()), expected, LINEARIZATION,
                      "central-difference linearization (~1e-9)")
    shifted = np.sort(solver_fem.analyze(vacuum(spring, inertias=True, airframe="fixed")).eigen["frequency_hz"])[:2]
    assert np.all(np.abs(shifted / expected - 1) > INERTIA_SHIFT)


def test_rigid_pylon_vacuum_root_is_the_point_mass_value():
    """Free gimbal on the rigid pylon: the 3-dof model (pylon, disk tilt, gimbal spring K_link) of the helper."""
    free = dict(gimbal_spring_in_lb_per_rad=0.0)
    sc = vacuum(free, inertias=False)
    expected = pylon_root(sc)
    got = roots(solver_fem.analyze(sc))
    assert_near_equal(got[np.argmin(np.abs(got - expected))], expected, LINEARIZATION,
                      "central-difference linearization (~1e-9)")
    with_inertias = roots(solver_fem.analyze(vacuum(free, inertias=True)))
    assert np.abs(with_inertias - expected).min() > INERTIA_SHIFT * abs(expected)


def series_springs(turn: float):
    """Mass m on spring k1 in series with k2 through a massless node, in coordinates turned by `turn` (rad) so the
    massless direction is no coordinate: omega^2 = k1 k2 / ((k1 + k2) m)."""
    m, k1, k2 = 2.0, 300.0, 600.0
    c, s = math.cos(turn), math.sin(turn)
    rotation = np.array([[c, -s], [s, c]])
    mass = rotation @ np.diag([m, 0.0]) @ rotation.T
    stiffness = rotation @ np.array([[k1, -k1], [-k1, k1 + k2]]) @ rotation.T
    return mass, stiffness, math.sqrt(k1 * k2 / ((k1 + k2) * m)), m


def test_descriptor_roots_drop_the_infinite_ones():
    mass, stiffness, omega, _ = series_springs(0.4)
    u, sigma, vt = np.linalg.svd(mass)
    sigma[sigma < 1e-12 * sigma[0]] = 0.0
    values, _ = descriptor_roots((u, sigma, vt.T), np.zeros((2, 2)), stiffness)
    assert_near_equal(np.sort(values.imag), omega * np.array([-1.0, 1.0]), 1e-13, "a 1-dof eigenproblem: round-off")


def test_modal_damping_condenses_the_massless_direction():
    """C = M phi 2 zeta omega phi^T M on the one condensed mode: 2 zeta omega m on the mass, nothing on the node."""
    mass, stiffness, omega, m = series_springs(0.4)
    damping, frequencies = modal_damping(mass, stiffness, 0.01)
    assert_near_equal(frequencies, np.array([omega]), 1e-13, "a 1-dof eigenproblem: round-off")
    c, s = math.cos(0.4), math.sin(0.4)
    expected = 2 * 0.01 * omega * m * np.outer([c, s], [c, s])
    assert_near_equal(damping, expected, 1e-13, "a 1-dof eigenproblem: round-off")


def test_the_alternative_trims_with_air_loads_and_drops_only_the_feathering_roots():
    """Fig. 3 at 100 kt: the march converges with the massless feathering (its equation an algebraic one the
    implicit step solves), and only the three feathering roots (110-135 Hz with the inertias) leave the table."""
    sc = variant(FIG3, speeds=[100.0])
    baseline = solver_fem.analyze(sc)
    off = solver_fem.analyze(variant(FIG3, speeds=[100.0], rotor=without_section_inertias()))
    assert (off.trim["status"] == "converged").all()
    assert len(baseline.eigen) - len(off.eigen) == 3
    assert baseline.eigen["frequency_hz"].iloc[3:].min() > 100.0


def test_floquet_with_massless_feathering_is_a_failed_status_not_numbers():
    """The monodromy matrix needs the explicit first-order form, which a massless direction does not have."""
    sc = variant(FIG3, speeds=[100.0], rotor=without_section_inertias(), fem=dict(floquet=True))
    result = solver_fem.analyze(sc)
    assert result.trim["status"].str.contains("massless").all()
    assert result.eigen.empty
