"""Unsteady attached-flow aerodynamics in the linearized equations: thin-airfoil theory with Theodorsen's C(k)
realized by a few aerodynamic states per panel (a fitted rational approximation), and the apparent-mass loads.

Conventions (docs/design.md "Unsteady attached flow"): each panel is a section pitching about its quarter chord (the
pitch axis, a = -1/2) and plunging normal to its chord, in the free stream of its resultant velocity U (frozen
at trim). Motions are measured relative to the rotating hub frame, in section axes: plunge h along -n (down),
pitch theta about the span s = c x n (nose up). With b the semichord:

- circulatory lift: the section's static lift (slope cl_alpha of the linear model or of the C81 interpolant at
  trim) at the effective angle a_eff = C[a_34], a_34 the angle of attack of the three-quarter-chord normal
  velocity (the quasi-steady angle plus b theta'/U), normal to the resultant velocity, at the quarter chord;
- C(k) ~ 1 - sum_j a_j (i k) / (i k + p_j) with N poles p_j (LIFT_DEFICIENCY_FITS, fitted by
  tools/lift_deficiency/fit.py to the exact function), by N states z per panel driven by a_34 itself, not its
  rate: z_j' = (U/b) p_j (a_34 - z_j), a_eff = (1 - D) a_34 + a^T z with D = sum_j a_j = 1 - C(infinity);
- apparent mass: L_nc = pi rho b^2 (h'' + U theta' + (b/2) theta'') along n and, about the quarter chord,
  M_nc = pi rho b^2 (-(b/2) h'' - U b theta' - (3/8) b^2 theta''), independent of the airfoil table.

The trim is unchanged (a steady state in the rotating frame has no unsteady load). In the stability analysis the
states of every blade and panel join the equations and go through the multiblade transformation like the blade
coordinates, as first-order states.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import kinematics as kin
from .geometry import SystemModel
from .linearization import BladeLinearization, _hub_rates, _psi, _skew_points, _zcross_mat, instant_hub_columns

LIFT_DEFICIENCY_FITS = {
    2: ((0.05331053744, 0.3142665385),
        (0.1873830205, 0.3052045605)),   # max |C - C_exact| 1.34e-02
    3: ((0.01708355113, 0.1227976413, 0.4645501372),
        (0.05387848932, 0.2663594809, 0.1769689134)),   # max |C - C_exact| 4.13e-03
    4: ((0.007313404052, 0.05692655248, 0.209764637, 0.6736586756),
        (0.02172646846, 0.1275538445, 0.2626053004, 0.08731983682)),   # max |C - C_exact| 1.71e-03
    5: ((0.002896644255, 0.02330779755, 0.09759399448, 0.2823938817, 0.8324674428),
        (0.008286105747, 0.04722661279, 0.1769531614, 0.2141244926, 0.05307353874)),   # max |C - C_exact| 6.71e-04
    6: ((0.00125507746, 0.01014645309, 0.04483220392, 0.1399140883, 0.3589467611, 0.9891443476),
        (0.003529315482, 0.01901918792, 0.07825245434, 0.2017586285, 0.1636727538, 0.03362588426)),   # 2.91e-04
}
"""Poles p_j and residues a_j of C(k) ~ 1 - sum_j a_j i k / (i k + p_j) by the number of states per panel, printed
by tools/lift_deficiency/fit.py (minimax over k = 1e-4 to 20; the errors are those of the fit, tested)."""


def realization(n: int) -> tuple[np.ndarray, np.ndarray]:
    """(poles p, residues a) of the n-state approximation."""
    if n not in LIFT_DEFICIENCY_FITS:
        raise ValueError(f"no {n}-state approximation of C(k); fitted: {sorted(LIFT_DEFICIENCY_FITS)}")
    poles, residues = LIFT_DEFICIENCY_FITS[n]
    return np.array(poles), np.array(residues)


def deficiency(reduced_frequency: np.ndarray, n: int) -> np.ndarray:
    """The realization's C(k): the effective angle per unit three-quarter-chord angle in harmonic motion."""
    poles, residues = realization(n)
    ik = 1j * np.atleast_1d(np.asarray(reduced_frequency, float))[:, None]
    return 1.0 - (ik / (ik + poles[None, :])) @ residues


