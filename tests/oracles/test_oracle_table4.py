"""The oracle on the paper's Table 4 blade: converged frequencies, limits, geometry and what it leaves out."""

from dataclasses import replace

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg
from rotating_blade_oracle import (
    PointTerm,
    RitzModel,
    Segment,
    Spring,
    Table4Blade,
    constant,
    linear,
    pitch_link_geometry,
    solve_modes,
    static_preload_estimate,
    table4_blade_frequencies,
)

RPM = 742.0  # Table 1
PER_REV_HZ = RPM / 60.0
LABELS = ("flap 1", "lag 1", "torsion 1", "flap 2", "lag 2", "flap 3", "lag 3", "flap 4")

# The module docstring's tables (Hz, degree 20, printed to 6 decimals). The
# oracle is converged to 1e-10 there (test_table4_converges), so a relative
# 1e-6 only allows the printed rounding and catches any change of the model.
PRINTED = 1e-6
TABLE_742 = {
    0.0: (13.81225, 15.875624, 101.221876, 259.623835, 317.649145, 594.247793, 843.274493, 1149.271551),
    20.0: (13.80607, 15.879292, 94.561582, 259.313097, 318.083735, 592.844131, 845.938205, 1145.957851),
}
FAN = {  # percent of 742 RPM: (flap 1, lag 1, torsion 1, flap 2, lag 2), collective 0
    0: (5.45368, 15.64364, 100.488671, 254.050482, 316.223567),
    10: (5.59999, 15.646013, 100.496351, 254.110429, 316.237875),
    20: (6.017537, 15.653125, 100.519345, 254.289698, 316.280793),
    30: (6.655257, 15.664956, 100.55751, 254.586592, 316.352301),
    40: (7.456572, 15.681473, 100.610616, 254.998354, 316.452369),
    50: (8.37429, 15.702633, 100.678356, 255.521268, 316.58095),
    60: (9.373888, 15.728376, 100.760353, 256.150789, 316.737989),
    70: (10.431445, 15.758633, 100.85618, 256.881696, 316.923416),
    80: (11.530612, 15.793324, 100.965371, 257.708256, 317.137149),
    90: (12.660158, 15.832354, 101.087436, 258.624391, 317.379094),
    100: (13.81225, 15.875624, 101.221876, 259.623835, 317.649145),
    110: (14.98132, 15.923029, 101.368193, 260.700283, 317.947184),
    120: (16.163584, 15.974213, 101.525901, 261.847519, 318.273082),
}


def _table(modes):
    return "\n".join(
        f"  {label:10s} {f:12.6f} Hz {f / PER_REV_HZ:8.4f}/rev  KE flap/lag/torsion {s[0]:.3f}/{s[1]:.3f}/{s[2]:.3f}"
        for label, f, s in zip(modes.labels, modes.frequencies_hz, modes.kinetic_energy_shares)
    )


def _by_label(modes, *labels):
    return np.array([modes.frequencies_hz[modes.labels.index(label)] for label in labels])


@pytest.mark.parametrize("collective_deg", [0.0, 20.0])
def test_table4_at_742_rpm(collective_deg):
    modes = table4_blade_frequencies(RPM, collective_deg, n_modes=8)
    message = f"Table 4 blade, {RPM} RPM, collective {collective_deg} deg:\n{_table(modes)}"
    assert modes.labels == LABELS, message
    np.testing.assert_allclose(modes.frequencies_hz, TABLE_742[collective_deg], rtol=PRINTED, err_msg=message)
    # Each mode belongs clearly to its family (smallest largest-share measured 0.994).
    assert np.all(modes.kinetic_energy_shares.max(axis=1) > 0.99), message


def test_table4_converges():
    # The brief: the frequency of interest changes by less than 1e-7 on
    # refinement. Degrees 20 (default) and 28 (measured change 1e-11).
    default = table4_blade_frequencies(RPM, n_modes=8)
    finer = table4_blade_frequencies(RPM, n_modes=8, degree=28)
    change = np.abs(finer.frequencies_hz / default.frequencies_hz - 1.0)
    assert finer.labels == default.labels
    assert change.max() < 1e-7, f"degree 20 -> 28: {dict(zip(default.labels, change))}"


