"""Rotating uniform cantilever flap frequencies against Wright et al. (1982)."""

import numpy as np
import pytest

from solver_fem.fe.linearize import eigensolution, linearize
from solver_fem.fe.static import solve_static

# Wright, Smith, Thresher and Wang (1982), J. Appl. Mech. 49; Bir (2009),
# AIAA 2009-1035, Table 3a (copied in verification-data.md): omega
# sqrt(m L^4 / EI) of flap modes 1-3 against lambda = Omega sqrt(m L^4 / EI),
# no hub offset.
WRIGHT = {
    0: (3.516, 22.035, 61.697), 1: (3.682, 22.181, 61.842), 2: (4.137, 22.615, 62.273),
    3: (4.797, 23.320, 62.985), 4: (5.585, 24.273, 63.967), 5: (6.450, 25.446, 65.205),
    6: (7.360, 26.809, 66.684), 7: (8.300, 28.334, 68.386), 8: (9.257, 29.995, 70.293),
    9: (10.226, 31.771, 72.387), 10: (11.202, 33.640, 74.649), 11: (12.184, 35.589, 77.064),
    12: (13.170, 37.603, 79.615),
}
N_ELEMENTS = 16
# Discretization error of this mesh, measured on the non-rotating beam
# against the exact roots (test_fe_beam_modes): relative 2.6e-7, 1.4e-5,
# 1.2e-4; centrifugal stiffening only lowers it (measured).
DISCRETIZATION = np.array([1e-6, 2e-5, 1.5e-4])
# The table has three decimals: half a unit of the last one.
ROUNDING = 5e-4


def _flap_frequencies(cantilever, families, speed):
    # Unit m, L, EI: frequencies and rotor speed are already nondimensional.
    # EA = 1e7 stretches the beam by 7e-6 at lambda = 12 (negligible).
    model, _ = cantilever(N_ELEMENTS, 1.0, frame_speed_rad_per_s=float(speed), chord_bending_stiffness=1.0)
    equilibrium = solve_static(model)
    solution = eigensolution(linearize(model, equilibrium))
    omega = 2.0 * np.pi * solution.frequency_hz
    return omega[families(solution.modes) == "flap"][:3]


def _check(cantilever, families, speed):
    computed = _flap_frequencies(cantilever, families, speed)
    expected = np.array(WRIGHT[speed])
    np.testing.assert_array_less(np.abs(computed - expected), ROUNDING + DISCRETIZATION * expected)


@pytest.mark.parametrize("speed", [0, 3, 6, 9, 12])
def test_rotating_flap_frequencies_match_wright(cantilever, families, speed):
    _check(cantilever, families, speed)


@pytest.mark.slow
@pytest.mark.parametrize("speed", [1, 2, 4, 5, 7, 8, 10, 11])
def test_rotating_flap_frequencies_match_wright_full_table(cantilever, families, speed):
    _check(cantilever, families, speed)


def test_each_blade_in_its_own_azimuth_frame_has_the_same_rotating_coordinates():
    # Three blades, each in a frame spinning about z with its own azimuth at
    # t = 0 (120 degrees apart, one rotor): expressed in their own frames the
    # blades are identical, so their steady deflections (in frame
    # coordinates) and the frequency spectrum (each blade's repeated three
    # times) must agree to rounding, even at a later time with the frames
    # turned on.
    from solver_fem.fe.beam import BeamElements, BeamSection, beam_nodes, element_connectivity
    from solver_fem.fe.model import Model
    from solver_fem.fe.rotations import rotation_about_axis

    model = Model()
    section = BeamSection(axial_stiffness=1e4, torsion_stiffness=1.0, flap_bending_stiffness=1.0,
                          chord_bending_stiffness=3.0, mass_per_length=1.0, chord_inertia_per_length=0.01,
                          center_of_mass_offset_chord=0.05)
    blades = []
    for k in range(3):
        frame = model.add_frame([0.0, 0.0, 4.0],
                                orientation_at_t0=rotation_about_axis([0.0, 0.0, 1.0], 2 * np.pi * k / 3))
        nodes = beam_nodes(model, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], 2, frame=frame)
        model.add(BeamElements(model, element_connectivity(nodes), section))
        model.fix(nodes[0])
        blades.append(nodes)
    state = solve_static(model, model.initial_state(time_s=0.37))
    for nodes in blades[1:]:
        np.testing.assert_allclose(state.positions[nodes], state.positions[blades[0]], atol=1e-12)
    omega = eigensolution(linearize(model, state)).frequency_hz
    np.testing.assert_allclose(omega[0::3], omega[1::3], rtol=1e-9)
    np.testing.assert_allclose(omega[0::3], omega[2::3], rtol=1e-9)


