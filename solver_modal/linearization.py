"""The linearized rotor/gimbal/airframe equations about trim, in mixed coordinates (airframe and gimbal in
the fixed frame, each blade in its rotating frame).

Kinematics (canonical rotor axes, README.md): a point of blade k is at

    r = u(q_a) + R(alpha(q_a)) [d + R(gamma(g)) Rz(psi_k) rho(q_k)] - d

with u, alpha the airframe hub translation and rotation (d = hub minus rotation centre: the
rigid-pylon pivot, zero for modal airframes), gamma the gimbal tilt and rho the blade-frame
position. D'Alembert's principle, sum J^T (m a) + dU/dq = sum J^T F, linearized about the trim
(q_k constant in the rotating frame, airframe and gimbal at zero), gives

    M = sum m J^T J,   C = 2 sum m J^T J_t,   K = sum m (J^T J_tt + H:a*)

with J = dr/dq, J_t and J_tt its partial time derivatives along the reference motion and
H:a* the second derivatives of r contracted with the reference acceleration a*; the
aerodynamic forces add their velocity, orientation and H:F* terms the same way. J, J_t,
J_tt and the rotation-rotation second derivatives are written analytically; the blade's own
derivatives come from its model (blade.Blade) by complex step and central differences.
Every sum over the blade's points is a constant matrix of the blade (BladeMoments) that each
azimuth only sandwiches between its hub columns.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import aero
from . import kinematics as kin
from .blade import split_points
from .geometry import SystemModel
from .trim import Trim, spring_hessian


@dataclass(frozen=True)
class BladeLinearization:
    """Blade-frame quantities at trim, the same for every blade and azimuth in axial flow."""

    rho: np.ndarray         # (P, 3) mass points
    rho_q: np.ndarray       # (P, 3, n)
    mass: np.ndarray        # (P,)
    acc: np.ndarray         # (P, 3) reference (centripetal) acceleration
    s_inertia: np.ndarray   # (n, n) sum m a* . d2 rho / dq2
    rho_p: np.ndarray       # (A, 3) aerodynamic centres
    rho_pq: np.ndarray      # (A, 3, n)
    chord: np.ndarray       # (A, 3)
    chord_q: np.ndarray     # (A, 3, n)
    normal: np.ndarray
    normal_q: np.ndarray
    force: np.ndarray       # (A, 3) trim panel forces
    a_w: np.ndarray         # (A, 3, 3)
    a_c: np.ndarray
    a_n: np.ndarray
    s_aero: np.ndarray      # (n, n) sum F* . d2 rho_p / dq2
    moment: np.ndarray      # (A,) trim pitching moments about the span, nose up
    m_w: np.ndarray         # (A, 3) dM/dW, dM/dc, dM/dn
    m_c: np.ndarray
    m_n: np.ndarray
    chord_qq: np.ndarray    # (A, 3, n, n) second derivatives of the chord vectors
    springs: np.ndarray     # (2 + n, 2 + n) Hessian over (tilt_x, tilt_y, q)
    named: dict             # per-blade rows for flap, lag, pitch: (n,)


def blade_linearization(model: SystemModel, trim: Trim) -> BladeLinearization:
    """The blade-frame quantities of the linearized equations at the trim (the same for every blade)."""
    r = model.rotor
    b = r.blade
    om = r.omega
    q = trim.q_mean.copy()
    coll = trim.collective_rad
    pts, jac, hess = kin.jacobian_and_hessian(lambda x: b.points(x, np.full(x.shape[:-1], coll)), q)
    rho, rho_p, chord, normal = split_points(b, pts)
    J, Jp, chord_q, normal_q = split_points(b, jac, 1)
    Hm, Hp = split_points(b, hess, 2)[:2]
    acc = -om**2 * np.concatenate([rho[:, :2], np.zeros((rho.shape[0], 1))], 1)
    s_inertia = np.einsum("p,pi,pimn->mn", b.mass, acc, Hm)
    A = rho_p.shape[0]
    if r.density > 0:
        air = np.array([0.0, 0.0, -(trim.speed_in_per_s + trim.inflow_in_per_s)])
        W = air - om * np.stack([-rho_p[:, 1], rho_p[:, 0], np.zeros(A)], 1)
        scale = 0.5 * r.density * b.chord_in * b.aero_width
        args = (W, chord, normal, scale, b.chord_in, r.section, r.speed_of_sound_in_per_s)
        loads, d = aero.section_loads(*args), aero.load_derivatives(*args)
        F, moment = loads.force, loads.moment
        a_w, a_c, a_n, m_w, m_c, m_n = d.a_w, d.a_c, d.a_n, d.m_w, d.m_c, d.m_n
    else:
        F, moment = np.zeros((A, 3)), np.zeros(A)
        a_w = a_c = a_n = np.zeros((A, 3, 3))
        m_w = m_c = m_n = np.zeros((A, 3))
    return BladeLinearization(rho=rho, rho_q=J, mass=b.mass, acc=acc, s_inertia=s_inertia, rho_p=rho_p,
                              rho_pq=Jp, chord=chord, chord_q=chord_q, normal=normal, normal_q=normal_q,
                              force=F, a_w=a_w, a_c=a_c, a_n=a_n, s_aero=np.einsum("pi,pimn->mn", F, Hp),
                              moment=moment, m_w=m_w, m_c=m_c, m_n=m_n, chord_qq=split_points(b, hess, 2)[2],
                              springs=spring_hessian(b, q, np.zeros(2), coll), named=b.named_rows(q, coll))


def _to_blade(v, c, s):
    """Canonical vectors (..., 3, m) into blade axes at azimuths with cos c and sin s (shape (I,))."""
    x, y, z = v[..., 0, :], v[..., 1, :], v[..., 2, :]
    c = c[:, None]
    s = s[:, None]
    return np.stack([x * c + y * s, -x * s + y * c, np.broadcast_to(z, (c.shape[0],) + z.shape[-1:])], 1)


def _zx(v):
    """z-hat cross v along axis -2 (vectors stored as (..., 3, m)) or the last axis of (..., 3)."""
    return np.stack([-v[..., 1, :], v[..., 0, :], np.zeros_like(v[..., 0, :])], -2)


def _cross_cols(e, x):
    """e (I, 3, m) cross x (I or 1, P, 3) -> (I, P, 3, m), by components (np.cross is slow here)."""
    e0, e1, e2 = e[:, None, 0, :], e[:, None, 1, :], e[:, None, 2, :]
    x0, x1, x2 = x[..., 0, None], x[..., 1, None], x[..., 2, None]
    return np.stack([e1 * x2 - e2 * x1, e2 * x0 - e0 * x2, e0 * x1 - e1 * x0], -2)


def _hess_rot(E1, E2, X, f):
    """sum over points of f . (e1 x (e2 x X)) = (f.e2)(e1.X) - (f.X)(e1.e2): (I, m1, m2)."""
    e1x = X @ E1                                     # (I, P, m1)
    e2f = f @ E2
    fx = np.sum(f * X, axis=(1, 2))                  # (I,)
    return np.swapaxes(e1x, 1, 2) @ e2f - fx[:, None, None] * (np.swapaxes(E1, 1, 2) @ E2)


def _gram(A, B, w=None):
    """sum over points and components of w_p A[i,p,k,m] B[i,p,k,n] -> (I, m, n), as one matmul."""
    if w is not None:
        A = A * w[None, :, None, None]
    I = A.shape[0]
    return np.swapaxes(A.reshape(I, -1, A.shape[-1]), 1, 2) @ B.reshape(I, -1, B.shape[-1])


def _apply(mats, X):
    """per-point 3x3 matrices (P, 3, 3) applied to X (I, P, 3, m)."""
    return np.matmul(mats[None], X)


def _sym(a):
    return 0.5 * (a + np.swapaxes(a, -1, -2))


def _instant_frames(af, c, s, rotating_gimbal, blade_offset):
    """Gimbal (I, 3, 2), airframe rotation and translation (I, 3, na) and pivot offset (I, 3) in blade axes."""
    I = c.size
    if rotating_gimbal:
        co, so = np.cos(blade_offset), np.sin(blade_offset)
        Eg = np.stack([np.stack([co, -so, 0 * co], 1), np.stack([so, co, 0 * co], 1)], 2)
        return Eg, np.zeros((I, 3, 0)), np.zeros((I, 3, 0)), np.zeros((I, 3))
    Eg = np.stack([np.stack([-s, -c, 0 * c], 1), np.stack([c, -s, 0 * c], 1)], 2)
    return (Eg, _to_blade(af.rotation[None], c, s), _to_blade(af.translation[None], c, s),
            _to_blade(af.pivot_offset[None, :, None], c, s)[..., 0])


def _skew_points(v):
    """(P, 3) -> (P, 3, 3) with S(v) x = v x x."""
    return kin.skew(v)


@dataclass(frozen=True)
class BladeMoments:
    """Point sums of one blade at trim, in blade axes. With the point Jacobian written as
    J_p = Psi_p blockdiag(H, I_n), Psi_p = [I, -S(rho_p) | rho_q,p] (hub translation, hub rotation
    vector, blade dofs) and H the instant's hub columns, every sum over points becomes a constant
    (6+n)-square matrix sandwiched between H's."""

    m0: np.ndarray          # sum m Psi^T Psi
    c0: np.ndarray          # 2 sum m Psi^T Psi_t
    k0: np.ndarray          # sum m Psi^T Psi_tt
    k0_rot: np.ndarray      # sum m Psi^T Omega^2 Z^2 Psi (rotating-frame form)
    w_inertia: tuple        # (sum (rho f^T - f.rho I), sum f, sum rho_q x f) for f = m a*
    s_inertia: np.ndarray
    c_aero: np.ndarray      # sum Psi^T A_W Psi
    k_aero: np.ndarray      # -sum Psi^T (-A_W Psi_t + A_c D_c + A_n D_n)
    w_aero: tuple
    s_aero: np.ndarray
    springs: np.ndarray


