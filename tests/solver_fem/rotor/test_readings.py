"""Two readings of the paper as model options in solver_fem (assumptions A-LINK and A-OMEGA): the pitch horn held
at its zero-collective orientation (rotor.pitch_link.horn_orientation) and the rotor speed constant relative to
inertial space (operating.rotor_speed_reference). Where the readings coincide the results are identical; where
they differ, closed forms."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd
import pytest
from rotor_testing import variant
from shaft_roll import roll_frequencies, roll_root, roll_spring_airframe

import solver_fem
from solver_fem.fe.rotations import exp_map
from solver_fem.fe_rotor import build_fe_rotor
from solver_fem.pitch_link import PitchLinkGeometry
from solver_fem.rotor_layout import E_X

FIG3 = "fig03_single_load_path[delta3_deg=-15]"
FIG7 = "fig07_elastic_rotor"
DIFFERENCE_STEP = 1e-6
"""Central differences of the link length in rad: truncation ~1e-12, rounding ~1e-10 of the gradient."""
COUPLING_DEG = 1e-6
"""Far below the 2.5 deg the horn's turn with 30 deg of collective makes, far above the differences' error."""
EXACT = 1e-7
"""Rigid bodies of exact quadratures on a numerically linearized model (relative step 1e-6, error ~1e-10): a
closed form missed by a modeling error shows at 1e-3 or more."""


def with_link(sc, orientation: str):
    pitch_link = dataclasses.replace(sc.model.rotor.pitch_link, horn_orientation=orientation)
    return dataclasses.replace(sc, model=dataclasses.replace(
        sc.model, rotor=dataclasses.replace(sc.model.rotor, pitch_link=pitch_link)))


def assert_same_roots(a: pd.DataFrame, b: pd.DataFrame) -> None:
    """Two eigen tables of one model computed twice: their roots agree to solver_fem's run-to-run noise. Two runs
    of the same analysis in one process differ now and then by up to 1.8e-7 of a root (tests/compare/
    test_runner.py; rounding that varies between runs, amplified by the eigenproblem), so 1e-6 relative, not bit
    for bit; the shapes' normalization can flip a sign under that rounding, so only the roots are compared."""
    roots = ["frequency_hz", "damping_ratio", "real_per_s", "imag_rad_per_s"]
    pd.testing.assert_frame_equal(a[roots], b[roots], check_exact=False, rtol=1e-6, atol=1e-9)


def numbers(frame: pd.DataFrame) -> pd.DataFrame:
    """The numeric columns of a result table (its ids and hashes name the model, which differs)."""
    return frame.select_dtypes("number")


def link_length(rotor, collective_rad: float, pitch_rad: float = 0.0, flap_rad: float = 0.0) -> float:
    """Blade 0's pitch-link length with the swashplate at the commanded collective and the blade at it, then turned
    nose up by pitch_rad about its pitch axis and flapped up (toward -X, upstream) by flap_rad about the hub
    center."""
    rotor.set_collective(collective_rad)
    state = rotor.pitched_state(collective_rad)
    horn, swash = rotor.nodes.horns[0], rotor.nodes.swashplate
    links = rotor.control.links
    span = rotor.spans[0]
    turn = exp_map(pitch_rad * -rotor.rotation * span)
    center = rotor.model.reference_positions[rotor.nodes.hub]
    point = state.positions[horn] + turn @ state.rotations[horn] @ links.offset_a[0]
    point = center + exp_map(flap_rad * np.cross(E_X, span)) @ (point - center)
    end = state.positions[swash] + state.rotations[swash] @ links.offset_b[0]
    return float(np.linalg.norm(point - end))


def effective_delta3_deg(rotor, collective_rad: float) -> float:
    """atan of the link length's gradient in flap over that in pitch: the pitch-flap coupling, in the sign
    convention of PitchLinkGeometry.effective_delta3_deg."""
    h = DIFFERENCE_STEP
    d_pitch = (link_length(rotor, collective_rad, pitch_rad=h) - link_length(rotor, collective_rad, pitch_rad=-h))
    d_flap = (link_length(rotor, collective_rad, flap_rad=h) - link_length(rotor, collective_rad, flap_rad=-h))
    return math.degrees(math.atan(d_flap / d_pitch))


@pytest.mark.parametrize("delta3", [-15.0, -45.0])
def test_the_held_horn_keeps_the_zero_collective_coupling_at_any_collective(delta3):
    sc = variant(FIG3, rotor=dict(pitch_link=dataclasses.replace(variant(FIG3).model.rotor.pitch_link,
                                                                  delta3_deg=delta3)))
    turning = build_fe_rotor(with_link(sc, "turns_with_collective"), airframe="held")
    held = build_fe_rotor(with_link(sc, "zero_collective"), airframe="held")
    geometry = PitchLinkGeometry.from_case(sc.model.rotor.pitch_link)
    for collective_deg in (0.0, 10.0, 30.0):
        theta = math.radians(collective_deg)
        length = sc.model.rotor.pitch_link.swashplate_below_hub_in
        for rotor in (turning, held):     # unstrained at the commanded collective
            assert link_length(rotor, theta) == pytest.approx(length, rel=1e-14)
        assert effective_delta3_deg(held, theta) == pytest.approx(delta3, abs=COUPLING_DEG)
        # the turning horn: the geometry's own coupling (-17.47 deg at 30 deg for delta3 = -15, docs/design.md)
        assert effective_delta3_deg(turning, theta) == pytest.approx(geometry.effective_delta3_deg(theta),
                                                                     abs=COUPLING_DEG)
    assert abs(effective_delta3_deg(turning, math.radians(30.0)) - delta3) > 1.0


