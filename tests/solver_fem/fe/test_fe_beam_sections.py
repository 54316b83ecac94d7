"""Section offsets, built-in twist and section inertia of the beam against exact results."""

import numpy as np
import pytest
from scipy.integrate import quad

from solver_fem.fe.beam import BeamElements, BeamSection, beam_nodes, element_connectivity
from solver_fem.fe.energy import kinetic_energy
from solver_fem.fe.linearize import eigensolution, linearize
from solver_fem.fe.loads import NodalLoads
from solver_fem.fe.model import Model
from solver_fem.fe.rotations import log_map, rotation_about_axis
from solver_fem.fe.static import solve_static

# Small loads keep the geometric nonlinearity at relative ~1e-12, and the
# loads below produce constant or linear moment, which the quadratic element
# represents exactly: rounding-level tolerance 1e-9.
EXACT = 1e-9


def test_elastic_axis_offset_turns_axial_load_into_bending_and_shear_load_into_torsion(cantilever):
    # Stiffness about an elastic axis offset (e_y, e_z) from the reference
    # line (where the loads act): an axial tip load P has moment P e_z about
    # y, so the tip turns by -P e_z L / EI_flap (constant moment); a flap load
    # Q at the reference line has torque -Q e_y about the elastic axis, so the
    # tip twists by -Q e_y L / GJ.
    length, ei, gj, e_y, e_z, load = 2.0, 3.0, 0.7, 0.05, 0.02, 1e-6
    model, nodes = cantilever(4, length, flap_bending_stiffness=ei, torsion_stiffness=gj,
                              elastic_axis_offset_chord=e_y, elastic_axis_offset_flap=e_z)
    model.add(NodalLoads([nodes[-1]], forces=[[load, 0.0, 0.0]]))
    turn = log_map(solve_static(model).rotations[-1])
    assert turn[1] == pytest.approx(-load * e_z * length / ei, rel=EXACT)

    model, nodes = cantilever(4, length, flap_bending_stiffness=ei, torsion_stiffness=gj,
                              elastic_axis_offset_chord=e_y, elastic_axis_offset_flap=e_z)
    model.add(NodalLoads([nodes[-1]], forces=[[0.0, 0.0, load]]))
    turn = log_map(solve_static(model).rotations[-1])
    assert turn[0] == pytest.approx(-load * e_y * length / gj, rel=1e-7)


def test_twisted_beam_tip_deflection(cantilever):
    # Linearly pretwisted cantilever (section turned by phi(s) = phi_0 + k s)
    # with EI_flap != EI_chord under a tip load along z. Small-deflection
    # theory: curvature = R(phi) diag(1/EI_f, 1/EI_c) R(phi)^T M(s), with
    # M(s) = P (L - s) about -y; tip displacement = int (L - s) curvature x
    # e_x ds, by quadrature here. The element's twist field is exactly linear
    # (interpolated rotation about a common axis); the error that remains is
    # discretization of the varying section stiffness and falls with the mesh.
    length, ei_flap, ei_chord, load = 1.0, 1.0, 9.0, 1e-6
    twist_root, twist_rate = np.deg2rad(30.0), np.deg2rad(-40.0)

    # Bending about the section's y' (chord axis) is flap (EI_flap), about z'
    # chord (EI_chord). Global moment about y: components along y', z'.
    def curvature(s):
        phi = twist_root + twist_rate * s
        c, sn = np.cos(phi), np.sin(phi)
        y_axis, z_axis = np.array([0.0, c, sn]), np.array([0.0, -sn, c])
        moment = np.array([0.0, -load * (length - s), 0.0])
        return y_axis * (moment @ y_axis) / ei_flap + z_axis * (moment @ z_axis) / ei_chord

    # Small deflection: displacement rate u' = theta x e_x, theta' = curvature,
    # so the tip displacement is int (L - s) curvature(s) x e_x ds.
    tip = np.array([quad(lambda s, i=i: (length - s) * np.cross(curvature(s), [1.0, 0.0, 0.0])[i], 0.0, length,
                         epsabs=1e-16, epsrel=1e-13)[0] for i in range(3)])
    errors = []
    for n_elements in (2, 4, 8):
        model = Model()
        nodes = beam_nodes(model, [0.0, 0.0, 0.0], [length, 0.0, 0.0], n_elements,
                           twist_rad=lambda f: twist_root + twist_rate * length * f)
        model.add(BeamElements(model, element_connectivity(nodes), BeamSection(
            axial_stiffness=1e7, torsion_stiffness=1.0, flap_bending_stiffness=ei_flap,
            chord_bending_stiffness=ei_chord, mass_per_length=1.0)))
        model.fix(nodes[0])
        model.add(NodalLoads([nodes[-1]], forces=[[0.0, 0.0, load]]))
        errors.append(np.abs(solve_static(model).positions[-1] - [length, 0.0, 0.0] - tip).max() / np.abs(tip).max())
    # Measured 1.7e-4, 1.1e-5, 6.6e-7 relative at 2, 4, 8 elements: the
    # fourth-order rate of the element (4.0); bounds with margin.
    assert errors[-1] < 2e-6
    assert np.log2(errors[0] / errors[1]) > 3.5 and np.log2(errors[1] / errors[2]) > 3.5


