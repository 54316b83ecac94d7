"""Eigen-analysis of the averaged fixed-frame equations and the projection of eigenvectors onto the shared
named coordinates (cases.results)."""

from __future__ import annotations

import numpy as np
from scipy.optimize import linear_sum_assignment

from cases.results import GIMBAL_COORDINATES, multiblade_parts, parse_coordinate

from .geometry import SystemModel
from .linearization import BladeLinearization


def structural_roots(lam: np.ndarray, state_matrix: np.ndarray) -> np.ndarray:
    """Which of the roots of the system with aerodynamic states are the structure's: all but those assigned one to
    one (nearest in the complex plane) to the eigenvalues of the state matrix alone, the lags' own poles, which
    the structure they are driven by perturbs little. Matching the structure to its quasi-steady roots instead
    fails where the unsteady aerodynamics move a heavily damped mode far: at delta3 = -45 deg and 30 kt the
    gimbal regressive root is -8.96 + 11.17i quasi-steady and -22.23 + 19.25i with the states, and the
    quasi-steady match took two real state roots near -9 for it."""
    poles = np.linalg.eigvals(state_matrix)
    rows, cols = linear_sum_assignment(np.abs(poles[:, None] - lam[None, :]))
    keep = np.ones(lam.size, dtype=bool)
    keep[cols] = False
    return keep


MASSLESS_TOLERANCE = 1e-12
"""A coordinate is massless when its mass row is below this fraction of the largest mass entry: a rigid blade
without section inertias has its mass points on the pitch axis, so its feathering's row is zero exactly (the
kinematics never move a point off the axis); the lightest coordinate with mass, the feathering with the Table 4
inertias (9.6e-3 lb-s^2-in), is 1.8e-4 of the rigid pylon's 52.5 lb-s^2-in."""


def massless_coordinates(M: np.ndarray) -> np.ndarray:
    """Which coordinates carry no mass (their rows of the symmetric mass matrix are zero)."""
    return np.abs(M).max(axis=1) <= MASSLESS_TOLERANCE * np.abs(M).max()


def eigen(M, C, K, states=None):
    """Eigenvalues and displacement parts of the eigenvectors of M x'' + C x' + K x = F s, with first-order
    states s' = A s + G_d x + G_v x' when states = (F, G_d, G_v, A) is given. Massless coordinates are condensed
    (`condensed`): they take no roots of their own."""
    massless = massless_coordinates(M)
    if not massless.any():
        lam, vec = _eigen(M, C, K, states)
        return lam, vec[:M.shape[0]]
    reduced, recover = condensed(M, C, K, states, massless)
    lam, vec = _eigen(*reduced)
    return lam, recover(lam, vec)


def condensed(M, C, K, states, massless):
    """The equations with the massless coordinates x_0 eliminated, and the map back to all coordinates.

    A massless coordinate's equation C_0r x_r' + K_0r x_r + K_00 x_0 = F_0 s is algebraic when no rate of x_0
    enters anywhere (C and G_v zero in its columns): x_0 = K_00^-1 (F_0 s - C_0r x_r' - K_0r x_r), and the rest
    keeps the form M x'' + C x' + K x = F s, s' = A s + G_d x + G_v x'. Two roots per massless coordinate (its
    infinite ones) leave the problem. A rate-dependent massless coordinate (a first-order equation) raises."""
    n = M.shape[0]
    z, r = np.flatnonzero(massless), np.flatnonzero(~massless)
    F, G_d, G_v, A_s = states if states is not None else (np.zeros((n, 0)), np.zeros((0, n)), np.zeros((0, n)),
                                                          np.zeros((0, 0)))
    if any(np.abs(X[:, z]).max(initial=0.0) > MASSLESS_TOLERANCE * np.abs(X).max(initial=0.0) for X in (C, G_v)):
        raise ArithmeticError("a massless coordinate whose rate enters the equations (first-order, not algebraic)")
    solve = np.linalg.solve
    X_k, X_c, X_f = solve(K[np.ix_(z, z)], K[np.ix_(z, r)]), solve(K[np.ix_(z, z)], C[np.ix_(z, r)]), \
        solve(K[np.ix_(z, z)], F[z])
    K_r0 = K[np.ix_(r, z)]
    M_r, C_r, K_r = M[np.ix_(r, r)], C[np.ix_(r, r)] - K_r0 @ X_c, K[np.ix_(r, r)] - K_r0 @ X_k
    reduced_states = None
    if states is not None:
        G_0 = G_d[:, z]
        reduced_states = (F[r] - K_r0 @ X_f, G_d[:, r] - G_0 @ X_k, G_v[:, r] - G_0 @ X_c, A_s + G_0 @ X_f)

    def recover(lam, vec):
        full = np.zeros((n, lam.size), dtype=complex)
        x_r, s = vec[:r.size], vec[2 * r.size:]
        full[r] = x_r
        full[z] = X_f @ s - X_k @ x_r - (X_c @ x_r) * lam
        return full

    return (M_r, C_r, K_r, reduced_states), recover


def _eigen(M, C, K, states=None):
    """Eigenvalues and eigenvectors (all states: displacements, rates, aerodynamic states) of the first-order
    form; M must be invertible."""
    n = M.shape[0]
    Z, I = np.zeros((n, n)), np.eye(n)
    if states is None:
        return np.linalg.eig(np.block([[Z, I], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]]))
    F, G_d, G_v, A_s = states
    m = A_s.shape[0]
    system = np.block([[Z, I, np.zeros((n, m))],
                       [-np.linalg.solve(M, K), -np.linalg.solve(M, C), np.linalg.solve(M, F)],
                       [G_d, G_v, A_s]])
    return np.linalg.eig(system)


def named_projection(model: SystemModel, lin: BladeLinearization, names) -> np.ndarray:
    """Rows mapping fixed-frame (multiblade) coordinates onto the shared named coordinates."""
    r = model.rotor
    N, n, na = r.blade_count, r.blade.n_dof, model.airframe.n_dof
    ntot = na + 2 + N * n
    parts = multiblade_parts(N)
    rows = []
    for coordinate in map(parse_coordinate, names):
        row = np.zeros(ntot)
        if coordinate.kind == "airframe":
            if coordinate.name in model.airframe.names:     # a locked airframe (verification set-up) stays zero
                row[model.airframe.names.index(coordinate.name)] = 1.0
        elif coordinate.kind == "gimbal":
            row[na + GIMBAL_COORDINATES.index(coordinate.name)] = 1.0
        else:
            m = parts.index(coordinate.part)
            row[na + 2 + m * n: na + 2 + (m + 1) * n] = lin.named[coordinate.quantity]
        rows.append(row)
    return np.array(rows)