def _psi(rho, rho_q):
    P = rho.shape[0]
    return np.concatenate([np.broadcast_to(np.eye(3), (P, 3, 3)), -_skew_points(rho), rho_q], -1)


def _zcross_mat(om):
    return om * np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])


def _hub_rates(v, rho_q, Z):
    """Psi-like rates: [0, -S(v) | Z rho_q]."""
    P = v.shape[0]
    return np.concatenate([np.zeros((P, 3, 3)), -_skew_points(v), Z @ rho_q], -1)


def _wsums(rho, rho_q, f):
    w = np.einsum("pi,pj->ij", rho, f) - np.sum(f * rho) * np.eye(3)
    q = np.sum(kin.cross(np.moveaxis(rho_q, -1, 1), f[:, None, :]), axis=0).T if rho_q.shape[-1] else np.zeros((3, 0))
    return w, f.sum(0), q


def _pitching_moment_terms(lin: BladeLinearization, Pp, Pp_t, Dc, Dn):
    """Damping and stiffness of the sections' pitching moments M s (s = c x n, about the span), in the blade
    coordinates (hub translation, hub rotation, blade q).

    The moment works through the section's rotation: its generalized force is r M with r = (0, s, n . c_q).
    Linearized: r dM (dM from the relative velocity, the chord and the normal, like the forces) plus M times the
    change of r: the follower rotation of s with the hub (-1/2 S(s) for the exponential map, as for an equivalent
    couple of follower forces; the airframe and gimbal rotations are taken as one small rotation vector here),
    s_q from the blade coordinates, and c_q^T n_q + n . c_qq for the blade rows."""
    A, nb = lin.rho_p.shape[0], lin.rho_pq.shape[-1]
    if not np.any(lin.moment) and not np.any(lin.m_w):
        return 0.0, 0.0
    span = kin.cross(lin.chord, lin.normal)
    span_q = kin.cross(np.moveaxis(lin.chord_q, -1, 1), lin.normal[:, None]) \
        + kin.cross(lin.chord[:, None], np.moveaxis(lin.normal_q, -1, 1))          # (A, n, 3)
    rotation = np.concatenate([np.zeros((A, 3)), span, np.einsum("pi,pin->pn", lin.normal, lin.chord_q)], 1)
    damping = np.einsum("pi,pj->ij", rotation, np.einsum("pc,pcj->pj", lin.m_w, Pp))
    dM = np.einsum("pc,pcj->pj", -lin.m_w, Pp_t) + np.einsum("pc,pcj->pj", lin.m_c, Dc) \
        + np.einsum("pc,pcj->pj", lin.m_n, Dn)
    change = np.zeros((A, 6 + nb, 6 + nb))
    change[:, 3:6, 3:6] = -0.5 * _skew_points(span)
    change[:, 3:6, 6:] = np.swapaxes(span_q, 1, 2)
    change[:, 6:, 6:] = np.einsum("pcm,pcn->pmn", lin.chord_q, lin.normal_q) \
        + np.einsum("pc,pcmn->pmn", lin.normal, lin.chord_qq)
    stiffness = -np.einsum("pi,pj->ij", rotation, dM) - np.einsum("p,pij->ij", lin.moment, change)
    return damping, stiffness


