"""Eigen-analysis of the averaged fixed-frame equations and the projection of eigenvectors onto the shared
named coordinates (cases.results)."""

from __future__ import annotations

import numpy as np
import scipy.linalg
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


def eigen(M, C, K, states=None):
    """Eigenvalues and displacement parts of the eigenvectors of M x'' + C x' + K x = F s, with first-order
    states s' = A s + G_d x + G_v x' when states = (F, G_d, G_v, A) is given."""
    n = M.shape[0]
    Z, I = np.zeros((n, n)), np.eye(n)
    if states is not None:
        F, G_d, G_v, A_s = states
        m = A_s.shape[0]
        system = np.block([[Z, I, np.zeros((n, m))],
                           [-np.linalg.solve(M, K), -np.linalg.solve(M, C), np.linalg.solve(M, F)],
                           [G_d, G_v, A_s]])
        lam, vec = np.linalg.eig(system)
        return lam, vec[:n]
    try:
        A = np.block([[Z, I], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
        lam, vec = np.linalg.eig(A)
    except np.linalg.LinAlgError:
        lam, vec = scipy.linalg.eig(np.block([[Z, I], [-K, -C]]), np.block([[I, Z], [Z, M]]))
        keep = np.isfinite(lam)
        lam, vec = lam[keep], vec[:, keep]
    return lam, vec[:n]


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


