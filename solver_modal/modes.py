"""Rotating in-vacuo modes of the elastic blade (hub and swashplate held) from its beam model, and the modal
basis the trim and stability use: the lowest flap, lag and torsion modes (numerics.modal counts).

The mass and stiffness matrices of the nodal coordinates are those of the undamped symmetric problem about
a state d (centrifugal terms in, Coriolis out; docs/design.md "Conventions of the elastic stage"):

    M = sum_p m_p J_p^T J_p,
    K = d2(strain + bearings + link)/dd2 - Omega^2 sum_p m_p (J_xp^T J_xp + J_yp^T J_yp) + sum_p m_p a*_p . H_p

with a* = -Omega^2 (x, y, 0) the centripetal acceleration of each mass point (hub frame: the blade's own frame
is mounted by the precone and undersling, blade.Mount). Every point depends on the
nodal coordinates through the six local variables of its station (v, w, v', w', alpha, U), linear in d but
for the foreshortening U (beam.Stations), so J = f_w W and H = W^T f_ww W + f_U U_dd: the point functions are
differentiated in their six local variables only (complex step, central differences).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from cases import UnsupportedFeature

from .beam import BeamBlade, axis_points, density, section_triads
from .kinematics import COMPLEX_STEP, HESSIAN_STEP, jacobian_and_hessian

FAMILIES = ("flap", "lag", "torsion")


@dataclass(frozen=True)
class BladeModes:
    """Selected modes: shapes (n_dofs, n) scaled to a largest nodal displacement (in) or rotation (rad) of 1."""

    shapes: np.ndarray
    frequency_hz: np.ndarray
    family: tuple[str, ...]
    all_frequency_hz: np.ndarray
    all_family: tuple[str, ...]
    mass_matrix: np.ndarray      # (n_dofs, n_dofs) of the nodal coordinates at the state the modes are about


def _pointwise_derivatives(fn, local: np.ndarray):
    """Per-point value, first and second derivatives of fn(local (..., P, k)) -> (..., P, c) in the k local
    variables of each point: (P, c), (P, c, k), (P, c, k, k)."""
    k = local.shape[-1]
    eye = np.eye(k)
    h = HESSIAN_STEP
    shifted = np.concatenate([local[None] + h * eye[:, None, :], local[None] - h * eye[:, None, :], local[None]])
    stepped = shifted[:, None] + 1j * COMPLEX_STEP * eye[None, :, None, :]          # (2k + 1, k, P, k)
    d1 = fn(stepped).imag / COMPLEX_STEP                                             # (2k + 1, k, P, c)
    value = fn(local.astype(float))
    jac = np.moveaxis(d1[-1], 0, -1)                                                 # (P, c, k)
    hess = np.moveaxis((d1[:k] - d1[k:2 * k]) / (2 * h), (0, 1), (-1, -2))           # (P, c, k, k)
    return value, jac, 0.5 * (hess + np.swapaxes(hess, -1, -2))


def _station_jacobian(blade: BeamBlade, y: np.ndarray, stations: np.ndarray) -> np.ndarray:
    """W_s = d(v, w, v', w', alpha, U)/dy at the given stations: (S, 6, m)."""
    st = blade.stations
    return np.concatenate([st.rows[stations], st.fore_gradient(y)[stations, None, :]], 1)


def vacuum_matrices(blade: BeamBlade, y: np.ndarray, collective: float, omega: float) -> tuple[np.ndarray, np.ndarray]:
    """M and K of the blade's coordinates about the state y, hub and swashplate held, in vacuum."""
    st = blade.stations
    local = st.local(y)
    ps = blade.mass_station
    # a mass point is axis(v, w, U) + T(v', w', alpha) offset: only the section triad is nonlinear, so it is
    # differentiated once per station in its three angles and applied to each point's offset
    stations, point_station = np.unique(ps, return_inverse=True)
    sub = st.subset(stations)

    def triad(angles):
        w = np.zeros(angles.shape[:-1] + (6,), dtype=angles.dtype)
        w[..., 2:5] = angles
        return section_triads(sub, w).reshape(angles.shape[:-1] + (9,))

    t0, t1, t2 = _pointwise_derivatives(triad, local[stations, 2:5])
    o = blade.mass_offset
    T = t0.reshape(-1, 3, 3)[point_station]
    rho = axis_points(sub, local[stations])[point_station] + np.einsum("pij,pj->pi", T, o)
    f_w = np.zeros((ps.size, 3, 6))
    P = st.mount.rotation
    f_w[:, :, 0], f_w[:, :, 1], f_w[:, :, 5] = P[:, 1], P[:, 2], P[:, 0]            # v, w, U move the axis
    f_w[:, :, 2:5] = np.einsum("pijk,pj->pik", t1.reshape(-1, 3, 3, 3)[point_station], o)
    f_ww = np.zeros((ps.size, 3, 6, 6))
    f_ww[:, :, 2:5, 2:5] = np.einsum("pijkl,pj->pikl", t2.reshape(-1, 3, 3, 3, 3)[point_station], o)
    W = _station_jacobian(blade, y, np.arange(st.x.size))
    Wp = W[ps]
    J = f_w @ Wp                                                                     # (P, 3, m)
    m = blade.mass
    mJ = (m[:, None, None] * J).reshape(-1, J.shape[-1])
    M = mJ.T @ J.reshape(-1, J.shape[-1])
    g = -m[:, None] * omega**2 * np.concatenate([rho[:, :2], np.zeros((rho.shape[0], 1))], 1)   # m a*
    K = -omega**2 * (mJ.reshape(J.shape)[:, :2].reshape(-1, J.shape[-1]).T @ J[:, :2].reshape(-1, J.shape[-1]))
    gH = np.einsum("pc,pckl->pkl", g, f_ww) @ Wp                                     # (P, 6, m)
    K = K + Wp.reshape(-1, Wp.shape[-1]).T @ gH.reshape(-1, Wp.shape[-1])
    K = K + st.fore_hessian(y, np.bincount(ps, g @ P[:, 0], st.x.size))              # U acts along the coned span
    # strain energy: each quadrature point's density in its (k_y, k_z, alpha, alpha')
    strain = blade.strain
    z = np.einsum("gkm,m->gk", strain.rows, y)
    _, _, e_zz = _pointwise_derivatives(lambda zz: density(zz, strain)[..., None], z)
    weighted = (strain.weight[:, None, None] * e_zz[:, 0]) @ strain.rows                # (G, 4, m)
    K = K + strain.rows.reshape(-1, strain.rows.shape[-1]).T @ weighted.reshape(-1, strain.rows.shape[-1])
    # bearings and link: each a function of the local variables of the one or two stations it reads
    zero_tilt = lambda z: np.zeros(z.shape[:-1] + (2,))
    joints = [((b.a, b.b), lambda z, b=b: blade.bearing_energy(b, z[..., :6], z[..., 6:])) for b in blade.bearings]
    if blade.horn is not None:
        joints.append(((blade.horn.station,), lambda z: blade.link_energy(z, zero_tilt(z), collective)))
    for used, energy in joints:
        used = np.array(used)
        _, grad, hess = jacobian_and_hessian(energy, local[used].ravel())
        Wu = W[used].reshape(used.size * 6, -1)
        K = K + Wu.T @ hess @ Wu + st.fore_hessian(y, np.bincount(used, grad.reshape(used.size, 6)[:, 5],
                                                                  st.x.size))
    return 0.5 * (M + M.T), 0.5 * (K + K.T)


