"""Cantilever natural frequencies against exact Euler-Bernoulli and torsion results, with a convergence study."""

import numpy as np
from scipy.optimize import brentq

from solver_fem.fe.linearize import eigensolution, linearize

# Published roots (verification-data.md, from any vibration text, e.g.
# Blevins, "Formulas for natural frequency and mode shape", Table 8-1).
PUBLISHED_BETA_L = np.array([1.875104, 4.694091, 7.854757])


def _exact_beta_l():
    """Roots of cos(x) cosh(x) = -1 near the published values, to 1e-14."""
    return np.array([brentq(lambda x: np.cos(x) * np.cosh(x) + 1.0, b - 0.01, b + 0.01, xtol=1e-15)
                     for b in PUBLISHED_BETA_L])


def test_published_roots_are_the_frequency_equation_roots():
    # Published to 7 significant digits: half a unit of the last one.
    np.testing.assert_allclose(_exact_beta_l(), PUBLISHED_BETA_L, atol=5e-7)


# Section: EI = 1, m = 1 (flap); chord EI 30 keeps lag modes apart; torsion
# GJ = 1 with polar inertia 0.01 (chord inertia; flap inertia 0 so bending
# has no rotary inertia, as in Euler-Bernoulli theory); EA = GA = 1e7 makes
# shear and extension add under 1e-6 relative to the bending frequencies.
SECTION = dict(chord_bending_stiffness=30.0, flap_inertia_per_length=0.0, chord_inertia_per_length=0.01)
POLAR_INERTIA = 0.01


def _cantilever_errors(cantilever, families, n_elements):
    model, _ = cantilever(n_elements, 1.0, **SECTION)
    solution = eigensolution(linearize(model, model.initial_state()))
    omega = 2.0 * np.pi * solution.frequency_hz
    family = families(solution.modes)
    bending = _exact_beta_l() ** 2  # omega sqrt(m L^4 / EI) with all unit
    torsion = (2 * np.arange(1, 4) - 1) * np.pi / 2 * np.sqrt(1.0 / POLAR_INERTIA)
    return omega[family == "flap"][:3] / bending - 1.0, omega[family == "torsion"][:3] / torsion - 1.0


def test_cantilever_frequencies_converge_at_fourth_order(cantilever, families):
    meshes = (2, 4, 8, 16)
    errors = [_cantilever_errors(cantilever, families, n) for n in meshes]
    bending = np.array([e[0] for e in errors])
    torsion = np.array([e[1] for e in errors])
    # Consistent-mass FE frequencies converge from above.
    assert np.all(bending > 0.0) and np.all(torsion > 0.0)
    # Quadratic elements: eigenvalue error O(h^4) (Strang and Fix, ch. 6),
    # i.e. a factor 16 per halving. Measured rates 3.8-4.1 for every mode;
    # 3.5 leaves room for the pre-asymptotic coarse meshes.
    rates_bending = np.log2(bending[:-1] / bending[1:])
    rates_torsion = np.log2(torsion[:-1] / torsion[1:])
    assert np.all(rates_bending[1:] > 3.5), rates_bending
    assert np.all(rates_torsion[1:] > 3.5), rates_torsion
    # At 16 elements (measured 2.6e-7, 1.4e-5, 1.2e-4 bending; 6e-8, 5e-6,
    # 4e-5 torsion): bounds a factor 2 above the measurement.
    np.testing.assert_array_less(bending[-1], [6e-7, 3e-5, 2.5e-4])
    np.testing.assert_array_less(torsion[-1], [2e-7, 1e-5, 8e-5])