def test_the_held_horn_mirrors_with_the_rotation():
    """docs/design.md: in axial flow the reversed rotor is the mirror image, eigenvalues unchanged; the held
    horn's built-in rotation turns nose up about -s times the span, so a sign slip there would show (140 kt:
    32 deg of collective)."""
    sc = with_link(variant(FIG3, speeds=[140.0]), "zero_collective")
    eigen = [solver_fem.analyze(variant_rotation(sc, s)).eigen for s in (1, -1)]
    roots = [np.sort_complex(e["real_per_s"].to_numpy() + 1j * e["imag_rad_per_s"].to_numpy()) for e in eigen]
    np.testing.assert_allclose(roots[1], roots[0], rtol=EXACT, atol=0.0)


def variant_rotation(sc, rotation: int):
    return dataclasses.replace(sc, model=dataclasses.replace(
        sc.model, rotor=dataclasses.replace(sc.model.rotor, rotation=rotation)))


def test_the_two_horn_readings_give_one_vacuum_result_at_zero_collective():
    """Rigid (single load path) and elastic (dual) rotors: the same results (assert_same_roots); at 20 deg they
    differ."""
    for name in (FIG3, FIG7):
        sc = variant(name, operating=dict(collective_deg=0.0), speeds=[0.0])
        sc = dataclasses.replace(sc, model=dataclasses.replace(sc.model, aero=dataclasses.replace(sc.model.aero,
                                                                                                  loads="none")))
        turning, held = (solver_fem.analyze(with_link(sc, o)) for o in ("turns_with_collective", "zero_collective"))
        assert_same_roots(turning.eigen, held.eigen)
    sc = variant(FIG3, operating=dict(collective_deg=20.0), speeds=[0.0])
    sc = dataclasses.replace(sc, model=dataclasses.replace(sc.model, aero=dataclasses.replace(sc.model.aero,
                                                                                              loads="none")))
    turning, held = (solver_fem.analyze(with_link(sc, o)) for o in ("turns_with_collective", "zero_collective"))
    assert not np.allclose(numbers(turning.eigen), numbers(held.eigen), rtol=1e-6, atol=0.0)


def test_the_rigid_pylon_does_not_roll_the_shaft_so_both_rotor_speed_readings_agree():
    shaft, inertial = (variant(FIG3, operating=dict(rotor_speed_reference=r), speeds=[60.0, 140.0])
                       for r in ("shaft", "inertial"))
    assert_same_roots(solver_fem.analyze(shaft).eigen, solver_fem.analyze(inertial).eigen)


def rotor_on_a_roll_spring(reference: str):
    """Fig. 3's rotor, untwisted, at zero collective in vacuum, on one airframe mode that only rolls the shaft
    about its own axis (tests/helpers/shaft_roll.py)."""
    airframe = roll_spring_airframe()
    sc = variant(FIG3, speeds=[0.0], rotor=dict(twist_at_75_percent_deg=0.0, twist_rate_deg_per_radius=0.0),
                 operating=dict(rotor_speed_reference=reference, collective_deg=0.0))
    m = sc.model
    return dataclasses.replace(sc, model=dataclasses.replace(m, airframe=airframe,
                                                             aero=dataclasses.replace(m.aero, loads="none")))


def test_a_roll_of_the_shaft_spins_the_rotor_only_when_the_speed_follows_the_shaft():
    """The closed form of tests/helpers/shaft_roll.py: omega^2 = K / (1 + J) with the spin following the shaft,
    K held in inertial space."""
    follows, held = roll_frequencies(variant(FIG3).model.rotor)
    shaft = roll_root(solver_fem.analyze(rotor_on_a_roll_spring("shaft")))
    inertial = roll_root(solver_fem.analyze(rotor_on_a_roll_spring("inertial")))
    assert shaft.imag == pytest.approx(follows, rel=EXACT) and inertial.imag == pytest.approx(held, rel=EXACT)
    assert abs(shaft.real) < EXACT * shaft.imag and abs(inertial.real) < EXACT * inertial.imag


def test_the_inertial_rotor_speed_is_the_shaft_reading_on_modes_without_their_hub_roll():
    """docs/design.md "Rotor speed": the airframe's own mass and stiffness are the modes' either way, so on the
    Table 3 modes the reading is the baseline with each mode's hub rotation about X removed. The two go through
    the shaft node by different paths (its roll held, or the modes without it), so they agree to rounding, not
    bit for bit: 1.2e-11 1/s measured at 100 kt (0 at 160 kt), on roots up to 2.3e4 1/s (assert_same_roots)."""
    sc = variant("fig06_rigid_rotor_wing[rotor_mass_accounting=remove_lumped_mass]", speeds=[100.0, 160.0])
    modal = sc.model.airframe.modal
    assert any(m.theta_x_rad != 0.0 for m in modal.modes)
    no_roll = tuple(dataclasses.replace(m, theta_x_rad=0.0) for m in modal.modes)
    airframe = dataclasses.replace(sc.model.airframe, modal=dataclasses.replace(modal, modes=no_roll))
    rolled_out = dataclasses.replace(sc, model=dataclasses.replace(sc.model, airframe=airframe))
    inertial = variant("fig06_rigid_rotor_wing[rotor_mass_accounting=remove_lumped_mass]", speeds=[100.0, 160.0],
                       operating=dict(rotor_speed_reference="inertial"))
    assert_same_roots(solver_fem.analyze(inertial).eigen, solver_fem.analyze(rolled_out).eigen)
    assert not np.allclose(numbers(solver_fem.analyze(sc).eigen), numbers(solver_fem.analyze(inertial).eigen),
                           rtol=1e-6, atol=0.0)
