"""solver_modal's elastic blade: its beam model against exact and independent results, the rigid limit, and the
modal reduction's convergence; Fig. 7 checks are in test_modal_fig07.py."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
from modal_testing import subcase, variant
from scipy.optimize import brentq

import solver_modal
from cases.catalog import resolve
from solver_modal.beam import BeamSpec, Mesh, Section, StationBook, assemble
from solver_modal.elastic_blade import trim_on_modes
from solver_modal.geometry import build_model
from solver_modal.modes import blade_modes, vacuum_matrices

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "oracles"))
from rotating_blade_oracle import RotatingCantilever, rotating_cantilever_modes, table4_blade_frequencies  # noqa: E402

FAN_742 = "fan_elastic_blade[rotor_speed_rpm=742.0]"
BETA_L = np.array([brentq(lambda x: math.cos(x) * math.cosh(x) + 1.0, a, b) for a, b in ((1, 3), (4, 6), (7, 9))])
"""Clamped-free Euler-Bernoulli roots beta_n L of cos(x) cosh(x) = -1 (1.875104, 4.694091, 7.854757)."""
WRIGHT = {  # Wright, Smith, Thresher and Wang (1982), rotating uniform cantilever, flap: lambda -> modes 1-3
    0: (3.516, 22.035, 61.697), 2: (4.137, 22.615, 62.273), 5: (6.450, 25.446, 65.205),
    8: (9.257, 29.995, 70.293), 12: (13.170, 37.603, 79.615)}


def uniform_beam(n_elements, length=1.0, mass=1.0, flap_ei=1.0, chord_ei=1.0, gj=1.0, flap_inertia=0.0,
                 chord_inertia=0.0, root=0.0, pitch=0.0, twist_rate=0.0):
    """A uniform cantilever clamped at `root`, as solver_modal's beam model (no joints, no aerodynamics)."""
    c = lambda v: (lambda x: v + 0.0 * np.asarray(x))
    section = Section(flap_ei=c(flap_ei), chord_ei=c(chord_ei), gj=c(gj), ea=c(1e12), mass=c(mass),
                      flap_inertia=c(flap_inertia), chord_inertia=c(chord_inertia),
                      twist=lambda x: pitch + twist_rate * (np.asarray(x) - root))
    mesh = Mesh(beams=(BeamSpec(nodes=np.linspace(root, root + length, n_elements + 1), section=section,
                                clamped_root=True, support_x=root),))
    return mesh


def frequencies(mesh, omega):
    blade = assemble(mesh, omega, StationBook(mesh), np.zeros(0), np.zeros(0), 0, [], None, {})
    M, K = vacuum_matrices(blade, np.zeros(blade.n_coordinates), 0.0, omega)
    w2 = scipy.linalg.eigh(K, M, eigvals_only=True)
    return np.sqrt(np.clip(w2, 0, None))


def flap_frequencies(n_elements, omega=0.0):
    """The three lowest roots of a beam whose chordwise stiffness (1e4) puts every lag root above them; a flap
    section inertia of 1e-9 (rotary inertia changes the third mode by 6e-8) and a chord one of 1e-5 keep the
    torsion roots far above too (lowest ~500 rad/s against 62), without the ~1e11 spread of eigenvalues that 1e-9 on
    both made: that put a rounding floor of ~1e-7 on the fundamental's 16-element error (measured 7.7e-8 and
    1.5e-7 with numpy 2.4 and 1.26), the size of the error itself."""
    mesh = uniform_beam(n_elements, chord_ei=1e4, gj=1.0, flap_inertia=1e-9, chord_inertia=1e-5)
    return frequencies(mesh, omega)[:3]


def test_cantilever_bending_converges_to_the_exact_roots_at_fourth_order():
    exact = BETA_L**2
    errors = [np.abs(flap_frequencies(n) / exact - 1) for n in (4, 8, 16)]
    # Hermite cubic elements with consistent mass: frequency error O(h^4), so each halving divides it by ~16
    # (log2 ~ 4); the third mode is not yet asymptotic on 4 elements (measured 3.67 there)
    rates = np.log2(errors[0] / errors[1]), np.log2(errors[1] / errors[2])
    assert np.all(rates[0][:2] > 3.8) and np.all(rates[1] > 3.8), rates
    # 16 elements: within 5e-5 of the exact roots for the first three modes (the third is the coarsest)
    assert np.all(errors[2] < 5e-5), errors[2]


