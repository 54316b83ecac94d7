"""Undersling and precone in solver_modal: closed forms for the gimballed rotor in vacuum, invariants of
the trim, and the rotation-reversal symmetry with the blades moved off the gimbal pivot and coned."""

from __future__ import annotations

import functools
import math
import sys
from pathlib import Path

import numpy as np
import pytest
from modal_testing import subcase, variant
from test_modal_fig07 import crossing, energy_shares

import solver_modal
from cases.constants import GRAVITY_IN_PER_S2

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "oracles"))
from rotating_blade_oracle import table4_static_coning  # noqa: E402

FIG3 = "fig03_single_load_path[delta3_deg=-15]"
FIG7 = "fig07_elastic_rotor"
EXACT = 1e-7
"""As in the ladder tests: the rigid-body inertias are exact quadratures and the second derivatives central
differences of complex-step gradients (~1e-10); a modeling error would show at 1e-3 or more."""


def bare_rotor(undersling_in: float, spring: float | None = None):
    """Fig. 3's rotor as lines of mass (no section inertia, feathering locked) on a rigid support, in vacuum;
    its own gimbal spring (25 in-lb/rad) unless another is given (36000 puts nu near 1.3, so that both whirl
    frequencies are well away from zero)."""
    rotor = dict(section_flap_inertia_lb_s2=0.0, section_chord_inertia_lb_s2=0.0, undersling_in=undersling_in)
    if spring is not None:
        rotor["gimbal_spring_in_lb_per_rad"] = spring
    return variant(subcase(FIG3), speeds_kt=[0.0], airframe=dict(model="fixed"), rotor=rotor)


def gimbal_frequencies_hz(sc) -> np.ndarray:
    """Fixed-frame gimbal whirl frequencies of the spinning rotor on its gimbal spring K: the rotor is a
    symmetric top about the pivot, polar inertia C = N m R^3 / 3 (lines of mass from the hub centre), diametral
    inertia A = C / 2 + M u^2 (parallel axes: every blade point sits u along the shaft from the pivot, M = N m R
    the rotor mass). In the fixed frame a tilt whirling at omega obeys A omega^2 - C Omega omega - K = 0
    (nutation the positive root, precession the negative one). With u = 0, A = C / 2 and the roots are
    Omega (1 +- nu), nu^2 = 1 + K / (A Omega^2), the rotating-frame statement; with u != 0 there is no such
    rotating-frame form (A != C / 2) and the quadratic replaces it."""
    r = sc.model.rotor
    m = r.weight_per_length_lb_per_in / GRAVITY_IN_PER_S2
    N, R, u = r.blade_count, r.radius_in, r.undersling_in
    C = N * m * R**3 / 3.0
    A = C / 2.0 + N * m * R * u * u
    om = sc.model.operating.rotor_speed_rpm * 2 * math.pi / 60
    K = r.gimbal_spring_in_lb_per_rad
    disc = math.sqrt((C * om) ** 2 + 4 * A * K)
    return np.sort(np.abs([(C * om + disc) / (2 * A), (C * om - disc) / (2 * A)])) / (2 * math.pi)


def solver_gimbal_frequencies_hz(sc) -> np.ndarray:
    res = solver_modal.analyze(sc, lock_feathering=True, aero=False, rotor_damping=False)
    return np.sort(res.eigen["frequency_hz"].to_numpy())


@pytest.mark.parametrize("undersling_in", [-1.92, -0.96, 0.96, 1.92])
def test_undersling_gimbal_frequencies_follow_the_symmetric_top(undersling_in):
    sc = bare_rotor(undersling_in, spring=36000.0)
    np.testing.assert_allclose(solver_gimbal_frequencies_hz(sc), gimbal_frequencies_hz(sc), rtol=EXACT)


def test_undersling_changes_the_nutation_frequency_evenly_and_by_about_one_percent_at_4_percent_radius():
    """The expected figure: about -0.95 % in the nutation frequency at -4 % R with the case's 25 in-lb/rad gimbal
    spring (measured -0.951 %, closed form and solver alike); even in u because only u^2 enters the inertia."""
    base = solver_gimbal_frequencies_hz(bare_rotor(0.0))
    under, over = (solver_gimbal_frequencies_hz(bare_rotor(u)) for u in (-1.92, 1.92))
    np.testing.assert_allclose(under, over, rtol=EXACT)
    change = under[1] / base[1] - 1.0
    assert -0.0105 < change < -0.0085, change


@pytest.mark.parametrize("name", [FIG3, FIG7])
def test_undersling_leaves_the_axial_flow_trim_unchanged(name):
    """In axial flow the blades see the same air and the same centrifugal field wherever they sit along the
    shaft: the gimbal stays untilted, so the trim cannot depend on u (to the trim tolerance)."""
    sc = variant(subcase(name), speeds_kt=[120.0])
    base = solver_modal.analyze(sc).trim
    moved = solver_modal.analyze(variant(sc, rotor=dict(undersling_in=-1.92))).trim
    for column in ("commanded_collective_deg", "pitch_075_deg", "thrust_lb"):
        assert moved[column].iloc[0] == pytest.approx(base[column].iloc[0], rel=1e-9, abs=1e-9), column


