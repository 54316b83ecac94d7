"""Generalized-alpha integration: energy conservation, frequency vs linearization, large-amplitude pendulum,
dissipation, failure reporting."""

import numpy as np
import pytest
from scipy.special import ellipk

from solver_fem.fe.bodies import RigidBodies
from solver_fem.fe.connectors import bearing, hinge
from solver_fem.fe.energy import kinetic_energy, strain_energy
from solver_fem.fe.integrator import GeneralizedAlpha, consistent_accelerations, integrate
from solver_fem.fe.linearize import eigensolution, linearize
from solver_fem.fe.loads import NodalLoads
from solver_fem.fe.model import Model
from solver_fem.fe.newton import ConvergenceError, NewtonSettings
from solver_fem.fe.static import solve_static


def _crossing_times(times, signal):
    """Times of the downward zero crossings, linearly interpolated."""
    i = np.flatnonzero((signal[:-1] > 0.0) & (signal[1:] <= 0.0))
    return times[i] - signal[i] * (times[i + 1] - times[i]) / (signal[i + 1] - signal[i])


def test_free_vibration_conserves_energy_and_matches_linearized_frequency(cantilever):
    # Non-rotating cantilever started from the reference shape with a small
    # velocity along its first bending mode; rho_inf = 1 (trapezoidal rule:
    # no numerical dissipation), 24 steps per period, 10 periods.
    model, nodes = cantilever(2, 1.0, axial_stiffness=1e4, chord_bending_stiffness=4.0,
                              flap_inertia_per_length=1e-3, chord_inertia_per_length=1e-3)
    start = model.initial_state()
    modes = eigensolution(linearize(model, start))
    omega = 2.0 * np.pi * modes.frequency_hz[0]
    shape = modes.modes[:, 0].real
    tip_velocity = 1e-3 * omega  # tip amplitude 1e-3 L: linear regime
    start.velocities = tip_velocity * shape / shape[6 * nodes[-1] + 2]
    start = consistent_accelerations(model, start)
    energy_0 = kinetic_energy(model, start) + strain_energy(model, start)

    step = 2.0 * np.pi / omega / 24
    history = []
    # Tangents reused across steps to keep the test fast; the converged
    # steps are the same to the increment tolerance (see the reuse test).
    integrate(model, start, step, 240, GeneralizedAlpha(1.0), NewtonSettings(tangent_update="when_slow"),
              observe=lambda s: history.append((s.time_s, s.positions[-1, 2],
                                                kinetic_energy(model, s) + strain_energy(model, s))))
    times, tip, energy = np.array(history).T
    # The trapezoidal rule conserves the energy of a linear system exactly;
    # what is left is the geometric nonlinearity at amplitude 1e-3
    # (relative ~(1e-3)^2) and Newton's tolerance: measured 2.7e-8 over 10
    # periods, bound 1e-6.
    assert np.abs(energy / energy_0 - 1.0).max() < 1e-6
    # The trapezoidal rule shortens the frequency to (2/h) atan(omega h / 2)
    # (period elongation, Hughes 2000 sec. 9.3); against that, measured 4e-7
    # (finite amplitude and crossing interpolation), bound 1e-5.
    measured = 2.0 * np.pi / np.diff(_crossing_times(times, tip)).mean()
    algorithmic = 2.0 / step * np.arctan(omega * step / 2.0)
    assert measured == pytest.approx(algorithmic, rel=1e-5)
    # And against the linearized eigenvalue itself: the period error of
    # (omega h)^2 / 12 = 5.7e-3 at 24 steps per period, within 1e-4 of it.
    assert measured / omega - 1.0 == pytest.approx(-(omega * step) ** 2 / 12.0, abs=1e-4)


def _pendulum(release_angle_rad, length, mass=3.0, gravity=9.81):
    """Point mass on a massless rod, hinged about y at the origin, under a dead load -z."""
    model = Model()
    ground = model.add_nodes([[0.0, 0.0, 0.0]])
    position = length * np.array([np.sin(release_angle_rad), 0.0, -np.cos(release_angle_rad)])
    body = model.add_nodes([position])
    model.add(RigidBodies(body, mass))
    model.add(hinge(model, ground[0], body[0], [0.0, 1.0, 0.0], offset_b=-position))
    model.add(NodalLoads(body, forces=[[0.0, 0.0, -mass * gravity]]))
    model.fix(ground)
    return model