def test_cantilever_torsion_converges_to_the_exact_roots_at_second_order():
    polar = 2e-3
    errors = []
    for n in (8, 16, 32):
        # bending 1e4 stiffer than torsion keeps the three lowest roots torsional (first bending ~350 rad/s,
        # third torsion 176 rad/s); a 1e8 contrast left the first root's 1e-4 error with ~3e-5 of rounding that
        # changed with the BLAS thread count (rates 2.47 on one thread, 1.82 on two)
        mesh = uniform_beam(n, flap_ei=1e4, chord_ei=1e4, gj=1.0, flap_inertia=polar / 2, chord_inertia=polar / 2)
        w = frequencies(mesh, 0.0)[:3]
        errors.append(np.abs(w / ((2 * np.arange(1, 4) - 1) * math.pi / 2 * math.sqrt(1.0 / polar)) - 1))
    # linear torsion elements with consistent inertia: error O(h^2), each halving divides it by 4 (measured
    # rates 2.0001-2.0074 on one and two threads; 0.05 leaves room for the next order's h^4 term and nothing else)
    rates = np.log2(errors[0] / errors[1]), np.log2(errors[1] / errors[2])
    assert np.all(np.abs(np.array(rates) - 2.0) < 0.05), rates
    assert errors[2][0] < 2e-4, errors[2]   # 32 elements: (pi h)^2 / 48-level error of the first mode


@pytest.mark.parametrize("lam", sorted(WRIGHT))
def test_rotating_uniform_flap_matches_wright_et_al(lam):
    # the table has three decimals, so 6e-4 absolute (half a unit of the last digit plus the table's own
    # rounding, which the oracle measured at 5e-4) is what agreement means; 32 elements converge past it
    # (the third mode's discretization error is 2e-4 at 32 elements, O(h^4))
    w = flap_frequencies(32, omega=float(lam))
    np.testing.assert_allclose(w, WRIGHT[lam], atol=6e-4)


def test_twisted_anisotropic_rotating_beam_matches_the_independent_oracle():
    """A pitched, twisted beam with EI_f != EI_c, section inertias and a hub offset, spinning: flap-lag coupling
    through the principal axes, tension, in-plane softening and the propeller moment all enter."""
    spec = dict(length=10.0, mass=0.02, flap_ei=2.0e3, chord_ei=1.6e4, gj=5.0e3, flap_inertia=4e-5,
                chord_inertia=6e-4, root=1.0, pitch=math.radians(20.0), twist_rate=math.radians(-30.0) / 10.0)
    omega = 40.0
    oracle = rotating_cantilever_modes(RotatingCantilever(
        tip_radius=11.0, mass_per_length=0.02, flap_stiffness=2.0e3, chord_stiffness=1.6e4, torsion_stiffness=5.0e3,
        flap_section_inertia=4e-5, chord_section_inertia=6e-4, root_radius=1.0, root_pitch_rad=math.radians(20.0),
        twist_rate_rad_per_length=math.radians(-30.0) / 10.0), omega, n_modes=6)
    ours = frequencies(uniform_beam(24, **spec), omega)[:6] / (2 * math.pi)
    # 24 Hermite elements leave ~1e-6 on bending and linear torsion elements ~2e-4 on torsion (O(h^2), checked
    # above); the oracle is converged to 1e-10. A formulation error (a missing coupling term) shows at 1e-2.
    np.testing.assert_allclose(ours, oracle.frequencies_hz, rtol=3e-4)


def table4_frequencies(sc):
    """The blade's in-vacuo modes (hub and swashplate held) about its static equilibrium in a vacuum case."""
    model = build_model(sc)
    num = sc.numerics.modal
    collective = math.radians(sc.model.operating.collective_deg)
    state = trim_on_modes(model, sc, 0.0, np.zeros(model.beam.mesh.n_dofs), collective, 0.0, model.rotor.blade).state
    return blade_modes(model.beam, state, collective, sc.model.operating.rotor_speed_rpm * math.pi / 30,
                       dict(flap=num.flap_modes, lag=num.lag_modes, torsion=num.torsion_modes))


