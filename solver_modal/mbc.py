"""Multiblade coordinates: the basis of docs/design.md ("Results") and the transformation of mixed-coordinate
matrices to the fixed frame."""

from __future__ import annotations

import math

import numpy as np

from .geometry import SystemModel


def mbc_basis(N: int, psi0: np.ndarray, omega: float):
    """B[s, k, m] = basis_m(psi_k): q_k = sum_m B z_m, with derivatives and the inverse (docs/design.md)."""
    psi = psi0[:, None] + 2 * math.pi * np.arange(N)[None] / N
    cols, d1, d2, w = [np.ones_like(psi)], [np.zeros_like(psi)], [np.zeros_like(psi)], [1.0 / N]
    for h in range(1, (N - 1) // 2 + 1):
        cc, ss = np.cos(h * psi), np.sin(h * psi)
        cols += [cc, ss]
        d1 += [-h * omega * ss, h * omega * cc]
        d2 += [-(h * omega) ** 2 * cc, -(h * omega) ** 2 * ss]
        w += [2.0 / N, 2.0 / N]
    if N % 2 == 0:
        sign = (-1.0) ** np.arange(N)
        cols.append(np.broadcast_to(sign, psi.shape))
        d1.append(np.zeros_like(psi))
        d2.append(np.zeros_like(psi))
        w.append(1.0 / N)
    B, Bd, Bdd = (np.stack(x, -1) for x in (cols, d1, d2))
    Binv = np.swapaxes(B, 1, 2) * np.array(w)[None, :, None]
    return B, Bd, Bdd, Binv


def _blocks(x: np.ndarray, per_blade: int, fixed: int, fixed_value: float) -> np.ndarray:
    """The transformation of [fixed coordinates, blade 0 block, blade 1 block, ...] that a per-station basis
    x (S, N, N) makes: identity (times fixed_value) on the fixed coordinates, x (x) I on the blade blocks (the
    multiblade coordinates ordered by component, then by the block's entries)."""
    S, N = x.shape[:2]
    out = np.zeros((S, fixed + N * per_blade, fixed + N * per_blade))
    out[:, :fixed, :fixed] = fixed_value * np.eye(fixed)
    out[:, fixed:, fixed:] = np.einsum("skm,ij->skimj", x, np.eye(per_blade)).reshape(S, N * per_blade, N * per_blade)
    return out


def fixed_frame(model: SystemModel, M, C, K, psi0):
    """Transform mixed-coordinate matrices to multiblade coordinates (per station)."""
    r = model.rotor
    N, n, na = r.blade_count, r.blade.n_dof, model.airframe.n_dof
    B, Bd, Bdd, Binv = mbc_basis(N, psi0, r.omega)
    nf = na + 2
    T, Td, Tdd, L = (_blocks(x, n, nf, v) for x, v in ((B, 1.0), (Bd, 0.0), (Bdd, 0.0), (Binv, 1.0)))
    Mf = L @ M @ T
    Cf = L @ (C @ T + 2 * M @ Td)
    Kf = L @ (K @ T + C @ Td + M @ Tdd)
    return Mf, Cf, Kf


def _times_basis(X: np.ndarray, x: np.ndarray, per_blade: int) -> np.ndarray:
    """X (S, rows, N per_blade) times the blade-block basis x (S, N, N) (x) I, without forming the Kronecker
    product (the states' blocks are hundreds wide)."""
    S, rows = X.shape[:2]
    N = x.shape[1]
    return np.einsum("srkp,skm->srmp", X.reshape(S, rows, N, per_blade), x).reshape(S, rows, N * per_blade)


def _basis_times(x: np.ndarray, X: np.ndarray, per_blade: int) -> np.ndarray:
    """(x (x) I) X for X (S, N per_blade, cols)."""
    S, _, cols = X.shape
    N = x.shape[1]
    return np.einsum("smk,skpc->smpc", x, X.reshape(S, N, per_blade, cols)).reshape(S, N * per_blade, cols)


def fixed_frame_states(model: SystemModel, terms, psi0):
    """The aerodynamic states' blocks in multiblade coordinates (per station): with q = T z and mu = B_s nu,
    M_f z'' + C_f z' + K_f z = F_f nu and nu' = A_f nu + G_d z + G_v z'. Returns (F_f, G_d, G_v, A_f)."""
    r = model.rotor
    N, n, na = r.blade_count, r.blade.n_dof, model.airframe.n_dof
    B, Bd, _, Binv = mbc_basis(N, psi0, r.omega)
    nf = na + 2
    p = terms.A.shape[0] // N
    T, Td, L = _blocks(B, n, nf, 1.0), _blocks(Bd, n, nf, 0.0), _blocks(Binv, n, nf, 1.0)
    S = psi0.size
    A = np.broadcast_to(terms.A, (S,) + terms.A.shape)
    A_f = _basis_times(Binv, _times_basis(A, B, p) - _times_basis(np.broadcast_to(np.eye(N * p), A.shape), Bd, p), p)
    return (L @ _times_basis(terms.F, B, p), _basis_times(Binv, terms.E_d @ T + terms.E_v @ Td, p),
            _basis_times(Binv, terms.E_v @ T, p), A_f)
