"""Rigid bodies, bearings, hinges, constant-velocity joints, axial springs and the modal super-element
against hand results."""

import numpy as np
import pytest
import scipy.linalg as la
from scipy.optimize import brentq

from solver_fem.fe.assembly import _term_in_frame, evaluate
from solver_fem.fe.axial_spring import AxialSprings
from solver_fem.fe.bodies import RigidBodies
from solver_fem.fe.connectors import Connectors, bearing, constant_velocity_joint, driven_joint, hinge
from solver_fem.fe.damping import LinearDamping
from solver_fem.fe.integrator import consistent_accelerations, integrate
from solver_fem.fe.kinematics import FrameBlock
from solver_fem.fe.linearize import eigensolution, linearize
from solver_fem.fe.loads import NodalLoads
from solver_fem.fe.model import Model
from solver_fem.fe.newton import NewtonSettings
from solver_fem.fe.rotations import exp_map, log_map, rotation_about_axis
from solver_fem.fe.static import solve_static
from solver_fem.fe.superelement import ModalSuperElement

# Eigenvalues of small dense hand-built problems are good to ~1e-12; the FE
# path adds the complex-step tangents (exact) and a dense eigensolver, so
# 1e-9 relative is a rounding-level tolerance with margin.
ROUNDING = 1e-9


def _grounded_body(mass, inertia, offset, stiffness, frame=0):
    model = Model()
    ground = model.add_nodes([[0.0, 0.0, 0.0]], frame=frame)
    body = model.add_nodes([[0.0, 0.0, 0.0]], frame=frame)
    model.add(RigidBodies(body, mass, inertia, offset))
    connector = model.add(bearing(model, ground[0], body[0], stiffness))
    model.fix(ground)
    return model, body[0], connector


def _omega(model, state=None):
    state = model.initial_state() if state is None else state
    return np.sort(2.0 * np.pi * eigensolution(linearize(model, state)).frequency_hz)


def test_rigid_body_with_offset_on_a_six_component_spring():
    # Hand result: x translation and x rotation are single DOFs; the offset e
    # along x couples y translation with z rotation and z translation with y
    # rotation through M = [[m, +-m e], [+-m e, J + m e^2]], K = diag(k).
    mass, e = 2.0, 0.3
    inertia = np.diag([0.5, 0.7, 0.9])
    k = np.array([8.0, 18.0, 32.0, 1.0, 2.0, 3.0])
    model, _, _ = _grounded_body(mass, inertia, [e, 0.0, 0.0], k)
    lag = la.eigh(np.diag([k[1], k[5]]), np.array([[mass, mass * e], [mass * e, inertia[2, 2] + mass * e * e]]),
                  eigvals_only=True)
    flap = la.eigh(np.diag([k[2], k[4]]), np.array([[mass, -mass * e], [-mass * e, inertia[1, 1] + mass * e * e]]),
                   eigvals_only=True)
    expected = np.sort(np.sqrt(np.r_[k[0] / mass, k[3] / inertia[0, 0], lag, flap]))
    np.testing.assert_allclose(_omega(model), expected, rtol=ROUNDING)