def test_table4_blade_at_742_rpm_matches_the_independent_oracle():
    modes = table4_frequencies(subcase(FAN_742))
    # the oracle's outer bearing holds the cuff/blade along the yoke's axis, as the beam model does (docs/design.md);
    # at zero collective its straight-state linearization leaves out 3e-5 (its own estimate)
    oracle = table4_blade_frequencies(742.0, outer_bearing_axis="yoke", about_static_pitch=True)
    ours = modes.all_frequency_hz[:6]
    assert list(modes.all_family[:3]) == ["flap", "lag", "torsion"]
    # the first flap, lag and torsion modes: the 3/1/7-element mesh is converged to ~1e-4 there (see the
    # refinement test); the second flap and lag to ~5e-4, the third flap to 1.2e-3 (discretization of the blade)
    np.testing.assert_allclose(ours[:3], oracle.frequencies_hz[:3], rtol=2e-4)
    np.testing.assert_allclose(ours[3:5], oracle.frequencies_hz[3:5], rtol=6e-4)
    np.testing.assert_allclose(ours[5], oracle.frequencies_hz[5], rtol=1.5e-3)


def test_table4_blade_refinement_closes_on_the_oracle():
    sc = subcase(FAN_742)
    fine = variant(sc, numerics=dict(beam_elements_yoke=6, beam_elements_cuff=2, beam_elements_blade=21))
    oracle = table4_blade_frequencies(742.0, outer_bearing_axis="yoke", about_static_pitch=True).frequencies_hz[:6]
    coarse_error = np.abs(table4_frequencies(sc).all_frequency_hz[:6] / oracle - 1)
    fine_error = np.abs(table4_frequencies(fine).all_frequency_hz[:6] / oracle - 1)
    # the discretization-limited modes (flap 2 and 3) close by more than tenfold on a mesh two to three times
    # finer (O(h^4)); flap, lag and torsion 1 reach 5e-5: what remains on lag 1 (4e-5, measured) stays with
    # EA -> infinity and finer meshes, a second-order difference between the two models' outer-bearing support
    assert np.all(fine_error[[3, 5]] < coarse_error[[3, 5]] / 10), (coarse_error, fine_error)
    assert np.all(fine_error[:3] < 5e-5), fine_error


def test_table4_blade_at_20_deg_collective_matches_the_oracle():
    sc = variant(subcase(FAN_742), operating=dict(collective_deg=20.0))
    modes = table4_frequencies(sc)
    oracle = table4_blade_frequencies(742.0, collective_deg=20.0, outer_bearing_axis="yoke", about_static_pitch=True)
    ours = modes.all_frequency_hz[:3]
    # flap and lag: as at zero collective
    np.testing.assert_allclose(ours[:2], oracle.frequencies_hz[:2], rtol=5e-4)
    # torsion: the oracle re-linearizes only about the static pitch; it leaves out the geometric stiffness of
    # the link and bearing preloads at 20 deg (link force ~15 lb, bearing moment ~40 in-lb), which it
    # estimates as a few tenths of a percent of the 3,800 in-lb/rad feathering stiffness
    assert ours[2] == pytest.approx(oracle.frequencies_hz[2], rel=5e-3)


def fixed_frame_roots(sc, speeds):
    res = solver_modal.analyze(variant(sc, speeds_kt=speeds))
    assert set(res.trim["status"]) == {"converged"}, res.trim["status"]
    e = res.eigen
    return {v: g["real_per_s"].to_numpy() + 1j * g["imag_rad_per_s"].to_numpy() for v, g in e.groupby("speed_kt")}


