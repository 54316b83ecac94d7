"""A pitch-plunge typical section run through solver_modal's own linearization and unsteady aerodynamics, and an
independent p-k solution of the same section with the exact Theodorsen function (tests only).

The section (span w, semichord b, elastic axis at a b aft of mid-chord in Theodorsen's notation; solver_modal's
aerodynamic centre is the quarter chord, (a + 1/2) b ahead of it) is one "blade" of a rotor that barely turns
(Omega = 1e-3 rad/s), at radius R, pitched 90 deg so that its chord faces the axial stream. Its coordinates are
the plunge h of the elastic axis (down, normal to the chord) and the pitch alpha (nose up), on springs k_h and
k_alpha; its mass m per length sits at x_alpha b aft of the elastic axis with radius of gyration r b about it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.special import hankel2

import solver_modal
from solver_modal.airfoil import LinearSection
from solver_modal.geometry import AirframeModel, RotorModel, SystemModel
from solver_modal.trim import Trim

RADIUS_IN = 40.0
OMEGA = 1e-3          # rad/s: centrifugal, Coriolis and in-plane velocities vanish against the stream


@dataclass(frozen=True)
class Section:
    """A typical section: elastic axis a, mass ratio mu = m / (pi rho b^2), r^2 about the elastic axis, x_alpha,
    sigma = omega_h / omega_a."""

    a: float = -0.5
    mu: float = 20.0
    r2: float = 0.25
    x_alpha: float = 0.1
    sigma: float = 0.4
    semichord_in: float = 3.0
    omega_alpha: float = 100.0          # rad/s
    density: float = 1.1e-7             # lb-s^2/in^4 (sea level)
    width_in: float = 1.0

    @property
    def mass(self) -> float:            # per length
        return self.mu * math.pi * self.density * self.semichord_in**2

    @property
    def structure(self):
        """M, K of (h, alpha) per unit span."""
        m, b = self.mass, self.semichord_in
        S, I = m * self.x_alpha * b, m * self.r2 * b * b
        return np.array([[m, S], [S, I]]), np.diag([m * (self.sigma * self.omega_alpha) ** 2,
                                                    I * self.omega_alpha**2])


@dataclass(frozen=True)
class SectionBlade:
    """The typical section as a solver_modal blade model (blade.Blade interface)."""

    section: Section
    dof_names: tuple = ("plunge_in", "pitch_rad")
    dof_is_translation: tuple = (True, False)
    twist_075_rad: float = 0.0

    @property
    def n_dof(self) -> int:
        return 2

    @property
    def chord_in(self) -> float:
        return 2 * self.section.semichord_in

    @property
    def aero_width(self) -> np.ndarray:
        return np.array([self.section.width_in])

    @property
    def _mass_points(self):
        """Two points on the chord line with the section's mass, static unbalance and inertia about the axis."""
        s, b = self.section, self.section.semichord_in
        total = s.mass * s.width_in
        offset = b * math.sqrt(s.r2 - s.x_alpha**2)
        return np.full(2, 0.5 * total), np.array([-s.x_alpha * b - offset, -s.x_alpha * b + offset])

    @property
    def mass(self) -> np.ndarray:
        return self._mass_points[0]

    def rest(self, collective):
        return np.zeros(2)

    def points(self, q, collective):
        angle = 0.5 * math.pi + q[..., 1]
        zero = 0 * angle
        chord = np.stack([zero, np.cos(angle), np.sin(angle)], -1)
        normal = np.stack([zero, -np.sin(angle), np.cos(angle)], -1)
        axis = np.stack([zero + RADIUS_IN, q[..., 0], zero], -1)          # plunge down = -normal at rest = +y
        along = self._mass_points[1]
        mass = axis[..., None, :] + along[:, None] * chord[..., None, :]
        quarter_chord = axis + (self.section.a + 0.5) * self.section.semichord_in * chord
        return np.concatenate([mass, quarter_chord[..., None, :], chord[..., None, :], normal[..., None, :]], -2)

    def spring_energy(self, q, tilt, collective):
        _, K = self.section.structure
        w = self.section.width_in
        return 0.5 * w * (K[0, 0] * q[..., 0] ** 2 + K[1, 1] * q[..., 1] ** 2)

    def named_rows(self, q, collective):
        return dict(flap=np.zeros(2), lag=np.zeros(2), pitch=np.array([0.0, 1.0]))

    def trim_outputs(self, q, collective):
        return dict(pitch_075_rad=0.0)


