"""solver_modal's unsteady aerodynamics against exact results: Theodorsen's function, the flutter speed of a
typical section by the p-k method with the exact C(k), and the invariants of the Fig. 9 rotor (the trim does not
change, the state count converges, the Floquet analysis with states agrees with the constant-coefficient one)."""

from __future__ import annotations

import functools

import numpy as np
import pytest
from modal_testing import subcase, variant
from scipy.optimize import brentq
from test_modal_fig07 import FIG7, beam_flutter
from typical_section import Section, pk_roots, solver_roots, theodorsen

import solver_modal
from cases import resolve
from solver_modal.unsteady import LIFT_DEFICIENCY_FITS, deficiency

REDUCED_FREQUENCIES = np.linspace(1e-3, 2.0, 2000)


FITTED = sorted(LIFT_DEFICIENCY_FITS)


def test_every_realization_has_the_exact_static_gain():
    """A steady angle of attack is fully felt (C(0) = 1) by construction of the approximation, for any N."""
    for n in FITTED:
        assert abs(deficiency(0.0, n)[0] - 1.0) < 1e-15


def test_realizations_approach_the_apparent_mass_limit_as_states_are_added():
    """C(infinity) = 1/2 for Theodorsen's function; the fits' 1 - sum a_j converge to it (the fit weights k up to
    20): 0.5074 (2 states), 0.5028, 0.5008, 0.50034, 0.50014 (6)."""
    gaps = [abs(1.0 - sum(LIFT_DEFICIENCY_FITS[n][1]) - 0.5) for n in FITTED]
    assert all(later < earlier for earlier, later in zip(gaps, gaps[1:]))
    assert gaps[FITTED.index(4)] < 1e-3


MEASURED_ERRORS = {2: (0.0134, 0.0127, 0.73), 3: (0.0041, 0.0041, 0.24), 4: (0.0017, 0.0016, 0.091),
                   5: (0.00066, 0.00063, 0.038), 6: (0.00025, 0.00023, 0.015)}
"""Largest errors over k = 0-2 against the exact C(k): complex, magnitude, phase (deg), measured."""


@pytest.mark.parametrize("n", FITTED)
def test_realizations_match_theodorsen_function(n):
    """Each realization against C(k) in Hankel functions (scipy.special), k up to 2 (the blades see the wing modes
    at k = 0.02-0.1, their own torsion near 0.1). The bounds are the measured errors plus 5 %: they fail if a
    pole or residue of the table is changed in its third digit."""
    exact = theodorsen(REDUCED_FREQUENCIES)
    realized = deficiency(REDUCED_FREQUENCIES, n)
    bound = 1.05 * np.array(MEASURED_ERRORS[n])
    assert np.max(np.abs(realized - exact)) < bound[0]
    assert np.max(np.abs(np.abs(realized) - np.abs(exact))) < bound[1]
    assert np.max(np.abs(np.degrees(np.angle(realized / exact)))) < bound[2]


@pytest.mark.slow
def test_the_fitting_tool_reproduces_the_table():
    """tools/lift_deficiency/fit.py is the table's source: rerun, it prints the same poles and residues (to the
    ten digits printed)."""
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    out = subprocess.run([sys.executable, str(root / "tools" / "lift_deficiency" / "fit.py")], capture_output=True,
                         text=True, check=True).stdout
    table = {}
    exec(out, {}, table)                         # the tool prints a Python literal
    for n, (poles, residues) in table["LIFT_DEFICIENCY_FITS"].items():
        np.testing.assert_allclose(poles, LIFT_DEFICIENCY_FITS[n][0], rtol=1e-8)
        np.testing.assert_allclose(residues, LIFT_DEFICIENCY_FITS[n][1], rtol=1e-8)


# --- the typical section: solver_modal's linearization and states against the exact p-k flutter speed ---------

SECTION = Section()                                    # mu 20, r^2 1/4, x_alpha 0.1, sigma 0.4, a = -1/2
U_REF = SECTION.semichord_in * SECTION.omega_alpha     # speeds are reduced by b omega_alpha


def least_damping(roots: np.ndarray) -> float:
    return float(np.min(-roots.real / np.abs(roots)))