def test_infinite_spring_component_is_a_constraint_with_zero_relative_motion():
    # Axial component rigid (numpy.inf), the rest elastic. A load along x and
    # y: the rigid component reports zero relative motion to rounding (it is
    # an equation, not a stiff spring), its multiplier is the reaction (equal
    # and opposite to the load), and the elastic component deflects F/k
    # exactly (the problem is linear in these translations). The multiplier
    # is the connector's internal force in that component (what k s would be
    # for an elastic one), here the tension that holds the load.
    k = np.array([np.inf, 10.0, 10.0, 5.0, 5.0, 5.0])
    model, body, connector = _grounded_body(1.0, np.eye(3), None, k)
    load = np.array([7.0, 3.0, 0.0])
    model.add(NodalLoads([body], forces=[load]))
    state = solve_static(model)
    block = FrameBlock.gather(model, state, connector)
    motion = connector.relative_motion(block.to_inertial(np.arange(1)), np.arange(1))[0]
    assert abs(motion[0]) < 1e-15
    assert motion[1] == pytest.approx(load[1] / k[1], rel=1e-12)
    assert state.multipliers[0] == pytest.approx(load[0], rel=1e-12)
    # The linearization eliminates the rigid component: five frequencies,
    # sqrt(k/m) and sqrt(k_rot/J).
    np.testing.assert_allclose(_omega(model), np.sqrt([5.0, 5.0, 5.0, 10.0, 10.0]), rtol=ROUNDING)
    # Dynamics: a push along the rigid axis for 20 steps moves nothing.
    start = model.initial_state()
    start.velocities[6:9] = [1.0, 1.0, 0.0]
    final, _ = integrate(model, consistent_accelerations(model, start), 0.05, 20)
    assert abs(final.positions[body, 0]) < 1e-14


@pytest.mark.parametrize("axis, centrifugal", [([0.0, 1.0, 0.0], "flap"), ([0.0, 0.0, 1.0], "lag")])
def test_hinged_mass_in_a_rotating_frame(axis, centrifugal):
    # A point mass m at distance l outboard of a hinge at radius e, spinning
    # at Omega about z; torsional spring k and damper c at the hinge. Hand
    # result (moments of the centrifugal force about the hinge, Johnson,
    # Helicopter Theory, 1980, sec. 9-2 and 9-4 for point masses):
    #   flap: omega^2 = Omega^2 (1 + e / l) + k / (m l^2)
    #   lag:  omega^2 = Omega^2 e / l + k / (m l^2)
    # damping ratio c / (2 omega m l^2); the hinge carries m Omega^2 (e + l).
    speed, e, l, mass, k, c = 10.0, 0.3, 1.0, 2.0, 5.0, 0.1
    model = Model()
    frame = model.add_frame([0.0, 0.0, speed])
    hub = model.add_nodes([[e, 0.0, 0.0]], frame=frame)
    body = model.add_nodes([[e, 0.0, 0.0]], frame=frame)
    model.add(RigidBodies(body, mass, np.zeros((3, 3)), [l, 0.0, 0.0]))
    model.add(hinge(model, hub[0], body[0], axis, stiffness=k, damping=c))
    model.fix(hub)
    state = solve_static(model)
    # The three translational multipliers are the hinge force components.
    assert np.linalg.norm(state.multipliers[:3]) == pytest.approx(mass * speed**2 * (e + l), rel=1e-12)
    centrifugal_stiffness = speed**2 * (1.0 + e / l) if centrifugal == "flap" else speed**2 * e / l
    omega_n = np.sqrt(centrifugal_stiffness + k / (mass * l * l))
    solution = eigensolution(linearize(model, state))
    zeta = c / (2.0 * omega_n * mass * l * l)
    assert solution.damping_ratio[0] == pytest.approx(zeta, rel=ROUNDING)
    assert 2.0 * np.pi * solution.frequency_hz[0] == pytest.approx(omega_n * np.sqrt(1 - zeta**2), rel=ROUNDING)


