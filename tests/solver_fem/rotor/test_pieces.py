"""solver_fem pieces that stand alone: pitch-link geometry, lifting-line section loads, MBC, inflow."""

from __future__ import annotations

import math

import numpy as np
import pytest
from tolerance import assert_near_equal

from cases import resolve
from cases.schema import PitchLink
from solver_fem import mbc
from solver_fem.aero import LiftingLine, momentum_inflow_in_per_s
from solver_fem.pitch_link import PitchLinkGeometry


def test_pitch_link_gives_nominal_delta3_at_zero_collective():
    # Exact by construction (both link ends on the circle through the baseline horn point):
    # only rounding separates the geometric delta3 from the nominal one.
    for delta3 in (0.0, -15.0, -30.0, -45.0, 20.0):
        link = PitchLinkGeometry.from_case(PitchLink(delta3_deg=delta3))
        assert link.effective_delta3_deg(0.0) == pytest.approx(delta3, abs=1e-10)
        assert math.hypot(link.spanwise_in, link.chordwise_in) == pytest.approx(math.hypot(0.7, 2.6), rel=1e-14)


def test_baseline_horn_sits_near_the_papers_coordinates():
    # docs/design.md: the baseline -15 deg sits 0.07 deg from the paper's (0.7, 2.6) horn.
    link = PitchLinkGeometry.from_case(PitchLink(delta3_deg=-15.0))
    assert -math.degrees(math.atan(0.7 / 2.6)) == pytest.approx(-15.07, abs=0.005)
    assert link.spanwise_in == pytest.approx(0.7, abs=0.005)
    assert link.chordwise_in == pytest.approx(2.6, abs=0.005)


def test_collective_changes_delta3_and_control_stiffness_as_design_states():
    # docs/design.md: at 30 deg collective "delta3 about -17.5 deg, control stiffness about 0.72 of its
    # zero-collective value". "About" is read as the last quoted digit: +/-0.1 deg and +/-0.01.
    link = PitchLinkGeometry.from_case(PitchLink(delta3_deg=-15.0))
    theta = math.radians(30.0)
    assert link.effective_delta3_deg(theta) == pytest.approx(-17.5, abs=0.1)
    ratio = link.control_stiffness_in_lb_per_rad(theta) / link.control_stiffness_in_lb_per_rad(0.0)
    assert ratio == pytest.approx(0.72, abs=0.01)
    horn, swash = link.horn_point(theta), link.swashplate_point(theta)
    assert_near_equal(np.linalg.norm(horn - swash), 12.0, 1e-14,
                      "the link keeps its length (the swashplate end travels along the shaft only): to rounding")
    assert link.commanded_collective_rad(float(link.swashplate_axial_in(theta))) == pytest.approx(theta, abs=1e-12)


def test_zero_collective_control_stiffness_is_k_times_horn_arm_squared():
    link = PitchLinkGeometry.from_case(PitchLink(delta3_deg=-15.0, stiffness_lb_per_in=975.0))
    assert_near_equal(link.control_stiffness_in_lb_per_rad(0.0), 975.0 * link.chordwise_in**2, 1e-12,
                      "the link is parallel to the shaft at zero collective, so the arm is the chordwise offset "
                      "exactly; the stiffness is a derivative of the link geometry, exact to its rounding")


def test_panels_are_seventeen_equal_strips_from_the_root_cutout():
    (subcase,) = resolve("fig03_single_load_path[delta3_deg=-15]")
    line = LiftingLine.from_case(subcase.model.rotor, subcase.model.aero)
    assert line.centers_in.size == 17
    assert np.allclose(line.widths_in, (48.0 - 7.5) / 17, rtol=1e-14)
    assert line.centers_in[0] == pytest.approx(7.5 + 0.5 * 40.5 / 17, rel=1e-14)


def test_section_loads_lift_normal_drag_along_flow():
    line = LiftingLine(centers_in=np.array([30.0]), widths_in=np.array([1.0]), chord_in=6.0,
                       lift_slope_per_rad=5.7, drag_coefficient=0.0095)
    chord, normal, span = np.array([0.0, 1.0, 0.0]), np.array([-1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])
    alpha = math.radians(5.0)
    speed = 1000.0
    # air coming at the leading edge from below the chord (positive alpha), plus a radial part that is ignored
    air = speed * (-math.cos(alpha) * chord + math.sin(alpha) * normal) + 300.0 * span
    force = line.section_forces(air, chord, normal, span, 1.0e-7)
    q = 0.5 * 1.0e-7 * speed**2 * 6.0
    flow = air - 300.0 * span
    lift_dir = np.cross(span, flow / speed) * -1.0
    assert np.dot(force, flow / speed) == pytest.approx(q * 0.0095, rel=1e-12)
    assert np.dot(force, lift_dir) == pytest.approx(q * 5.7 * alpha, rel=1e-12)
    assert np.dot(force, span) == pytest.approx(0.0, abs=1e-12)


