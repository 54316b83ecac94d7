"""Two readings of the paper as model options in solver_modal (assumptions A-LINK and A-OMEGA): the pitch horn
held at its zero-collective orientation (rotor.pitch_link.horn_orientation) and the rotor speed constant relative
to inertial space (operating.rotor_speed_reference). Where the readings coincide the results are identical; where
they differ, closed forms."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd
import pytest
from modal_testing import subcase, variant
from shaft_roll import roll_frequencies, roll_root, roll_spring_airframe

import solver_modal
from solver_modal.beam import build_beam_blade
from solver_modal.geometry import build_airframe
from solver_modal.kinematics import jacobian_and_hessian
from solver_modal.rigid_blade import build_rigid_blade

FIG3 = "fig03_single_load_path[delta3_deg=-15]"
FIG7 = "fig07_elastic_rotor"
COUPLING_DEG = 1e-6
"""The coupling is a ratio of second derivatives, central differences of complex-step gradients (~1e-10
relative): 1e-6 deg is far below the 2.5 deg the horn's turn with 30 deg of collective makes."""
EXACT = 1e-7
"""The rigid-body inertias are exact quadratures, the second derivatives central differences of complex-step
gradients (~1e-10): a closed form missed by a modeling error shows at 1e-3 or more."""


def numbers(frame: pd.DataFrame) -> pd.DataFrame:
    """The numeric columns of a result table (its ids and hashes name the model, which differs)."""
    return frame.select_dtypes("number")


def with_link(sc, orientation: str):
    return variant(sc, rotor=dict(pitch_link=dataclasses.replace(sc.model.rotor.pitch_link,
                                                                 horn_orientation=orientation)))


def effective_delta3_deg(sc, collective_rad: float) -> float:
    """The pitch-flap coupling of the link at the unloaded blade: the link stretch's gradient in flap over that in
    feathering, from the Hessian of its energy (k g g^T where the link is unstrained; pitch bearing removed).
    Flap up is a gimbal tilt about the blade's -y axis."""
    blade = dataclasses.replace(build_rigid_blade(sc), feather_spring=0.0)

    def energy(x):
        tilt = np.stack([0 * x[..., 1], -x[..., 1]], -1)
        return blade.spring_energy(x[..., :1], tilt, collective_rad)

    value, _, hessian = jacobian_and_hessian(energy, np.array([collective_rad, 0.0]))
    assert value == pytest.approx(0.0, abs=1e-20)             # unstrained at the commanded collective
    return math.degrees(math.atan(hessian[0, 1] / hessian[0, 0]))


@pytest.mark.parametrize("delta3", [-15.0, -45.0])
def test_the_held_horn_keeps_the_zero_collective_coupling_at_any_collective(delta3):
    sc = variant(subcase(FIG3), rotor=dict(pitch_link=dataclasses.replace(subcase(FIG3).model.rotor.pitch_link,
                                                                           delta3_deg=delta3)))
    turning, held = with_link(sc, "turns_with_collective"), with_link(sc, "zero_collective")
    for case in (turning, held):
        assert effective_delta3_deg(case, 0.0) == pytest.approx(delta3, abs=COUPLING_DEG)
    for collective_deg in (10.0, 30.0):
        assert effective_delta3_deg(held, math.radians(collective_deg)) == pytest.approx(delta3, abs=COUPLING_DEG)
    # the turning horn: docs/design.md's "delta3 about -17.5 deg at 30 deg collective" for the baseline
    if delta3 == -15.0:
        assert effective_delta3_deg(turning, math.radians(30.0)) == pytest.approx(-17.5, abs=0.05)


def test_the_two_horn_readings_have_one_energy_at_zero_collective():
    """Rigid blades of both load paths and the elastic beam: the same link energy at any state, bit for bit,
    at zero collective; at 20 deg (0.35 rad) they differ."""
    rng = np.random.default_rng(3)
    for name in (FIG3, "fig04_dual_load_path[delta3_deg=-15]"):
        sc = subcase(name)
        turning, held = build_rigid_blade(with_link(sc, "turns_with_collective")), \
            build_rigid_blade(with_link(sc, "zero_collective"))
        q, tilt = 0.05 * rng.standard_normal((6, turning.n_dof)), 0.02 * rng.standard_normal((6, 2))
        np.testing.assert_array_equal(turning.spring_energy(q, tilt, 0.0), held.spring_energy(q, tilt, 0.0))
        assert np.all(turning.spring_energy(q, tilt, 0.35) != held.spring_energy(q, tilt, 0.35))
    sc = subcase(FIG7)
    turning, held = build_beam_blade(with_link(sc, "turns_with_collective")), \
        build_beam_blade(with_link(sc, "zero_collective"))
    y = np.concatenate([[1.0, 0.0], 1e-3 * rng.standard_normal(turning.n_coordinates - 2)])
    tilt = np.array([0.01, -0.02])
    assert turning.spring_energy(y, tilt, 0.0) == held.spring_energy(y, tilt, 0.0)
    y_pitched = y.copy()
    y_pitched[1] = 0.35
    assert turning.spring_energy(y_pitched, tilt, 0.35) != held.spring_energy(y_pitched, tilt, 0.35)


