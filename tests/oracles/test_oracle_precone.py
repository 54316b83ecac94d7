"""The oracle's static flattening of a preconed blade: limits, two strong-form solutions, the link, Table 4 values.

Measured values for the solvers' tests (Table 4 blade, 742 RPM, delta3 -15
deg, in vacuo, hub and swashplate held, the loads precone creates; degree
20, converged to 1e-8 or better; the module docstring of
rotating_blade_oracle, "Precone", for the definitions):

    precone  collective  tip flap w(R)  tip slope w'(R)  tip coning  horn pitch  tip twist    link force
    deg      deg         in             rad              deg (hub)   deg         deg          lb
    2.5       0          -1.713745      -0.0371873       0.3703059   0.8663899   -1.049e-06   0.8693439
    2.5      40          -1.713534      -0.03718256      0.3705772   1.086885     1.738e-07   0.9118205
    5.0       0          -3.446740      -0.07479324      0.7226273   1.742826    -2.121e-06   1.757724
    5.0      40          -3.446647      -0.07479107      0.7227508   2.009224     2.822e-07   1.706608

The blade flattens: the soft yoke gives way to the normal component of the
centrifugal force and the tip tangent keeps 15% of the precone; the cuff
pitches nose up (the horn point, inboard of the yoke's bending, rises as the
cuff flaps down, and the link holds it). The tip twist relative to the horn
station is tiny (GJ 1e9 lb-in^2). Tip lag v is of order 5e-4 in, set by
weak couplings (see test_table4_measured_values).
"""

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg
from rotating_blade_oracle import (
    RotatingCantilever,
    Table4Blade,
    coned_axes,
    pitch_link_geometry,
    rotating_cantilever_static_coning,
    table4_static_coning,
)
from strong_form_shooting import coned_static_deflection

RPM = 742.0  # Table 1
SCALARS = ("tip_flap_in", "tip_flap_slope_rad", "tip_z_in", "tip_lag_v_in", "horn_pitch_deg", "tip_twist_deg",
           "link_force_lb")


def _scalars(result):
    return np.array([getattr(result, name) for name in SCALARS])


def test_no_rotation_no_flattening():
    # Omega = 0: no centrifugal load, so no deflection at all and the coning is
    # the precone exactly (the solvers' nonrotating check).
    still = table4_static_coning(0.0, 5.0, 40.0)
    assert np.all(_scalars(still) == 0.0), still
    assert still.tip_coning_deg == 5.0
    np.testing.assert_allclose(still.tip_height_in, 48.0 * np.sin(np.radians(5.0)), rtol=1e-15)
    # Slow rotation: the load grows like Omega^2 while the stiffness is still
    # nearly the structure's, so the deflection scales with Omega^2. The
    # centrifugal stiffening, (13.81 / 5.454)^2 - 1 = 5.4 times the flap
    # stiffness at full speed (flap 1 at 742 and 0 RPM), is 2.2e-3 of it at 2%
    # and 5.4e-4 at 1%: the ratio moves by their difference (measured 1.6e-3).
    slow, slower = (table4_static_coning(RPM * f, 5.0).tip_flap_in for f in (0.02, 0.01))
    assert abs(4.0 * slower / slow - 1.0) < 3e-3, (slow, slower)


@pytest.mark.parametrize("collective_deg", [0.0, 40.0])
def test_zero_precone_no_deflection(collective_deg):
    # Without precone every load this function applies vanishes identically.
    assert np.all(_scalars(table4_static_coning(RPM, 0.0, collective_deg)) == 0.0)