@pytest.mark.parametrize("polar_over_diametral", [2.0, 1.5])
def test_gimbal_on_a_constant_velocity_joint(polar_over_diametral):
    # A rotor disk (polar inertia I_p, diametral I_d) on a constant-velocity
    # joint with tilt spring K, spinning with the shaft at Omega. Fixed-frame
    # whirl frequencies solve I_d w^2 - I_p Omega w - K = 0 (gyroscopic
    # rotor, e.g. Genta, Dynamics of Rotating Systems, 2005, ch. 3); in the
    # shaft frame they are |w - Omega|. For I_p = 2 I_d both are
    # nu Omega with nu^2 = 1 + K / (I_d Omega^2), the gimbal result of
    # verification-data.md.
    speed, diametral, tilt_stiffness = 20.0, 0.5, 100.0
    polar = polar_over_diametral * diametral
    model = Model()
    frame = model.add_frame([speed, 0.0, 0.0])
    shaft = model.add_nodes([[0.0, 0.0, 0.0]], frame=frame)
    hub = model.add_nodes([[0.0, 0.0, 0.0]], frame=frame)
    model.add(RigidBodies(hub, 1.0, np.diag([polar, diametral, diametral])))
    model.add(constant_velocity_joint(model, shaft[0], hub[0], [1.0, 0.0, 0.0], tilt_stiffness))
    model.fix(shaft)
    fixed = np.roots([diametral, -polar * speed, -tilt_stiffness])
    expected = np.sort(np.abs(fixed - speed))
    np.testing.assert_allclose(_omega(model), expected, rtol=ROUNDING)
    if polar_over_diametral == 2.0:
        nu = np.sqrt(1.0 + tilt_stiffness / (diametral * speed**2))
        np.testing.assert_allclose(_omega(model), [nu * speed] * 2, rtol=ROUNDING)


@pytest.mark.parametrize("moment, twist_reacted", [([3.0, 0.0, 0.0], True), ([0.0, 0.02, 0.0], False)])
def test_constant_velocity_joint_transmits_torque_and_tilts_on_its_spring(moment, twist_reacted):
    # A shaft-axis torque is reacted by the joint: the hub does not turn at
    # all and the twist multiplier carries the torque. A tilt moment about a
    # fixed axis normal to the shaft turns the hub about that axis only, by
    # M / K exactly (planar: the rotation vector is the angle).
    tilt_stiffness = 50.0
    model = Model()
    shaft = model.add_nodes([[0.0, 0.0, 0.0]])
    hub = model.add_nodes([[0.0, 0.0, 0.0]])
    model.add(constant_velocity_joint(model, shaft[0], hub[0], [1.0, 0.0, 0.0], tilt_stiffness))
    model.add(NodalLoads(hub, moments=[moment]))
    model.fix(shaft)
    state = solve_static(model)
    psi = log_map(state.rotations[hub[0]])
    assert abs(psi[0]) < 1e-15
    if twist_reacted:
        assert np.abs(psi).max() < 1e-15
        assert state.multipliers[3] == pytest.approx(moment[0], rel=1e-12)
    else:
        np.testing.assert_allclose(psi, [0.0, moment[1] / tilt_stiffness, 0.0], rtol=1e-12, atol=1e-15)


def test_pitch_link_with_offset_attachment_points():
    # Feathering body on a hinge about x; the pitch horn point sits c aft of
    # the axis (node offset, turning with the body) and a link of stiffness
    # k runs from it to a ground point h below. Small motion: moment k c^2
    # per radian, so omega = c sqrt(k / J). Large motion under a moment M:
    # the exact equilibrium M = k (l(theta) - h) dl/dtheta with l(theta) the
    # distance from (0, -c cos theta, -c sin theta) to (0, -c, -h).
    c, h, k, inertia = 2.6, 12.0, 500.0, 0.3
    model = Model()
    ground = model.add_nodes([[0.0, 0.0, 0.0]])
    blade = model.add_nodes([[0.0, 0.0, 0.0]])
    swashplate = model.add_nodes([[0.0, -c, -h]])
    model.add(RigidBodies(blade, 1.0, np.diag([inertia, 1.0, 1.0])))
    model.add(hinge(model, ground[0], blade[0], [1.0, 0.0, 0.0]))
    model.add(AxialSprings(model, [[blade[0], swashplate[0]]], k, offset_a=[0.0, -c, 0.0]))
    model.fix([ground[0], swashplate[0]])
    np.testing.assert_allclose(_omega(model)[0], c * np.sqrt(k / inertia), rtol=ROUNDING)

    # Moment 1000 of a capacity of about 1900 (the link's lever arm c cos
    # theta shrinks with theta).
    moment = 1000.0
    model.add(NodalLoads(blade, moments=[[moment, 0.0, 0.0]]))
    state = solve_static(model, load_steps=2)

    def length(theta):
        return np.hypot(-c * np.cos(theta) + c, -c * np.sin(theta) + h)

    def imbalance(theta):
        slope = (length(theta + 1e-7) - length(theta - 1e-7)) / 2e-7
        return moment - k * (length(theta) - h) * slope

    theta = brentq(imbalance, 0.0, 0.8, xtol=1e-14)  # below the capacity peak near 0.86
    # The reference's slope is a central difference (error ~1e-12): 1e-8.
    assert log_map(state.rotations[blade[0]])[0] == pytest.approx(theta, rel=1e-8)
    assert theta > 0.3  # a genuinely large rotation of the horn