def blade_moments(model: SystemModel, lin: BladeLinearization) -> BladeMoments:
    om = model.rotor.omega
    Z = _zcross_mat(om)
    m = lin.mass
    Psi = _psi(lin.rho, lin.rho_q)
    vel = lin.rho @ Z.T
    Psi_t = _hub_rates(vel, lin.rho_q, Z)
    Psi_tt = _hub_rates(lin.acc, lin.rho_q, Z @ Z)
    gram = lambda A, B, w=None: np.einsum("pki,pkj->ij", A if w is None else A * w[:, None, None], B)
    m0 = gram(Psi, Psi, m)
    c0 = 2 * gram(Psi, Psi_t, m)
    k0 = gram(Psi, Psi_tt, m)
    k0_rot = gram(Psi, Z @ Z @ Psi, m)
    Pp = _psi(lin.rho_p, lin.rho_pq)
    Pp_t = _hub_rates(lin.rho_p @ Z.T, lin.rho_pq, Z)
    A = lin.rho_p.shape[0]
    Dc = np.concatenate([np.zeros((A, 3, 3)), -_skew_points(lin.chord), lin.chord_q], -1)
    Dn = np.concatenate([np.zeros((A, 3, 3)), -_skew_points(lin.normal), lin.normal_q], -1)
    c_aero = gram(Pp, lin.a_w @ Pp)
    k_aero = -gram(Pp, -lin.a_w @ Pp_t + lin.a_c @ Dc + lin.a_n @ Dn)
    c_moment, k_moment = _pitching_moment_terms(lin, Pp, Pp_t, Dc, Dn)
    return BladeMoments(m0=m0, c0=c0, k0=k0, k0_rot=k0_rot,
                        w_inertia=_wsums(lin.rho, lin.rho_q, m[:, None] * lin.acc), s_inertia=lin.s_inertia,
                        c_aero=c_aero + c_moment, k_aero=k_aero + k_moment,
                        w_aero=_wsums(lin.rho_p, lin.rho_pq, lin.force),
                        s_aero=lin.s_aero, springs=lin.springs)