@dataclass(frozen=True)
class UnsteadyBlade:
    """The unsteady terms of one blade at trim, in its blade coordinates (hub translation, hub rotation, q)."""

    lift: np.ndarray            # (A, 6+n) generalized force per unit effective angle of attack
    angle_rate: np.ndarray      # (A, 6+n) d a_34 / d q' (quasi-steady angle and the pitch-rate term)
    angle: np.ndarray           # (A, 6+n) d a_34 / d q (without the hub columns' rotation, added per instant)
    pitch: np.ndarray           # (A, 6+n) pitch about the span per unit q
    pitch_arm: np.ndarray       # (A,) b / U: the pitch-rate term's coefficient in a_34
    mass: np.ndarray            # (6+n, 6+n) apparent mass
    damping: np.ndarray         # (6+n, 6+n) apparent-mass damping
    state_matrix: np.ndarray    # (A, N, N) -(U/b) diag(p)
    state_input: np.ndarray     # (A, N) (U/b) p
    output: np.ndarray          # (N,) -a: a_eff = (1 - D) a_34 - output . z
    feedthrough: float          # D = sum a = 1 - C(infinity)

    @property
    def states_per_blade(self) -> int:
        return self.state_matrix.shape[0] * self.state_matrix.shape[1]


def unsteady_blade(model: SystemModel, lin: BladeLinearization, speed_in_per_s: float, inflow_in_per_s: float,
                   n_states: int) -> UnsteadyBlade:
    r, b = model.rotor, model.rotor.blade
    om = r.omega
    A = lin.rho_p.shape[0]
    Z = _zcross_mat(om)
    Pp = _psi(lin.rho_p, lin.rho_pq)
    Pp_t = _hub_rates(lin.rho_p @ Z.T, lin.rho_pq, Z)
    Dc = np.concatenate([np.zeros((A, 3, 3)), -_skew_points(lin.chord), lin.chord_q], -1)
    Dn = np.concatenate([np.zeros((A, 3, 3)), -_skew_points(lin.normal), lin.normal_q], -1)
    air = np.array([0.0, 0.0, -(speed_in_per_s + inflow_in_per_s)])
    W = air - om * np.stack([-lin.rho_p[:, 1], lin.rho_p[:, 0], np.zeros(A)], 1)
    c, n = lin.chord, lin.normal
    wc, wn = np.sum(W * c, 1), np.sum(W * n, 1)
    U = np.sqrt(wc * wc + wn * wn)
    slope = r.section(np.arctan2(wn, -wc), U / r.speed_of_sound_in_per_s).cl_alpha
    half_chord = 0.5 * b.chord_in
    # quasi-steady angle of attack: d alpha = (wn dwc - wc dwn) / U^2 through W, c and n
    a_w = (wn[:, None] * c - wc[:, None] * n) / (U * U)[:, None]
    a_c = (wn / (U * U))[:, None] * W
    a_n = (-wc / (U * U))[:, None] * W
    span = kin.cross(c, n)
    pitch = np.concatenate([np.zeros((A, 3)), span, np.einsum("pi,pin->pn", n, lin.chord_q)], 1)
    arm = half_chord / U                               # the 3/4-chord point lies a semichord aft of the 1/4 chord
    angle_rate = -np.einsum("pc,pcj->pj", a_w, Pp) + arm[:, None] * pitch
    angle = (-np.einsum("pc,pcj->pj", a_w, Pp_t) + np.einsum("pc,pcj->pj", a_c, Dc)
             + np.einsum("pc,pcj->pj", a_n, Dn))
    lift_direction = (wn[:, None] * c - wc[:, None] * n) / U[:, None]
    scale = 0.5 * r.density * b.chord_in * b.aero_width
    lift = np.einsum("pcj,pc->pj", Pp, (scale * U * U * slope)[:, None] * lift_direction)
    plunge_up = np.einsum("pcj,pc->pj", Pp, n)         # u = Pp^T n: upward normal displacement per unit q
    k_am = math.pi * r.density * half_chord**2 * b.aero_width
    outer = lambda x, y: np.einsum("p,pi,pj->ij", k_am, x, y)
    mass = (outer(plunge_up, plunge_up) - 0.5 * half_chord * (outer(plunge_up, pitch) + outer(pitch, plunge_up))
            + 0.375 * half_chord**2 * outer(pitch, pitch))
    damping = np.einsum("p,pi,pj->ij", k_am * U, -plunge_up + half_chord * pitch, pitch)
    poles, residues = realization(n_states)
    rate = U / half_chord
    return UnsteadyBlade(lift=lift, angle_rate=angle_rate, angle=angle, pitch=pitch, pitch_arm=arm, mass=mass,
                         damping=damping, state_matrix=-rate[:, None, None] * np.diag(poles)[None],
                         state_input=rate[:, None] * poles[None], output=-residues,
                         feedthrough=float(residues.sum()))


