"""Rotor structural damping: a fraction of critical on every in-vacuo rotating mode of the rotor model.

The rotor's coordinates here are the gimbal tilt (in the axes of blade 0) and every blade's own
coordinates (all rigid-blade motions, or the retained elastic modes): the modes of the undamped
symmetric problem about the trim (centrifugal terms in, Coriolis out, airframe fixed) get
C_r = M Phi diag(2 zeta omega) Phi^T M, assembled in the rotating frame (docs/design.md).
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg

from .eigen import massless_coordinates
from .geometry import SystemModel
from .linearization import BladeLinearization, _sym, instant_matrices


def rotor_damping_rotating(model: SystemModel, lin: BladeLinearization, moments=None) -> np.ndarray:
    """Damping matrix of the rotor in rotating coordinates [gimbal (2, blade-0 axes), blades]:
    zeta on every in-vacuo mode of the undamped symmetric problem (centrifugal in, Coriolis out)."""
    r = model.rotor
    N, n = r.blade_count, r.blade.n_dof
    offsets = 2 * math.pi * np.arange(N) / N
    M, _, K = instant_matrices(model, lin, offsets, rotating_gimbal=True, aero_on=False, blade_offset=offsets,
                               moments=moments)
    nt = 2 + N * n
    Mg = np.zeros((nt, nt))
    Kg = np.zeros((nt, nt))
    for k in range(N):
        idx = np.r_[0:2, 2 + k * n: 2 + (k + 1) * n]
        Mg[np.ix_(idx, idx)] += M[k]
        Kg[np.ix_(idx, idx)] += K[k]
    Kg[:2, :2] += r.gimbal_spring * np.eye(2)
    if r.damping_ratio == 0.0:
        return np.zeros((nt, nt))
    omega, phi = _rotating_modes(Mg, Kg)
    Mphi = Mg @ phi
    return Mphi @ np.diag(2 * r.damping_ratio * omega) @ Mphi.T


def _rotating_modes(M: np.ndarray, K: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Frequencies and mass-normalized shapes of the undamped symmetric problem. Massless coordinates (a rigid
    blade's feathering without section inertias) follow the others statically, x_0 = -K_00^-1 K_0r x_r: the
    modes are those of the condensed problem, and M phi is zero on x_0, so the damping leaves those rows empty."""
    massless = massless_coordinates(M)
    z, r = np.flatnonzero(massless), np.flatnonzero(~massless)
    K, M = _sym(K), _sym(M)
    follow = -np.linalg.solve(K[np.ix_(z, z)], K[np.ix_(z, r)])
    w2, phi_r = scipy.linalg.eigh(K[np.ix_(r, r)] + K[np.ix_(r, z)] @ follow, M[np.ix_(r, r)])
    phi = np.zeros((M.shape[0], r.size))
    phi[r], phi[z] = phi_r, follow @ phi_r
    return np.sqrt(np.clip(w2, 0.0, None)), phi
