"""Lifting-line aerodynamics: panel layout, section loads (linear or C81 coefficients, quasi-steady or
thin-airfoil unsteady), uniform momentum inflow.

docs/design.md "Aerodynamics" and "Quasi-steady aerodynamics": 17 equal panels from the root cutout to the tip,
loads at the panel centers; the section sees the instantaneous air velocity relative to its aerodynamic
center (on the pitch axis, the quarter chord), with the radial (spanwise) component removed; alpha =
atan2(U_P, U_T) from the chord line; lift normal to the in-plane relative velocity, drag along it, the section
moment about the span (nose up) at the pitch axis. Coefficients: cl = a alpha, cd and cm constant (Table 1),
or the panel's C81 table at (alpha, Mach = U / speed of sound) (solver_fem.airfoil_tables).

Unsteady attached flow (docs/design.md "Conventions of the elastic stage", `aero.unsteady_model = "thin_airfoil"`):
Theodorsen's theory about the quarter chord (a = -1/2), the resultant in-plane velocity U the free stream
(magnitude quasi-steady), motions relative to the rotating hub frame in the section's axes: plunge h along
-n (down), pitch theta about s = c x n (nose up). With b the semichord:

- circulatory lift: the static cl (linear, or the table) at the effective angle alpha_eff, at the quarter
  chord, normal to the resultant velocity; alpha_eff is C(k) applied to the three-quarter-chord angle
  alpha_34 = alpha + b theta' / U (solver_fem.unsteady: N lagged angles per panel); drag and moment
  coefficients stay at the quasi-steady alpha;
- apparent mass: L_nc = pi rho b^2 (h'' + U theta' + (b/2) theta'') along n and, about the quarter chord,
  M_nc = -pi rho b^2 ((b/2) h'' + U b theta' + (3/8) b^2 theta''), independent of the table.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from cases.constants import SLUG_PER_FT3_TO_LB_S2_PER_IN4, knots_to_in_per_s
from cases.schema import Aerodynamics, FemNumerics, Operating, Rotor
from solver_fem.airfoil_tables import TableSections
from solver_fem.fe.rotations import cross
from solver_fem.unsteady import WagnerRealization, realization

DEFAULT_LAG_STATES = FemNumerics().aero_lag_states
"""The lagged angles per panel when none are asked for: the schema's default, defined there once."""


@dataclass
class SectionMotion:
    """A section's motion relative to the rotating hub frame (inertial components, (..., 3)): angular velocity,
    acceleration of its aerodynamic center and angular acceleration (the thin-airfoil model's inputs)."""

    angular_velocity: np.ndarray
    acceleration: np.ndarray
    angular_acceleration: np.ndarray


@dataclass
class SectionLoads:
    """Per unit span: force and moment (..., 3), inertial; the three-quarter-chord angle alpha_34, the resultant
    speed U (in/s) and the Mach number (...) (the unsteady states' inputs and rates)."""

    force: np.ndarray
    moment: np.ndarray
    alpha_34: np.ndarray
    speed: np.ndarray
    mach: np.ndarray


def panel_edges_in(aero: Aerodynamics, radius_in: float) -> np.ndarray:
    """Panel edges (in) from the root cutout to the tip (A-PANELS): equal widths, or cosine spacing, whose edge i
    sits at the fraction sin^2(pi i / 2N) of the aerodynamic span (narrow panels at root and tip)."""
    root_in = aero.root_cutout_r_over_R * radius_in
    if aero.panel_spacing == "equal":
        return np.linspace(root_in, radius_in, aero.panel_count + 1)
    angle = 0.5 * np.pi * np.arange(aero.panel_count + 1) / aero.panel_count
    return root_in + (radius_in - root_in) * np.sin(angle) ** 2


def _dot(a, b):
    return np.sum(a * b, axis=-1)