@pytest.mark.parametrize("name,rotor", [(FIG3, dict(undersling_in=-1.92, precone_deg=2.5)),
                                        (FIG7, dict(undersling_in=0.96, precone_deg=5.0))])
def test_reversing_rotation_leaves_eigenvalues_unchanged_with_undersling_and_precone(name, rotor):
    sc = variant(subcase(name), speeds_kt=[150.0], rotor=rotor)
    plus = solver_modal.analyze(sc).eigen.sort_values("root")
    minus = solver_modal.analyze(variant(sc, rotor=dict(rotor, rotation=-1))).eigen.sort_values("root")
    lam = [e["real_per_s"].to_numpy() + 1j * e["imag_rad_per_s"].to_numpy() for e in (plus, minus)]
    # the mirror map is exact; 1e-8 of the spectral radius covers the round-off of the assembly
    np.testing.assert_allclose(lam[1], lam[0], atol=1e-8 * np.max(np.abs(lam[0])))


# --- the pitch-lag coupling of precone (Fig. 12) --------------------------------------------------------------

FIG12 = "fig12_precone[precone_deg={}]"


@functools.cache
def fig12_trim(precone_deg: float):
    sc = variant(subcase(FIG12.format(precone_deg)), speeds_kt=[180.0], aero=dict(unsteady_model="quasi_steady"))
    return sc, solver_modal.analyze(sc).trim.iloc[0]


def hinge_estimate(sc, trim) -> float:
    """The paper's mechanism on a hinge layout: a flap flexure inboard of the lag motion carries the steady flap
    moment M about the hub's chordwise axis y; lagging the pitch axis back by zeta, e = (1, -zeta, 0), gives that
    moment a component -zeta M_y along the pitch axis, which the pitch link (torsional stiffness k_link a^2 about
    the axis, a the horn's chordwise arm) balances: K_pz = -d theta / d zeta = M_y / (k_link a^2). On a windmill at
    low thrust the flexure moment balances the centrifugal moment of the coned blade,
    M_y = -Omega^2 int m s^2 ds sin(beta) cos(beta) (beta the coning; the flexure pushes the blade up), so K_pz
    is negative (lag back, pitch up) whenever the blade cones at all: the sign the paper gives."""
    r = sc.model.rotor
    m = r.weight_per_length_lb_per_in / GRAVITY_IN_PER_S2
    om = sc.model.operating.rotor_speed_rpm * 2 * math.pi / 60
    beta = math.radians(trim["coning_deg"])
    moment = -om**2 * m * r.radius_in**3 / 3.0 * math.sin(beta) * math.cos(beta)
    return moment / (r.pitch_link.stiffness_lb_per_in * r.pitch_link.horn_chordwise_in**2)


def test_precone_moves_the_pitch_lag_coupling_against_the_hinge_mechanism():
    """Finding: on the Table 4 dual load path the cuff/blade feathers on two bearings that pass forces,
    not moments, at points on its pitch axis, so the steady flap moment reaches the cuff as forces on the axis,
    whose moment about the axis vanishes at first order: the hinge mechanism above is absent. What precone does
    to K_pz here comes instead from the flattened blade (the yoke bends the coned blade toward the plane of
    rotation, coning 0.85 deg at 5 deg precone) and acts the other way, an order of magnitude smaller. Measured
    at 180 kt (feathering about the horn section's own span axis, cases.results "pitch"): K_pz -0.0139 (0 deg),
    -0.0077 (2.5 deg), -0.0017 (5 deg), the change +0.0123 at 5 deg against a hinge estimate of -0.136.
    solver_fem's geometrically exact beams give the same change on the Fig. 7 model to 2 %
    (tests/solver_fem/rotor/test_mount_coupling.py), so it is the model's, not one formulation's."""
    sc0, base = fig12_trim(0.0)
    sc5, coned = fig12_trim(5.0)
    change = coned["pitch_lag_coupling"] - base["pitch_lag_coupling"]
    estimate = hinge_estimate(sc5, coned)
    assert estimate < 0 and coned["coning_deg"] < 5.0     # the blade flattens below its precone
    # opposite sign, and under a fifth of the hinge estimate's size (measured 0.09 of it)
    assert change > 0 and change < 0.2 * abs(estimate), (change, estimate)


# --- Figs. 11 and 12: the flutter trends beside the paper's ----------------------------------------------------

NEAR_FLUTTER = [170.0, 180.0, 190.0, 200.0]
"""Brackets every crossing the trend tests read (180 to 198 kt measured)."""


