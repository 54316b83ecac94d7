"""solver_fem's thin-airfoil model on its own: Jones' C(k) against the exact Theodorsen function, and a
two-dimensional pitch-plunge typical section built from solver_fem's own section loads and aerodynamic states
against an exact flutter solution written here.

The harness (`section_system`) is one panel of solver_fem.aero.LiftingLine (the production section loads,
complex-stepped) on a rigid section with plunge h (down) and pitch theta (nose up) about an elastic axis at
a b aft of mid-chord, the lifting line's reference point (the quarter chord) (a + 1/2) b ahead of it, plus the
two Jones states of solver_fem.unsteady per panel; its flutter speed is where the first-order system's least
damped root crosses zero. The exact reference (`flutter_reduced_speed`) is the classical k-method on
Theodorsen's equations about the elastic axis with C(k) from Hankel functions (scipy.special.hankel2): at the
flutter point, where the artificial damping g is zero, it is exact (the p-k and k methods agree there).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.special import hankel2
from tolerance import assert_near_equal

from solver_fem import unsteady
from solver_fem.aero import LiftingLine, SectionMotion

SEMICHORD = 1.0          # in; with unit mass per span and omega_alpha = 1 rad/s, U / (b omega_alpha) is U
OMEGA_ALPHA = 1.0


def theodorsen(k):
    """The exact lift deficiency C(k) = H1(k) / (H1(k) + i H0(k)) (Hankel functions of the second kind)."""
    k = np.asarray(k, float)
    h1, h0 = hankel2(1, k), hankel2(0, k)
    return h1 / (h1 + 1j * h0)


# ----- the realization's C(k) -------------------------------------------------------------------------------

def test_jones_realization_against_the_exact_lift_deficiency():
    k = np.linspace(1e-4, 2.0, 20001)
    exact, jones = theodorsen(k), unsteady.lift_deficiency(k)
    error = np.abs(jones - exact)
    magnitude = np.abs(np.abs(jones) - np.abs(exact))
    phase_deg = np.degrees(np.abs(np.angle(jones) - np.angle(exact)))
    # Jones' two-lag fit of Wagner's function is good to about 1.5 % of C (measured: 0.0145 at k = 0.41,
    # magnitude 0.0129, phase 1.31 deg at k = 0.44, the numbers unsteady.py states); the bounds sit just above
    # them, so a wrong coefficient or a sign slip in the realization fails
    assert error.max() == pytest.approx(0.0145, abs=5e-4)
    assert magnitude.max() < 0.0135
    assert phase_deg.max() < 1.35
    # the limits are exact by construction: C(0) = 1 (steady states: trim unchanged), C(inf) = 1/2
    assert unsteady.lift_deficiency(0.0) == pytest.approx(1.0, abs=1e-15)
    assert unsteady.lift_deficiency(1e9) == pytest.approx(0.5, abs=1e-8)


def test_the_states_realize_the_stated_transfer_function():
    """x_j' = r_j (alpha_34 - x_j), alpha_eff = (1 - A1 - A2) alpha_34 + A . x, in harmonic motion at k, is
    C_J(k) (b / U = 1 here)."""
    for k in (0.0, 0.05, 0.4, 2.0):
        rates = unsteady.state_rates(1.0)
        lagged = rates / (1j * k + rates)               # x_j per unit alpha_34
        assert unsteady.effective_angle(1.0, lagged) == pytest.approx(unsteady.lift_deficiency(k), abs=1e-14)


# ----- the typical section -----------------------------------------------------------------------------------

def section_structure(a, mu, r2, x_alpha, sigma):
    """(M, K, density) of (h, theta) per unit span: unit mass, semichord 1, omega_alpha 1; mu = m / (pi rho b^2)."""
    m, b = 1.0, SEMICHORD
    s, inertia = m * x_alpha * b, m * r2 * b * b
    return (np.array([[m, s], [s, inertia]]), np.diag([m * (sigma * OMEGA_ALPHA) ** 2, inertia * OMEGA_ALPHA**2]),
            m / (mu * math.pi * b * b))


def _section_loads(line, density, speed, arm, q, qd, qdd, alpha_offset=None):
    """Generalized forces (Q_h, Q_theta) and alpha_34 of the section from the lifting line's section loads.

    Chord c0 = e_x toward the leading edge, lift normal n0 = e_z, nose-up axis c0 x n0; the reference point (the
    quarter chord) sits `arm` = (a + 1/2) b ahead of the elastic axis. h down along -n0, theta nose up."""
    h, th = q[..., 0], q[..., 1]
    hd, thd = qd[..., 0], qd[..., 1]
    hdd, thdd = qdd[..., 0], qdd[..., 1]
    ones = np.ones_like(h)
    c0, n0 = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])
    axis = np.cross(c0, n0)
    chord = np.cos(th)[..., None] * c0 + np.sin(th)[..., None] * n0
    normal = np.cos(th)[..., None] * n0 - np.sin(th)[..., None] * c0
    velocity = -hd[..., None] * n0 + (arm * thd)[..., None] * normal
    acceleration = (-hdd[..., None] * n0 + (arm * thdd)[..., None] * normal - (arm * thd * thd)[..., None] * chord)
    motion = SectionMotion(thd[..., None] * axis, acceleration, thdd[..., None] * axis)
    air = -speed * c0 - velocity
    loads = line.section_loads(air, chord, normal, ones[..., None] * axis, density, motion=motion,
                               lagged=q[..., 2:4], alpha_offset=alpha_offset)
    q_h = -np.sum(loads.force * n0, axis=-1)
    q_theta = np.sum(loads.moment * axis, axis=-1) + arm * np.sum(loads.force * normal, axis=-1)
    return np.stack([q_h, q_theta], axis=-1), loads.alpha_34


def section_system(a, mu, r2, x_alpha, sigma, speed):
    """First-order system matrix of the section with solver_fem's section loads and Jones states at a reduced
    speed U / (b omega_alpha): y = [h, theta, h', theta', x_1, x_2]. Linearized about zero angle of attack by
    complex steps of the production loads (configuration, rates, rate derivatives, effective angle)."""
    mass, stiffness, density = section_structure(a, mu, r2, x_alpha, sigma)
    line = LiftingLine(centers_in=np.array([1.0]), widths_in=np.array([1.0]), chord_in=2 * SEMICHORD,
                       lift_slope_per_rad=2 * math.pi, drag_coefficient=0.0, unsteady=True,
                       speed_of_sound_in_per_s=1e12)
    arm = (a + 0.5) * SEMICHORD
    h = 1e-30
    steps = 1j * h * np.eye(4)
    zero4 = np.zeros((4, 4))
    zero2 = np.zeros((4, 2))
    # configuration perturbations carry the two lagged angles too (q[..., 2:4])
    q_forces, q_angle = _section_loads(line, density, speed, arm, steps, zero2, zero2)
    v_forces, v_angle = _section_loads(line, density, speed, arm, zero4, steps[:, :2], zero2)
    a_forces, _ = _section_loads(line, density, speed, arm, zero4, zero2, steps[:, :2])
    d_q, d_v, d_a = q_forces.imag.T / h, v_forces.imag.T[:, :2] / h, a_forces.imag.T[:, :2] / h
    e_q, e_v = q_angle.imag / h, v_angle.imag[:2] / h
    effective = mass - d_a
    rates = unsteady.state_rates(speed / SEMICHORD)
    top = np.hstack([np.zeros((2, 2)), np.eye(2), np.zeros((2, 2))])
    dynamics = np.linalg.solve(effective, np.hstack([-stiffness + d_q[:, :2], d_v, d_q[:, 2:]]))
    states = np.hstack([rates[:, None] * e_q[None, :2], rates[:, None] * e_v[None, :], -np.diag(rates)])
    return np.vstack([top, dynamics, states])


def section_flutter_speed(a, mu, r2, x_alpha, sigma, low=0.5, high=6.0):
    """Lowest reduced speed at which the harness's least damped root crosses to unstable (bisection on a scan)."""
    def growth(u):
        return np.linalg.eigvals(section_system(a, mu, r2, x_alpha, sigma, u)).real.max()

    speeds = np.linspace(low, high, 56)
    values = [growth(u) for u in speeds]
    for u0, u1, g0, g1 in zip(speeds, speeds[1:], values, values[1:]):
        if g0 < 0.0 <= g1:
            return brentq(growth, u0, u1, xtol=1e-12)
    raise AssertionError("no flutter in the scanned range")


