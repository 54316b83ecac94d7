"""Fit the exponential (indicial) approximations of Wagner's function that solver_fem realizes as lagged angles
(solver_fem/unsteady.py, WAGNER_FITS), and print them as that table.

Wagner's function phi(s), the circulatory lift's response to a step in the three-quarter-chord angle in the
reduced time s = U t / b, is approximated in the time domain, as an indicial model is:

    phi(s) ~ 1 - sum_j A_j exp(-b_j s),    sum_j A_j = 1/2  (phi(0) = 1/2 exact; phi(inf) = 1 by form).

The exact phi comes from Theodorsen's C(k) = F + i G by the Fourier cosine integral

    phi(s) = 1 + (2 / pi) int_0^inf G(k) / k cos(k s) dk

(scipy.integrate.quad's Fourier weight; C(k) from Hankel functions of the second kind, scipy.special). The
fit is least squares on 300 reduced times log-spaced over 0.01-2000 (each decade weighted alike: the wing
modes of a tiltrotor sit at reduced frequencies 0.01-0.1, which is reduced times 10-100, the blade modes
nearer 1); the A_j are the linear least-squares amplitudes for given rates under the sum constraint, the
rates minimize the residual (scipy.optimize.least_squares on their logarithms from rates log-spaced over
0.005-1). Deterministic: fixed grid, fixed start.

This is solver_fem's own realization, independent of solver_modal's, which fits C(k) in the frequency domain.

Run from the repository root: python tools/wagner/fit.py
"""

from __future__ import annotations

import warnings

import numpy as np
from scipy.integrate import IntegrationWarning, quad
from scipy.optimize import least_squares
from scipy.special import hankel2

REDUCED_TIMES = np.geomspace(0.01, 2000.0, 300)
COUNTS = range(3, 7)      # two lags are R. T. Jones' published approximation (solver_fem/unsteady.py)


def lift_deficiency(k):
    h1, h0 = hankel2(1, k), hankel2(0, k)
    return h1 / (h1 + 1j * h0)


def wagner(s: float) -> float:
    """phi(s) from the cosine integral (split at k = 1: its integrand has a log singularity at k = 0)."""
    def integrand(k):
        return lift_deficiency(k).imag / k

    with warnings.catch_warnings():
        # the oscillatory tail's error estimate is pessimistic; the sine form agrees to 1e-7 (checked)
        warnings.simplefilter("ignore", IntegrationWarning)
        near = quad(integrand, 1e-12, 1.0, weight="cos", wvar=s, limit=400)[0]
        far = quad(integrand, 1.0, np.inf, weight="cos", wvar=s, limit=400)[0]
    return 1.0 + 2.0 / np.pi * (near + far)


def amplitudes(rates: np.ndarray, deficit: np.ndarray) -> np.ndarray:
    """Least-squares A_j of 1 - phi = sum A_j exp(-b_j s) with sum A_j = 1/2 (the last eliminated)."""
    decay = np.exp(-np.outer(REDUCED_TIMES, rates))
    free, *_ = np.linalg.lstsq(decay[:, :-1] - decay[:, -1:], deficit - 0.5 * decay[:, -1], rcond=None)
    return np.append(free, 0.5 - free.sum())


def fit(n: int, deficit: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    def residual(log_rates):
        rates = np.exp(log_rates)
        return np.exp(-np.outer(REDUCED_TIMES, rates)) @ amplitudes(rates, deficit) - deficit

    log_rates = least_squares(residual, np.log(np.geomspace(0.005, 1.0, n)), xtol=1e-14, ftol=1e-14).x
    order = np.argsort(log_rates)
    rates = np.exp(log_rates[order])
    return amplitudes(rates, deficit), rates, float(np.abs(residual(np.log(rates))).max())


def main() -> None:
    deficit = 1.0 - np.array([wagner(s) for s in REDUCED_TIMES])
    print("WAGNER_FITS = {")
    for n in COUNTS:
        a, b, worst = fit(n, deficit)
        print(f"    {n}: (({', '.join(f'{v:.10f}' for v in a)}),")
        print(f"        ({', '.join(f'{v:.10f}' for v in b)})),    # largest |phi error| {worst:.2e}")
    print("}")


if __name__ == "__main__":
    main()
