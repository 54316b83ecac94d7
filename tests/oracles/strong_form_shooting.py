"""Second, independent solution of the oracle's rotating-beam equations: shooting on their strong form.

The Euler-Lagrange equations of the energies in rotating_blade_oracle's
docstring, for a uniform, linearly twisted cantilever (hub offset e, tip
radius R), harmonic motion at frequency omega, are (' = d/dx; D_yy, D_zz,
D_yz the bending stiffnesses and S_yy, S_zz, S_yz the section second moments
of mass in hub axes at the local section angle alpha(x); T the centrifugal
tension; c the slope-product factor, 1 for the rotation-vector
parametrization):

    M_v = D_zz v'' - D_yz w''              M_w = D_yy w'' - D_yz v''
    G_v = T v' - c Omega^2 S_yz w' / 2 - omega^2 (S_yy v' + S_yz w')
    G_w = T w' - Omega^2 S_zz w' - c Omega^2 S_yz v' / 2 - omega^2 (S_zz w' + S_yz v')
    V_v = M_v' - G_v,   V_v' = m (Omega^2 + omega^2) v
    V_w = M_w' - G_w,   V_w' = m omega^2 w
    (GJ phi')' = (Omega^2 (I_c - I_f) cos 2 alpha - omega^2 (I_f + I_c)) phi

clamped at e (v = v' = w = w' = phi = 0), free at R (M_v = M_w = V_v = V_w =
0, GJ phi' = 0). A frequency is a root of the determinant of the tip values
of the four (bending) or one (torsion) root-loaded solutions, integrated with
an adaptive eighth-order Runge-Kutta method (scipy's DOP853). Nothing here is
shared with the Rayleigh-Ritz solution: no basis, no quadrature, no
assembly, no eigen-solver.
"""

from __future__ import annotations

import numpy as np
import scipy.integrate
import scipy.optimize

from rotating_blade_oracle import RotatingCantilever

_TOLERANCE = dict(method="DOP853", rtol=1e-12, atol=1e-13)


def _section(beam: RotatingCantilever, x: float):
    alpha = beam.root_pitch_rad + beam.twist_rate_rad_per_length * (x - beam.root_radius)
    c, s = np.cos(alpha), np.sin(alpha)
    ei_f, ei_c = beam.flap_stiffness, beam.chord_stiffness
    i_f, i_c = beam.flap_section_inertia, beam.chord_section_inertia
    d_yz = (ei_f - ei_c) * s * c
    # [M_v, M_w] = bending @ [v'', w'']
    bending = np.array([[ei_f * s * s + ei_c * c * c, -d_yz], [-d_yz, ei_f * c * c + ei_c * s * s]])
    s_yy = i_c * c * c + i_f * s * s
    s_zz = i_f * c * c + i_c * s * s
    s_yz = (i_c - i_f) * s * c
    return alpha, bending, s_yy, s_zz, s_yz


def _bending_rhs(beam, speed, omega, slope_product_factor):
    m = beam.mass_per_length
    R = beam.tip_radius
    o2 = speed**2
    w2 = omega**2
    c = slope_product_factor

    def rhs(x, y):
        y = y.reshape(8, 4)
        v, dv, w, dw, Mv, Mw, Vv, Vw = y
        _, bending, s_yy, s_zz, s_yz = _section(beam, x)
        tension = 0.5 * m * o2 * (R**2 - x**2)
        ddv, ddw = np.linalg.solve(bending, np.vstack([Mv, Mw]))
        Gv = tension * dv - 0.5 * c * o2 * s_yz * dw - w2 * (s_yy * dv + s_yz * dw)
        Gw = tension * dw - o2 * s_zz * dw - 0.5 * c * o2 * s_yz * dv - w2 * (s_zz * dw + s_yz * dv)
        return np.concatenate([dv, ddv, dw, ddw, Vv + Gv, Vw + Gw, m * (o2 + w2) * v, m * w2 * w])

    return rhs


def bending_determinant(
    beam: RotatingCantilever, speed: float, omega: float, slope_product_factor: float = 1.0
) -> float:
    """det of the tip (M_v, M_w, V_v, V_w) of the four solutions started by unit root loads."""
    start = np.zeros((8, 4))
    start[4:, :] = np.eye(4)
    solution = scipy.integrate.solve_ivp(
        _bending_rhs(beam, speed, omega, slope_product_factor),
        (beam.root_radius, beam.tip_radius),
        start.ravel(),
        **_TOLERANCE,
    )
    tip = solution.y[:, -1].reshape(8, 4)
    return float(np.linalg.det(tip[4:, :]))


def torsion_tip_torque(beam: RotatingCantilever, speed: float, omega: float) -> float:
    """Tip torque GJ phi' of the solution started with phi = 0, GJ phi' = 1 at the root."""
    i_f, i_c = beam.flap_section_inertia, beam.chord_section_inertia

    def rhs(x, y):
        alpha = _section(beam, x)[0]
        restoring = speed**2 * (i_c - i_f) * np.cos(2 * alpha) - omega**2 * (i_f + i_c)
        return [y[1] / beam.torsion_stiffness, restoring * y[0]]

    solution = scipy.integrate.solve_ivp(rhs, (beam.root_radius, beam.tip_radius), [0.0, 1.0], **_TOLERANCE)
    return float(solution.y[1, -1])


def refine_root(function, estimate: float, relative_bracket: float = 1e-4) -> float:
    """The root of function(omega) in estimate * (1 +- relative_bracket) (a sign change must be there)."""
    low, high = estimate * (1.0 - relative_bracket), estimate * (1.0 + relative_bracket)
    return scipy.optimize.brentq(function, low, high, xtol=1e-14 * estimate, rtol=1e-14)
