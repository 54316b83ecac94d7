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
assembly, no eigen-solver. coned_static_deflection solves the static
flattening of the same cantilever under precone (the oracle's "Precone"
energies) the same way.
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


# --- static coning under precone ----------------------------------------------


def _generators() -> np.ndarray:
    """G_i with G_i a = e_i x a (the rotation vector's generators)."""
    return np.array([np.cross(np.eye(3)[i], np.eye(3)) for i in range(3)]).transpose(0, 2, 1)


_G = _generators()


def coned_section_potential(beam: RotatingCantilever, x: float, speed: float, precone_rad: float):
    """Gradient g and Hessian H at theta = 0 of Omega^2 n.R S R^T n / 2, R = exp[theta x], coned axes.

    S = I_c eta eta^T + I_f zeta zeta^T (the section's second moments of mass),
    n = (sin b, 0, cos b) the shaft in coned axes. Written from the matrix
    products (R S R^T = S + [A, S] + (A^2 S + S A^2) / 2 - A S A + O(3), A =
    sum theta_i G_i), not from the oracle's expanded scalars.
    """
    alpha = _section(beam, x)[0]
    eta = np.array([0.0, np.cos(alpha), np.sin(alpha)])
    zeta = np.array([0.0, -np.sin(alpha), np.cos(alpha)])
    S = beam.chord_section_inertia * np.outer(eta, eta) + beam.flap_section_inertia * np.outer(zeta, zeta)
    n = np.array([np.sin(precone_rad), 0.0, np.cos(precone_rad)])
    half = 0.5 * speed**2
    g = half * np.einsum("a,iab,b->i", n, _G @ S - S @ _G, n)
    GG = np.einsum("iab,jbc->ijac", _G, _G)
    GSG = np.einsum("iab,bc,jcd->ijad", _G, S, _G)
    second = 0.5 * ((GG + GG.transpose(1, 0, 2, 3)) @ S + S @ (GG + GG.transpose(1, 0, 2, 3)))
    second -= GSG + GSG.transpose(1, 0, 2, 3)
    return g, half * np.einsum("a,ijab,b->ij", n, second, n)


def coned_static_deflection(beam: RotatingCantilever, speed: float, precone_rad: float, x) -> np.ndarray:
    """Static deflection of the coned cantilever under the loads precone creates: rows v, v', w, w', phi at x.

    The Euler-Lagrange equations of the oracle's coned energies (its module
    docstring, "Precone"; section terms from coned_section_potential, the
    rotation vector theta = (phi, -w', v')), with the states
    (v, v', w, w', phi, M_v, M_w, V_v, V_w, Q), Q = GJ phi':

        [M_v, M_w] = bending [v'', w''],  G_v = c^2 T v' + dE/dtheta_z,  G_w = c^2 T w' - dE/dtheta_y
        M_v' = V_v + G_v,  V_v' = m Omega^2 v
        M_w' = V_w + G_w,  V_w' = m Omega^2 s^2 w - m Omega^2 s c x
        Q' = dE/dtheta_x

    (E the section potential, less its value without precone at first order:
    the propeller moment Omega^2 S_yz phi belongs to the straight blade).
    Clamped at the root, free at the tip (M, V, Q = 0); linear, so the
    particular solution and the five root-load solutions are integrated
    together (DOP853) and combined to meet the tip conditions.
    """
    m, R, e = beam.mass_per_length, beam.tip_radius, beam.root_radius
    o2 = speed**2
    c, s = np.cos(precone_rad), np.sin(precone_rad)

    def rhs(xi, y):
        y = y.reshape(10, 6)
        v, dv, w, dw, phi, Mv, Mw, Vv, Vw, Q = y
        _, bending, _, _, _ = _section(beam, xi)
        g, H = coned_section_potential(beam, xi, speed, precone_rad)
        g[0] -= coned_section_potential(beam, xi, speed, 0.0)[0][0]
        theta = np.vstack([phi, -dw, dv])
        dE = H @ theta
        dE[:, 0] += g  # first-order loads act on the particular solution only
        load = np.zeros(6)
        load[0] = m * o2 * s * c * xi
        tension = c**2 * 0.5 * m * o2 * (R**2 - xi**2)
        ddv, ddw = np.linalg.solve(bending, np.vstack([Mv, Mw]))
        Gv = tension * dv + dE[2]
        Gw = tension * dw - dE[1]
        return np.concatenate(
            [dv, ddv, dw, ddw, Q / beam.torsion_stiffness, Vv + Gv, Vw + Gw, m * o2 * v,
             m * o2 * s**2 * w - load, dE[0]]
        )

    start = np.zeros((10, 6))
    start[5:, 1:] = np.eye(5)
    solution = scipy.integrate.solve_ivp(rhs, (e, R), start.ravel(), dense_output=True, **_TOLERANCE)
    tip = solution.y[:, -1].reshape(10, 6)
    root_loads = np.linalg.solve(tip[5:, 1:], -tip[5:, 0])
    combination = np.concatenate([[1.0], root_loads])
    states = solution.sol(np.atleast_1d(np.asarray(x, dtype=float))).reshape(10, 6, -1)
    return np.einsum("ikn,k->in", states[:5], combination)