def test_modal_super_element_and_lumped_mass_convention():
    # Two modes, unit generalized mass, stiffness omega^2, hub shapes with
    # translations and rotations. Alone: the table frequencies. With a rigid
    # mass m at the hub: M = I + m Phi_t^T Phi_t (hand, 2x2). With that mass
    # first removed from the modal mass (M = I - m Phi_t^T Phi_t, the
    # docs/design.md default) and the body added back: the table frequencies again.
    omega = np.array([3.0, 7.0])
    shapes = np.array([[1.0, 0.0, 0.3, 0.0, 0.0, 0.1], [0.0, 0.5, 1.0, 0.2, 0.0, 0.0]])
    translation = shapes[:, :3]
    mass = 0.4

    def build(generalized_mass=None, with_body=False):
        model = Model()
        hub = model.add_nodes([[1.0, 2.0, 3.0]])
        model.add(ModalSuperElement(model, hub[0], omega, shapes, generalized_mass,
                                    None if generalized_mass is None else np.diag(omega**2)))
        if with_body:
            model.add(RigidBodies(hub, mass))
        return model

    np.testing.assert_allclose(_omega(build()), omega, rtol=ROUNDING)
    coupled = np.eye(2) + mass * translation @ translation.T
    expected = np.sqrt(la.eigh(np.diag(omega**2), coupled, eigvals_only=True))
    np.testing.assert_allclose(_omega(build(with_body=True)), expected, rtol=ROUNDING)
    removed = np.eye(2) - mass * translation @ translation.T
    np.testing.assert_allclose(_omega(build(removed, with_body=True)), omega, rtol=ROUNDING)