def hub_columns(Eg, Ea, Ta, d, n: int) -> np.ndarray:
    """H (I, 6 + n, nl): the blade-axes hub translation, hub rotation and blade coordinates of each instant's
    local coordinates [airframe, gimbal (2), blade]."""
    I, na = Ea.shape[0], Ea.shape[-1]
    Hb = np.zeros((I, 6 + n, na + 2 + n))
    Hb[:, :3, :na] = Ta - kin.skew(d) @ Ea
    Hb[:, 3:6, :na] = Ea
    Hb[:, 3:6, na:na + 2] = Eg
    Hb[:, 6:, na + 2:] = np.eye(n)
    return Hb


def instant_hub_columns(model: SystemModel, psi: np.ndarray) -> np.ndarray:
    """hub_columns at blade instants at azimuths psi (fixed-frame airframe and gimbal coordinates)."""
    Eg, Ea, Ta, d = _instant_frames(model.airframe, np.cos(psi), np.sin(psi), False, None)
    return hub_columns(Eg, Ea, Ta, d, model.rotor.blade.n_dof)


def instant_matrices(model: SystemModel, lin: BladeLinearization, psi: np.ndarray, *, rotating_gimbal=False,
                     aero_on=True, blade_offset=None, moments: BladeMoments | None = None):
    """Local M, C, K (I, nl, nl) for blade instants at azimuths psi (I,), local coordinates
    [airframe, gimbal (2), blade dofs], from the blade's summed moments (see BladeMoments and
    `instant_matrices_pointwise`, the same equations point by point)."""
    bm = moments if moments is not None else blade_moments(model, lin)
    r = model.rotor
    af = model.airframe
    n = r.blade.n_dof
    c, s = np.cos(psi), np.sin(psi)
    I = psi.size
    Eg, Ea, Ta, d = _instant_frames(af, c, s, rotating_gimbal, blade_offset)
    na = Ea.shape[-1]
    nl = na + 2 + n
    Hb = hub_columns(Eg, Ea, Ta, d, n)
    Hbt = np.swapaxes(Hb, 1, 2)
    sandwich = lambda X: Hbt @ X @ Hb
    a_, g_, b_ = slice(0, na), slice(na, na + 2), slice(na + 2, nl)
    EaT, EgT = np.swapaxes(Ea, 1, 2), np.swapaxes(Eg, 1, 2)

    def second_order(wsums, s_qq):
        w, fsum, q = wsums
        wx = w[None] + d[:, :, None] * fsum[None, None, :] - (d @ fsum)[:, None, None] * np.eye(3)   # X = rho + d
        Hm = np.zeros((I, nl, nl))
        Hm[:, a_, a_] = _sym(EaT @ wx @ Ea)
        Hm[:, g_, g_] = _sym(EgT @ w @ Eg)
        hag = EaT @ w @ Eg
        Hm[:, a_, g_] = hag
        Hm[:, g_, a_] = np.swapaxes(hag, 1, 2)
        haq = EaT @ q
        hgq = EgT @ q
        Hm[:, a_, b_] = haq
        Hm[:, b_, a_] = np.swapaxes(haq, 1, 2)
        Hm[:, g_, b_] = hgq
        Hm[:, b_, g_] = np.swapaxes(hgq, 1, 2)
        Hm[:, b_, b_] = s_qq
        return Hm

    M = sandwich(bm.m0)
    if rotating_gimbal:
        C = np.zeros_like(M)          # Coriolis out: the undamped symmetric problem
        K = sandwich(bm.k0_rot)
    else:
        C = sandwich(bm.c0)
        K = sandwich(bm.k0)
    K = K + second_order(bm.w_inertia, bm.s_inertia)
    T = np.zeros((I, 2 + n, nl))
    T[:, :2, na:na + 2] = Eg[:, :2, :]
    T[:, 2:, na + 2:] = np.eye(n)
    K = K + np.swapaxes(T, 1, 2) @ bm.springs @ T
    if aero_on and r.density > 0 and not rotating_gimbal:
        K = K + sandwich(bm.k_aero) - second_order(bm.w_aero, bm.s_aero)
        C = C + sandwich(bm.c_aero)
    return M, C, K