@dataclass(frozen=True)
class StateTerms:
    """The unsteady terms in mixed coordinates at S stations: dM, dC, dK (S, ntot, ntot) to add, the states'
    force F (S, ntot, ns), their inputs E_d, E_v (S, ns, ntot) and their own matrix A (ns, ns), for
    M q'' + C q' + K q = F mu and mu' = A mu + E_d q + E_v q' (ns = N blades x panels x states)."""

    dM: np.ndarray
    dC: np.ndarray
    dK: np.ndarray
    F: np.ndarray
    E_d: np.ndarray
    E_v: np.ndarray
    A: np.ndarray


def mixed_state_terms(model: SystemModel, ub: UnsteadyBlade, psi0: np.ndarray) -> StateTerms:
    """Assemble the unsteady terms of every blade instant into the mixed coordinates (as mixed_matrices)."""
    r, af = model.rotor, model.airframe
    N, n, na = r.blade_count, r.blade.n_dof, af.n_dof
    S, om = psi0.size, r.omega
    psi = (psi0[:, None] + 2 * math.pi * np.arange(N)[None] / N).ravel()
    H = instant_hub_columns(model, psi)                                # (I, 6+n, nl)
    Z = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    H1, H2 = np.zeros_like(H), np.zeros_like(H)
    for rows in (slice(0, 3), slice(3, 6)):                            # fixed-frame hub motion seen turning
        H1[:, rows] = -om * Z @ H[:, rows]
        H2[:, rows] = om**2 * Z @ Z @ H[:, rows]
    Ht = np.swapaxes(H, 1, 2)
    D = ub.feedthrough
    g = ub.lift
    G1 = np.einsum("pi,pj->ij", g, D * ub.angle_rate - ub.pitch_arm[:, None] * ub.pitch)
    G2 = np.einsum("pi,pj->ij", g, D * ub.angle)
    G3 = np.einsum("pi,pj->ij", g, (D - 1.0) * ub.pitch_arm[:, None] * ub.pitch)
    Ma, Ca = ub.mass, ub.damping
    dM = Ht @ Ma @ H
    dC = Ht @ (2.0 * Ma @ H1 + Ca @ H) + Ht @ G1 @ H
    dK = Ht @ (Ma @ H2 + Ca @ H1) + Ht @ G2 @ H + Ht @ G3 @ H1
    panels, states = ub.state_matrix.shape[:2]
    ns_blade = panels * states
    force = -np.einsum("kix,px,s->kips", Ht, g, ub.output).reshape(H.shape[0], -1, ns_blade)
    rate_rows = np.einsum("px,kxj->kpj", ub.angle_rate, H)
    angle_rows = np.einsum("px,kxj->kpj", ub.angle, H) + np.einsum("p,px,kxj->kpj", ub.pitch_arm, ub.pitch, H1)
    E_v = np.einsum("ps,kpj->kpsj", ub.state_input, rate_rows).reshape(H.shape[0], ns_blade, -1)
    E_d = np.einsum("ps,kpj->kpsj", ub.state_input, angle_rows).reshape(H.shape[0], ns_blade, -1)
    nl = na + 2 + n
    ntot = na + 2 + N * n
    out = {key: np.zeros((S, ntot, ntot)) for key in ("dM", "dC", "dK")}
    F = np.zeros((S, ntot, N * ns_blade))
    Ed = np.zeros((S, N * ns_blade, ntot))
    Ev = np.zeros_like(Ed)
    local = {"dM": dM, "dC": dC, "dK": dK}
    for k in range(N):
        idx = np.r_[0:na + 2, na + 2 + k * n: na + 2 + (k + 1) * n]
        ix = np.ix_(idx, idx)
        own = slice(k * ns_blade, (k + 1) * ns_blade)
        for key, value in local.items():
            out[key][:, ix[0], ix[1]] += value.reshape(S, N, nl, nl)[:, k]
        F[:, idx, own] += force.reshape(S, N, nl, ns_blade)[:, k]
        Ed[:, own, idx] += E_d.reshape(S, N, ns_blade, nl)[:, k]
        Ev[:, own, idx] += E_v.reshape(S, N, ns_blade, nl)[:, k]
    blade_block = np.zeros((ns_blade, ns_blade))
    for p in range(panels):
        blade_block[p * states:(p + 1) * states, p * states:(p + 1) * states] = ub.state_matrix[p]
    return StateTerms(dM=out["dM"], dC=out["dC"], dK=out["dK"], F=F, E_d=Ed, E_v=Ev,
                      A=np.kron(np.eye(N), blade_block))