@dataclass(frozen=True)
class LiftingLine:
    """Panel centers and widths (in), the section coefficients (linear, or C81 tables by panel) and the unsteady
    model (quasi-steady or thin-airfoil)."""

    centers_in: np.ndarray
    widths_in: np.ndarray
    chord_in: float
    lift_slope_per_rad: float
    drag_coefficient: float
    moment_coefficient: float = 0.0
    tables: TableSections | None = None
    unsteady: bool = False
    speed_of_sound_in_per_s: float = field(default=1116.5 * 12.0)
    wagner: WagnerRealization = field(default_factory=lambda: realization(DEFAULT_LAG_STATES))

    @classmethod
    def from_case(cls, rotor: Rotor, aero: Aerodynamics, operating: Operating | None = None,
                  lag_states: int = DEFAULT_LAG_STATES) -> LiftingLine:
        edges = panel_edges_in(aero, rotor.radius_in)
        centers = 0.5 * (edges[1:] + edges[:-1])
        tables = TableSections.from_case(aero, rotor.radius_in, centers) if aero.section_model == "c81" else None
        sound = 12.0 * (operating.speed_of_sound_ft_per_s if operating is not None else 1116.5)
        return cls(centers_in=centers, widths_in=np.diff(edges), chord_in=rotor.chord_in,
                   lift_slope_per_rad=aero.lift_slope_per_rad, drag_coefficient=aero.drag_coefficient,
                   moment_coefficient=aero.moment_coefficient, tables=tables,
                   unsteady=aero.unsteady_model == "thin_airfoil", speed_of_sound_in_per_s=sound,
                   wagner=realization(lag_states))

    @property
    def semichord_in(self) -> float:
        return 0.5 * self.chord_in

    def coefficients(self, alpha_lift, alpha, mach, panel):
        """(cl at alpha_lift, cd and cm at alpha) of panels `panel` (index array broadcasting with the angles)."""
        if self.tables is None:
            zero = np.zeros(np.broadcast_shapes(np.shape(alpha), np.shape(mach)))
            return self.lift_slope_per_rad * alpha_lift, zero + self.drag_coefficient, zero + self.moment_coefficient
        t = self.tables
        return (t.coefficient(t.lift, alpha_lift, mach, panel)[0], t.coefficient(t.drag, alpha, mach, panel)[0],
                t.coefficient(t.moment, alpha, mach, panel)[0])

    def section_loads(self, air_velocity, chord_dir, normal_dir, span_dir, density, panel=None,
                      motion: SectionMotion | None = None, lagged=None, alpha_offset=None) -> SectionLoads:
        """Loads per unit span (lb/in, in-lb/in) on sections; all vectors (..., 3) inertial.

        air_velocity: velocity of the air relative to the section's aerodynamic center; chord_dir: unit chord
        toward the leading edge; normal_dir: unit normal on the suction side (lift side at positive angle of
        attack); span_dir: unit span; density in lb-s^2/in^4; panel: each section's panel index (C81 region).
        Unsteady model only: motion relative to the hub frame, and lagged, the (..., N) lagged angles of
        solver_fem.unsteady, or None for their steady values (alpha_eff = alpha_34: the march, module
        docstring of solver_fem.lifting_line); alpha_offset, added to the effective angle (its derivative is
        the states' force). Complex-analytic (complex steps through the C81 tables follow the breakpoint rule).
        """
        w = air_velocity - _dot(air_velocity, span_dir)[..., None] * span_dir
        u_t = -_dot(w, chord_dir)       # oncoming flow along the chord, toward the trailing edge
        u_p = _dot(w, normal_dir)       # flow up through the chord line (positive angle of attack)
        speed = np.sqrt(u_t * u_t + u_p * u_p)
        # atan2(u_p, u_t) by the half-angle identity, which is complex-analytic (the element groups are
        # differentiated by complex step); it holds everywhere but on reversed flow (u_t < 0, u_p = 0)
        alpha = 2.0 * np.arctan(u_p / (speed + u_t))
        mach = speed / self.speed_of_sound_in_per_s
        pitch_axis = cross(chord_dir, normal_dir)          # nose-up rotation axis (span-wise)
        b = self.semichord_in
        alpha_34 = alpha
        if self.unsteady and motion is not None:
            alpha_34 = alpha + b * _dot(motion.angular_velocity, pitch_axis) / speed
        alpha_lift = alpha_34
        if self.unsteady and lagged is not None:
            alpha_lift = self.wagner.effective_angle(alpha_34, lagged)
        if alpha_offset is not None:
            alpha_lift = alpha_lift + alpha_offset
        if panel is None:
            panel = np.zeros(np.shape(alpha), dtype=int)
        cl, cd, cm = self.coefficients(alpha_lift, alpha, mach, panel)
        q_c = 0.5 * density * self.chord_in * speed
        lift_dir_times_speed = u_t[..., None] * normal_dir + u_p[..., None] * chord_dir  # (lift unit) * speed
        force = q_c[..., None] * (cl[..., None] * lift_dir_times_speed + cd[..., None] * w)
        moment = (q_c * speed * self.chord_in * cm)[..., None] * pitch_axis
        if self.unsteady and motion is not None:
            plunge_acc = -_dot(motion.acceleration, normal_dir)                 # h'', h down
            pitch_rate = _dot(motion.angular_velocity, pitch_axis)
            pitch_acc = _dot(motion.angular_acceleration, pitch_axis)
            k = math.pi * density * b * b
            lift_nc = k * (plunge_acc + speed * pitch_rate + 0.5 * b * pitch_acc)
            moment_nc = -k * b * (0.5 * plunge_acc + speed * pitch_rate + 0.375 * b * pitch_acc)
            force = force + lift_nc[..., None] * normal_dir
            moment = moment + moment_nc[..., None] * pitch_axis
        return SectionLoads(force=force, moment=moment, alpha_34=alpha_34, speed=speed, mach=mach)

    def section_forces(self, air_velocity, chord_dir, normal_dir, span_dir, density):
        """Quasi-steady force per unit span (lb/in) of the first panel's coefficients (see section_loads)."""
        return self.section_loads(air_velocity, chord_dir, normal_dir, span_dir, density).force


def density_lb_s2_per_in4(operating: Operating) -> float:
    return operating.density_slug_per_ft3 * SLUG_PER_FT3_TO_LB_S2_PER_IN4


def airspeed_in_per_s(speed_kt: float) -> float:
    return knots_to_in_per_s(speed_kt)


def momentum_inflow_in_per_s(thrust_lb: float, airspeed: float, density: float, radius_in: float) -> float:
    """Uniform axial-flight momentum inflow v = T / (2 rho A (V + v)), signed (docs/design.md).

    Solves v^2 + V v - T / (2 rho A) = 0 for the root that vanishes with T.
    A windmill (T < 0) gives v < 0. Raises if the momentum solution does not exist
    (V^2 + 2 T / (rho A) < 0: the turbulent-wake region, not reached in these cases).
    """
    area = math.pi * radius_in**2
    disc = airspeed**2 + 2.0 * thrust_lb / (density * area)
    if disc < 0.0:
        raise ValueError(f"no momentum-theory inflow for thrust {thrust_lb:.4g} lb at {airspeed:.4g} in/s")
    root = math.sqrt(disc)
    # (-V + sqrt(V^2 + 2T/(rho A))) / 2 written without cancellation
    return (2.0 * thrust_lb / (density * area)) / (2.0 * (airspeed + root)) if airspeed + root > 0 else 0.0