def mixed_matrices(model: SystemModel, lin: BladeLinearization, c_rot: np.ndarray, psi0: np.ndarray, moments=None):
    """M, C, K (S, n, n) in coordinates [airframe, g1c, g1s, blade 0 dofs, blade 1 dofs, ...] at the
    azimuths psi0 (S,) of blade 0."""
    r = model.rotor
    af = model.airframe
    N, n, na = r.blade_count, r.blade.n_dof, af.n_dof
    S = psi0.size
    psi = (psi0[:, None] + 2 * math.pi * np.arange(N)[None] / N).ravel()
    Ml, Cl, Kl = instant_matrices(model, lin, psi, moments=moments)
    nl = na + 2 + n
    ntot = na + 2 + N * n
    Ml, Cl, Kl = (x.reshape(S, N, nl, nl) for x in (Ml, Cl, Kl))
    M = np.zeros((S, ntot, ntot))
    C = np.zeros((S, ntot, ntot))
    K = np.zeros((S, ntot, ntot))
    for k in range(N):
        idx = np.r_[0:na + 2, na + 2 + k * n: na + 2 + (k + 1) * n]
        ix = np.ix_(idx, idx)
        M[:, ix[0], ix[1]] += Ml[:, k]
        C[:, ix[0], ix[1]] += Cl[:, k]
        K[:, ix[0], ix[1]] += Kl[:, k]
    a_ = slice(0, na)
    M[:, a_, a_] += af.mass
    C[:, a_, a_] += af.damping
    K[:, a_, a_] += af.stiffness
    g_ = slice(na, na + 2)
    K[:, g_, g_] += r.gimbal_spring * np.eye(2)
    # rotating-frame structural damping: gimbal rotating coords = T g (tilt in blade-0 axes)
    c, s = np.cos(psi0), np.sin(psi0)
    T = np.zeros((S, 2 + N * n, ntot))
    T[:, 0, na], T[:, 0, na + 1] = -s, c
    T[:, 1, na], T[:, 1, na + 1] = -c, -s
    T[:, 2:, na + 2:] = np.eye(N * n)
    Td = np.zeros_like(T)
    Td[:, 0, na], Td[:, 0, na + 1] = -c * r.omega, -s * r.omega
    Td[:, 1, na], Td[:, 1, na + 1] = s * r.omega, -c * r.omega
    Tt = np.swapaxes(T, 1, 2)
    C += Tt @ c_rot @ T
    K += Tt @ c_rot @ Td
    return M, C, K