def _families(blade: BeamBlade, M: np.ndarray, shapes: np.ndarray) -> tuple[str, ...]:
    """Each mode's family by where its kinetic energy lies: lag (v, v'), flap (w, w') or torsion (alpha)."""
    kind = np.tile(np.arange(5), blade.mesh.n_dofs // 5)
    groups = {"lag": (kind == 0) | (kind == 1), "flap": (kind == 2) | (kind == 3), "torsion": kind == 4}
    Mphi = M @ shapes
    shares = {name: np.sum(shapes[mask] * Mphi[mask], 0) for name, mask in groups.items()}
    order = list(shares)
    stacked = np.stack([shares[k] for k in order])
    return tuple(order[i] for i in np.argmax(stacked, 0))


def blade_modes(blade: BeamBlade, y: np.ndarray, collective: float, omega: float,
                counts: dict[str, int]) -> BladeModes:
    """The lowest `counts[family]` modes of each family about the state y (nodal coordinates)."""
    M, K = vacuum_matrices(blade, y, collective, omega)
    try:
        w2, phi = scipy.linalg.eigh(K, M)
    except np.linalg.LinAlgError as exc:
        raise UnsupportedFeature("solver_modal", "?", f"blade modes: the beam model's mass matrix is singular "
                                 f"({exc})") from None
    family = _families(blade, M, phi)
    chosen = []
    for name in FAMILIES:
        picks = [j for j in range(w2.size) if family[j] == name][:counts.get(name, 0)]
        if len(picks) < counts.get(name, 0):
            raise UnsupportedFeature("solver_modal", "?", f"the beam model has only {len(picks)} {name} modes")
        chosen += picks
    chosen.sort()
    shapes = phi[:, chosen]
    kind = np.tile(np.arange(5), blade.mesh.n_dofs // 5)
    displacement = (kind == 0) | (kind == 2) | (kind == 4)       # v, w (in) and alpha (rad), not the slopes
    largest = shapes[displacement][np.argmax(np.abs(shapes[displacement]), 0), np.arange(len(chosen))]
    freq = np.sqrt(np.clip(w2, 0.0, None)) / (2 * np.pi)
    return BladeModes(shapes=shapes / largest, frequency_hz=freq[chosen], family=tuple(family[j] for j in chosen),
                      all_frequency_hz=freq, all_family=family, mass_matrix=M)
