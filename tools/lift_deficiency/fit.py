"""Fit the rational approximations of Theodorsen's lift deficiency function that solver_modal realizes as
aerodynamic states (solver_modal/unsteady.py, LIFT_DEFICIENCY_FITS), and print them as that table.

    C(k) ~ 1 - sum_j a_j (i k) / (i k + p_j),    k = omega b / U,

n poles p_j > 0 (nondimensional by U / b) and residues a_j. C(0) = 1 holds by construction; the a_j are the
linear least-squares residues for given poles, and the poles minimize the largest error |C - C_exact| over
reduced frequencies 1e-4 to 20 (dense where the rotor's wing modes sit, k = 0.01-0.1), by least squares on the
error raised to growing powers (4, 8, 16: a smooth path to the minimax). C_exact is H1(2)(k) / (H1(2)(k) +
i H0(2)(k)) from scipy.special. Deterministic: fixed starting poles, no random restarts.

Run from the repository root: python tools/lift_deficiency/fit.py
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import least_squares
from scipy.special import hankel2

K = np.concatenate([np.geomspace(1e-4, 0.05, 300), np.linspace(0.05, 2.0, 800)[1:], np.linspace(2.0, 20.0, 100)[1:]])
EXACT = hankel2(1, K) / (hankel2(1, K) + 1j * hankel2(0, K))


def columns(poles: np.ndarray, k: np.ndarray) -> np.ndarray:
    return (1j * k[:, None]) / (1j * k[:, None] + poles[None, :])


def residues(poles: np.ndarray) -> np.ndarray:
    phi = columns(poles, K)
    target = 1.0 - EXACT
    a, *_ = np.linalg.lstsq(np.vstack([phi.real, phi.imag]), np.concatenate([target.real, target.imag]), rcond=None)
    return a


def error(log_poles: np.ndarray) -> np.ndarray:
    poles = np.exp(log_poles)
    return np.abs(1.0 - columns(poles, K) @ residues(poles) - EXACT)


def fit(n: int) -> tuple[np.ndarray, np.ndarray, float]:
    x = np.log(np.geomspace(0.01, 1.0, n))
    for power in (2, 4, 8, 16):
        x = least_squares(lambda y, power=power: error(y) ** (power / 2), x, xtol=1e-12, ftol=1e-12).x
    poles = np.sort(np.exp(x))
    return poles, residues(poles), float(error(np.log(poles)).max())


def main() -> None:
    print("LIFT_DEFICIENCY_FITS = {")
    for n in range(2, 7):
        poles, a, worst = fit(n)
        print(f"    {n}: (({', '.join(f'{p:.10g}' for p in poles)}),")
        print(f"        ({', '.join(f'{r:.10g}' for r in a)})),   # max |C - C_exact| {worst:.2e}")
    print("}")


if __name__ == "__main__":
    main()