@pytest.mark.parametrize("speed", [6.0, 12.0])
def test_rotating_lag_frequencies_are_flap_frequencies_softened_by_omega_squared(cantilever, families, speed):
    # For a uniform, inextensible beam with equal flap and chord stiffness,
    # in-plane (lag) bending sees the same centrifugal stiffening as flap
    # plus the in-plane softening -m Omega^2 v, so omega_lag^2 =
    # omega_flap^2 - Omega^2 mode by mode (e.g. Bielawa 1992, sec. 8; Hodges
    # and Dowell 1974). Extensibility adds a Coriolis lag-extension coupling
    # of order m Omega^2 L^2 / EA: measured deviation 2.2e-5 at EA = 1e7 and
    # lambda = 12, and 100 times more at EA = 1e5 (so it is that coupling,
    # not an error): bound 3e-5, and the 1/EA scaling within 10%.
    def deviation(axial_stiffness):
        model, _ = cantilever(8, 1.0, frame_speed_rad_per_s=speed, chord_bending_stiffness=1.0,
                              axial_stiffness=axial_stiffness)
        solution = eigensolution(linearize(model, solve_static(model)))
        omega = 2.0 * np.pi * solution.frequency_hz
        family = families(solution.modes)
        flap, lag = omega[family == "flap"][:3], omega[family == "lag"][:3]
        return lag**2 / (flap**2 - speed**2) - 1.0

    stiff, soft = deviation(1e7), deviation(1e5)
    assert np.abs(stiff).max() < 3e-5
    np.testing.assert_allclose(soft / stiff, 100.0, rtol=0.1)


def test_centrifugal_stretch_converges_at_fourth_order(cantilever):
    # A spinning bar (no transverse load) under its own centrifugal load:
    # EA u'' + m Omega^2 (x + u) = 0, u(0) = 0, u'(L) = 0, whose solution is
    # u = sin(k x) / (k cos(k L)) - x with k^2 = m Omega^2 / EA (exact: the
    # beam's extension strain is exactly u' in pure stretching and the
    # centrifugal load is exactly m Omega^2 (x + u)). This is the static
    # convergence study under a distributed load: measured tip errors 1.0e-4,
    # 6.5e-6, 4.1e-7, 2.5e-8 at 1, 2, 4, 8 elements (rate 4.0).
    axial_stiffness, speed = 100.0, 5.0
    k = np.sqrt(speed**2 / axial_stiffness)
    exact_tip = np.tan(k) / k - 1.0
    errors = []
    for n_elements in (1, 2, 4, 8):
        model, nodes = cantilever(n_elements, 1.0, frame_speed_rad_per_s=speed, axial_stiffness=axial_stiffness)
        state = solve_static(model)
        errors.append(abs(state.positions[-1, 0] - 1.0 - exact_tip))
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(rates > 3.8), rates
    assert errors[-1] < 5e-8


def test_section_kinematics_along_a_spinning_beam(cantilever):
    # At rest in a frame spinning at Omega about z, every section moves with
    # the frame: the inertial velocity at any xi is Omega x X(xi) and the
    # angular velocity is Omega, exactly (rounding, 1e-12), which is what an
    # aerodynamic model reads through BeamElements.section_at.
    from solver_fem.fe.kinematics import FrameBlock

    speed = 7.0
    model, _ = cantilever(3, 2.0, frame_speed_rad_per_s=speed)
    state = model.initial_state(time_s=0.2)
    beam = model.groups[0]
    elements = np.arange(3)
    kinematics = FrameBlock.gather(model, state, beam).to_inertial(elements)
    xi = np.array([-0.8, 0.1, 0.65])
    position, triad, velocity, omega = beam.section_at(kinematics, xi)
    np.testing.assert_allclose(velocity, np.cross([0.0, 0.0, speed], position), atol=1e-12)
    np.testing.assert_allclose(omega, np.broadcast_to([0.0, 0.0, speed], omega.shape), atol=1e-12)
    # The position is on the turned span line at the right radius.
    radius = (elements + 0.5 * (1.0 + xi)) * 2.0 / 3
    np.testing.assert_allclose(np.linalg.norm(position, axis=1), radius, rtol=1e-12)
    np.testing.assert_allclose(triad[:, :, 0], position / radius[:, None], atol=1e-12)