def solver_roots(section: Section, speed_in_per_s: float, aero_states: int, unsteady: bool = True) -> np.ndarray:
    """The section's roots from solver_modal (three identical blades on a stiff gimbal: the collective roots)."""
    blade = SectionBlade(section)
    rotor = RotorModel(blade=blade, blade_count=3, radius_in=RADIUS_IN, omega=OMEGA, gimbal_spring=1e12,
                       damping_ratio=0.0, rotation=1, density=section.density,
                       section=LinearSection(2 * math.pi, 0.0, 0.0), speed_of_sound_in_per_s=1e12, inflow="none",
                       collective_in_vacuum_rad=0.0)
    empty = np.zeros((0, 0))
    airframe = AirframeModel(names=(), mass=empty, damping=empty, stiffness=empty, translation=np.zeros((3, 0)),
                             rotation=np.zeros((3, 0)), pivot_offset=np.zeros(3))
    model = SystemModel(rotor=rotor, airframe=airframe, speeds_in_per_s=(speed_in_per_s,), speeds_kt=(0.0,))
    # the symmetric section at zero pitch carries no load: q = 0 is its equilibrium exactly (a trim would only
    # scale its residual by the vanishing centrifugal force of the slow rotor)
    trim = Trim(status="converged", speed_in_per_s=speed_in_per_s, collective_rad=0.0, harmonics=np.zeros((1, 2)),
                gimbal=np.zeros(2), inflow_in_per_s=0.0, thrust_lb=0.0, torque_in_lb=0.0, pitch_075_rad=0.0,
                iterations=0, residual=0.0)
    rows = solver_modal.analyze_point(model, trim, ["pitch_0"], 12, False, aero_states if unsteady else 0).rows
    lam = np.array([complex(r["real_per_s"], r["imag_rad_per_s"]) for r in rows])
    structural = lam[(lam.imag > 0.2 * section.omega_alpha) & (lam.imag < 3 * section.omega_alpha)]
    return np.unique(np.round(structural, 6))


def theodorsen(k: np.ndarray) -> np.ndarray:
    """C(k) = H1(2)(k) / (H1(2)(k) + i H0(2)(k)), Bessel-function form (scipy.special)."""
    return hankel2(1, k) / (hankel2(1, k) + 1j * hankel2(0, k))


def pk_roots(section: Section, speed: float, iterations: int = 200) -> np.ndarray:
    """Roots of the section by the p-k method with the exact C(k): det(p^2 M + K - A(p, k)) = 0 with the
    aerodynamic matrix at k = Im(p) b / U, iterated to a fixed point for each structural mode."""
    M, K = section.structure
    b, rho, a = section.semichord_in, section.density, section.a
    pi_rb2 = math.pi * rho * b * b

    def aero(p, k):
        """Theodorsen about the elastic axis at a: lift L (up) and moment M (nose up) per unit span are
        L = pi rho b^2 (h'' + U alpha' - b a alpha'') + 2 pi rho U b C(k) w,
        M = pi rho b^2 (b a h'' - U b (1/2 - a) alpha' - b^2 (1/8 + a^2) alpha'') + 2 pi rho U b^2 (a + 1/2) C(k) w,
        w = h' + U alpha + b (1/2 - a) alpha' (h down); returned as the matrix A of [-L, M] = -A [h, alpha]."""
        C = theodorsen(max(k, 1e-9))
        w = np.array([p, speed + b * (0.5 - a) * p])
        circulatory = 2 * math.pi * rho * speed * b * C * w
        lift = pi_rb2 * np.array([p * p, speed * p - b * a * p * p]) + circulatory
        moment = pi_rb2 * np.array([b * a * p * p, -speed * b * (0.5 - a) * p - b * b * (0.125 + a * a) * p * p]) \
            + b * (a + 0.5) * circulatory
        return np.array([lift, -moment])        # equations: M q'' + K q = [-L, M]

    roots = []
    for guess in np.sqrt(np.linalg.eigvals(np.linalg.solve(M, K))):
        p = 1j * guess
        for _ in range(iterations):
            k = abs(p.imag) * b / speed

            def det(z, k=k):
                return np.linalg.det(z * z * M + K + aero(z, k))

            # Newton on the determinant at fixed k
            for _ in range(30):
                h = 1e-6 * abs(p)
                step = det(p) / ((det(p + h) - det(p - h)) / (2 * h))
                p -= step
                if abs(step) < 1e-12 * abs(p):
                    break
            if abs(abs(p.imag) * b / speed - k) < 1e-12:
                break
        roots.append(complex(p.real, abs(p.imag)))
    return np.array(sorted(roots, key=lambda z: z.imag))


def flutter_speed(roots_at, speeds) -> float:
    """First speed where a root's real part crosses zero (linear interpolation of the damping ratio)."""
    damping = []
    for v in speeds:
        lam = roots_at(v)
        damping.append(np.min(-lam.real / np.abs(lam)))
    damping = np.array(damping)
    i = int(np.argmax(damping < 0))
    return speeds[i - 1] + (speeds[i] - speeds[i - 1]) * damping[i - 1] / (damping[i - 1] - damping[i])