def test_table4_fan():
    rows = []
    for percent, expected in FAN.items():
        modes = table4_blade_frequencies(RPM * percent / 100.0, n_modes=6)
        computed = _by_label(modes, "flap 1", "lag 1", "torsion 1", "flap 2", "lag 2")
        row = "  ".join(f"{label} {f:10.4f}" for label, f in zip(modes.labels, modes.frequencies_hz))
        rows.append(f"  {percent:3d}%  {row}")
        np.testing.assert_allclose(computed, expected, rtol=PRINTED, err_msg="fan, Hz:\n" + "\n".join(rows))
    flap = np.array([v[0] for v in FAN.values()])
    lag = np.array([v[1] for v in FAN.values()])
    # Centrifugal stiffening raises both, flap far more (its tension term is not
    # offset by the in-plane softening -m Omega^2 v^2).
    assert np.all(np.diff(flap) > 0) and np.all(np.diff(lag) > 0)
    assert flap[-1] / flap[0] > 2.5 and lag[-1] / lag[0] < 1.05


def test_yoke_chord_stiffness_sets_the_lag_mode():
    # The paper (Fig. 14 text): the rotating lag frequency falls below 1/rev
    # (soft in-plane) when the yoke chord stiffness is reduced to 40% of the
    # baseline, and stays above 1/rev at 60%.
    lag = {s: _by_label(table4_blade_frequencies(RPM, n_modes=3, yoke_chord_stiffness_scale=s), "lag 1")[0] / PER_REV_HZ
           for s in (0.4, 0.6, 0.8, 0.9, 1.0, 1.2)}
    assert lag[0.4] < 1.0 < lag[0.6], f"lag 1 in /rev: {lag}"
    assert np.all(np.diff(list(lag.values())) > 0), f"lag 1 in /rev: {lag}"


def _rigid_feathering_hz(rotor_speed_rpm, collective_deg, delta3_deg=-15.0):
    """Hand formula: rigid cuff/blade feathering on the link, both bearings' pitch springs, propeller moment.

    omega^2 = (k_link a^2 + 2 k_theta + Omega^2 int (I_c - I_f) cos 2 alpha dx) / int (I_f + I_c) dx
    over the cuff (half section inertias) and the blade; a = d(stretch)/d(pitch)
    of the link at the collective.
    """
    blade = Table4Blade()
    theta = np.radians(collective_deg)
    link = pitch_link_geometry(blade, theta, np.radians(delta3_deg))
    e, arm = link.link_direction, link.horn_arm_in
    a = e[2] * arm[1] - e[1] * arm[2]  # e . (e_x x arm)
    speed = rotor_speed_rpm * np.pi / 30.0
    i_f, i_c = blade.flap_section_inertia_lb_s2, blade.chord_section_inertia_lb_s2
    cuff_length = blade.outer_bearing_station_in - blade.inner_bearing_station_in
    cos_integral = 0.5 * cuff_length * np.cos(2 * theta) + scipy.integrate.quad(
        lambda x: np.cos(2 * (theta + blade.blade_twist_rad(x))), blade.outer_bearing_station_in, blade.radius_in
    )[0]
    stiffness = (
        blade.pitch_link_stiffness_lb_per_in * a**2
        + 2 * blade.bearing_rotational_stiffness_in_lb_per_rad
        + speed**2 * (i_c - i_f) * cos_integral
    )
    inertia = (i_f + i_c) * (0.5 * cuff_length + blade.radius_in - blade.outer_bearing_station_in)
    return np.sqrt(stiffness / inertia) / (2 * np.pi)


@pytest.mark.parametrize("rotor_speed_rpm, collective_deg", [(0.0, 0.0), (RPM, 0.0), (RPM, 20.0)])
def test_stiff_structure_tends_to_rigid_feathering(rotor_speed_rpm, collective_deg):
    # Every EI and GJ and the bearings' lateral springs x 1e3 and x 1e4: the
    # cuff/blade becomes a rigid body on the yoke whose only soft motion is
    # feathering on the link, the bearing pitch springs and the propeller
    # moment. The oracle's torsion mode must approach the hand formula like
    # the remaining compliance, 1 / scale (measured 1.4e-4 and 1.0e-5).
    hand = _rigid_feathering_hz(rotor_speed_rpm, collective_deg)
    gaps = []
    for scale in (1e3, 1e4):
        modes = table4_blade_frequencies(
            rotor_speed_rpm, collective_deg, n_modes=3, beam_stiffness_scale=scale,
            bearing_lateral_stiffness_lb_per_in=90000.0 * scale,
        )
        assert modes.labels[0] == "torsion 1", modes.labels
        gaps.append(modes.frequencies_hz[0] / hand - 1.0)
    message = f"hand formula {hand:.6f} Hz, relative gaps at x1e3, x1e4: {gaps}"
    assert abs(gaps[1]) < 2e-5, message
    assert 5.0 < gaps[0] / gaps[1] < 20.0, message


