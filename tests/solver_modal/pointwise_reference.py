"""A second, point-by-point implementation of solver_modal's instant matrices, for tests only.

solver_modal.linearization.instant_matrices computes M, C, K of each blade instant from the blade's summed
moments sandwiched between hub columns; this module sums the same equations over the points one by one,
so a test can check that the algebra behind the fast form changes nothing.
"""

from __future__ import annotations

import numpy as np

from solver_modal.geometry import SystemModel
from solver_modal.linearization import (
    BladeLinearization,
    _apply,
    _cross_cols,
    _gram,
    _hess_rot,
    _instant_frames,
    _sym,
    _zx,
)


def instant_matrices_pointwise(model: SystemModel, lin: BladeLinearization, psi: np.ndarray, *, rotating_gimbal=False,
                     aero_on=True, blade_offset=None):
    """Local M, C, K (I, nl, nl) for blade instants at azimuths psi (I,), local coordinates
    [airframe, gimbal (2), blade dofs]. With rotating_gimbal the gimbal coordinates are the tilt in
    the frame of blade 0 (blade_offset = psi_k - psi_0 per instant), the airframe is left out and the
    equations are the time-invariant rotating-frame ones.

    This is the point-by-point form of the equations; `instant_matrices` computes the same matrices
    from the blade's summed moments (a test checks that they agree)."""
    r = model.rotor
    af = model.airframe
    om = r.omega
    n = r.blade.n_dof
    c, s = np.cos(psi), np.sin(psi)
    I = psi.size
    Eg, Ea, Ta, d = _instant_frames(af, c, s, rotating_gimbal, blade_offset)
    na = Ea.shape[-1]
    nl = na + 2 + n

    def jacobians(rho, rho_q, acc):
        """J, J_t, J_tt (I, P, 3, nl) in blade axes."""
        P = rho.shape[0]
        vel = om * np.stack([-rho[:, 1], rho[:, 0], np.zeros(P)], 1)
        Xa = rho[None] + d[:, None, :]
        Ja = Ta[:, None] + _cross_cols(Ea, Xa)
        Jg = _cross_cols(Eg, np.broadcast_to(rho, (I,) + rho.shape))
        Jb = np.broadcast_to(rho_q, (I,) + rho_q.shape)
        J = np.concatenate([Ja, Jg, Jb], -1)
        if rotating_gimbal:
            Jt = om * _zx(J)
            Jtt = om * _zx(Jt)
        else:
            vb = np.broadcast_to(vel, (I,) + vel.shape)
            ab = np.broadcast_to(acc, (I,) + acc.shape)
            Jt = np.concatenate([_cross_cols(Ea, vb), _cross_cols(Eg, vb), om * _zx(Jb)], -1)
            Jtt = np.concatenate([_cross_cols(Ea, ab), _cross_cols(Eg, ab), om**2 * _zx(_zx(Jb))], -1)
        return J, Jt, Jtt

    def second_order(rho, rho_q, f, s_qq):
        """sum over points of f . d2 r / dq2 (I, nl, nl)."""
        Hm = np.zeros((I, nl, nl))
        P = rho.shape[0]
        fb = np.broadcast_to(f, (I, P, 3))
        Xa = rho[None] + d[:, None, :]
        rb = np.broadcast_to(rho, (I, P, 3))
        a_, g_, b_ = slice(0, na), slice(na, na + 2), slice(na + 2, nl)
        Hm[:, a_, a_] = _sym(_hess_rot(Ea, Ea, Xa, fb))
        Hm[:, g_, g_] = _sym(_hess_rot(Eg, Eg, rb, fb))
        Hag = _hess_rot(Ea, Eg, rb, fb)
        Hm[:, a_, g_] = Hag
        Hm[:, g_, a_] = np.swapaxes(Hag, 1, 2)
        qxf = np.sum(np.cross(rho_q, f[:, :, None], axisa=1, axisb=1, axisc=1), axis=0)   # (3, n)
        Haq = np.swapaxes(Ea, 1, 2) @ qxf
        Hgq = np.swapaxes(Eg, 1, 2) @ qxf
        Hm[:, a_, b_] = Haq
        Hm[:, b_, a_] = np.swapaxes(Haq, 1, 2)
        Hm[:, g_, b_] = Hgq
        Hm[:, b_, g_] = np.swapaxes(Hgq, 1, 2)
        Hm[:, b_, b_] = s_qq
        return Hm

    J, Jt, Jtt = jacobians(lin.rho, lin.rho_q, lin.acc)
    m = lin.mass
    M = _gram(J, J, m)
    C = 2 * _gram(J, Jt, m)
    K = _gram(J, Jtt, m) + second_order(lin.rho, lin.rho_q, m[:, None] * lin.acc,
                                                                 lin.s_inertia)
    if rotating_gimbal:
        C = np.zeros_like(C)          # Coriolis out: the undamped symmetric problem
    # springs of the blade: gimbal tilt in blade axes is Eg[:2] g
    T = np.zeros((I, 2 + n, nl))
    T[:, :2, na:na + 2] = Eg[:, :2, :]
    T[:, 2:, na + 2:] = np.eye(n)
    K = K + np.swapaxes(T, 1, 2) @ lin.springs @ T
    if aero_on and model.rotor.density > 0 and not rotating_gimbal:
        Jp, Jpt, _ = jacobians(lin.rho_p, lin.rho_pq, np.zeros_like(lin.rho_p))
        A = lin.rho_p.shape[0]

        def orient(v, v_q):
            vb = np.broadcast_to(v, (I, A, 3))
            return np.concatenate([_cross_cols(Ea, vb), _cross_cols(Eg, vb),
                                   np.broadcast_to(v_q, (I,) + v_q.shape)], -1)

        Dc = orient(lin.chord, lin.chord_q)
        Dn = orient(lin.normal, lin.normal_q)
        dF_dq = -_apply(lin.a_w, Jpt) + _apply(lin.a_c, Dc) + _apply(lin.a_n, Dn)
        K = K - _gram(Jp, dF_dq) - second_order(lin.rho_p, lin.rho_pq, lin.force, lin.s_aero)
        C = C + _gram(Jp, _apply(lin.a_w, Jp))
    return M, C, K