def test_large_amplitude_pendulum_period_on_a_hinge():
    # Released from 90 degrees: the quarter period is K(k) sqrt(l/g),
    # k = sin(45 deg) (complete elliptic integral, e.g. Landau and Lifshitz,
    # Mechanics, sec. 11). 100 steps per quarter period: the scheme's period
    # error is of order (omega h)^2 / 12 ~ 2e-4 here (measured 1e-4); bound 3e-4.
    length, gravity = 2.0, 9.81
    model = _pendulum(np.pi / 2, length, gravity=gravity)
    quarter = ellipk(np.sin(np.pi / 4) ** 2) * np.sqrt(length / gravity)
    history = []
    integrate(model, consistent_accelerations(model, model.initial_state()), quarter / 100, 110,
              observe=lambda s: history.append((s.time_s, s.positions[1, 0], s.positions[1, 2])))
    times, x, z = np.array(history).T
    assert _crossing_times(times, x)[0] == pytest.approx(quarter, rel=3e-4)
    # The hinge is a constraint, not a spring: the rod keeps its length to
    # rounding throughout (1e-12 of l).
    assert np.abs(np.hypot(x, z) - length).max() < 1e-12 * length


def _amplification_matrix(scheme, omega_h):
    """Amplification of (u, h v, h^2 a) per step for u'' + omega^2 u = 0 (h = 1).

    Written from the scheme's three defining equations (module docstring of
    solver_fem.fe.integrator), with the equation of motion v' = -omega^2 u
    holding at every step.
    """
    b, g, am, af, w2 = scheme.beta, scheme.gamma, scheme.alpha_m, scheme.alpha_f, omega_h**2
    left = np.array([[1.0, 0.0, -b], [0.0, 1.0, -g], [(1.0 - af) * w2, 0.0, 1.0 - am]])
    right = np.array([[1.0, 1.0, 0.5 - b], [0.0, 1.0, 1.0 - g], [-af * w2, 0.0, -am]])
    return np.linalg.solve(left, right)


@pytest.mark.parametrize("rho", [0.0, 0.5, 0.8, 1.0])
def test_linear_response_is_the_schemes_amplification_and_dissipation_is_rho_infinity(rho):
    # A unit mass on a unit spring (a rigid body on a bearing: exactly linear
    # in translation) marched 12 steps at omega h = 3 reproduces the
    # amplification matrix's powers to rounding (1e-10 relative), which pins
    # the implementation to the published scheme; the matrix's spectral
    # radius tends to rho_inf as omega h grows (Chung and Hulbert 1993: that
    # is what rho_inf means), within 1e-3 at omega h = 1e6.
    scheme = GeneralizedAlpha(rho)
    step = 3.0
    model = Model()
    ground = model.add_nodes([[0.0, 0.0, 0.0]])
    body = model.add_nodes([[0.0, 0.0, 0.0]])
    model.add(RigidBodies(body, 1.0, np.eye(3)))
    model.add(bearing(model, ground[0], body[0], np.full(6, 1.0)))
    model.fix(ground)
    start = model.initial_state()
    start.velocities[6] = 1.0
    start = consistent_accelerations(model, start)
    displacements = []
    integrate(model, start, step, 12, scheme, observe=lambda s: displacements.append(s.positions[1, 0]))

    amplification = _amplification_matrix(scheme, step)
    state, expected = np.array([0.0, step * 1.0, 0.0]), []
    for _ in range(12):
        state = amplification @ state
        expected.append(state[0])
    np.testing.assert_allclose(displacements, expected, rtol=1e-10, atol=1e-13)
    radius = np.abs(np.linalg.eigvals(_amplification_matrix(scheme, 1e6))).max()
    assert radius == pytest.approx(rho, abs=1e-3)


def test_non_convergence_is_reported_with_iterations_and_residual():
    model = _pendulum(np.pi / 2, 2.0)
    start = consistent_accelerations(model, model.initial_state())
    with pytest.raises(ConvergenceError) as failure:
        integrate(model, start, 0.05, 1, settings=NewtonSettings(max_iterations=1))
    assert failure.value.iterations == 1
    assert failure.value.residual_norm > 0.0


def test_rho_infinity_outside_its_range_is_refused():
    with pytest.raises(ValueError, match="rho_infinity"):
        GeneralizedAlpha(1.5)


def test_reused_tangents_reach_the_same_steps():
    # Modified Newton only changes how each step's equations are solved, not
    # the equations: the states agree to the increment tolerance (1e-10 of the
    # model size, with margin 1e-8), with far fewer tangent assemblies.
    model = _pendulum(np.pi / 3, 2.0)
    start = consistent_accelerations(model, model.initial_state())
    results = {}
    for policy in ("iteration", "step", "when_slow"):
        final, statistics = integrate(model, start, 0.02, 30, settings=NewtonSettings(tangent_update=policy))
        results[policy] = (final.positions[1], statistics.tangents)
    for policy in ("step", "when_slow"):
        np.testing.assert_allclose(results[policy][0], results["iteration"][0], atol=1e-8 * 2.0)
    assert results["when_slow"][1] < results["step"][1] < results["iteration"][1]


def test_unknown_tangent_policy_is_refused():
    with pytest.raises(ValueError, match="tangent_update"):
        NewtonSettings(tangent_update="sometimes")