def _rigid_cuff_blade_hz(rotor_speed_rpm, collective_deg, delta3_deg=-15.0):
    """Hand model: the cuff/blade as one rigid body on the two bearings and the link, the yoke rigid.

    Coordinates (v0, w0, zeta, beta, phi): v = v0 + zeta (x - 2.5),
    w = w0 + beta (x - 2.5), phi uniform. The module docstring's energies for
    these motions: the bearings' lateral springs on v, w at 2.5 and 7.5 in
    and rotational springs on zeta, beta, phi; the link on its stretch; the
    cuff's compression and the blade's tension on zeta^2 + beta^2; in-plane
    softening; the section terms. Integrals by adaptive quadrature.
    """
    blade = Table4Blade()
    theta, speed2 = np.radians(collective_deg), (rotor_speed_rpm * np.pi / 30.0) ** 2
    m = blade.mass_per_length_lb_s2_per_in2
    i_f, i_c = blade.flap_section_inertia_lb_s2, blade.chord_section_inertia_lb_s2
    x_i, x_o, R = blade.inner_bearing_station_in, blade.outer_bearing_station_in, blade.radius_in
    pieces = (  # (from, to, mass per length, section-inertia factor, section angle, axial force / Omega^2)
        (x_i, x_o, m / 2, 0.5, lambda x: theta, lambda x: -0.25 * m * (x**2 - x_i**2)),
        (x_o, R, m, 1.0, lambda x: theta + blade.blade_twist_rad(x), lambda x: 0.5 * m * (R**2 - x**2)),
    )

    def integral(f, a, b):
        return scipy.integrate.quad(f, a, b, epsabs=1e-13, epsrel=1e-13)[0]

    M, K = np.zeros((5, 5)), np.zeros((5, 5))
    for a, b, mass, factor, angle, force in pieces:
        moments = [integral(lambda x, k=k, mass=mass: mass * (x - x_i) ** k, a, b) for k in range(3)]
        s_yy = integral(lambda x, factor=factor, angle=angle:
                        factor * (i_c * np.cos(angle(x)) ** 2 + i_f * np.sin(angle(x)) ** 2), a, b)
        s_zz = integral(lambda x, factor=factor, angle=angle:
                        factor * (i_f * np.cos(angle(x)) ** 2 + i_c * np.sin(angle(x)) ** 2), a, b)
        s_yz = integral(lambda x, factor=factor, angle=angle:
                        factor * (i_c - i_f) * np.sin(angle(x)) * np.cos(angle(x)), a, b)
        propeller = integral(lambda x, factor=factor, angle=angle:
                             factor * (i_c - i_f) * np.cos(2 * angle(x)), a, b)
        tension = integral(force, a, b)
        rigid = np.array([[moments[0], moments[1]], [moments[1], moments[2]]])
        for translation, rotation in ((0, 2), (1, 3)):
            M[np.ix_([translation, rotation], [translation, rotation])] += rigid
        M[2, 2] += s_yy
        M[3, 3] += s_zz
        M[2, 3] += s_yz
        M[3, 2] += s_yz
        M[4, 4] += factor * (i_f + i_c) * (b - a)
        K[np.ix_([0, 2], [0, 2])] -= speed2 * rigid  # in-plane softening
        K[2, 2] += speed2 * tension
        K[3, 3] += speed2 * (tension - s_zz)
        K[2, 3] -= 0.5 * speed2 * s_yz
        K[3, 2] -= 0.5 * speed2 * s_yz
        K[4, 4] += speed2 * propeller
    for translation, rotation in ((0, 2), (1, 3)):
        for lever in (0.0, x_o - x_i):
            g = np.zeros(5)
            g[translation], g[rotation] = 1.0, lever
            K += blade.bearing_lateral_stiffness_lb_per_in * np.outer(g, g)
    K[[2, 3, 4], [2, 3, 4]] += 2 * blade.bearing_rotational_stiffness_in_lb_per_rad
    link = pitch_link_geometry(blade, theta, np.radians(delta3_deg))
    e_y, e_z = link.link_direction[1:]
    a_x, a_y, a_z = link.horn_arm_in
    g = np.array([e_y, e_z, e_y * a_x, e_z * a_x, e_z * a_y - e_y * a_z])
    K += blade.pitch_link_stiffness_lb_per_in * np.outer(g, g)
    return np.sqrt(scipy.linalg.eigh(K, M, eigvals_only=True)) / (2 * np.pi)


