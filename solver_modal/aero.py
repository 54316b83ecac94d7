"""Quasi-steady lifting-line section loads (force and pitching moment) and their linearization.

Each panel's load follows from the instantaneous air velocity relative to its aerodynamic centre, W,
resolved on the section's chord c (toward the leading edge) and normal n; the radial component is ignored
(docs/design.md, quasi-steady aerodynamics). With wc = W.c, wn = W.n, U = |(wc, wn)|, the angle of attack is
alpha = atan2(wn, -wc) and the Mach number U / a; per unit 1/2 rho chord width the force is

    f_c c + f_n n,   f_c = U (cl wn + cd wc),   f_n = U (cd wn - cl wc)

(lift normal to the in-plane flow, drag along it) and the pitching moment about the span axis s = c x n,
nose up, U^2 chord cm. Derivatives are analytic: the coefficients' slopes in alpha and Mach come from the
section model (airfoil.py), chained through alpha(wc, wn) and U(wc, wn).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .airfoil import Coefficients


@dataclass(frozen=True)
class SectionLoads:
    """Panel forces (..., A, 3) and pitching moments about the span (..., A), and the coefficients used."""

    force: np.ndarray
    moment: np.ndarray
    coefficients: Coefficients


def _local(W, c, n):
    wc = np.sum(W * c, -1)
    wn = np.sum(W * n, -1)
    return wc, wn, np.sqrt(wc * wc + wn * wn)


def section_loads(W, c, n, scale, chord_in: float, section, speed_of_sound: float) -> SectionLoads:
    """Loads of panels with relative air velocity W, chord and normal vectors c, n (..., A, 3);
    scale = 1/2 rho chord width (A,)."""
    wc, wn, U = _local(W, c, n)
    co = section(np.arctan2(wn, -wc), U / speed_of_sound)
    fc = U * (co.cl * wn + co.cd * wc)
    fn = U * (co.cd * wn - co.cl * wc)
    force = scale[..., None] * (fc[..., None] * c + fn[..., None] * n)
    return SectionLoads(force=force, moment=scale * chord_in * U * U * co.cm, coefficients=co)


@dataclass(frozen=True)
class LoadDerivatives:
    """dF = A_W dW + A_c dc + A_n dn (each (A, 3, 3)) and dM = m_W.dW + m_c.dc + m_n.dn (each (A, 3))."""

    a_w: np.ndarray
    a_c: np.ndarray
    a_n: np.ndarray
    m_w: np.ndarray
    m_c: np.ndarray
    m_n: np.ndarray


def load_derivatives(W, c, n, scale, chord_in: float, section, speed_of_sound: float) -> LoadDerivatives:
    """Analytic derivatives of section_loads at one state (A panels)."""
    wc, wn, U = _local(W, c, n)
    co = section(np.arctan2(wn, -wc), U / speed_of_sound)
    # chain rule through alpha = atan2(wn, -wc) and Mach = U / a
    da = np.stack([wn, -wc], -1) / (U * U)[..., None]                 # (d alpha / d wc, d alpha / d wn)
    dU = np.stack([wc, wn], -1) / U[..., None]
    dmach = dU / speed_of_sound

    def d(value_alpha, value_mach):
        return value_alpha[..., None] * da + value_mach[..., None] * dmach

    dcl, dcd, dcm = d(co.cl_alpha, co.cl_mach), d(co.cd_alpha, co.cd_mach), d(co.cm_alpha, co.cm_mach)
    lift_part = co.cl * wn + co.cd * wc
    drag_part = co.cd * wn - co.cl * wc
    dfc = dU * lift_part[..., None] + U[..., None] * (dcl * wn[..., None] + dcd * wc[..., None]
                                                      + np.stack([co.cd, co.cl], -1))
    dfn = dU * drag_part[..., None] + U[..., None] * (dcd * wn[..., None] - dcl * wc[..., None]
                                                      + np.stack([-co.cl, co.cd], -1))
    dm = chord_in * (2 * U[..., None] * dU * co.cm[..., None] + (U * U)[..., None] * dcm)
    fc = U * lift_part
    fn = U * drag_part
    s = scale[..., None]
    g_wc = s * (dfc[..., 0, None] * c + dfn[..., 0, None] * n)        # dF / d wc
    g_wn = s * (dfc[..., 1, None] * c + dfn[..., 1, None] * n)        # dF / d wn
    outer = lambda a, b: a[..., :, None] * b[..., None, :]
    eye = np.eye(3)
    m_wc, m_wn = scale * dm[..., 0], scale * dm[..., 1]
    return LoadDerivatives(
        a_w=outer(g_wc, c) + outer(g_wn, n),
        a_c=outer(g_wc, W) + (s * fc[..., None])[..., None] * eye,
        a_n=outer(g_wn, W) + (s * fn[..., None])[..., None] * eye,
        m_w=m_wc[..., None] * c + m_wn[..., None] * n,
        m_c=m_wc[..., None] * W,
        m_n=m_wn[..., None] * W)