def test_flap_strong_form_by_collocation():
    # The brief's strong form for a uniform, isotropic cantilever without
    # section inertia, coned at the hub centre (root offset e):
    #   EI w'''' - (c^2 T w')' - m Omega^2 s^2 w = -m Omega^2 s c x,  T = m Omega^2 (R^2 - x^2) / 2,
    # clamped at e, free at R (EI w'' = 0, EI w''' - c^2 T w' = 0), solved by
    # scipy's collocation (solve_bvp), nothing shared with the Ritz solution.
    e, R, m, EI, speed, beta = 0.1, 1.0, 1.0, 1.0, 5.0, np.radians(10.0)
    c, s = np.cos(beta), np.sin(beta)

    def rhs(x, y):  # y = (w, w', M = EI w'', V = M' - c^2 T w')
        tension = c**2 * 0.5 * m * speed**2 * (R**2 - x**2)
        return np.vstack([y[1], y[2] / EI, y[3] + tension * y[1], m * speed**2 * (s**2 * y[0] - s * c * x)])

    def ends(root, tip):
        return np.array([root[0], root[1], tip[2], tip[3]])

    mesh = np.linspace(e, R, 201)
    collocated = scipy.integrate.solve_bvp(rhs, ends, mesh, np.zeros((4, mesh.size)), tol=1e-9, max_nodes=100000)
    assert collocated.success, collocated.message
    beam = RotatingCantilever(tip_radius=R, mass_per_length=m, flap_stiffness=EI, chord_stiffness=EI,
                              torsion_stiffness=1.0, root_radius=e)
    ritz = rotating_cantilever_static_coning(beam, speed, beta)
    x = np.linspace(e, R, 10)
    w = ritz.evaluate("beam", x, "w")[:, 0]
    slope = ritz.evaluate("beam", x, "w", 1)[:, 0]
    scale = np.abs(w).max()
    # solve_bvp's fourth-order collocation at residual tolerance 1e-9 (the
    # mesh it refines to, 630 nodes, costs 0.04 s): measured agreement 3e-13
    # of the largest deflection, so 1e-9 bounds the collocation error alone.
    np.testing.assert_allclose(w, collocated.sol(x)[0], atol=1e-9 * scale)
    np.testing.assert_allclose(slope, collocated.sol(x)[1], atol=1e-9 * np.abs(slope).max())
    # Untwisted, isotropic, no section inertia: nothing loads lag or twist.
    for field_name in ("v", "phi"):
        assert np.abs(ritz.evaluate("beam", x, field_name)).max() < 1e-14 * scale
    # And the blade flattens: the tip moves toward the plane of rotation.
    assert w[-1] < 0.0


def test_coupled_static_coning_against_shooting():
    # Twisted (-0.5 rad over the span), pitched, anisotropic (EI_c = 5 EI_f),
    # soft in torsion, hub offset, large section inertias (radius of gyration
    # 0.1 L), lambda = 4, precone 10 deg: every term of the coned energy
    # matters (without the section terms' O(beta) cross terms the tip twist
    # changes by 108%, the lag by 2e-4; without their O(beta^2) changes, by
    # 1.4% and 5e-4). The shooting solution
    # takes its section terms from matrix products of the rotation, not from
    # the oracle's expanded scalars; measured agreement 6e-13 of each field's
    # largest value, so 1e-9 is far from both solutions' errors.
    beam = RotatingCantilever(tip_radius=1.0, mass_per_length=1.0, flap_stiffness=1.0, chord_stiffness=5.0,
                              torsion_stiffness=0.05, flap_section_inertia=0.002, chord_section_inertia=0.01,
                              root_radius=0.1, root_pitch_rad=0.3, twist_rate_rad_per_length=-0.5)
    speed, beta = 4.0, np.radians(10.0)
    x = np.linspace(0.1, 1.0, 7)
    shot = coned_static_deflection(beam, speed, beta, x)
    ritz = rotating_cantilever_static_coning(beam, speed, beta)
    fields = (("v", 0), ("v", 1), ("w", 0), ("w", 1), ("phi", 0))
    for row, (field_name, derivative) in zip(shot, fields):
        computed = ritz.evaluate("beam", x, field_name, derivative)[:, 0]
        scale = np.abs(row).max()
        assert scale > 1e-3, (field_name, derivative, scale)  # each field is loaded
        np.testing.assert_allclose(computed, row, atol=1e-9 * scale, err_msg=f"{field_name}^({derivative})")