def test_the_two_horn_readings_give_one_vacuum_result_at_zero_collective():
    sc = variant(subcase(FIG3), speeds_kt=[0.0], aero=dict(loads="none"))
    turning, held = (solver_modal.analyze(with_link(sc, o)) for o in ("turns_with_collective", "zero_collective"))
    pd.testing.assert_frame_equal(numbers(turning.eigen), numbers(held.eigen), check_exact=True)


def with_speed_reference(sc, reference: str):
    return variant(sc, operating=dict(rotor_speed_reference=reference))


def test_the_rigid_pylon_does_not_roll_the_shaft_so_both_rotor_speed_readings_agree():
    sc = variant(subcase(FIG3), speeds_kt=[60.0, 140.0])
    shaft, inertial = (with_speed_reference(sc, r) for r in ("shaft", "inertial"))
    np.testing.assert_array_equal(build_airframe(shaft).rotation, build_airframe(inertial).rotation)
    pd.testing.assert_frame_equal(numbers(solver_modal.analyze(shaft).eigen),
                                  numbers(solver_modal.analyze(inertial).eigen), check_exact=True)


def rotor_on_a_roll_spring(reference: str):
    """Fig. 3's rotor, untwisted, at zero collective in vacuum, on one airframe mode that only rolls the shaft
    about its own axis (tests/helpers/shaft_roll.py)."""
    airframe = roll_spring_airframe()
    sc = variant(subcase(FIG3), speeds_kt=[0.0], aero=dict(loads="none"),
                 rotor=dict(twist_at_75_percent_deg=0.0, twist_rate_deg_per_radius=0.0),
                 operating=dict(rotor_speed_reference=reference))
    return dataclasses.replace(sc, model=dataclasses.replace(sc.model, airframe=airframe))


def test_a_roll_of_the_shaft_spins_the_rotor_only_when_the_speed_follows_the_shaft():
    """The closed form of tests/helpers/shaft_roll.py: omega^2 = K / (1 + J) with the spin following the shaft,
    K held in inertial space."""
    follows, held = roll_frequencies(subcase(FIG3).model.rotor)
    shaft = roll_root(solver_modal.analyze(rotor_on_a_roll_spring("shaft")))
    inertial = roll_root(solver_modal.analyze(rotor_on_a_roll_spring("inertial")))
    assert shaft.imag == pytest.approx(follows, rel=EXACT) and inertial.imag == pytest.approx(held, rel=EXACT)
    assert abs(shaft.real) < EXACT * shaft.imag and abs(inertial.real) < EXACT * inertial.imag


def test_the_inertial_rotor_speed_is_the_shaft_reading_on_modes_without_their_hub_roll():
    """docs/design.md "Rotor speed": the airframe's own mass and stiffness are the modes' either way, so on the
    Table 3 modes the reading is, bit for bit, the baseline with each mode's hub rotation about X removed."""
    sc = variant(subcase("fig06_rigid_rotor_wing[rotor_mass_accounting=remove_lumped_mass]"),
                 speeds_kt=[100.0, 160.0])
    modal = sc.model.airframe.modal
    assert any(m.theta_x_rad != 0.0 for m in modal.modes)
    no_roll = tuple(dataclasses.replace(m, theta_x_rad=0.0) for m in modal.modes)
    rolled_out = variant(sc, airframe=dict(modal=dataclasses.replace(modal, modes=no_roll)))
    inertial = with_speed_reference(sc, "inertial")
    pd.testing.assert_frame_equal(numbers(solver_modal.analyze(inertial).eigen),
                                  numbers(solver_modal.analyze(rolled_out).eigen), check_exact=True)
    assert not np.allclose(numbers(solver_modal.analyze(sc).eigen), numbers(solver_modal.analyze(inertial).eigen),
                           rtol=1e-6, atol=0.0)