@pytest.mark.slow
def test_stiffened_elastic_rotor_tends_to_the_rigid_dual_load_path():
    speeds = [60.0, 160.0]
    rigid = fixed_frame_roots(subcase("fig06_rigid_rotor_wing[rotor_mass_accounting=remove_lumped_mass]"), speeds)
    gaps = {}
    for scale in ("1e3", "1e4"):
        (sc,) = resolve(f"rigid_limit_stiffness_x{scale}")
        elastic = fixed_frame_roots(sc, speeds)
        worst = 0.0
        for v in speeds:
            low = rigid[v][np.abs(rigid[v]) < 2 * math.pi * 40]          # the roots below 40 Hz
            nearest = np.array([elastic[v][np.argmin(np.abs(elastic[v] - lam))] for lam in low])
            worst = max(worst, float(np.max(np.abs(nearest - low) / np.abs(low))))
        gaps[scale] = worst
    # the elastic compliance the rigid model lacks scales as 1/stiffness: ten times stiffer, ten times closer
    # (within a factor of 2 for what does not scale: quadrature and the bearing-rotation measure, ~1e-7)
    assert gaps["1e3"] < 1e-2
    assert 5.0 < gaps["1e3"] / gaps["1e4"] < 20.0, gaps


def test_every_elastic_numerics_setting_changes_the_result():
    sc = variant(subcase(FAN_742))
    base = table4_frequencies(sc).all_frequency_hz[:6]
    for change in (dict(beam_elements_yoke=4), dict(beam_elements_cuff=2), dict(beam_elements_blade=9)):
        assert not np.allclose(table4_frequencies(variant(sc, numerics=change)).all_frequency_hz[:6], base,
                               rtol=1e-9, atol=0), change
    res = solver_modal.analyze(sc)
    more = solver_modal.analyze(variant(sc, numerics=dict(flap_modes=4)))
    assert len(more.eigen) > len(res.eigen)         # one more flap mode: one more root per multiblade coordinate


def test_fan_case_collective_modes_are_the_rotating_blade_frequencies():
    """With the shaft fixed, the collective (u_0) modes are the blade's rotating frequencies with Coriolis in;
    at zero coning that changes them by < 1e-4 from the Coriolis-free blade modes."""
    res = solver_modal.analyze(subcase(FAN_742))
    e = res.eigen
    share = np.abs(e["shape_flap_0_re"] + 1j * e["shape_flap_0_im"]) \
        + np.abs(e["shape_lag_0_re"] + 1j * e["shape_lag_0_im"]) \
        + np.abs(e["shape_pitch_0_re"] + 1j * e["shape_pitch_0_im"])
    collective = np.sort(e.loc[share > 0.5, "frequency_hz"].to_numpy())
    blade = table4_frequencies(subcase(FAN_742)).frequency_hz
    np.testing.assert_allclose(collective[:6], np.sort(blade), rtol=1e-4)
    assert res.trim["status"].iloc[0] == "converged" and res.trim["thrust_lb"].iloc[0] == 0.0


def test_mode_basis_choice_is_read():
    sc = variant(resolve("fig07_elastic_rotor")[0], speeds_kt=[190.0])
    trim = solver_modal.analyze(sc)
    reference = solver_modal.analyze(variant(sc, numerics=dict(mode_basis="reference")))
    assert list(reference.trim["mode_bases"]) == [0] and list(trim.trim["mode_bases"]) != [0]
    a, b = trim.eigen.sort_values("root"), reference.eigen.sort_values("root")
    light = (a["damping_ratio"].to_numpy() < 0.2) & (a["frequency_hz"].to_numpy() < 20)
    # the bases span different subspaces: the lightly damped roots move (0.02 Hz and 0.4 % critical measured
    # at 190 kt, 2.9 kt of Fig. 7 flutter speed), and converge together as modes are added (test_modal_fig07)
    assert np.max(np.abs(a["damping_ratio"].to_numpy() - b["damping_ratio"].to_numpy())[light]) > 1e-4


def test_elastic_trim_columns_and_named_coordinates():
    res = solver_modal.analyze(variant(resolve("fig07_elastic_rotor")[0], speeds_kt=[100.0]))
    row = res.trim.iloc[0]
    for c in ("coning_deg", "tip_flap_in", "tip_lag_in", "tip_twist_deg"):
        assert math.isfinite(row[c])
    # the zero-torque windmill: negative thrust; the stiff blade's tip lag and elastic twist stay small
    assert row["thrust_lb"] < 0
    assert abs(row["tip_twist_deg"]) < 0.05 and abs(row["tip_lag_in"]) < 0.1
    assert {"shape_flap_mid_1c_re", "shape_twist_0_re", "shape_lag_mid_1s_im"} <= set(res.eigen.columns)