def test_large_flapping_in_a_rotating_frame_conserves_the_jacobi_integral():
    # Point mass m on a flap hinge (axis y) at radius e in a frame spinning at
    # Omega about z, hinge spring k, released from 0.5 rad. In the rotating
    # frame the Jacobi integral H = 1/2 m |v_rel|^2 + 1/2 k beta^2
    # - 1/2 m Omega^2 (x^2 + y^2) is conserved (Coriolis forces do no work;
    # e.g. Goldstein, Classical Mechanics, sec. 4.10). The trapezoidal rule
    # (rho_inf = 1) conserves only quadratic invariants exactly, so H
    # oscillates by a second-order error: measured over one period 9.5e-2 and
    # 2.0e-2 (of H ~ 139) at 40 and 80 steps per period, rate 2.2; a wrong
    # centrifugal or Coriolis term would leave an O(1) drift instead.
    # At 0.01 rad the period from the time history must be the linearized
    # one, omega^2 = Omega^2 (1 + e / l) + k / (m l^2), after the trapezoidal
    # elongation (2/h) atan(omega h / 2) (bound 1e-4: amplitude and crossing
    # interpolation).
    speed, e, l, mass, k = 10.0, 0.3, 1.0, 2.0, 5.0

    def build(release):
        model = Model()
        frame = model.add_frame([0.0, 0.0, speed])
        hub = model.add_nodes([[e, 0.0, 0.0]], frame=frame)
        body = model.add_nodes([[e + l * np.cos(release), 0.0, l * np.sin(release)]], frame=frame)
        model.add(RigidBodies(body, mass))
        model.add(hinge(model, hub[0], body[0], [0.0, 1.0, 0.0], stiffness=k,
                        offset_b=[-l * np.cos(release), 0.0, -l * np.sin(release)]))
        model.fix(hub)
        return model

    omega = np.sqrt(speed**2 * (1 + e / l) + k / (mass * l * l))
    period = 2 * np.pi / omega

    def march(release, steps_per_period, periods):
        model = build(release)
        start = consistent_accelerations(model, model.initial_state())
        history = []

        def record(state):
            x, y, z = state.positions[1]
            v = state.velocities[6:9]
            beta = np.arctan2(z, x - e) - release
            jacobi = 0.5 * mass * v @ v + 0.5 * k * beta**2 - 0.5 * mass * speed**2 * (x * x + y * y)
            history.append((state.time_s, z, jacobi))

        record(start)
        integrate(model, start, period / steps_per_period, steps_per_period * periods,
                  settings=NewtonSettings(tangent_update="when_slow"), observe=record)
        return np.array(history).T

    variation = []
    for steps_per_period in (40, 80):
        _, _, jacobi = march(0.5, steps_per_period, 1)
        variation.append(np.abs(jacobi - jacobi[0]).max())
    assert variation[1] < 0.05
    assert np.log2(variation[0] / variation[1]) > 1.8

    times, z, _ = march(0.01, 40, 2)
    step = period / 40
    measured = 2 * np.pi / np.diff(_crossing_times(times, z)).mean()
    assert measured == pytest.approx(2 / step * np.arctan(omega * step / 2), rel=1e-4)


def test_spinning_beam_flap_vibration_matches_its_linearized_frequency(cantilever, families):
    # A uniform blade spinning at lambda = 6 (rotating frame), started from
    # its centrifugally stretched equilibrium with a small velocity along the
    # first flap mode: the time history's frequency equals the linearized
    # one after the trapezoidal elongation (2/h) atan(omega h / 2), 1e-5
    # (amplitude 1e-4 L and crossing interpolation), so the march and the
    # linearization see the same centrifugal and Coriolis terms.
    speed = 6.0
    model, nodes = cantilever(4, 1.0, frame_speed_rad_per_s=speed, axial_stiffness=1e4, chord_bending_stiffness=4.0,
                              flap_inertia_per_length=1e-3, chord_inertia_per_length=1e-3)
    trim = solve_static(model)
    modes = eigensolution(linearize(model, trim))
    first_flap = np.flatnonzero(families(modes.modes) == "flap")[0]
    omega = 2.0 * np.pi * modes.frequency_hz[first_flap]
    # Complex (gyroscopic) mode: fix its phase by the tip flap component.
    shape = (modes.modes[:, first_flap] / modes.modes[6 * nodes[-1] + 2, first_flap]).real
    start = trim.copy()
    start.velocities = 1e-4 * omega * shape
    step = 2.0 * np.pi / omega / 30
    history = []
    integrate(model, consistent_accelerations(model, start), step, 90, GeneralizedAlpha(1.0),
              NewtonSettings(tangent_update="when_slow"),
              observe=lambda s: history.append((s.time_s, s.positions[-1, 2])))
    times, tip = np.array(history).T
    measured = 2.0 * np.pi / np.diff(_crossing_times(times, tip)).mean()
    assert measured == pytest.approx(2.0 / step * np.arctan(omega * step / 2.0), rel=1e-5)