def test_momentum_inflow_is_signed_and_solves_its_equation():
    rho, radius, v_air = 0.002377 / 12**4, 48.0, 3000.0
    area = math.pi * radius**2
    for thrust in (-20.0, 0.0, 35.0):
        v = momentum_inflow_in_per_s(thrust, v_air, rho, radius)
        assert np.sign(v) == np.sign(thrust)
        assert v * (v_air + v) == pytest.approx(thrust / (2 * rho * area), rel=1e-12, abs=1e-12)


@pytest.mark.parametrize("blades", [3, 4, 5])
def test_mbc_forward_is_the_inverse_of_the_columns(blades):
    psi = 0.37
    forward = mbc.multiblade_from_blades(blades, psi)
    columns = mbc.blade_to_multiblade_columns(blades, psi)
    assert np.allclose(forward @ columns, np.eye(blades), atol=1e-14)
    full = mbc.full_transform(2, blades, 3, psi)
    assert np.allclose(mbc.full_inverse(2, blades, 3, psi) @ full, np.eye(full.shape[0]), atol=1e-14)


def test_mbc_psi_derivatives_match_finite_differences():
    h = 1e-5
    for order in (1, 2):
        analytic = mbc.full_transform(1, 3, 2, 0.4, order)
        lower = mbc.full_transform(1, 3, 2, 0.4 - h, order - 1)
        upper = mbc.full_transform(1, 3, 2, 0.4 + h, order - 1)
        # central difference, truncation h^2/6 ~ 2e-11
        assert np.allclose(analytic, (upper - lower) / (2 * h), atol=1e-9)


def test_mbc_of_a_rotating_blade_pattern_is_a_constant_cyclic():
    # u_k = cos(psi_k - 0.3): a 1/rev pattern gives u_1c = cos 0.3, u_1s = sin 0.3 at every psi
    for psi in np.linspace(0, 2 * np.pi, 7):
        psi_k = psi + 2 * np.pi * np.arange(3) / 3
        z = mbc.multiblade_from_blades(3, psi) @ np.cos(psi_k - 0.3)
        assert np.allclose(z, [0.0, math.cos(0.3), math.sin(0.3)], atol=1e-14)


def _oscillator_march(mass, stiffness, h, rho, steps, q0=1.0):
    """A mass on an axial spring (one free DOF) marched with fe's generalized-alpha, the trim's integrator."""
    import solver_fem.fe as fe

    model = fe.Model()
    ground, body = model.add_nodes(np.zeros((2, 3)))
    model.add(fe.RigidBodies([body], mass, np.eye(3)))
    model.add(fe.bearing(model, ground, body, [stiffness, 0.0, 0.0, 0.0, 0.0, 0.0]))
    model.fix(ground)
    model.fix(body, components=range(1, 6))
    state = model.initial_state()
    state.positions[body, 0] = q0
    state.accelerations[0 + 6] = -stiffness * q0 / mass
    history = [state]
    fe.integrate(model, state, h, steps, fe.GeneralizedAlpha(rho), fe.NewtonSettings(increment_tolerance=1e-14),
                 observe=history.append)

    class Sample:
        def __init__(self, s):
            self.q = np.array([s.positions[body, 0]])
            self.v = np.array([s.velocities[6]])

    return [Sample(s) for s in history]


def test_integrator_conserves_energy_without_dissipation():
    # docs/design.md ladder 1: rho_infinity = 1 is the trapezoidal rule, which conserves the energy of a
    # linear undamped oscillator exactly; only the Newton tolerance (1e-14) and rounding remain.
    # 200 steps = 8 periods (omega = 5 rad/s): the property is per step, so drift would show long before
    mass, stiffness = 2.0, 50.0
    history = _oscillator_march(mass, stiffness, h=0.05, rho=1.0, steps=200)
    energy = [0.5 * mass * s.v[0] ** 2 + 0.5 * stiffness * s.q[0] ** 2 for s in history]
    assert max(abs(e - energy[0]) for e in energy) <= 1e-10 * energy[0]


def test_integrator_dissipates_at_rho_infinity_for_unresolved_frequencies():
    # For omega h -> infinity the generalized-alpha amplification matrix has spectral radius rho_inf,
    # as a repeated eigenvalue (a Jordan block), so the state norm decays like n rho^n: over steps 100 to
    # 200 the factor (200/100) is divided out. At omega h = 1e4 the finite-frequency correction is ~1e-4;
    # 1e-3 allows for it.
    history = _oscillator_march(1.0, 1.0e8, h=1.0, rho=0.8, steps=200)
    norms = [math.hypot(s.q[0] * 1e4, s.v[0]) for s in history]
    rate = (norms[200] / norms[100] / 2.0) ** (1.0 / 100)
    assert rate == pytest.approx(0.8, abs=1e-3)