def _exact_stretch_rate(link, axes, swashplate_end, u, theta):
    """d/d epsilon of the exact link length after a rigid motion epsilon (u, theta) of the cuff, at 0.

    u and theta in coned axes, at the cuff node (2.5 in); the horn point goes
    to node + epsilon u + exp(epsilon [theta x]) arm. Complex step: exact to
    rounding.
    """
    h = 1e-30
    turn = scipy.linalg.expm(1j * h * np.cross(theta, np.eye(3)).T)  # turn @ a = a + i h theta x a + ...
    horn = axes @ (np.array([2.5, 0.0, 0.0]) + 1j * h * u + turn @ link.horn_arm_in)
    gap = horn - swashplate_end
    return np.sqrt(np.sum(gap * gap)).imag / h


def _linear_stretch(link, u, theta):
    """The oracle's first-order stretch (its PointTerms) for that motion: v, w = u_y, u_z, theta = (phi, -w', v')."""
    value = {("v", 0): u[1], ("v", 1): theta[2], ("w", 0): u[2], ("w", 1): -theta[1], ("phi", 0): theta[0]}
    return sum(t.coefficient * value[(t.field, t.derivative)] for t in link.stretch_terms(2.5))


@pytest.mark.parametrize("collective_deg", [0.0, 40.0])
def test_pitch_link_under_precone(collective_deg):
    blade, beta = Table4Blade(), np.radians(5.0)
    axes = coned_axes(beta)
    link = pitch_link_geometry(blade, np.radians(collective_deg), np.radians(-15.0), precone_rad=beta)
    # The design document: horn point 0.7 in along the coned span, 2.6 in
    # chordwise (on the -15 deg circle, 0.0031 in away); the swashplate end
    # (hub frame) directly below the zero-collective horn point, on the shaft line.
    flat = pitch_link_geometry(blade, 0.0, np.radians(-15.0), precone_rad=beta)
    np.testing.assert_allclose(flat.horn_point_in, [0.7, -2.6, 0.0], atol=3.2e-3)
    below = axes @ flat.horn_point_in
    swashplate_end = np.array([below[0], below[1], link.swashplate_z_in])
    horn = axes @ link.horn_point_in
    # Unstrained at the reference, pointing from the swashplate end to the horn.
    np.testing.assert_allclose(np.linalg.norm(horn - swashplate_end), 12.0, rtol=1e-14)
    np.testing.assert_allclose(axes @ link.link_direction, (horn - swashplate_end) / 12.0, atol=1e-15)
    # The first-order stretch against the exact length under rigid cuff
    # motions (axial translation excluded: the oracle's cuff moves axially only
    # at second order). Both are first-order exact: rounding only, 1e-13.
    rng = np.random.default_rng(7)
    for _ in range(5):
        u, theta = np.array([0.0, *rng.normal(size=2)]), rng.normal(size=3)
        exact = _exact_stretch_rate(link, axes, swashplate_end, u, theta)
        np.testing.assert_allclose(_linear_stretch(link, u, theta), exact, rtol=1e-13, atol=1e-13)
    if collective_deg == 0.0:
        # Parallel to the shaft: (sin b, 0, cos b) in coned axes. A rigid turn
        # of the cuff about the shaft moves the horn point normal to it: no
        # stretch, which needs the tilt term (without it: c s y_h = -0.23 in/rad).
        np.testing.assert_allclose(link.link_direction, [np.sin(beta), 0.0, np.cos(beta)], atol=1e-15)
        shaft = np.array([np.sin(beta), 0.0, np.cos(beta)])
        u = np.cross(shaft, [2.5, 0.0, 0.0])
        assert abs(_linear_stretch(link, u, shaft)) < 1e-15
        assert abs(_exact_stretch_rate(link, axes, swashplate_end, u, shaft)) < 1e-14