def test_super_element_hub_follows_its_modes():
    # A static hub load F: eta = K^-1 Phi^T F and the hub moves by Phi^T eta.
    omega = np.array([3.0, 7.0])
    shapes = np.array([[1.0, 0.0, 0.3, 0.0, 0.0, 0.1], [0.0, 0.5, 1.0, 0.2, 0.0, 0.0]])
    model = Model()
    hub = model.add_nodes([[0.0, 0.0, 0.0]])
    model.add(ModalSuperElement(model, hub[0], omega, shapes))
    force = np.array([0.2, -0.1, 0.3])
    model.add(NodalLoads(hub, forces=[force]))
    state = solve_static(model)
    eta = (shapes[:, :3] @ force) / omega**2
    np.testing.assert_allclose(state.scalars, eta, rtol=1e-9)
    np.testing.assert_allclose(state.positions[0], shapes[:, :3].T @ eta, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(log_map(state.rotations[0]), shapes[:, 3:].T @ eta, rtol=1e-6, atol=1e-15)


@pytest.mark.parametrize("frame_speed", [0.0, 30.0])
def test_linear_damping_acts_on_frame_relative_rates(frame_speed):
    # A unit mass on springs k with a damping matrix c on its y translation:
    # damping ratio c / (2 sqrt(k m)) (single DOF, hand result). In a frame
    # spinning about x the same matrix acts on rates relative to the frame,
    # so the spin itself is not damped: the steady state has no damping force
    # and the y/z pair keeps the damping of c on y (the spin couples y and z
    # through Coriolis, so check the total decay: the sum of -Re(lambda) over
    # the y/z roots equals c / (2 m)).
    k, c, mass = 4.0, 0.2, 1.0
    model = Model()
    frame = model.add_frame([frame_speed, 0.0, 0.0])
    ground = model.add_nodes([[0.0, 0.0, 0.0]], frame=frame)
    body = model.add_nodes([[0.0, 0.0, 0.0]], frame=frame)
    model.add(RigidBodies(body, mass, np.eye(3)))
    model.add(bearing(model, ground[0], body[0], np.full(6, k)))
    damping = np.zeros((6, 6))
    damping[1, 1] = c
    model.add(LinearDamping(body, damping))
    model.fix(ground)
    state = model.initial_state()
    assert np.abs(evaluate(model, state).residual).max() < 1e-14
    solution = eigensolution(linearize(model, state))
    if frame_speed == 0.0:
        damped = solution.damping_ratio[np.abs(solution.damping_ratio) > 1e-12]
        assert damped == pytest.approx([c / (2.0 * np.sqrt(k * mass))], rel=ROUNDING)
    total_decay = -np.sum(solution.eigenvalues.real)
    assert total_decay == pytest.approx(c / (2.0 * mass), rel=ROUNDING)



def test_linear_damping_residual_is_the_matrix_times_the_frame_relative_rates():
    """At random node rates in a spinning, tilted frame the group's residual is C v, v the rates relative to the
    frame in frame components (no inertial rates in it: exact but for the rounding of one product), and a rate
    perturbation dv gives C (v + dv)."""
    rng = np.random.default_rng(11)
    model = Model()
    frame = model.add_frame([3.0, -1.0, 7.0], orientation_at_t0=exp_map(np.array([0.3, 0.2, 0.1])))
    nodes = model.add_nodes(rng.standard_normal((2, 3)), frame=frame)
    damping = rng.standard_normal((12, 12))
    group = model.add(LinearDamping(nodes, damping))
    state = model.initial_state(0.4)
    state.velocities = rng.standard_normal(state.velocities.shape)
    v = state.velocities[model.node_dofs(nodes).ravel()]
    residual = evaluate(model, state, tangents=False).residual[model.node_dofs(nodes).ravel()]
    one_product = 1e-13        # the rounding of one 12-term product, with room for BLAS orderings
    assert np.abs(residual - damping @ v).max() <= one_product * np.abs(damping @ v).max()
    dv = rng.standard_normal((1, 12))
    perturbed = _term_in_frame(FrameBlock.gather(model, state, group), group.terms[0])(None, dv, None, np.arange(1))
    assert np.abs(perturbed[0] - damping @ (v + dv[0])).max() <= one_product * np.abs(damping @ v).max()

def test_bad_model_input_is_refused_with_a_clear_error():
    model = Model()
    with pytest.raises(ValueError, match="proper rotation"):
        model.add_nodes([[0.0, 0.0, 0.0]], [np.diag([1.0, 1.0, -1.0])])
    with pytest.raises(ValueError, match="frame 3 does not exist"):
        model.add_nodes([[0.0, 0.0, 0.0]], frame=3)
    node = model.add_nodes([[0.0, 0.0, 0.0]])
    with pytest.raises(ValueError, match="outside"):
        model.add(RigidBodies([node[0] + 5], 1.0))
    with pytest.raises(ValueError, match="same rigid components"):
        Connectors(model, [[0, 0], [0, 0]], [[np.inf, 1, 1, 1, 1, 1], [1, 1, 1, 1, 1, 1]])


@pytest.mark.parametrize("polar_over_diametral", [2.0, 1.5])
def test_gimbal_on_a_driven_shaft_in_the_inertial_frame(polar_over_diametral):
    # The same gimbaled disk as above, now spun in the inertial frame by a
    # driven joint (a motor) instead of a rotating frame. Linearized about
    # the spinning state (rate-transport terms active), the whirl
    # frequencies are the fixed-frame roots of I_d w^2 - I_p Omega w - K = 0
    # (for I_p = 2 I_d: (nu -/+ 1) Omega, verification-data.md), to
    # rounding. After marching 1.5 revolutions (72 steps per revolution, as
    # the paper's RCAS trim) the hub has turned by exactly Omega t (the drive
    # is a constraint; 1e-13) and the linearization there, about a rotation
    # of 3 pi, gives the same frequencies: the problem is time-invariant in
    # the inertial frame.
    speed, diametral, tilt_stiffness = 20.0, 0.5, 100.0
    polar = polar_over_diametral * diametral
    model = Model()
    ground = model.add_nodes([[0.0, 0.0, 0.0]])
    shaft = model.add_nodes([[0.0, 0.0, 0.0]])
    hub = model.add_nodes([[0.0, 0.0, 0.0]])
    model.add(RigidBodies(hub, 1.0, np.diag([polar, diametral, diametral])))
    model.add(driven_joint(model, ground[0], shaft[0], [1.0, 0.0, 0.0], speed))
    model.add(constant_velocity_joint(model, shaft[0], hub[0], [1.0, 0.0, 0.0], tilt_stiffness))
    model.fix(ground)
    spinning = model.initial_state()
    spinning.velocities[model.node_dofs([shaft[0], hub[0]])[:, 3]] = speed
    expected = np.sort(np.abs(np.roots([diametral, -polar * speed, -tilt_stiffness])))
    np.testing.assert_allclose(_omega(model, spinning), expected, rtol=ROUNDING)

    final, _ = integrate(model, consistent_accelerations(model, spinning), 2 * np.pi / speed / 72, 108,
                         settings=NewtonSettings(tangent_update="when_slow"))
    turned = rotation_about_axis([1.0, 0.0, 0.0], speed * final.time_s)
    np.testing.assert_allclose(final.rotations[hub[0]], turned, atol=1e-13)
    np.testing.assert_allclose(_omega(model, final), expected, rtol=ROUNDING)


def test_three_rigid_blades_on_a_gimbal_give_the_gimbal_frequency():
    # verification-data.md: a gimbal carrying N >= 3 blades has
    # nu^2 = 1 + K_G / (I_G Omega^2) with I_G = (N/2) I_b when the blades'
    # polar inertia is twice their diametral one. Three point-mass blades
    # m at radius r (I_b = m r^2), each its own node joined to the hub by an
    # all-rigid bearing (18 constraint equations) with the hub on a
    # constant-velocity joint (4 more), spinning in the shaft frame: the two
    # gimbal roots sit at nu Omega in the rotating frame, to rounding.
    speed, mass, radius, gimbal_stiffness = 30.0, 0.2, 1.5, 40.0
    model = Model()
    frame = model.add_frame([speed, 0.0, 0.0])
    shaft = model.add_nodes([[0.0, 0.0, 0.0]], frame=frame)
    hub = model.add_nodes([[0.0, 0.0, 0.0]], frame=frame)
    model.add(constant_velocity_joint(model, shaft[0], hub[0], [1.0, 0.0, 0.0], gimbal_stiffness))
    for k in range(3):
        azimuth = 2 * np.pi * k / 3
        tip = radius * np.array([0.0, -np.sin(azimuth), np.cos(azimuth)])
        blade = model.add_nodes([tip], frame=frame)
        model.add(RigidBodies(blade, mass))
        model.add(Connectors(model, [[hub[0], blade[0]]], np.full(6, np.inf)))
    model.fix(shaft)
    state = solve_static(model)
    gimbal_inertia = 1.5 * mass * radius**2
    nu = np.sqrt(1.0 + gimbal_stiffness / (gimbal_inertia * speed**2))
    np.testing.assert_allclose(_omega(model, state), [nu * speed, nu * speed], rtol=ROUNDING)