def test_isotropic_section_frequencies_do_not_see_twist():
    # With EI_flap = EI_chord and equal section inertias the section is
    # axisymmetric, so built-in twist changes nothing in the exact theory;
    # the element interpolates the total rotation (twist included), so the
    # twisted and untwisted meshes differ by a discretization error, which
    # must vanish at the element's rate. Measured over the first 8
    # frequencies: 5.2e-3, 7.3e-4, 5.3e-5 at 2, 4, 8 elements (rate 3.8).
    def frequencies(twist, n_elements):
        model = Model()
        nodes = beam_nodes(model, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], n_elements, twist_rad=twist)
        model.add(BeamElements(model, element_connectivity(nodes), BeamSection(
            axial_stiffness=1e5, torsion_stiffness=1.0, flap_bending_stiffness=1.0, chord_bending_stiffness=1.0,
            mass_per_length=1.0, flap_inertia_per_length=0.01, chord_inertia_per_length=0.01)))
        model.fix(nodes[0])
        return eigensolution(linearize(model, model.initial_state())).frequency_hz[:8]

    difference = [np.abs(frequencies(lambda f: 1.2 * f, n) / frequencies(None, n) - 1.0).max() for n in (4, 8)]
    assert difference[1] < 1e-4
    assert np.log2(difference[0] / difference[1]) > 3.5


def test_kinetic_energy_of_rigid_motions_carries_mass_offsets(cantilever):
    # A rigid spin w about the reference line of a beam with centre of mass
    # offset (c_y, c_z) and section inertias about the centre of mass has
    # T = 1/2 w^2 L (I_flap + I_chord + m (c_y^2 + c_z^2)); a rigid
    # translation v has T = 1/2 m L v^2. Both motions are exactly
    # representable, so the consistent mass gives them to rounding (1e-12).
    length, mass, i_flap, i_chord, c_y, c_z = 2.0, 1.5, 0.02, 0.05, 0.1, -0.03
    model, nodes = cantilever(3, length, mass_per_length=mass, flap_inertia_per_length=i_flap,
                              chord_inertia_per_length=i_chord, center_of_mass_offset_chord=c_y,
                              center_of_mass_offset_flap=c_z)
    state = model.initial_state()
    state.velocities[3::6] = 0.7  # angular velocity about x at every node
    spin = 0.5 * 0.7**2 * length * (i_flap + i_chord + mass * (c_y**2 + c_z**2))
    assert kinetic_energy(model, state) == pytest.approx(spin, rel=1e-12)
    state.velocities[:] = 0.0
    state.velocities[1::6] = 0.3
    assert kinetic_energy(model, state) == pytest.approx(0.5 * mass * length * 0.3**2, rel=1e-12)


@pytest.mark.parametrize("speed", [0.0, 5.0])
def test_propeller_moment_raises_torsion_frequencies(cantilever, families, speed):
    # Uniform blade spinning about z, chord in the rotation plane: the
    # propeller moment adds the
    # uniform torsional spring Omega^2 (I_chord - I_flap) per unit length,
    # which leaves the fixed-free torsion mode shapes unchanged, so
    # omega_n^2 = ((2n - 1) pi / 2)^2 GJ / (I_p L^2) + Omega^2 (I_c - I_f) / I_p
    # (Bielawa, Rotary Wing Structural Dynamics, 1992, sec. 7). This section
    # model has no tension-torsion (trapeze) term, so that is exact for it;
    # 8 elements leave a discretization error of 1e-6, 1e-4, 6e-4 (see the
    # cantilever convergence test): tolerances 3e-6, 2e-4, 1.2e-3.
    # No flap inertia: it would add a Coriolis coupling Omega (I_c - I_f -
    # I_p) = -2 Omega I_f between torsion and flap slope (Euler's equations).
    i_flap, i_chord, gj = 0.0, 0.01, 1.0
    polar = i_flap + i_chord
    model, _ = cantilever(8, 1.0, frame_speed_rad_per_s=speed, torsion_stiffness=gj, chord_bending_stiffness=50.0,
                          flap_inertia_per_length=i_flap, chord_inertia_per_length=i_chord)
    solution = eigensolution(linearize(model, solve_static(model)))
    omega = 2.0 * np.pi * solution.frequency_hz[families(solution.modes) == "torsion"][:3]
    n = np.arange(1, 4)
    expected = np.sqrt(((2 * n - 1) * np.pi / 2) ** 2 * gj / polar + speed**2 * (i_chord - i_flap) / polar)
    np.testing.assert_array_less(np.abs(omega / expected - 1.0), [3e-6, 2e-4, 1.2e-3])


def test_frequencies_do_not_depend_on_the_beam_orientation():
    # Objectivity: the same twisted, offset beam laid along an arbitrary
    # direction with an arbitrary chord direction (a rigid rotation of the
    # whole problem) has the same frequencies, to rounding (1e-9).
    def frequencies(rotation):
        model = Model()
        end = rotation @ np.array([1.0, 0.0, 0.0])
        chord = rotation @ np.array([0.0, 1.0, 0.0])
        nodes = beam_nodes(model, [0.0, 0.0, 0.0], end, 3, chord_direction=chord, twist_rad=lambda f: 0.6 * f)
        model.add(BeamElements(model, element_connectivity(nodes), BeamSection(
            axial_stiffness=1e4, torsion_stiffness=0.8, flap_bending_stiffness=1.0, chord_bending_stiffness=5.0,
            mass_per_length=1.0, flap_inertia_per_length=0.002, chord_inertia_per_length=0.01,
            center_of_mass_offset_chord=0.03, elastic_axis_offset_flap=0.01)))
        model.fix(nodes[0])
        return eigensolution(linearize(model, model.initial_state())).frequency_hz

    turned = rotation_about_axis([0.3, -0.8, 0.5], 2.2)
    np.testing.assert_allclose(frequencies(turned), frequencies(np.eye(3)), rtol=EXACT)


def test_non_physical_sections_are_refused(cantilever):
    with pytest.raises(ValueError, match="mass_per_length must be non-negative"):
        cantilever(1, 1.0, mass_per_length=-1.0)
    with pytest.raises(ValueError, match="flap_bending_stiffness must be positive"):
        cantilever(1, 1.0, flap_bending_stiffness=0.0)