def test_table4_converges():
    # Spectral convergence (the frequencies converge to 1e-11 by degree 14):
    # degree 16 -> 20 -> 24 moves every reported value by <= 2e-9 relative
    # (the tiny tip lag; the rest 1e-10), measured; 1e-8 is the bound.
    results = [_scalars(table4_static_coning(RPM, 5.0, 40.0, degree=d)) for d in (16, 20, 24)]
    for coarse in results[:2]:
        np.testing.assert_allclose(coarse, results[2], rtol=1e-8)


# The oracle's own flap 1 at 0 and 742 RPM (module docstring's fan, Hz): the
# share of flap stiffness that is centrifugal, 1 - (5.454 / 13.812)^2 = 0.844.
FLAP_1_HZ_STILL, FLAP_1_HZ_742 = 5.45368, 13.81225
CENTRIFUGAL_SHARE = 1.0 - (FLAP_1_HZ_STILL / FLAP_1_HZ_742) ** 2


def test_table4_flattening_is_linear_in_sin_cos():
    # Linear theory: the load is proportional to sin b cos b, and the stiffness
    # changes with b at second order (tension x cos^2 b, softening x sin^2 b),
    # so d / (s c) = d_0 (1 + q b^2 + ...). Measured q: tip flap 1.640 and
    # 1.656 at 2.5 and 5 deg, slope 1.642 and 1.658, horn pitch 1.630 and
    # 1.677: the same within 3%. The O(b) stiffness changes (section cross
    # terms, link tilt) are small beside q b^2 (1.3% at 5 deg): removed, they
    # move the horn pitch by 1.4e-3 and 2.7e-4, the tip flap by 4e-5 and 2e-7.
    def per_sin_cos(precone_deg):
        b = np.radians(precone_deg)
        r = table4_static_coning(RPM, precone_deg)
        return np.array([r.tip_flap_in, r.tip_flap_slope_rad, r.horn_pitch_deg]) / (np.sin(b) * np.cos(b))

    limit = per_sin_cos(0.01)  # its own higher-order terms are below 1e-6
    q = {p: (per_sin_cos(p) / limit - 1.0) / np.radians(p) ** 2 for p in (2.5, 5.0)}
    message = f"second-order coefficients q: {q}"
    assert np.all(np.abs(q[5.0] / q[2.5] - 1.0) < 0.03), message
    # A rigid blade on a flap spring: d ~ 1 / (k + K_cf cos 2b), so q = 2 x the
    # centrifugal share of the flap stiffness (1.688 from flap 1); the elastic
    # blade (flexure, not hinge) is 3% below it.
    assert np.all(np.abs(q[2.5] / (2.0 * CENTRIFUGAL_SHARE) - 1.0) < 0.06), message
    # The same rigid blade keeps a fraction k / (k + K_cf) = (5.454 / 13.812)^2
    # = 0.156 of the precone at the tip; the elastic blade keeps 0.148 (5% off).
    kept = table4_static_coning(RPM, 2.5).tip_coning_deg / 2.5
    assert abs(kept / (1.0 - CENTRIFUGAL_SHARE) - 1.0) < 0.08, kept


# Measured (degree 20): the module docstring of this file. (precone, collective)
# in deg -> tip flap (in), tip slope (rad), tip coning (deg), horn pitch (deg),
# tip twist (deg), link force (lb).
MEASURED_742 = {
    (2.5, 0.0): (-1.713745, -0.0371873, 0.3703059, 0.8663899, -1.049e-06, 0.8693439),
    (2.5, 40.0): (-1.713534, -0.03718256, 0.3705772, 1.086885, 1.738e-07, 0.9118205),
    (5.0, 0.0): (-3.446740, -0.07479324, 0.7226273, 1.742826, -2.121e-06, 1.757724),
    (5.0, 40.0): (-3.446647, -0.07479107, 0.7227508, 2.009224, 2.822e-07, 1.706608),
}
# Converged to 1e-8 (test_table4_converges): the tolerance is the printed
# rounding, half a unit of the 7th significant digit (the 4th for the twist).
MEASURED_RTOL = (1e-6, 1e-6, 1e-6, 1e-6, 1e-3, 1e-6)