def flutter_reduced_speed(a, mu, r2, x_alpha, sigma, deficiency=theodorsen):
    """Exact flutter speed U_F / (b omega_alpha) by the k-method on Theodorsen's equations about the elastic
    axis: K (1 + i g) q = omega^2 (M + pi rho b^4 A(k)) q in (h / b, theta); flutter where a branch's g = 0."""
    m_s, k_s, rho = section_structure(a, mu, r2, x_alpha, sigma)
    b = SEMICHORD
    m_s = np.diag([b, 1.0]) @ m_s @ np.diag([b, 1.0])       # coordinates h / b and theta, h row times b
    k_s = np.diag([b, 1.0]) @ k_s @ np.diag([b, 1.0])

    def roots(k):
        c = deficiency(k)
        lift_h = -1.0 + 2j * c / k
        lift_t = a + 1j / k + 2 * c / k**2 + 2j * c * (0.5 - a) / k
        moment_h = -a + 2j * (a + 0.5) * c / k
        moment_t = 0.125 + a * a - 1j * (0.5 - a) / k + 2 * (a + 0.5) * c * (1 / k**2 + 1j * (0.5 - a) / k)
        aero = np.array([[-lift_h, -lift_t], [moment_h, moment_t]])
        z = np.linalg.eigvals(np.linalg.solve(k_s, m_s + math.pi * rho * b**4 * aero))
        z = z[np.argsort(z.real)]
        return z

    def g(k, branch):
        z = roots(k)[branch]
        return z.imag / z.real

    ks = np.geomspace(3.0, 0.05, 400)                       # decreasing k: increasing speed
    best = None
    for branch in (0, 1):
        values = [g(k, branch) for k in ks]
        for k0, k1, g0, g1 in zip(ks, ks[1:], values, values[1:]):
            if np.sign(g0) != np.sign(g1):
                k_f = brentq(g, k1, k0, args=(branch,), xtol=1e-14)
                omega = 1.0 / math.sqrt(roots(k_f)[branch].real)
                speed = omega * b / k_f / (b * OMEGA_ALPHA)
                best = speed if best is None else min(best, speed)
                break
    return best


