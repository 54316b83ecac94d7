"""Undersling and precone in solver_fem: the symmetric top on the gimbal, the trim that the blade
plane's place on the shaft cannot change, the preconed blade flattening against the independent static
rotating-beam solution (tests/oracles), rotation reversal with the blades moved off the pivot and coned, and
the geometry itself (where the nodes, horn and swashplate end sit)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from rotor_testing import blade_oracle, variant

import solver_fem
from cases import resolve
from cases.constants import GRAVITY_IN_PER_S2
from cases.results import coordinate_names
from solver_fem.blade_measures import steady_elastic_measures
from solver_fem.fe_rotor import build_fe_rotor
from solver_fem.rotor_layout import E_X
from solver_fem.stability import analyze_stability
from solver_fem.trim import quasi_static_predictor, set_flight, steady_trim, vacuum_equilibrium, zero_torque_trim

table4_static_coning = blade_oracle().table4_static_coning

FIG3 = "fig03_single_load_path[delta3_deg=-15]"
FIG4 = "fig04_dual_load_path[delta3_deg=-15]"
FIG7 = "fig07_elastic_rotor"
FAN_742 = "fan_elastic_blade[rotor_speed_rpm=742.0]"
OMEGA = 742.0 * math.pi / 30.0


# ----- geometry --------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", [FIG3, FIG4, FIG7])
def test_blades_hang_from_the_hub_center_coned_and_the_link_stays_parallel_to_the_shaft(name):
    """docs/design.md elastic stage: every blade point at hub center + r e_r, the hub center -u e_X from the pivot,
    e_r coned upstream by the precone; horn point 0.7 in along the coned span and 2.6 in chordwise (delta3 -15:
    on the circle through them, rotor_layout / pitch_link), the swashplate end L = 12 in straight aft of it."""
    u, precone = -1.92, math.radians(5.0)
    rotor = build_fe_rotor(variant(name, rotor=dict(undersling_in=u, precone_deg=5.0)))
    m = rotor.model
    center = m.reference_positions[rotor.nodes.hub]
    assert center == pytest.approx([-u, 0.0, 0.0], abs=1e-15)
    assert m.reference_positions[rotor.nodes.shaft] == pytest.approx([0.0, 0.0, 0.0], abs=1e-15)
    for k, blade in enumerate(rotor.nodes.blades):
        span = rotor.spans[k]
        assert span @ E_X == pytest.approx(-math.sin(precone), abs=1e-15)     # upstream: toward -X
        assert rotor.leads[k] @ E_X == pytest.approx(0.0, abs=1e-15)
        arms = m.reference_positions[blade.all] - center
        # on the coned span line (rounding of the node placement only)
        assert np.abs(arms - np.outer(arms @ span, span)).max() < 1e-13
    links = rotor.control.links
    horn = (m.reference_positions[links.node_ids[:, 0]]
            + np.einsum("kij,kj->ki", m.reference_rotations[links.node_ids[:, 0]], links.offset_a))
    swash = m.reference_positions[links.node_ids[:, 1]] + links.offset_b
    geometry = rotor.control.geometry
    expected_horn = center + geometry.spanwise_in * rotor.spans - geometry.chordwise_in * rotor.leads
    assert horn == pytest.approx(expected_horn, abs=1e-13)
    assert swash - horn == pytest.approx(np.outer(np.ones(3), 12.0 * E_X), abs=1e-13)


def test_collective_keeps_the_link_length_with_precone():
    """The swashplate travel for a collective (pitch_link: the coned horn pitching about the coned axis, the
    swashplate end moving along the shaft) leaves the link unstrained when the blade turns by that collective."""
    sc = variant(FIG7, rotor=dict(undersling_in=-0.96, precone_deg=5.0))
    rotor = build_fe_rotor(sc, airframe="held")
    links = rotor.control.links
    for theta in (0.3, 0.8):
        rotor.set_collective(theta)
        state = rotor.pitched_state(theta)
        ids = links.node_ids
        length = links.length(state.positions[ids], state.rotations[ids], np.arange(ids.shape[0]))
        # closed-form travel against the fe geometry: rounding only
        assert length == pytest.approx(links.free_length, abs=1e-12)


# ----- undersling: the symmetric top on the gimbal ---------------------------------------------------------------
def bare_rotor(undersling_in: float, spring: float):
    """Fig. 3's rotor as lines of mass (no section inertia, feathering locked, no structural damping) on a rigid
    support, in vacuum (air loads off), with the gimbal spring given."""
    return variant(FIG3, speeds=[0.0], rotor=dict(undersling_in=undersling_in, gimbal_spring_in_lb_per_rad=spring,
                                                  structural_damping_ratio=0.0))


def solver_gimbal_frequencies_hz(sc) -> np.ndarray:
    options = dict(lock_feathering=True, section_inertia=False)
    held, free = (build_fe_rotor(sc, airframe="fixed", **options) for _ in range(2))
    set_flight(held, sc, 0.0, 0.0, aero=False)
    state, *_ = quasi_static_predictor(held, sc, 0.0, 0.0, solve_collective=False)
    trim = steady_trim(held, sc, 0.0, state, 0.0)
    names = [n for n in coordinate_names(sc) if n != "pylon_pitch"]
    result = analyze_stability(held, free, sc, trim, names, 0.0, aero=False)
    assert np.all(np.abs(result.eigenvalues.real) < 1e-6 * OMEGA)      # undamped: a gyroscopic system
    return np.unique(np.round(np.abs(result.eigenvalues.imag) / (2 * math.pi), 9))


def symmetric_top_frequencies_hz(sc) -> np.ndarray:
    """Derived here. The bare rotor is a symmetric top about the pivot: N lines of mass m from the hub center to
    R, the hub center u along the shaft from the pivot. Polar inertia C = N m R^3 / 3; diametral inertia about
    the pivot A = A0 + M u^2 with A0 = C / 2 (N >= 3 blades in the plane: sum of r^2 sin^2 psi_k = N / 2 r^2)
    and M = N m R (parallel axes, every point u along the shaft). A tilt (gamma_y + i gamma_z) e^{i w t} whirling
    at w in the fixed frame, the rotor spinning at Omega, with the gimbal spring K: A w^2 - C Omega w - K = 0
    (nutation the positive root, precession the negative one). With u = 0, A = C / 2 and the roots are
    (1 +- nu) Omega with nu^2 = 1 + K / (A0 Omega^2): docs/design.md's statement. With u != 0, A != C / 2: no
    rotating-frame frequency nu makes both roots nu +- 1 per rev; what replaces it is this quadratic, whose
    roots in the rotating frame, w -+ Omega, are no longer equal."""
    r = sc.model.rotor
    m = r.weight_per_length_lb_per_in / GRAVITY_IN_PER_S2
    n, radius, u = r.blade_count, r.radius_in, r.undersling_in
    polar = n * m * radius**3 / 3.0
    diametral = polar / 2.0 + n * m * radius * u * u
    k = r.gimbal_spring_in_lb_per_rad
    root = math.sqrt((polar * OMEGA) ** 2 + 4.0 * diametral * k)
    return np.sort(np.abs([(polar * OMEGA + root), (polar * OMEGA - root)]) / (2.0 * diametral)) / (2 * math.pi)


@pytest.mark.parametrize("undersling_in", [-1.92, -0.96, 0.96, 1.92])
def test_undersling_gimbal_frequencies_follow_the_symmetric_top(undersling_in):
    # 36000 in-lb/rad puts nu near 1.3 (both whirl roots far from zero). Exact model: the rigid-body inertias
    # are 32-point Gauss quadratures of polynomials (exact) and the constant-coefficient system is exact in
    # vacuum; only the central-difference linearization (~1e-9 relative) separates the numbers: 1e-7 as in
    # the ladder's nu +- 1 test (measured 3.6e-8).
    sc = bare_rotor(undersling_in, 36000.0)
    np.testing.assert_allclose(solver_gimbal_frequencies_hz(sc), symmetric_top_frequencies_hz(sc), rtol=1e-7)


def test_undersling_lowers_the_nutation_frequency_evenly_by_about_one_percent_at_4_percent_radius():
    """The expected figure with the case's own 25 in-lb/rad gimbal spring: the nutation root drops by 0.951 %
    (closed form: 24.7363 -> 24.5011 Hz) at u = -4 % R, the same for +4 % R (only u^2 enters A)."""
    base, under, over = (solver_gimbal_frequencies_hz(bare_rotor(u, 25.0)) for u in (0.0, -1.92, 1.92))
    # mirror images of each other about the pivot plane: equal to the linearization noise (~1e-9)
    np.testing.assert_allclose(under, over, rtol=1e-8)
    change = under[-1] / base[-1] - 1.0
    expected = symmetric_top_frequencies_hz(bare_rotor(-1.92, 25.0))[-1] / symmetric_top_frequencies_hz(
        bare_rotor(0.0, 25.0))[-1] - 1.0
    assert expected == pytest.approx(-0.00951, abs=5e-6)            # the closed form's own value, 4 digits
    assert change == pytest.approx(expected, abs=1e-7)                # linearization noise on a 1 % change


# ----- undersling: axial-flow trim -------------------------------------------------------------------------------
@pytest.mark.parametrize("name", [FIG3, FIG4, FIG7])
def test_undersling_leaves_the_axial_flow_trim_unchanged(name):
    """In axial flow the blades see the same air and the same centrifugal field wherever the blade plane sits
    along the shaft, and the gimbal stays untilted: the trim is the same configuration moved along X."""
    results = []
    for u in (0.0, -1.92):
        sc = variant(name, speeds=[120.0], rotor=dict(undersling_in=u))
        held = build_fe_rotor(sc, airframe="held")
        trim = zero_torque_trim(held, sc, 120.0)
        assert trim.converged
        state = trim.states[0]
        arms = state.positions[held.rotor_nodes] - held.model.reference_positions[held.nodes.hub]
        results.append((trim, arms))
    (base, base_arms), (moved, moved_arms) = results
    # the same Newton and march on the same equations (only the reference positions differ): agreement to
    # the trim's convergence (increments below 1e-11, torque 1e-3 in-lb on ~1e4 in-lb of blade torque)
    assert moved.collective_rad == pytest.approx(base.collective_rad, rel=1e-8, abs=1e-10)
    assert moved.pitch_075_rad == pytest.approx(base.pitch_075_rad, rel=1e-8, abs=1e-10)
    assert moved.thrust_lb == pytest.approx(base.thrust_lb, rel=1e-7, abs=1e-6)
    assert np.abs(moved_arms - base_arms).max() < 1e-8


# ----- precone: the blade flattens -------------------------------------------------------------------------------
def vacuum_measures(precone_deg: float, rpm: float = 742.0, undersling_in: float = 0.0) -> dict:
    sc = variant(FAN_742, rotor=dict(precone_deg=precone_deg, undersling_in=undersling_in),
                 operating=dict(rotor_speed_rpm=rpm))
    held = build_fe_rotor(sc, airframe="held")
    trim = vacuum_equilibrium(held, sc, 0.0)
    assert trim.converged, trim.status
    return steady_elastic_measures(held, trim.states[0])


def test_at_a_crawling_rotor_speed_the_coning_is_the_precone():
    """Nothing bends a coned blade that does not turn. At 0.1 % of 742 RPM the flattening (growing as Omega^2,
    the yoke's own stiffness holding it) is 2.7e-5 deg (the oracle: 2.72e-5 deg), so the coning equals the
    precone to 1e-4 deg."""
    measures = vacuum_measures(5.0, rpm=0.742)
    assert measures["coning_deg"] == pytest.approx(5.0, abs=1e-4)


@pytest.mark.parametrize("precone_deg,nonlinear", [(2.5, 0.002), (5.0, 0.008)])
def test_the_coned_blade_flattens_like_the_independent_static_solution(precone_deg, nonlinear):
    """Against the Rayleigh-Ritz oracle's linear static solution of the preconed Table 4 blade at 742 RPM
    (tests/oracles, table4_static_coning, with the unconed loads, so that both are the whole static state;
    the outer bearing axially rigid along the yoke tip's axis, as rotor_joints puts it). The soft yoke gives
    way: the tip keeps about 15 % of the precone. The oracle is linear; its own estimate of the nonlinear
    share (a rigid blade on a spring flattening as much) is 0.20 % at 2.5 deg and 0.79 % at 5 deg, the bound
    here with a 25 % margin. Measured: this model flattens 0.14 % and 0.57 % less (a quadratic in the
    precone: no linear part, 12 to 40 elements move it < 1e-5); tip flap 0.13 % and 0.52 % less."""
    oracle = table4_static_coning(742.0, precone_deg, unconed_loads=True, outer_bearing_axis="yoke")
    measures = vacuum_measures(precone_deg)
    flattening = precone_deg - measures["coning_deg"]
    expected = precone_deg - oracle.tip_coning_deg
    assert measures["coning_deg"] < precone_deg
    assert abs(flattening / expected - 1.0) < 1.25 * nonlinear, (flattening, expected)
    assert abs(measures["tip_flap_in"] / oracle.tip_z_in - 1.0) < 1.25 * nonlinear


def test_undersling_leaves_the_vacuum_coning_unchanged():
    # the centrifugal field about the shaft is the same at every point along it: rounding only
    coned, moved = vacuum_measures(5.0), vacuum_measures(5.0, undersling_in=-1.92)
    for key in ("coning_deg", "tip_flap_in", "tip_twist_deg"):
        assert moved[key] == pytest.approx(coned[key], rel=1e-9, abs=1e-12), key


# ----- rotation reversal -----------------------------------------------------------------------------------------
def _eigenvalues(sc):
    result = solver_fem.analyze(sc)
    assert (result.trim["status"] == "converged").all()
    lam = result.eigen["real_per_s"].to_numpy() + 1j * result.eigen["imag_rad_per_s"].to_numpy()
    return np.sort_complex(lam)


@pytest.mark.parametrize("name,speed,rotor", [
    (FIG3, 150.0, dict(undersling_in=-1.92, precone_deg=2.5)),
    (FIG4, 120.0, dict(undersling_in=0.96, precone_deg=5.0)),
    pytest.param(FIG7, 150.0, dict(undersling_in=0.96, precone_deg=5.0), marks=pytest.mark.slow),
])
def test_reversing_rotation_leaves_eigenvalues_unchanged_with_undersling_and_precone(name, speed, rotor):
    # the mirror about the X-Y plane maps the rotor (coned, moved along the shaft) and the rigid pylon / Table
    # 3 modes onto themselves; equality to the linearization error, 1e-6 of the largest root (as the ladder)
    base = _eigenvalues(variant(name, speeds=[speed], rotor=rotor))
    mirrored = _eigenvalues(variant(name, speeds=[speed], rotor=dict(rotor, rotation=-1)))
    assert np.abs(base - mirrored).max() <= 1e-6 * np.abs(base).max()


# ----- Figs. 11 and 12 (C81 tables and unsteady aerodynamics: skipped until solver_fem runs them) ---------------
def _paper_member_or_skip(member_id: str):
    (sc,) = resolve(member_id)
    try:
        build_fe_rotor(sc, airframe="held")
    except solver_fem.UnsupportedFeature as exc:
        pytest.skip(f"solver_fem does not run {member_id} yet: {exc}")
    return sc


@pytest.mark.slow
@pytest.mark.parametrize("figure,members,paper", [
    ("fig11_undersling[undersling_in={}]", (0.0, -0.96, -1.92, 0.96, 1.92), (174.0, 183.0, 196.0, 169.0, 168.0)),
    ("fig12_precone[precone_deg={}]", (0.0, 2.5, 5.0), (183.0, 176.0, 169.0)),
])
def test_undersling_and_precone_move_the_flutter_speed_the_way_the_paper_says(figure, members, paper, tools):
    """The paper: undersling raises the wing-beam flutter speed, oversling lowers it; precone lowers it. The
    signs of the changes from the first member are the check (the values are reported, not tuned: the
    substitute airfoil tables shift every absolute value)."""
    speeds = []
    for value in members:
        sc = _paper_member_or_skip(figure.format(value))
        speeds.append(tools.flutter_speed(tools.follow(solver_fem.analyze(sc), "wing_beam")))
    assert None not in speeds, speeds
    for speed, reference in zip(speeds[1:], paper[1:]):
        assert np.sign(speed - speeds[0]) == np.sign(reference - paper[0]), (speeds, paper)