@pytest.mark.parametrize("precone_deg, collective_deg", list(MEASURED_742))
def test_table4_measured_values(precone_deg, collective_deg):
    r = table4_static_coning(RPM, precone_deg, collective_deg)
    computed = (r.tip_flap_in, r.tip_flap_slope_rad, r.tip_coning_deg, r.horn_pitch_deg, r.tip_twist_deg,
                r.link_force_lb)
    message = f"precone {precone_deg}, collective {collective_deg}: {r._replace(deflection=None)}"
    for value, expected, rtol in zip(computed, MEASURED_742[precone_deg, collective_deg], MEASURED_RTOL):
        np.testing.assert_allclose(value, expected, rtol=rtol, err_msg=message)
    beta = np.radians(precone_deg)
    assert r.tip_coning_deg == precone_deg + np.degrees(np.arctan(r.tip_flap_slope_rad))
    np.testing.assert_allclose(r.tip_z_in, r.tip_flap_in * np.cos(beta), rtol=1e-15)
    np.testing.assert_allclose(r.tip_height_in, 48.0 * np.sin(beta) + r.tip_z_in, rtol=1e-15)
    # Tip lag: weak couplings only (section inertias, the link's tilt), < 1e-3 in.
    assert abs(r.tip_lag_v_in) < 1e-3, message


# The gap between a difference of full static states and the coning part, at
# 5 deg precone: measured relative 2.5e-5 (tip flap and slope) and 1.0e-3
# (horn pitch) at collective 0, 2.7e-3 and 5.4e-3 at 40 deg (where the
# unconed loads pitch the blade 2.9 deg); tip lag 1.1e-3 and 8.4e-3 in
# (absolute: the coning's own lag is smaller). Bounds 1.5 x those.
GAP_BOUNDS = {
    0.0: dict(tip_flap_in=3.8e-5, tip_flap_slope_rad=3.8e-5, horn_pitch_deg=1.5e-3, tip_lag_v_in=1.7e-3),
    40.0: dict(tip_flap_in=4.1e-3, tip_flap_slope_rad=4.1e-3, horn_pitch_deg=8.1e-3, tip_lag_v_in=1.3e-2),
}


@pytest.mark.parametrize("collective_deg", list(GAP_BOUNDS))
def test_against_a_difference_of_full_static_states(collective_deg):
    # A solver with the whole static problem reports its state at b less its
    # state at zero precone. With the unconed loads (propeller moment, bearing
    # pitch springs preloaded by the collective) the oracle computes the same;
    # at zero precone they are static_preload_estimate's (module docstring:
    # -0.238 deg and 5.56 lb at collective 0, three digits).
    if collective_deg == 0.0:
        unconed = table4_static_coning(RPM, 0.0, unconed_loads=True)
        assert abs(unconed.horn_pitch_deg + 0.238) < 5e-4 and abs(unconed.link_force_lb - 5.56) < 5e-3, unconed
    full = {b: _scalars(table4_static_coning(RPM, b, collective_deg, unconed_loads=True)) for b in (0.0, 5.0)}
    coning = _scalars(table4_static_coning(RPM, 5.0, collective_deg))
    # The gap: the unconed loads' response to the O(b) stiffness changes
    # (link tilt, section cross terms).
    gap = dict(zip(SCALARS, full[5.0] - full[0.0] - coning))
    message = f"gap {gap}"
    for name, bound in GAP_BOUNDS[collective_deg].items():
        size = abs(gap[name]) if name == "tip_lag_v_in" else abs(gap[name] / coning[SCALARS.index(name)])
        assert size < bound, f"{name}: {size} >= {bound}; {message}"