@pytest.mark.parametrize("rotor_speed_rpm, collective_deg", [(0.0, 0.0), (RPM, 0.0), (RPM, 20.0)])
def test_stiff_beams_tend_to_the_rigid_cuff_blade_on_its_bearings(rotor_speed_rpm, collective_deg):
    # Every EI and GJ x 1e5 and x 1e6, bearings and link as in Table 2 / 4: the
    # five lowest modes (rigid cuff/blade rocking and translating on the
    # bearings, feathering on the link) approach the hand model like the beams'
    # remaining compliance, 1 / scale (measured gaps <= 1.3e-3 and 1.3e-4).
    hand = _rigid_cuff_blade_hz(rotor_speed_rpm, collective_deg)
    gaps = [
        table4_blade_frequencies(rotor_speed_rpm, collective_deg, n_modes=5, beam_stiffness_scale=scale).frequencies_hz
        / hand - 1.0
        for scale in (1e5, 1e6)
    ]
    message = f"hand model {hand} Hz, relative gaps at x1e5 {gaps[0]}, x1e6 {gaps[1]}"
    assert np.abs(gaps[1]).max() < 2e-4, message
    assert np.all((5.0 < gaps[0] / gaps[1]) & (gaps[0] / gaps[1] < 20.0)), message


def _merged_single_beam(blade):
    """The limit of rigid bearings at zero collective: yoke and cuff as one beam 2.5-7.5 in.

    Stiffnesses, masses and section inertias of yoke and cuff add (both at
    section angle 0; the cuff is isotropic), and the axial forces add to the
    whole outboard centrifugal force m Omega^2 (48^2 - x^2) / 2: the
    dual-load-path split (cuff in compression, the outer bearing's load in
    the yoke) must sum to it. The link acts on this beam at 2.5 in.
    """
    m = blade.mass_per_length_lb_s2_per_in2
    i_f, i_c = blade.flap_section_inertia_lb_s2, blade.chord_section_inertia_lb_s2
    yoke_flap = linear(0.0, 36000.0, 7.5, 5040.0)
    yoke_chord = linear(0.0, 288000.0, 7.5, 100800.0)

    def force(x):
        return 0.5 * m * (48.0**2 - np.asarray(x, dtype=float) ** 2)

    def piece(x_start, x_end, flap, chord, torsion, angle):
        return Segment("beam", x_start, x_end, constant(m), flap, chord, torsion, constant(i_f), constant(i_c),
                       angle, force)

    segments = (
        piece(0.0, 2.5, yoke_flap, yoke_chord, constant(1.008e7), constant(0.0)),
        piece(2.5, 7.5, lambda x: yoke_flap(x) + 1.728e6, lambda x: yoke_chord(x) + 1.728e6,
              constant(1.008e7 + 1.008e9), constant(0.0)),
        piece(7.5, 48.0, constant(1.44e7), constant(1.44e7), constant(1.008e9), blade.blade_twist_rad),
    )
    link = pitch_link_geometry(blade, 0.0, np.radians(-15.0))
    terms = tuple(replace(t, member="beam") for t in link.stretch_terms(2.5))
    clamp = tuple((PointTerm(1.0, "beam", 0.0, f, d),) for f, d in (("v", 0), ("v", 1), ("w", 0), ("w", 1), ("phi", 0)))
    return RitzModel(segments, (Spring(blade.pitch_link_stiffness_lb_per_in, terms),), (), clamp)