HODGES_PIERCE = dict(a=-0.2, mu=20.0, r2=0.24, x_alpha=0.1, sigma=0.4)
"""Hodges and Pierce, Introduction to Structural Dynamics and Aeroelasticity (2nd ed., Sec. 5.5, the p-k
example): elastic axis at a = -1/5, mu = 20, r^2 = 0.24, x_theta = 0.1, sigma = 0.4; flutter at
U / (b omega_theta) = 2.1839 with the exact Theodorsen function."""

QUARTER_CHORD = dict(a=-0.5, mu=20.0, r2=0.25, x_alpha=0.1, sigma=0.4)
"""The same kind of section pitching about its quarter chord, the rotor's pitch axis (a = -1/2)."""


def test_exact_reference_reproduces_the_literature_flutter_speed():
    # the k-method with Hankel-function C(k), brentq to 1e-14 in k: the literature's four digits
    assert flutter_reduced_speed(**HODGES_PIERCE) == pytest.approx(2.1839, abs=5e-5)


@pytest.mark.parametrize("section", [HODGES_PIERCE, QUARTER_CHORD], ids=["hodges_pierce", "quarter_chord"])
def test_section_flutter_speed(section):
    harness = section_flutter_speed(**section)
    # 1. the harness is solver_fem's section model with Jones' C(k): it must match the exact flutter solution
    #    of Theodorsen's equations with that same C_J(k) (both exact at a harmonic flutter point)
    jones = flutter_reduced_speed(**section, deficiency=unsteady.lift_deficiency)
    assert_near_equal(harness, jones, 1e-8, "the root finders' precision (measured 1e-15); a wrong apparent-mass "
                      "term, pitch-rate arm or state coupling moves it by far more")
    # 2. against the exact Theodorsen function the difference is the realization's: Jones' C(k) within 0.0145
    #    of C lowers these flutter speeds by 0.62 % and 0.41 % (measured: Hodges-Pierce 2.17036 against
    #    2.18391, a = -1/2 3.70040 against 3.71559); bounded at 1 %, which a realization error of the size
    #    stated would not reach and a C(k) off by a few % would exceed
    exact = flutter_reduced_speed(**section)
    assert_near_equal(harness, exact, 1e-2, "Jones' realization of C(k) (measured 0.4-0.6 %)")
    assert harness < exact