def section_flutter_speed(roots_at, low: float, high: float) -> float:
    return brentq(lambda u: least_damping(roots_at(u * U_REF)), low, high, xtol=1e-6)


@pytest.fixture(scope="module")
def exact_flutter_speed() -> float:
    return section_flutter_speed(lambda u: pk_roots(SECTION, u), 2.5, 5.0)


def test_exact_p_k_flutter_speed_of_the_section_is_the_textbook_value(exact_flutter_speed):
    """The p-k method with exact C(k) is exact at zero damping. For this section (Bisplinghoff, Ashley and
    Halfman's pitch-plunge example parameters with a = -1/2) the reduced flutter speed is near 3.7; the check
    guards the p-k harness itself against a sign slip, which would move it by tens of percent (measured 3.7156)."""
    assert 3.6 < exact_flutter_speed < 3.85


@pytest.mark.parametrize("states,bound", [(3, 0.005), (4, 0.005), (6, 0.005)])
def test_section_flutter_speed_with_states_matches_exact_theodorsen(exact_flutter_speed, states, bound):
    """solver_modal's unsteady terms (circulatory lift through the states, pitch-rate term, apparent mass)
    against the exact p-k flutter speed. The states' C(k) error near the flutter reduced frequency (k ~ 0.17)
    is below 0.5 % for N >= 3; measured flutter-speed errors: +0.09 % (N = 3), -0.07 % (4), +0.003 % (6). A 0.5%
    bound: a missing apparent-mass or pitch-rate term moves the speed by more than 3%."""
    speed = section_flutter_speed(lambda u: solver_roots(SECTION, u, states), 2.5, 5.0)
    assert abs(speed / exact_flutter_speed - 1.0) < bound


HODGES_PIERCE = Section(a=-0.2, mu=20.0, r2=0.24, x_alpha=0.1, sigma=0.4)
"""The typical section of Hodges and Pierce, Introduction to Structural Dynamics and Aeroelasticity (2nd ed.,
2011), ch. 5: a = -1/5, e = -1/10 (x_alpha = e - a = 1/10), mu = 20, r^2 = 6/25, sigma = 2/5; its flutter with
unsteady (Peters finite-state) aerodynamics is near U/(b omega_theta) = 2.2. The elastic axis lies 0.3 b aft of
the quarter chord, so the solver's pitch-plunge coupling runs through the quarter-chord kinematics."""


def test_hodges_pierce_section_flutters_where_the_textbook_puts_it():
    """Exact p-k: 2.1839 (measured), inside the textbook's 'near 2.2'; the solver with 4 states: 2.1850
    (+0.05 %), with 6: 2.1837; quasi-steady 1.46."""
    exact = section_flutter_speed(lambda u: pk_roots(HODGES_PIERCE, u), 1.5, 3.0)
    assert 2.1 < exact < 2.3
    states = section_flutter_speed(lambda u: solver_roots(HODGES_PIERCE, u, 4), 1.5, 3.0)
    assert abs(states / exact - 1.0) < 0.005


def test_quasi_steady_section_flutter_is_far_from_the_unsteady_one(exact_flutter_speed):
    """Without the lift deficiency and apparent mass the section flutters at less than half the speed: the
    unsteady terms are genuinely in the equations the solver builds (measured 1.00 against 3.72)."""
    speed = section_flutter_speed(lambda u: solver_roots(SECTION, u, 0, unsteady=False), 0.5, 3.0)
    assert speed < 0.5 * exact_flutter_speed


# --- the Fig. 9 rotor ----------------------------------------------------------------------------------------

FIG9 = "fig09_unsteady_aero"
NEAR_FLUTTER = [180.0, 190.0, 200.0]


@functools.cache
def fig9(**numerics):
    return solver_modal.analyze(variant(subcase(FIG9), speeds_kt=NEAR_FLUTTER, numerics=numerics or None))


@functools.cache
def fig7():
    return solver_modal.analyze(variant(subcase(FIG7), speeds_kt=NEAR_FLUTTER))