@pytest.mark.parametrize("rotor_speed_rpm", [0.0, RPM])
def test_rigid_bearings_tend_to_the_merged_single_beam(rotor_speed_rpm):
    # Bearings' lateral springs x 1e4 and x 1e5 (rotational x 1e6 and x 1e7):
    # flap 1 and lag 1 approach the merged beam like the bearings' compliance,
    # 1 / scale (measured gaps 8.6e-5 / 5.2e-4 and 8.6e-6 / 5.2e-5 at rest).
    # Higher modes do not: between the bearings the soft yoke still bends on
    # its own (flap 3 stays 1% away).
    merged = solve_modes(_merged_single_beam(Table4Blade()), rotor_speed_rpm * np.pi / 30.0, 20, 2)
    gaps = []
    for scale in (1e4, 1e5):
        modes = table4_blade_frequencies(
            rotor_speed_rpm, n_modes=2, bearing_lateral_stiffness_lb_per_in=90000.0 * scale,
            bearing_rotational_stiffness_in_lb_per_rad=57.296 * 100 * scale,
        )
        assert modes.labels == merged.labels == ("flap 1", "lag 1"), (modes.labels, merged.labels)
        gaps.append(modes.frequencies_hz / merged.frequencies_hz - 1.0)
    message = f"merged beam {merged.frequencies_hz} Hz, gaps at x1e4 {gaps[0]}, x1e5 {gaps[1]}"
    assert np.abs(gaps[1]).max() < 1e-4, message
    assert np.all((5.0 < gaps[0] / gaps[1]) & (gaps[0] / gaps[1] < 20.0)), message


def test_scaling_every_stiffness_scales_nonrotating_frequencies():
    # Without rotation frequency^2 is stiffness over inertia: every stiffness
    # x 1e3 multiplies every frequency by sqrt(1e3). Conditioning costs a few
    # digits at this spread (1e7 between link and blade torsion), so 1e-8.
    scale = 1e3
    base = table4_blade_frequencies(0.0, n_modes=8)
    stiff = table4_blade_frequencies(
        0.0, n_modes=8, beam_stiffness_scale=scale, bearing_lateral_stiffness_lb_per_in=90000.0 * scale,
        bearing_rotational_stiffness_in_lb_per_rad=57.296 * scale, pitch_link_stiffness_lb_per_in=558.33 * scale,
    )
    np.testing.assert_allclose(stiff.frequencies_hz, np.sqrt(scale) * base.frequencies_hz, rtol=1e-8)


def test_pitch_link_geometry():
    blade = Table4Blade()
    flat = pitch_link_geometry(blade, 0.0, np.radians(-15.0))
    # Zero collective: link along the shaft, swashplate end 12 in aft; horn
    # point on the circle about the shaft through the paper's (0.7, -2.6), at
    # exactly -15 deg: (r sin 15, -r cos 15) = (0.6969, -2.6008), within 0.0031
    # in of the paper's point; the arm starts at the cuff node at 2.5 in.
    r = np.hypot(0.7, 2.6)
    np.testing.assert_allclose(flat.link_direction, [0.0, 0.0, 1.0], atol=1e-15)
    np.testing.assert_allclose(flat.swashplate_z_in, -12.0, atol=1e-12)
    on_circle = [r * np.sin(np.radians(15.0)), -r * np.cos(np.radians(15.0)), 0.0]
    np.testing.assert_allclose(flat.horn_point_in, on_circle, atol=1e-14)
    np.testing.assert_allclose(flat.horn_point_in, [0.7, -2.6, 0.0], atol=3.2e-3)
    np.testing.assert_allclose(flat.horn_arm_in, flat.horn_point_in - [2.5, 0.0, 0.0], atol=1e-15)
    # At 30 deg of collective the design document quotes delta3 about -17.5 deg
    # and a control stiffness about 0.72 of its zero-collective value (two and
    # three digits, so half a unit of the last one).
    pitched = pitch_link_geometry(blade, np.radians(30.0), np.radians(-15.0))
    swashplate_end = [flat.horn_point_in[0], flat.horn_point_in[1], pitched.swashplate_z_in]
    np.testing.assert_allclose(np.linalg.norm(pitched.horn_point_in - swashplate_end), 12.0, rtol=1e-12)

    def pitch_arm(link):
        e, arm = link.link_direction, link.horn_arm_in
        return e[2] * arm[1] - e[1] * arm[2]

    ratio = (pitch_arm(pitched) / pitch_arm(flat)) ** 2
    # Pitch-flap coupling of a rigid flap beta about the hub centre with the
    # link held: beta moves the horn point along the link by e_z x_h beta.
    tan_delta3 = pitched.link_direction[2] * pitched.horn_point_in[0] / pitch_arm(pitched)
    assert abs(ratio - 0.72) < 0.005, ratio
    assert abs(np.degrees(np.arctan(tan_delta3)) + 17.5) < 0.05, np.degrees(np.arctan(tan_delta3))