def beam_flutter_speed(name: str) -> float | None:
    """Wing-beam flutter speed: at each speed the root with the largest wing-beam share of kinetic energy, its
    damping ratio's first zero crossing (linear interpolation)."""
    sc = variant(subcase(name), speeds_kt=NEAR_FLUTTER)
    eigen = solver_modal.analyze(sc).eigen
    damping = []
    for _, g in eigen.groupby("speed_kt", sort=True):
        share = energy_shares(g, sc, ("wing_beam",))["wing_beam"]
        damping.append(g.iloc[int(np.argmax(share))]["damping_ratio"])
    return crossing(NEAR_FLUTTER, damping)


@pytest.mark.parametrize("figure,members,paper", [
    ("fig11_undersling[undersling_in={}]", (0.0, -0.96, 0.96), (174.0, 183.0, 169.0)),
    ("fig12_precone[precone_deg={}]", (0.0, 2.5, 5.0), (183.0, 176.0, 169.0)),
])
def test_undersling_and_precone_move_the_flutter_speed_the_way_the_paper_says(figure, members, paper):
    """The paper: undersling raises the flutter speed (174 -> 183 kt at -2 % R), oversling lowers it (169 at
    +2 % R), precone lowers it (183 -> 176 -> 169 at 0 / 2.5 / 5 deg). The signs of the changes are the check;
    the values are reported, not tuned (measured: 184.0, 196.3, 179.0 kt; 196.3, 188.5, 181.4 kt, with the
    substitute airfoil tables, which shift every absolute value)."""
    speeds = [beam_flutter_speed(figure.format(m)) for m in members]
    assert None not in speeds, speeds
    for speed, reference in zip(speeds[1:], paper[1:]):
        assert np.sign(speed - speeds[0]) == np.sign(reference - paper[0]), (speeds, paper)


# --- precone in vacuum: the blade flattens toward the plane of rotation ---------------------------------------

FAN_742 = "fan_elastic_blade[rotor_speed_rpm=742.0]"


def vacuum_trim(precone_deg: float, rpm: float = 742.0):
    sc = variant(subcase(FAN_742), rotor=dict(precone_deg=precone_deg))
    if rpm != 742.0:
        sc = variant(sc, operating=dict(rotor_speed_rpm=rpm))
    return solver_modal.analyze(sc).trim.iloc[0]


def test_at_a_crawling_rotor_speed_the_coning_is_the_precone():
    """Nothing bends a coned blade that does not turn. The flattening grows as Omega^2 at low speed, where the
    yoke's own stiffness holds it (measured 2.7e-3 deg at 1 % of 742 RPM); at 0.1 % it is 2.7e-5 deg, so the
    coning equals the precone to 1e-4 deg."""
    trim = vacuum_trim(5.0, rpm=0.742)
    assert trim["coning_deg"] == pytest.approx(5.0, abs=1e-4)


LINEAR_PRECONE_DEG = 0.25
"""A precone whose nonlinear share is negligible: 0.002 % by the oracle's estimate (it grows as precone^2)."""
LINEAR_THEORIES_DIFFER = 0.0015
"""The oracle's and this model's linear static flattening differ by 0.12 % (measured at 0.25 deg; the same with the
second-order kinematics, with the beam 4x finer and with 15 modes: not discretization, not located); the bound
keeps it from growing unseen."""


def _shares(precone_deg: float) -> tuple[float, float]:
    """(flattening, tip height) of this model relative to the oracle's linear static solution, less 1."""
    oracle = table4_static_coning(742.0, precone_deg, unconed_loads=True)
    trim = vacuum_trim(precone_deg)
    flattening = (precone_deg - trim["coning_deg"]) / (precone_deg - oracle.tip_coning_deg)
    return flattening - 1.0, trim["tip_flap_in"] / oracle.tip_z_in - 1.0


@pytest.mark.parametrize("precone_deg,nonlinear", [(2.5, 0.002), (5.0, 0.008)])
def test_the_coned_blade_flattens_like_the_independent_static_solution(precone_deg, nonlinear):
    """Against the Rayleigh-Ritz oracle's linear static solution of the preconed Table 4 blade at 742 RPM
    (tests/oracles, table4_static_coning, with the unconed loads so that both are the whole static state). The
    soft yoke gives way: the tip keeps about 15 % of the precone. The oracle is linear; its own estimate of the
    nonlinear share (a rigid blade on a spring flattening as much) is 0.20 % less flattening at 2.5 deg and 0.79 %
    at 5 deg. The model's difference at a small precone is the two linear theories'; what it adds at a larger
    one is the nonlinear share, required between 0.5 and 1.25 of the rigid blade's (a different structure
    flattening as much). Measured: 0.74 and 0.73 of it in flattening, 0.69 and 0.67 in tip height (the
    second-order kinematics gave 0.38 and 0.36, 0.33 and 0.31)."""
    linear = _shares(LINEAR_PRECONE_DEG)
    assert max(abs(linear[0]), abs(linear[1])) < LINEAR_THEORIES_DIFFER, linear
    for at, small in zip(_shares(precone_deg), linear):
        assert 0.5 * nonlinear < small - at < 1.25 * nonlinear, (at, small, nonlinear)