def test_unsteady_aerodynamics_leave_the_trim_unchanged():
    """A periodic steady state in the rotating frame carries no unsteady load (docs/design.md): the Fig. 9 trim is
    the Fig. 7 trim, to the trim tolerance."""
    steady, unsteady = fig7().trim, fig9().trim
    for column in ("commanded_collective_deg", "pitch_075_deg", "thrust_lb", "inflow_ft_per_s"):
        assert np.allclose(unsteady[column], steady[column], rtol=1e-9, atol=1e-9), column


def test_aero_states_are_reported_and_stable():
    """Every panel's states join the equations (3 blades x panels x N roots, reported per trim point) and decay
    on their own: the states are a stable realization, so their least damping ratio stays positive."""
    trim = fig9().trim
    sc = subcase(FIG9)
    panels = sc.model.aero.panel_count
    assert set(trim["aero_state_roots"]) == {3 * panels * sc.numerics.modal.aero_states}
    assert (trim["aero_state_least_damping"] > 0).all()


def test_fig09_flutter_speed_converges_in_the_state_count():
    """4 states per panel (the default) against 6: the flutter speed moves 0.19 kt (measured: 192.73, 193.77,
    193.42, 193.67, 193.62 kt with 2 to 6 states); 0.5 kt is the resolution a parity comparison needs (the
    engine's flutter tolerance is 1 kt)."""
    speeds = [beam_flutter(fig9(aero_states=n)) for n in (4, 6)]
    assert None not in speeds
    assert abs(speeds[0] - speeds[1]) < 0.5, speeds


def test_state_counts_without_a_fitted_realization_are_refused(tmp_path):
    from cases import CaseError, load_case, paper_case_paths

    (fig9_path,) = [p for p in paper_case_paths() if p.stem == FIG9]
    case = tmp_path / "too_many_states.toml"
    case.write_text(f'extends = "{fig9_path.as_posix()}"\n\n[case]\ntitle = "seven states"\n\n'
                    '[numerics.modal]\naero_states = 7\n')
    with pytest.raises(CaseError, match="aero_states"):
        load_case(case)


@pytest.mark.slow
def test_fig09_floquet_with_states_equals_constant_coefficients():
    """The states go through the multiblade transformation as first-order blade coordinates; the Floquet
    analysis integrates them in the rotating frame instead. In axial flow the two must agree (paper: identical
    results). Four states keep the monodromy integration to about a minute; the rotating-frame state poles
    (U/b up to ~2000 rad/s) set its step, so the check is at 1e-6 of the largest structural root."""
    e = solver_modal.analyze(variant(subcase(FIG9), speeds_kt=[190.0],
                                     numerics=dict(floquet=True))).eigen
    cc = e["real_per_s"].to_numpy() + 1j * e["imag_rad_per_s"].to_numpy()
    fl = e["floquet_real_per_s"].to_numpy() + 1j * e["floquet_imag_rad_per_s"].to_numpy()
    np.testing.assert_allclose(fl, cc, atol=1e-6 * np.max(np.abs(cc)))


def test_a_mode_the_aerodynamic_states_move_far_stays_a_structural_root():
    """The states' own roots are told apart by their own poles (solver_modal.eigen.structural_roots), not by the
    structure's quasi-steady roots: at delta3 = -45 deg and 30 kt the unsteady aerodynamics move the gimbal
    regressive root from -8.96 + 11.17i (quasi-steady) to -22.23 + 19.25i, where solver_fem has it too
    (-22.36 + 19.63i); matching to the quasi-steady roots took two real state roots near -9 instead."""
    minus45 = next(s for s in resolve("fig16_delta3") if s.member.endswith("-45"))
    result = solver_modal.analyze(variant(minus45, speeds_kt=(30.0,)))
    roots = result.eigen["real_per_s"].to_numpy() + 1j * result.eigen["imag_rad_per_s"].to_numpy()
    assert np.min(np.abs(roots - (-22.23 + 19.25j))) < 0.05
    assert not np.any((np.abs(roots.imag) < 1e-9) & (np.abs(roots + 9.0) < 1.0))   # no state root tabled there
    panels = minus45.model.aero.panel_count
    assert result.trim["aero_state_roots"].iloc[0] == 3 * panels * minus45.numerics.modal.aero_states
