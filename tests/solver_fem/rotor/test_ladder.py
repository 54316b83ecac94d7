"""docs/design.md ladder, level 2, for solver_fem's rigid-rotor model (and Floquet vs constant coefficient)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from rotor_testing import assert_stations_alike, variant
from tolerance import assert_near_equal

import solver_fem.fe as fe
from cases import resolve
from cases.constants import GRAVITY_IN_PER_S2
from cases.results import coordinate_names
from solver_fem.fe.rotations import exp_map
from solver_fem.fe_rotor import build_fe_rotor
from solver_fem.stability import analyze_stability, named_projection, state_space
from solver_fem.trim import quasi_static_predictor, set_flight, steady_trim, zero_torque_trim

FIG3 = "fig03_single_load_path[delta3_deg=-15]"
FIG4 = "fig04_dual_load_path[delta3_deg=-15]"
FIG6 = "fig06_rigid_rotor_wing[rotor_mass_accounting=remove_lumped_mass]"


def build_pair(sc, airframe="case", **options):
    """(held model for the trim, model for the stability analysis) of a sub-case."""
    held = build_fe_rotor(sc, airframe="fixed" if airframe == "fixed" else "held", **options)
    return held, build_fe_rotor(sc, airframe=airframe, **options)


def vacuum_stability(sc, models, collective_rad=0.0):
    """Stability of the rotor spinning in vacuum about its (feathering) equilibrium at a fixed collective."""
    held, free = models
    set_flight(held, sc, 0.0, 0.0, aero=False)
    state, *_ = quasi_static_predictor(held, sc, 0.0, collective_rad, solve_collective=False)
    trim = steady_trim(held, sc, 0.0, state, collective_rad)
    names = coordinate_names(sc) if free.airframe.kind != "fixed" else [n for n in coordinate_names(sc)
                                                                         if n != "pylon_pitch"]
    return analyze_stability(held, free, sc, trim, names, 0.0, aero=False)


def rotor_weight_mass():
    return 8.64 / GRAVITY_IN_PER_S2


def blade_flap_inertia():
    """Independent: 0.06 lb/in from the hub center to the 48 in tip, point masses on the span line."""
    return 0.06 / GRAVITY_IN_PER_S2 * 48.0**3 / 3.0


OMEGA = 742.0 * 2.0 * math.pi / 60.0


def _rigid_bodies(model):
    return [g for g in model.groups if isinstance(g, fe.RigidBodies)]


def test_dof_counts():
    # fe model with the airframe free (nodes: shaft, swashplate, hub, 3 cuff/blade nodes, plus the fixed
    # pylon pivot; 6 DOFs each; Table 3 modes as 4 scalars); independent coordinates = free DOFs minus
    # constraint equations.
    # Fig. 3: 7 nodes, 42 DOFs, 36 free; constraints: gimbal 4 + swashplate drive 6 + 3 pitch bearings x 5
    #   + pylon hinge 5 = 30; 6 coordinates: pylon pitch + 2 gimbal tilts + 3 x feathering.
    # Fig. 4: 36 free; 4 + 6 + 3 outer-bearing axial + 5 = 18; 18 coordinates: pylon + gimbal + 3 x (pitch,
    #   flap and lag rotation, flap and lag translation).
    # Fig. 6: 6 nodes + 4 modal scalars = 40 DOFs, all free; 4 + 6 + 3 + super-element 6 = 19; 21
    #   coordinates: 4 Table 3 modes + gimbal + 15 blade coordinates.
    for name, nodes, free, constraints, coordinates in ((FIG3, 7, 36, 30, 6), (FIG4, 7, 36, 18, 18),
                                                        (FIG6, 6, 40, 19, 21)):
        rotor = build_fe_rotor(resolve(name)[0])
        assert rotor.model.n_nodes == nodes
        assert rotor.model.free_dofs.size == free
        assert rotor.model.n_constraints == constraints
        assert rotor.n_coordinates == coordinates == free - constraints


def test_rotor_and_mast_mass():
    for name in (FIG3, FIG4):
        rotor = build_fe_rotor(resolve(name)[0])
        hub_and_blades, mast = _rigid_bodies(rotor.model)
        assert_near_equal(hub_and_blades.mass.sum(), rotor_weight_mass(), 1e-12,
                          "the rotor carries 8.64 lb once (Table 1): exact but for the sum's rounding")
        assert_near_equal(mast.mass.sum(), 0.48 / GRAVITY_IN_PER_S2, 1e-12,
                          "the mast: 0.01 lb/in over 48 in (Table 1), exact but for the sum's rounding")


def test_gimbal_modes_in_vacuum_sit_at_nu_plus_minus_one():
    # verification-data.md: gimbal of N >= 3 blades, nu^2 = 1 + K/(I_G Omega^2), I_G = (N/2) I_b;
    # fixed-frame frequencies (nu +/- 1)/rev. Set-up per docs/design.md ladder 2: rigid support, single load
    # path, feathering locked, no section inertia, nu = 1.3, rotor structural damping off.
    i_g = 1.5 * blade_flap_inertia()
    spring = (1.3**2 - 1.0) * i_g * OMEGA**2
    sc = variant(FIG3, rotor=dict(gimbal_spring_in_lb_per_rad=spring, structural_damping_ratio=0.0))
    models = build_pair(sc, airframe="fixed", lock_feathering=True, section_inertia=False)
    result = vacuum_stability(sc, models)
    per_rev = np.sort(np.abs(result.eigenvalues.imag)) / OMEGA
    # the constant-coefficient system is exact here; only the central-difference linearization
    # (relative ~1e-9) separates the numbers, so 1e-7 is ample
    assert per_rev == pytest.approx([0.3, 0.3, 2.3, 2.3], rel=1e-7)
    assert np.all(np.abs(result.eigenvalues.real) < 1e-6 * OMEGA)


def _pylon_root(result, near_hz):
    lam = result.eigenvalues[result.eigenvalues.imag > 0]
    return lam[np.argmin(np.abs(lam.imag / (2 * math.pi) - near_hz))]


def _expected_pylon():
    mast = 0.48 / GRAVITY_IN_PER_S2
    inertia = rotor_weight_mass() * 48.0**2 + mast * 48.0**2 / 3.0
    return inertia, math.sqrt(84000.0 / inertia) / (2 * math.pi), 104.4 / (2 * math.sqrt(84000.0 * inertia))


def test_rigid_pylon_in_vacuum_free_gimbal_no_rotor_damping():
    # docs/design.md ladder 2: inertia ~52.5 lb-in-s^2 (rotor mass at the hub plus mast), 6.37 Hz, 2.5 %.
    inertia, f_hz, zeta = _expected_pylon()
    assert inertia == pytest.approx(52.5, abs=0.05)
    sc = variant(FIG3, rotor=dict(gimbal_spring_in_lb_per_rad=0.0, structural_damping_ratio=0.0))
    # ideal disk (feathering locked, no section inertia): a free gimbal decouples exactly, so only the
    # linearization error (~1e-9) remains; 1e-6 leaves room without hiding a modelling slip
    models = build_pair(sc, lock_feathering=True, section_inertia=False)
    lam = _pylon_root(vacuum_stability(sc, models), f_hz)
    assert lam.imag / (2 * math.pi) == pytest.approx(f_hz * math.sqrt(1 - zeta**2), rel=1e-6)
    assert -lam.real / abs(lam) == pytest.approx(zeta, rel=1e-6)
    # the full rigid rotor (pitch links, feathering, section inertias): the links couple the free gimbal
    # to the shaft through delta3 (a small effective gimbal spring), so allow 0.5 % on frequency and
    # 0.05 % critical on damping
    models = build_pair(sc)
    lam = _pylon_root(vacuum_stability(sc, models), f_hz)
    assert lam.imag / (2 * math.pi) == pytest.approx(f_hz, rel=5e-3)
    assert -lam.real / abs(lam) == pytest.approx(zeta, abs=5e-4)


def test_rigid_pylon_with_rotor_damping_matches_independent_three_dof_model():
    # With the rotor's 1 % on, the rotating-frame damper on the gimbal (1 % of its 1/rev in-vacuo
    # rotating mode) adds damping to the pylon mode (docs/design.md: about 2.8 %). Independent model written
    # here: pylon alpha and the disk tilt gamma relative to the shaft (shaft axes, small angles):
    #   I_G (theta'' ) + I_p w (theta' x e_x) = -c_g (gamma' - w e_x x gamma),  theta = alpha e_y + gamma
    #   I alpha'' + c alpha' + k alpha = e_y . c_g (gamma' - w e_x x gamma)
    # with w = Omega (rotation +1), I_p = 2 I_G, c_g = 2 zeta Omega I_G (1/rev rotating mode, K_G = 0).
    inertia, f_hz, _ = _expected_pylon()
    i_g = 1.5 * blade_flap_inertia()
    i_p = 2.0 * i_g
    w = OMEGA
    c_g = 2.0 * 0.01 * OMEGA * i_g
    # coordinates x = [alpha, gamma_y, gamma_z]
    mass = np.array([[inertia + i_g, i_g, 0.0], [i_g, i_g, 0.0], [0.0, 0.0, i_g]])
    # gyroscopic: I_p w theta' x e_x = I_p w (0, theta_z', -theta_y'), theta_y' = alpha' + gamma_y'
    gyro = i_p * w * np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [-1.0, -1.0, 0.0]])
    # pylon row: the disk equations' y row added (the reaction acts on the shaft): x_alpha-row = alpha
    # equation + disk y equation, written directly as the Lagrangian with theta_y = alpha + gamma_y
    damp = np.zeros((3, 3))
    damp[0, 0] = 104.4
    damp[1:, 1:] = c_g * np.eye(2)
    circ = np.zeros((3, 3))
    circ[1:, 1:] = -c_g * w * np.array([[0.0, -1.0], [1.0, 0.0]])   # -c_g w (e_x x gamma)
    stiff = np.diag([84000.0, 0.0, 0.0]) + circ
    # the alpha row of the gyroscopic term is the disk's y moment (theta_y contains alpha)
    gyro[0] = gyro[1]
    lam = np.linalg.eigvals(state_space(mass, damp + gyro, stiff))
    lam = lam[lam.imag > 0]
    expected = lam[np.argmin(np.abs(lam.imag / (2 * math.pi) - f_hz))]
    zeta_expected = -expected.real / abs(expected)
    assert zeta_expected == pytest.approx(0.028, abs=0.001)   # docs/design.md "2.8 %"
    sc = variant(FIG3, rotor=dict(gimbal_spring_in_lb_per_rad=0.0, structural_damping_ratio=0.01))
    models = build_pair(sc, lock_feathering=True, section_inertia=False)
    got = _pylon_root(vacuum_stability(sc, models), f_hz)
    # same physics, two derivations: agreement to the linearization error (1e-6 relative)
    assert got.imag == pytest.approx(expected.imag, rel=1e-6)
    assert got.real == pytest.approx(expected.real, rel=1e-5)


def _independent_zero_torque_pitch(speed_kt, sc):
    """Blade-element quadrature over the 17 panel centers: pitch at 0.75 R for zero torque, uniform inflow."""
    op, rotor, aero = sc.model.operating, sc.model.rotor, sc.model.aero
    rho = op.density_slug_per_ft3 / 12.0**4
    v_air = speed_kt * 1.687810 * 12.0
    r_tip = rotor.radius_in
    edges = np.linspace(aero.root_cutout_r_over_R * r_tip, r_tip, aero.panel_count + 1)
    r = 0.5 * (edges[1:] + edges[:-1])
    dr = np.diff(edges)
    rate = math.radians(rotor.twist_rate_deg_per_radius)

    def loads(theta75, inflow):
        theta = theta75 + rate * (r / r_tip - 0.75)
        axial, tangential = v_air + inflow, OMEGA * r
        phi = np.arctan2(axial, tangential)
        u2 = axial**2 + tangential**2
        lift = 0.5 * rho * u2 * rotor.chord_in * aero.lift_slope_per_rad * (theta - phi)
        drag = 0.5 * rho * u2 * rotor.chord_in * aero.drag_coefficient
        torque_absorbed = 3 * np.sum((lift * np.sin(phi) + drag * np.cos(phi)) * r * dr)
        thrust = 3 * np.sum((lift * np.cos(phi) - drag * np.sin(phi)) * dr)
        return torque_absorbed, thrust

    inflow, theta = 0.0, math.atan2(v_air, OMEGA * 0.75 * r_tip)
    for _ in range(100):
        for _ in range(50):  # secant on theta for zero torque at this inflow
            q0, _ = loads(theta, inflow)
            q1, _ = loads(theta + 1e-6, inflow)
            step = q0 / ((q1 - q0) / 1e-6)
            theta -= step
            if abs(step) < 1e-14:
                break
        _, thrust = loads(theta, inflow)
        area = math.pi * r_tip**2
        new = (2 * thrust / (rho * area)) / (2 * (v_air + math.sqrt(v_air**2 + 2 * thrust / (rho * area))))
        if abs(new - inflow) < 1e-12:
            break
        inflow = new
    return theta, thrust, inflow


@pytest.mark.parametrize("speed_kt", [40.0, 120.0])
def test_zero_torque_pitch_matches_independent_blade_element_quadrature(speed_kt):
    sc = variant(FIG3, speeds=[speed_kt])
    trim = zero_torque_trim(build_fe_rotor(sc, airframe="held"), sc, speed_kt)
    assert trim.converged
    theta75, thrust, inflow = _independent_zero_torque_pitch(speed_kt, sc)
    # The rigid single-load-path blade only feathers, so the blade-element pitch distribution is exact;
    # the trim's torque tolerance (1e-3 in-lb) over dQ/dtheta (~1e4 in-lb/rad) bounds the pitch to 1e-7
    # rad; allow 1e-6 rad.
    assert trim.pitch_075_rad == pytest.approx(theta75, abs=1e-6)
    assert trim.thrust_lb == pytest.approx(thrust, rel=1e-5, abs=1e-4)
    assert trim.inflow_in_per_s == pytest.approx(inflow, rel=1e-5, abs=1e-6)
    assert thrust < 0.0  # a windmill: drag, not thrust


def test_multiblade_matrices_are_the_same_at_every_azimuth_in_axial_flow():
    sc = variant(FIG4, speeds=[100.0])
    held, free = build_pair(sc)
    trim = zero_torque_trim(held, sc, 100.0)
    result = analyze_stability(held, free, sc, trim, coordinate_names(sc), 100.0, by_symmetry=False)
    assert len(result.station_matrices) == 12
    # Rounding noise of the residual's acceleration stage (~3e-12 of the centrifugal loads carried by the pylon
    # row) divided by the rate step makes ~1e-6 of the largest entry; a periodic coefficient (a 1/rev gimbal-blade
    # coupling left over by a wrong MBC) would be O(1).
    assert_stations_alike(result, 1e-5)


def _eigenvalues(sc):
    import solver_fem

    result = solver_fem.analyze(sc)
    lam = result.eigen["real_per_s"].to_numpy() + 1j * result.eigen["imag_rad_per_s"].to_numpy()
    return np.sort_complex(lam), result


@pytest.mark.parametrize("name,speed", [(FIG3, 120.0), (FIG6, 160.0)])
def test_rotation_reversal_leaves_eigenvalues_unchanged(name, speed):
    # Table 3 modes are symmetric or antisymmetric about the X-Y plane, so mirroring the rotor (rotation
    # -1) maps the coupled system onto itself; the rigid pylon likewise. Equality to the linearization
    # error: 1e-6 of the largest root.
    base, _ = _eigenvalues(variant(name, speeds=[speed]))
    mirrored, result = _eigenvalues(variant(name, speeds=[speed], rotor=dict(rotation=-1)))
    assert (result.trim["status"] == "converged").all()
    assert np.abs(base - mirrored).max() <= 1e-6 * np.abs(base).max()


def test_refining_trim_step_and_azimuth_stations_leaves_results_unchanged():
    base, r0 = _eigenvalues(variant(FIG3, speeds=[110.0]))
    fine, r1 = _eigenvalues(variant(FIG3, speeds=[110.0], fem=dict(trim_steps_per_rev=144, stability_azimuths=24)))
    # axial flow: the periodic solution is steady in the blade frames, so the step only enters through
    # the march's convergence; 1e-6 of the largest root is the linearization noise level
    assert np.abs(base - fine).max() <= 1e-6 * np.abs(base).max()
    assert r0.trim["commanded_collective_deg"][0] == pytest.approx(r1.trim["commanded_collective_deg"][0], abs=1e-6)


# slow: the march needs ~20 revolutions from the perturbed start (~20 s with the fe-assembled rotor)
@pytest.mark.parametrize("steps", [pytest.param(72, marks=pytest.mark.slow), pytest.param(144, marks=pytest.mark.slow)])
def test_march_from_a_perturbed_start_reaches_the_same_trim(steps):
    # The predictor only starts the march: from a start 1 deg off in collective and in blade pitch the
    # march and the collective controller must arrive at the same periodic zero-torque solution.
    sc = variant(FIG3, speeds=[100.0], fem=dict(trim_steps_per_rev=steps))
    held = build_fe_rotor(sc, airframe="held")
    reference = zero_torque_trim(held, sc, 100.0)
    start = reference.states[0].copy()
    nodes, turn = held.feathering_turn(math.radians(1.0))
    start.rotations[nodes] = turn @ start.rotations[nodes]
    trim = zero_torque_trim(held, sc, 100.0, start=(start, reference.collective_rad + math.radians(1.0)))
    assert trim.converged and trim.revolutions > 2
    # both converged to torque 1e-3 in-lb, i.e. ~1e-7 rad of collective; allow 1e-6 rad
    assert trim.collective_rad == pytest.approx(reference.collective_rad, abs=1e-6)
    assert abs(trim.torque_residual_in_lb) < sc.numerics.fem.torque_tolerance_in_lb
    assert trim.periodicity_residual < sc.numerics.fem.periodicity_tolerance


@pytest.mark.slow   # ~50 s on two loaded cores (the monodromy matrix over one revolution); solver_modal's
#                     Floquet test holds the same property in the default run
def test_floquet_matches_constant_coefficient_in_axial_flow():
    sc = variant(FIG3, speeds=[100.0], fem=dict(floquet=True))
    _, result = _eigenvalues(sc)
    e = result.eigen
    # paper: Floquet "produced results identical to the constant-coefficient approximation". The
    # monodromy comes from fourth-order Magnus steps over 72 steps in the (periodic) original
    # coordinates; measured: 6e-5 of the root's magnitude at 72 steps, 3.8e-6 at 144 (the factor 16 of
    # fourth-order truncation), so 1e-4 bounds the truncation at the paper's 72 steps.
    for _, row in e.iterrows():
        magnitude = math.hypot(row["real_per_s"], row["imag_rad_per_s"])
        assert row["floquet_real_per_s"] == pytest.approx(row["real_per_s"], abs=1e-4 * magnitude)
        assert 2 * math.pi * row["floquet_frequency_hz"] == pytest.approx(row["imag_rad_per_s"],
                                                                          abs=1e-4 * magnitude)


def test_named_gimbal_coordinates_follow_the_shared_sign_convention():
    # cases/results.py: beta_k = gimbal_1c cos psi_k + gimbal_1s sin psi_k, flap positive upstream (-X).
    for rotation in (1, -1):
        sc = variant(FIG3, rotor=dict(rotation=rotation))
        rotor = build_fe_rotor(sc, airframe="fixed")
        t = 0.123
        base = rotor.pitched_state(0.0, time_s=t)
        proj = named_projection(rotor, base, ["gimbal_1c", "gimbal_1s"])
        frame = rotor.frame_orientation(t)
        for gy, gz in ((0.01, 0.0), (0.0, 0.01)):
            # tilt the hub and its blades rigidly by gamma (shaft axes) about the hub center
            tilt = frame.T @ exp_map(np.array([0.0, gy, gz])) @ frame
            state = base.copy()
            nodes = rotor.rotor_nodes
            state.rotations[nodes] = tilt @ base.rotations[nodes]
            state.positions[nodes] = base.positions[nodes] @ tilt.T
            increment = np.zeros(rotor.model.n_dofs)
            dofs = rotor.model.node_dofs(rotor.nodes.hub)
            increment[dofs[3:]] = frame.T @ np.array([0.0, gy, gz])   # the hub's spatial rotation increment
            z = rotor.coordinate_rows(base) @ increment
            g1c, g1s = proj[:, rotor.n_airframe : rotor.n_airframe + 2] @ z[rotor.n_airframe : rotor.n_airframe + 2]
            for k, blade in enumerate(b.body for b in rotor.nodes.blades):
                psi_k = OMEGA * t + 2 * np.pi * k / 3
                arm = 48.0 * rotor.spans[k] - rotor.model.reference_positions[blade]
                tip = frame @ (state.positions[blade] + state.rotations[blade] @ arm)
                beta = math.asin(-tip[0] / 48.0)
                # small-angle reading of a 0.01 rad tilt: second-order terms ~1e-4 relative
                assert beta == pytest.approx(g1c * math.cos(psi_k) + g1s * math.sin(psi_k), abs=2e-6)
