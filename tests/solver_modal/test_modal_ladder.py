"""Verification ladder, level 2 (docs/design.md) for solver_modal, plus Floquet vs constant coefficients (level 1).

Expected values are computed here from the model's own masses and published closed forms
(reference/verification-data.md: rigid flapping blade and gimbal).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from modal_testing import subcase, variant
from pointwise_reference import instant_matrices_pointwise
from scipy.optimize import brentq

import solver_modal
from cases.constants import GRAVITY_IN_PER_S2, SLUG_PER_FT3_TO_LB_S2_PER_IN4, knots_to_in_per_s
from solver_modal import linearization as lz
from solver_modal.damping import rotor_damping_rotating
from solver_modal.geometry import build_model
from solver_modal.mbc import fixed_frame, mbc_basis
from solver_modal.trim import solve_trim

FIG3 = "fig03_single_load_path[delta3_deg=-15]"
FIG4 = "fig04_dual_load_path[delta3_deg=-15]"
FIG6 = "fig06_rigid_rotor_wing[rotor_mass_accounting=remove_lumped_mass]"

EXACT = 1e-7
"""Relative tolerance against closed forms the model should meet to round-off: its rigid-body
inertias are exact quadratures, and its only approximate derivatives are central differences
of complex-step gradients (~1e-10 relative). 1e-7 leaves margin without hiding a modeling error,
which would show at 1e-3 or more."""


def blade_flap_inertia(sc) -> float:
    """I_b = integral m r^2 dr from the hub centre to the tip (0.06 lb/in, docs/design.md mass convention)."""
    r = sc.model.rotor
    return r.weight_per_length_lb_per_in / GRAVITY_IN_PER_S2 * r.radius_in**3 / 3.0


def omega(sc) -> float:
    return sc.model.operating.rotor_speed_rpm * 2 * math.pi / 60


def bare_rotor(sc, gimbal_spring, blades=3):
    """Single load path, no section inertia (polar = 2 x diametral inertia exactly), one speed (vacuum)."""
    return variant(sc, speeds_kt=[0.0], rotor=dict(gimbal_spring_in_lb_per_rad=gimbal_spring, blade_count=blades,
                                                  section_flap_inertia_lb_s2=0.0, section_chord_inertia_lb_s2=0.0))


@pytest.mark.parametrize("blades", [3, 4, 5])
def test_gimbal_modes_in_vacuum_sit_at_nu_plus_minus_one(blades):
    spring = 12000.0 * blades          # nu about 1.3 for this rotor at 742 rpm
    sc = bare_rotor(subcase(FIG3), gimbal_spring=spring, blades=blades)
    om = omega(sc)
    i_gimbal = blades / 2 * blade_flap_inertia(sc)
    nu = math.sqrt(1 + spring / (i_gimbal * om**2))
    assert 1.2 < nu < 1.5
    res = solver_modal.analyze(sc, lock_feathering=True, lock_pylon=True, aero=False, rotor_damping=False)
    freq = np.sort(res.eigen["frequency_hz"].to_numpy())
    expected = np.array([(nu - 1) * om, (nu + 1) * om]) / (2 * math.pi)
    np.testing.assert_allclose(freq, expected, rtol=EXACT)
    np.testing.assert_allclose(res.eigen["damping_ratio"], 0.0, atol=1e-9)   # undamped: zero to round-off


def pylon_inertia(sc) -> float:
    """Rotor mass at the hub on the 48 in lever plus the mast (0.01 lb/in) about its bottom."""
    p = sc.model.airframe.rigid_pylon
    rotor_mass = sc.model.rotor.weight_per_length_lb_per_in * sc.model.rotor.radius_in \
        * sc.model.rotor.blade_count / GRAVITY_IN_PER_S2
    mast = p.mast_weight_per_length_lb_per_in * p.mast_length_in / GRAVITY_IN_PER_S2
    return rotor_mass * p.mast_length_in**2 + mast * p.mast_length_in**2 / 3


def pylon_root(res):
    e = res.eigen
    row = e.iloc[int(np.argmax(np.abs(e["shape_pylon_pitch_re"] + 1j * e["shape_pylon_pitch_im"])))]
    lam = complex(row["real_per_s"], row["imag_rad_per_s"])
    return abs(lam), -lam.real / abs(lam)


def test_rigid_pylon_in_vacuum_with_free_gimbal():
    sc = bare_rotor(subcase(FIG3), gimbal_spring=0.0)
    p = sc.model.airframe.rigid_pylon
    inertia = pylon_inertia(sc)
    assert inertia == pytest.approx(52.5, abs=0.05)   # docs/design.md: about 52.5 lb-in-s^2
    res = solver_modal.analyze(sc, lock_feathering=True, aero=False, rotor_damping=False)
    natural, zeta = pylon_root(res)
    np.testing.assert_allclose(natural, math.sqrt(p.pitch_spring_in_lb_per_rad / inertia), rtol=EXACT)
    np.testing.assert_allclose(zeta, p.pitch_damper_in_lb_s_per_rad / (2 * math.sqrt(p.pitch_spring_in_lb_per_rad
                                                                                       * inertia)), rtol=EXACT)
    assert natural / (2 * math.pi) == pytest.approx(6.37, abs=0.01)
    assert zeta == pytest.approx(0.025, abs=0.0005)


def spinning_disk_on_pylon(sc, zeta_rotor):
    """Independent 3-dof model: pylon pitch and the absolute tilt of a rigid disk (polar 2 I_D) on a
    free gimbal whose 1% rotating-frame damper acts on the tilt relative to the shaft.

    Axes: x = +Z, y = +Y, z = -X (upstream) with the rotor spinning about +z (rotation = -1 in the
    case's convention). Disk: I_D tau'' + I_P Omega tau' x z = M; gimbal moment on the disk
    M = -c (g' - Omega z x g), g = tau - (0, theta); pylon: I theta'' + C theta' + K theta = -M_y.
    """
    p = sc.model.airframe.rigid_pylon
    om = omega(sc)
    i_d = 1.5 * blade_flap_inertia(sc)
    i_p = 2 * i_d
    c = 2 * zeta_rotor * om * i_d           # the in-vacuo rotating gimbal mode sits at 1/rev when K_G = 0
    # coordinates [theta, tau_x, tau_y]; g = (tau_x, tau_y - theta)
    G = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 1.0]])
    zx = np.array([[0.0, -1.0], [1.0, 0.0]])           # z cross (x, y)
    gimbal_c = c * G.T @ G                              # generalized damping of c g'
    gimbal_k = -c * om * G.T @ zx @ G                   # and of -c Omega z x g
    M = np.diag([pylon_inertia(sc), i_d, i_d])
    C = np.zeros((3, 3))
    C[0, 0] = p.pitch_damper_in_lb_s_per_rad
    C[1:, 1:] += i_p * om * np.array([[0.0, 1.0], [-1.0, 0.0]])   # tau' x z = (tau_y', -tau_x')
    K = np.diag([p.pitch_spring_in_lb_per_rad, 0.0, 0.0])
    C, K = C + gimbal_c, K + gimbal_k
    A = np.block([[np.zeros((3, 3)), np.eye(3)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    lam, vec = np.linalg.eig(A)
    j = int(np.argmax(np.abs(vec[0]) * (lam.imag > 0)))
    return abs(lam[j]), -lam[j].real / abs(lam[j])


def test_rigid_pylon_damping_with_rotor_structural_damping():
    sc = variant(bare_rotor(subcase(FIG3), gimbal_spring=0.0), rotor=dict(rotation=-1))
    res = solver_modal.analyze(sc, lock_feathering=True, aero=False, rotor_damping=True)
    natural, zeta = pylon_root(res)
    expected_natural, expected_zeta = spinning_disk_on_pylon(sc, sc.model.rotor.structural_damping_ratio)
    np.testing.assert_allclose([natural, zeta], [expected_natural, expected_zeta], rtol=EXACT)
    assert zeta == pytest.approx(0.028, abs=0.0005)    # docs/design.md: 2.8 % with the rotor's 1 % on


def blade_element_zero_torque(sc, speed_kt):
    """Independent quadrature on the 17 panel centres: pitch at 0.75 R and thrust of the zero-torque,
    momentum-inflow state of a rigid blade with -40 deg/R twist (no flap or lag in the single load path)."""
    r, a, op = sc.model.rotor, sc.model.aero, sc.model.operating
    R = r.radius_in
    rho = op.density_slug_per_ft3 * SLUG_PER_FT3_TO_LB_S2_PER_IN4
    om = omega(sc)
    V = knots_to_in_per_s(speed_kt)
    edges = np.linspace(a.root_cutout_r_over_R * R, R, a.panel_count + 1)
    x, dx = 0.5 * (edges[1:] + edges[:-1]), np.diff(edges)
    twist = np.radians(r.twist_rate_deg_per_radius) * (x / R - 0.75)

    def loads(pitch075, v):
        up, ut = V + v, om * x
        phi = np.arctan2(up, ut)
        cl = a.lift_slope_per_rad * (pitch075 + twist - phi)
        q = 0.5 * rho * (up**2 + ut**2) * r.chord_in * dx
        thrust = r.blade_count * np.sum(q * (cl * np.cos(phi) - a.drag_coefficient * np.sin(phi)))
        torque = r.blade_count * np.sum(q * (cl * np.sin(phi) + a.drag_coefficient * np.cos(phi)) * x)
        return thrust, torque

    def inflow(pitch075):
        v = 0.0
        for _ in range(200):
            thrust, _ = loads(pitch075, v)
            v = thrust / (2 * rho * math.pi * R**2 * (V + v))
        return v

    phi075 = math.atan2(V, om * 0.75 * R)          # zero torque lies within a few degrees of the inflow angle
    pitch = brentq(lambda p: loads(p, inflow(p))[1], phi075 - 0.2, phi075 + 0.2, xtol=1e-15)
    return pitch, loads(pitch, inflow(pitch))[0]


@pytest.mark.parametrize("speed_kt", [30.0, 90.0, 150.0])
def test_zero_torque_collective_matches_blade_element_quadrature(speed_kt):
    # the trim is converged past its default tolerance (1e-10 of the torque scale, about 1e-5 in-lb, which
    # leaves ~1e-7 lb of thrust) so that the comparison measures the model, not where Newton stopped
    sc = variant(subcase(FIG3), speeds_kt=[speed_kt], numerics=dict(trim_tolerance=1e-13))
    trim = solver_modal.analyze(sc).trim.iloc[0]
    pitch, thrust = blade_element_zero_torque(sc, speed_kt)
    assert trim["status"] == "converged"
    # both solve the same sums to round-off; 1e-7 deg and 1e-7 lb are far below any modeling difference
    assert trim["pitch_075_deg"] == pytest.approx(math.degrees(pitch), abs=1e-7)
    assert trim["thrust_lb"] == pytest.approx(thrust, abs=1e-7)
    assert abs(trim["torque_residual_in_lb"]) < 1e-6


def linearized(name, speed_kt, **options):
    sc = variant(subcase(name), speeds_kt=[speed_kt])
    model = build_model(sc, **options)
    num = sc.numerics.modal
    trim = solve_trim(model, model.speeds_in_per_s[0], num.trim_max_harmonic, num.trim_azimuths,
                      num.trim_tolerance, num.trim_max_iterations)
    lin = lz.blade_linearization(model, trim)
    c_rot = rotor_damping_rotating(model, lin)
    return model, lin, c_rot


@pytest.mark.parametrize("name", [FIG3, FIG4, FIG6])
def test_multiblade_matrices_are_the_same_at_every_azimuth_in_axial_flow(name):
    model, lin, c_rot = linearized(name, 120.0)
    psi0 = 2 * math.pi * np.arange(12) / 12
    Mf, Cf, Kf = fixed_frame(model, *lz.mixed_matrices(model, lin, c_rot, psi0), psi0)
    for X in (Mf, Cf, Kf):
        # periodic terms of an axisymmetric rotor in axial flow cancel exactly; 1e-10 of the matrix norm
        # is round-off of the 12 rotations and sums
        assert np.max(np.abs(X - X.mean(0))) <= 1e-10 * np.max(np.abs(X))


def mbc_round_trip(N):
    B, Bd, Bdd, Binv = mbc_basis(N, np.array([0.3]), 1.0)
    return Binv[0] @ B[0]


@pytest.mark.parametrize("blades", [2, 3, 4, 5, 6])
def test_mbc_transform_and_inverse(blades):
    np.testing.assert_allclose(mbc_round_trip(blades), np.eye(blades), atol=1e-14)


def eigenvalues(result):
    e = result.eigen.sort_values(["speed_kt", "root"])
    return e["real_per_s"].to_numpy() + 1j * e["imag_rad_per_s"].to_numpy()


@pytest.mark.parametrize("name,speeds", [(FIG3, [60.0, 130.0]), (FIG6, [100.0, 170.0])])
def test_reversing_rotation_leaves_eigenvalues_unchanged(name, speeds):
    sc = variant(subcase(name), speeds_kt=speeds)
    plus = eigenvalues(solver_modal.analyze(sc))
    minus = eigenvalues(solver_modal.analyze(variant(sc, rotor=dict(rotation=-1))))
    # the mirror map is exact; 1e-8 of the spectral radius covers the round-off of the assembly
    np.testing.assert_allclose(minus, plus, atol=1e-8 * np.max(np.abs(plus)))


def test_more_trim_harmonics_leave_results_unchanged():
    sc = variant(subcase(FIG4), speeds_kt=[60.0, 140.0])
    base = solver_modal.analyze(sc)
    fine = solver_modal.analyze(variant(sc, numerics=dict(trim_max_harmonic=3, trim_azimuths=36)))
    assert set(fine.trim["status"]) == {"converged"}
    # in axial flow the higher harmonics vanish, so trim and roots agree to the trim tolerance
    np.testing.assert_allclose(fine.trim["commanded_collective_deg"], base.trim["commanded_collective_deg"],
                               atol=1e-8)
    lam = eigenvalues(base)
    np.testing.assert_allclose(eigenvalues(fine), lam, atol=1e-7 * np.max(np.abs(lam)))


def test_floquet_agrees_with_constant_coefficients_in_axial_flow():
    sc = variant(subcase(FIG3), speeds_kt=[60.0, 130.0], numerics=dict(floquet=True))
    e = solver_modal.analyze(sc).eigen
    cc = e["real_per_s"].to_numpy() + 1j * e["imag_rad_per_s"].to_numpy()
    fl = e["floquet_real_per_s"].to_numpy() + 1j * e["floquet_imag_rad_per_s"].to_numpy()
    # the monodromy of the rotating-blade (non-MBC) system, by fourth-order Magnus steps (144 per rev),
    # carries an integration error ~1e-7 of the spectral radius (the feathering roots sit near 10/rev);
    # a wrong MBC or averaging would show at 1e-3 or more
    np.testing.assert_allclose(fl, cc, atol=1e-6 * np.max(np.abs(cc)))


def test_pitch_link_geometry_at_30_deg_collective():
    """docs/design.md: at 30 deg collective the effective delta3 is about -17.5 deg and the control
    stiffness about 0.72 of its zero-collective value."""
    from solver_modal.trim import spring_hessian

    blade = build_model(subcase(FIG3)).rotor.blade

    def feather_and_flap_terms(collective):
        return spring_hessian(blade, np.array([collective]), np.zeros(2), collective)
    # remove the pitch-bearing spring: keep the link's own stiffness
    k_bearing = blade.feather_spring
    h0 = feather_and_flap_terms(0.0)
    h30 = feather_and_flap_terms(math.radians(30))
    ratio = (h30[2, 2] - k_bearing) / (h0[2, 2] - k_bearing)
    # flap of blade 0 is a tilt about -y (blade axes): coupling d(theta)/d(beta) = H[theta, tilt_y] / H[theta, theta]
    coupling30 = h30[2, 1] / (h30[2, 2] - k_bearing)
    coupling0 = h0[2, 1] / (h0[2, 2] - k_bearing)
    # the case's delta3 is met exactly at zero collective (both link ends on the horn circle)
    assert math.degrees(-math.atan(coupling0)) == pytest.approx(-15.0, abs=1e-6)
    assert math.degrees(-math.atan(coupling30)) == pytest.approx(-17.5, abs=0.15)  # "about" in docs/design.md
    assert ratio == pytest.approx(0.72, abs=0.01)


def test_failed_trim_is_a_row_not_an_exception():
    sc = variant(subcase(FIG3), speeds_kt=[60.0, 90.0], numerics=dict(trim_max_iterations=1))
    res = solver_modal.analyze(sc)
    assert list(res.trim["status"].str.startswith("failed")) == [True, True]
    assert res.eigen.empty


def test_out_of_scope_features_are_refused_by_name():
    from cases import UnsupportedFeature

    sc = subcase(FIG6)
    rigid_link = dataclasses.replace(sc.model.rotor.pitch_link, stiffness_lb_per_in=math.inf)
    with pytest.raises(UnsupportedFeature, match="rigid pitch link"):
        solver_modal.analyze(variant(sc, rotor=dict(pitch_link=rigid_link)))


@pytest.mark.parametrize("name", [FIG3, FIG4, FIG6])
@pytest.mark.parametrize("rotating", [False, True])
def test_summed_moment_matrices_equal_the_point_by_point_equations(name, rotating):
    """The fast form (blade moments sandwiched between hub columns) is algebra on the same sums."""
    model, lin, _ = linearized(name, 140.0)
    psi = np.linspace(0.0, 2 * math.pi, 7)
    kw = dict(rotating_gimbal=True, aero_on=False, blade_offset=psi[::-1]) if rotating else {}
    fast = lz.instant_matrices(model, lin, psi, **kw)
    slow = instant_matrices_pointwise(model, lin, psi, **kw)
    for a, b in zip(fast, slow):
        # the same sums in a different order: agreement to round-off of the largest entry
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-11 * np.max(np.abs(b)))


def test_floquet_with_massless_feathering_is_refused_up_front():
    """Constant coefficients condense the massless feathering (test_modal_massless_feathering.py); the monodromy
    matrix has no state for it."""
    from cases import UnsupportedFeature

    sc = variant(subcase(FIG3), rotor=dict(section_flap_inertia_lb_s2=0.0, section_chord_inertia_lb_s2=0.0),
                 numerics=dict(floquet=True))
    with pytest.raises(UnsupportedFeature, match="massless feathering"):
        solver_modal.analyze(sc)


@pytest.mark.parametrize("rotation", [1, -1])
def test_gimbal_whirl_directions_follow_the_azimuth_convention(rotation):
    """With beta_k = g1c cos psi_k + g1s sin psi_k, a tilt whirling with the rotor (the (nu + 1)/rev
    mode) has g1s = -i g1c for a root exp(+i omega t); the (nu - 1)/rev mode whirls against it."""
    sc = variant(bare_rotor(subcase(FIG3), gimbal_spring=36000.0), rotor=dict(rotation=rotation))
    e = solver_modal.analyze(sc, lock_feathering=True, lock_pylon=True, aero=False, rotor_damping=False).eigen
    e = e.sort_values("frequency_hz")
    ratio = ((e["shape_gimbal_1s_re"] + 1j * e["shape_gimbal_1s_im"])
             / (e["shape_gimbal_1c_re"] + 1j * e["shape_gimbal_1c_im"])).to_numpy()
    np.testing.assert_allclose(ratio, [1j, -1j], atol=1e-9)   # exact circular whirl, round-off only
