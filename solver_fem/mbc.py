"""Multiblade coordinate transformation of per-blade rotating DOFs and of second-order coefficient matrices.

Convention (cases/results.py, docs/design.md): blade k at psi_k = psi + 2 pi k / N;
u_0 = (1/N) sum u_k, u_nc = (2/N) sum u_k cos(n psi_k), u_ns = (2/N) sum u_k sin(n psi_k),
u_d = (1/N) sum u_k (-1)^k (even N). The inverse is
u_k = u_0 + sum_n (u_nc cos n psi_k + u_ns sin n psi_k) + u_d (-1)^k.

The full transform acts on a DOF vector laid out as [fixed DOFs, blade 0 DOFs,
blade 1 DOFs, ...] and returns [fixed DOFs, MBC DOFs ordered by blade DOF then
by multiblade component (0, 1c, 1s, ..., d)].
"""

from __future__ import annotations

import numpy as np


def blade_to_multiblade_columns(blade_count: int, psi: float, order: int = 0) -> np.ndarray:
    """d^order/dpsi^order of the N x N matrix B with u_blades = B u_multiblade (rows k, columns 0, 1c, 1s, ...)."""
    k = np.arange(blade_count)
    psi_k = psi + 2.0 * np.pi * k / blade_count
    columns = [np.ones(blade_count) if order == 0 else np.zeros(blade_count)]
    for n in range(1, (blade_count - 1) // 2 + 1):
        # d^m/dpsi^m cos(n psi) = n^m cos(n psi + m pi / 2)
        columns.append(n**order * np.cos(n * psi_k + order * np.pi / 2))
        columns.append(n**order * np.sin(n * psi_k + order * np.pi / 2))
    if blade_count % 2 == 0:
        columns.append((-1.0) ** k if order == 0 else np.zeros(blade_count))
    return np.stack(columns, axis=1)


def multiblade_from_blades(blade_count: int, psi: float) -> np.ndarray:
    """The forward transform (N x N): u_multiblade = F u_blades, the exact inverse of the columns matrix."""
    k = np.arange(blade_count)
    psi_k = psi + 2.0 * np.pi * k / blade_count
    rows = [np.full(blade_count, 1.0 / blade_count)]
    for n in range(1, (blade_count - 1) // 2 + 1):
        rows.append(2.0 / blade_count * np.cos(n * psi_k))
        rows.append(2.0 / blade_count * np.sin(n * psi_k))
    if blade_count % 2 == 0:
        rows.append((-1.0) ** k / blade_count)
    return np.stack(rows, axis=0)


def full_transform(n_fixed: int, blade_count: int, dofs_per_blade: int, psi: float, order: int = 0) -> np.ndarray:
    """d^order/dpsi^order of T with x = T z: x = [fixed, blade-major blade DOFs], z = [fixed, DOF-major MBC]."""
    b = blade_to_multiblade_columns(blade_count, psi, order)
    n = n_fixed + blade_count * dofs_per_blade
    t = np.zeros((n, n))
    if order == 0:
        t[:n_fixed, :n_fixed] = np.eye(n_fixed)
    for d in range(dofs_per_blade):
        rows = n_fixed + np.arange(blade_count) * dofs_per_blade + d
        cols = n_fixed + d * blade_count + np.arange(blade_count)
        t[np.ix_(rows, cols)] = b
    return t


def full_inverse(n_fixed: int, blade_count: int, dofs_per_blade: int, psi: float) -> np.ndarray:
    """T^-1 built from the forward multiblade sums."""
    f = multiblade_from_blades(blade_count, psi)
    n = n_fixed + blade_count * dofs_per_blade
    t = np.zeros((n, n))
    t[:n_fixed, :n_fixed] = np.eye(n_fixed)
    for d in range(dofs_per_blade):
        rows = n_fixed + d * blade_count + np.arange(blade_count)
        cols = n_fixed + np.arange(blade_count) * dofs_per_blade + d
        t[np.ix_(rows, cols)] = f
    return t


def _times_transform(matrix, n_fixed, blade_count, dofs_per_blade, blades, keep_fixed):
    """matrix @ T for T with `blades` (N x N, rows k, columns 0, 1c, ...) on every blade DOF: the blade-major
    columns are mixed over the blade index by reshaping (no dense T)."""
    n = matrix.shape[0]
    blade = matrix[:, n_fixed:].reshape(n, blade_count, dofs_per_blade)   # (rows, blade k, blade DOF d)
    mixed = (np.swapaxes(blade, 1, 2) @ blades).reshape(n, blade_count * dofs_per_blade)
    fixed = matrix[:, :n_fixed] if keep_fixed else np.zeros((n, n_fixed))
    return np.concatenate([fixed, mixed], axis=1)


def _inverse_times(matrix, n_fixed, blade_count, dofs_per_blade, psi):
    """T^-1 @ matrix: the forward multiblade sums over the blade-major rows, DOF-major rows out."""
    forward = multiblade_from_blades(blade_count, psi)
    columns = matrix.shape[1]
    blade = matrix[n_fixed:].reshape(blade_count, dofs_per_blade * columns)            # (blade k, (d, column))
    mixed = (forward @ blade).reshape(blade_count, dofs_per_blade, columns)            # (part j, d, column)
    mixed = np.swapaxes(mixed, 0, 1).reshape(blade_count * dofs_per_blade, columns)
    return np.concatenate([matrix[:n_fixed], mixed], axis=0)


def transform_matrices(mass, damping, stiffness, n_fixed, blade_count, dofs_per_blade, psi, omega):
    """Fixed-frame (M, C, K) from rotating-frame ones at azimuth psi, rotor speed omega (rad/s).

    With x = T(psi) z and psi' = omega: x' = T z' + omega T_psi z and
    x'' = T z'' + 2 omega T_psi z' + omega^2 T_psipsi z, premultiplied by T^-1 (each blade coordinate mixes
    only with the same coordinate of the other blades, so T is applied by reshaping, never formed).
    """
    shape = (n_fixed, blade_count, dofs_per_blade)

    def times(matrix, order):
        columns = blade_to_multiblade_columns(blade_count, psi, order) * omega**order
        return _times_transform(np.asarray(matrix), *shape, columns, order == 0)

    m = _inverse_times(times(mass, 0), *shape, psi)
    c = _inverse_times(times(damping, 0) + 2.0 * times(mass, 1), *shape, psi)
    k = _inverse_times(times(stiffness, 0) + times(damping, 1) + times(mass, 2), *shape, psi)
    return m, c, k


def transform_state_terms(force, angle, angle_rate, state_matrix, n_fixed, blade_count, dofs_per_blade,
                          states_per_blade, psi, omega):
    """Fixed-frame terms of first-order per-blade states x (blade-major, states_per_blade each) coupled to the
    second-order coordinates z: M z'' + C z' + K z + force x = 0, x' = state_matrix x + angle z + angle_rate z'.

    With z = T(psi) z_m, x = B(psi) x_m (the same multiblade sums on the states, no fixed part):
    force_m = T^-1 force B, angle_m = B^-1 (angle T + omega angle_rate T_psi), angle_rate_m = B^-1 angle_rate T,
    state_matrix_m = B^-1 (state_matrix B - omega B_psi)."""
    structure = (n_fixed, blade_count, dofs_per_blade)
    states = (0, blade_count, states_per_blade)

    def times(matrix, shape, order):
        columns = blade_to_multiblade_columns(blade_count, psi, order) * omega**order
        return _times_transform(np.asarray(matrix), *shape, columns, order == 0)

    force_m = _inverse_times(times(force, states, 0), *structure, psi)
    angle_m = _inverse_times(times(angle, structure, 0) + times(angle_rate, structure, 1), *states, psi)
    angle_rate_m = _inverse_times(times(angle_rate, structure, 0), *states, psi)
    state_m = _inverse_times(times(state_matrix, states, 0) - times(np.eye(state_matrix.shape[0]), states, 1),
                             *states, psi)
    return force_m, angle_m, angle_rate_m, state_m
