"""Theodorsen's lift deficiency C(k) realized by indicial (Wagner-function) lagged angles: the aerodynamic states
of solver_fem's thin-airfoil model.

Wagner's function, the circulatory lift's response to a step in the three-quarter-chord angle in the reduced
time s = U t / b, is approximated by N exponentials,

    phi(s) = 1 - sum_j A_j exp(-b_j s),    sum_j A_j = 1/2  (phi(0) = C(infinity) = 1/2),

and by Duhamel's integral the effective angle is alpha_eff = phi(0) alpha_34 + int phi'(s - sigma)
alpha_34(sigma) d sigma; realized with N lagged angles x_j per panel,

    x_j' = (U / b) b_j (alpha_34 - x_j),    alpha_eff = (1 - sum A_j) alpha_34 + sum A_j x_j,

so that in harmonic motion C_N(k) = 1 - sum_j A_j i k / (i k + b_j) (C_N(0) = 1 exact). Each lagged angle's
steady value is the three-quarter-chord angle itself, so a state steady in the hub frame has alpha_eff =
alpha_34 = the quasi-steady angle: the trim is unchanged by the unsteady model, whatever N.

N = `numerics.fem.aero_lag_states`: 2 is R. T. Jones' approximation (NACA Report 681, 1940), A = (0.165,
0.335), b = (0.0455, 0.3), the classical indicial form; 3 to 6 are least-squares fits of the exact Wagner
function in the time domain (tools/wagner/fit.py: reduced times 0.01-2000, sum A_j = 1/2 imposed).
Against the exact C(k) = H1(k) / (H1(k) + i H0(k)) (Hankel functions of the second kind) over k = 0-2, the
largest |C_N - C| (tests/solver_fem/rotor/test_unsteady_section.py): N = 2 (Jones) 0.0145 (at k = 0.41;
magnitude 0.0129, phase 1.31 deg), 3: 0.0044 (0.36 deg), 4: 0.0016 (0.14 deg), 5: 0.0006 (0.05 deg), 6: 0.0003
(0.02 deg).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

JONES = ((0.165, 0.335), (0.0455, 0.3))
"""(A_j, b_j) of Jones' approximation of Wagner's function (NACA Report 681); b_j per unit reduced time."""

WAGNER_FITS = {
    3: ((0.0453797849, 0.2690094868, 0.1856107282),
        (0.0132244173, 0.1148164931, 0.4747011521)),
    4: ((0.0141465955, 0.1010813637, 0.2788117570, 0.1059602839),
        (0.0043687884, 0.0429860463, 0.1815297350, 0.6387463925)),
    5: ((0.0055734283, 0.0365164184, 0.1568183152, 0.2399501127, 0.0611417253),
        (0.0017884539, 0.0174024609, 0.0811974594, 0.2538680720, 0.8128978234)),
    6: ((0.0032074008, 0.0172147688, 0.0712847218, 0.1985040749, 0.1765076881, 0.0332813455),
        (0.0010905700, 0.0092277316, 0.0410971205, 0.1312970377, 0.3481648648, 1.0215022572)),
}
"""(A_j, b_j) of the time-domain fits of Wagner's function, as tools/wagner/fit.py prints them."""


@dataclass(frozen=True)
class WagnerRealization:
    """N lagged angles per panel: amplitudes A_j and rates b_j (per unit reduced time)."""

    amplitudes: np.ndarray
    rates: np.ndarray

    @property
    def states_per_panel(self) -> int:
        return self.rates.size

    @property
    def feedthrough(self) -> float:
        """alpha_eff per unit alpha_34 at once (phi(0) = C(infinity) = 1/2)."""
        return 1.0 - float(self.amplitudes.sum())

    def lift_deficiency(self, reduced_frequency) -> np.ndarray:
        """C_N(k): the effective angle per unit three-quarter-chord angle in harmonic motion."""
        ik = 1j * np.asarray(reduced_frequency, float)[..., None]
        return 1.0 - np.sum(self.amplitudes * ik / (ik + self.rates), axis=-1)

    def effective_angle(self, alpha_34, lagged):
        """alpha_eff from the three-quarter-chord angle (...) and the lagged angles (..., N)."""
        return self.feedthrough * alpha_34 + np.sum(self.amplitudes * lagged, axis=-1)

    def state_rates(self, speed_over_semichord) -> np.ndarray:
        """(..., N) the states' own rates (U / b) b_j: x_j' = rate_j (alpha_34 - x_j)."""
        return np.asarray(speed_over_semichord, float)[..., None] * self.rates


def realization(lag_states: int) -> WagnerRealization:
    """The realization with `lag_states` lagged angles per panel: Jones' for 2, a fit for 3 to 6."""
    if lag_states == 2:
        amplitudes, rates = JONES
    elif lag_states in WAGNER_FITS:
        amplitudes, rates = WAGNER_FITS[lag_states]
    else:
        raise ValueError(f"no Wagner-function realization with {lag_states} lagged angles (2 to 6 exist)")
    return WagnerRealization(np.array(amplitudes), np.array(rates))
