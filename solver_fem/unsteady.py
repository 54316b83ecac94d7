"""Theodorsen's lift deficiency C(k) realized by R. T. Jones' two-lag indicial (Wagner) approximation: the
aerodynamic states of solver_fem's thin-airfoil model.

Wagner's function (the circulatory lift's response to a step in the three-quarter-chord angle), in Jones'
approximation (R. T. Jones, NACA Report 681, 1940), in the reduced time s = U t / b:

    phi(s) = 1 - A_1 exp(-b_1 s) - A_2 exp(-b_2 s),  A = (0.165, 0.335),  b = (0.0455, 0.3).

By Duhamel's integral the effective angle is alpha_eff = phi(0) alpha_34 + int phi'(s - sigma) alpha_34(sigma)
d sigma; realized with two lagged angles x_j per panel,

    x_j' = (U / b) b_j (alpha_34 - x_j),    alpha_eff = (1 - A_1 - A_2) alpha_34 + A_1 x_1 + A_2 x_2,

so that in harmonic motion C_J(k) = 1 - sum_j A_j i k / (i k + b_j) (C_J(0) = 1, C_J(inf) = 1/2, both exact).
Each lagged angle's steady value is the three-quarter-chord angle itself, so a state steady in the hub frame
has alpha_eff = alpha_34 = the quasi-steady angle: the trim is unchanged by the unsteady model.

Against the exact C(k) = H1(k) / (H1(k) + i H0(k)) (Hankel functions of the second kind) over k = 0-2:
largest |C_J - C| 0.0145 (at k = 0.41), largest magnitude error 0.0129, largest phase error 1.31 deg (k = 0.44)
(tests/solver_fem/rotor/test_unsteady_section.py).
"""

from __future__ import annotations

import numpy as np

JONES_AMPLITUDES = np.array([0.165, 0.335])
"""A_j of Jones' approximation of Wagner's function (NACA Report 681)."""

JONES_RATES = np.array([0.0455, 0.3])
"""b_j, per unit reduced time U t / b (NACA Report 681)."""

STATES_PER_PANEL = JONES_RATES.size

FEEDTHROUGH = 1.0 - JONES_AMPLITUDES.sum()
"""alpha_eff per unit alpha_34 at once (phi(0) = C(infinity) = 1/2)."""


def lift_deficiency(reduced_frequency) -> np.ndarray:
    """C_J(k): the realization's effective angle per unit three-quarter-chord angle in harmonic motion."""
    ik = 1j * np.asarray(reduced_frequency, float)[..., None]
    return 1.0 - np.sum(JONES_AMPLITUDES * ik / (ik + JONES_RATES), axis=-1)


def effective_angle(alpha_34, lagged):
    """alpha_eff from the three-quarter-chord angle (...) and the lagged angles (..., 2)."""
    return FEEDTHROUGH * alpha_34 + np.sum(JONES_AMPLITUDES * lagged, axis=-1)


def state_rates(speed_over_semichord) -> np.ndarray:
    """(..., 2) the states' own rates (U / b) b_j: x_j' = rate_j (alpha_34 - x_j)."""
    return np.asarray(speed_over_semichord, float)[..., None] * JONES_RATES