def test_mode_shapes_are_mass_normalized_and_meet_the_conditions():
    modes = table4_blade_frequencies(RPM, n_modes=8)
    shapes = modes.shapes
    # Clamped at the hub centre.
    for field_name, derivative in (("v", 0), ("v", 1), ("w", 0), ("w", 1), ("phi", 0)):
        np.testing.assert_allclose(shapes.evaluate("yoke", 0.0, field_name, derivative), 0.0, atol=1e-9)
    # The rigid cuff/blade joint: displacement and slope continuous at 7.5 in.
    left = shapes.evaluate("cuff_blade", 7.5 - 1e-9, "w", 1)
    right = shapes.evaluate("cuff_blade", 7.5 + 1e-9, "w", 1)
    np.testing.assert_allclose(left, right, atol=1e-6)
    # Sign: the dominant field's largest excursion is positive; flap 1 lifts the tip.
    assert shapes.evaluate("cuff_blade", 48.0, "w")[0, 0] > 0.0
    # Lag 1: the blade's in-plane tip motion dominates; the twisted sections'
    # inertia couples a little flap in (measured tip w / v = 2.6e-3).
    tip_v, tip_w = shapes.evaluate("cuff_blade", 48.0, "v")[0, 1], shapes.evaluate("cuff_blade", 48.0, "w")[0, 1]
    assert abs(tip_v) > 100 * abs(tip_w), (tip_v, tip_w)
    np.testing.assert_allclose(modes.kinetic_energy_shares.sum(axis=1), 1.0, rtol=1e-12)


def test_overrides_are_checked():
    with pytest.raises(TypeError):
        table4_blade_frequencies(RPM, yoke_chord_stiffnes_scale=0.8)
    with pytest.raises(ValueError, match="outer_bearing_axis"):
        table4_blade_frequencies(RPM, outer_bearing_axis="blade")


@pytest.mark.parametrize("collective_deg", [0.0, 20.0])
def test_what_the_straight_state_leaves_out(collective_deg):
    # The oracle linearizes about the straight state and drops the first-order
    # loads (propeller moment of the twisted sections, bearing pitch springs
    # preloaded by theta_c). Their sizes, measured (module docstring):
    estimate = static_preload_estimate(RPM, collective_deg)
    torsion = estimate.labels.index("torsion 1")
    others = np.delete(np.arange(len(estimate.labels)), torsion)
    message = (
        f"collective {collective_deg}: static pitch at horn {np.degrees(estimate.static_pitch_at_horn_rad):.3f} deg, "
        f"link force {estimate.static_link_force_lb:.2f} lb, relative shifts for {estimate.labels}:\n"
        f"  static pitch {estimate.shift_static_pitch}\n  parametrization {estimate.shift_rotation_parametrization}\n"
        f"  bearing preload {estimate.shift_bearing_preload}\n  outer-bearing axis {estimate.shift_outer_bearing_axis}"
    )
    # Static pitch: nose down 0.24 deg at zero collective, 1.13 deg at 20 deg;
    # it moves torsion 1 by 2.6e-5 and 7.8e-3 (the horn arm turns), the rest
    # by at most 1.6e-4.
    assert abs(estimate.shift_static_pitch[torsion]) < (5e-5 if collective_deg == 0.0 else 1e-2), message
    assert np.abs(estimate.shift_static_pitch[others]).max() < 2e-4, message
    # Second-order terms of the dropped loads: at most 1.1e-6 and 3.4e-7.
    assert np.abs(estimate.shift_rotation_parametrization).max() < 2e-6, message
    assert np.abs(estimate.shift_bearing_preload).max() < 1e-6, message
    # Not a dropped load but a convention: an outer bearing rigid along a
    # body-fixed axis instead of hub x stiffens lag 1 by 0.27%, flap 3 by 0.11%.
    assert np.abs(estimate.shift_outer_bearing_axis).max() < 3e-3, message
