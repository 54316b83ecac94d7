"""Lifting-line aerodynamics: panel layout, quasi-steady linear section loads, uniform momentum inflow.

DESIGN.md "Aerodynamics" and "Quasi-steady aerodynamics": 17 equal panels from
the root cutout to the tip, loads at the panel centers; the section sees the
instantaneous air velocity relative to its aerodynamic center (on the pitch
axis), with the radial (spanwise) component removed; cl = a alpha with
alpha = atan2(U_P, U_T) measured from the chord line, cd constant, cm = 0
(so no section moment: the aerodynamic center is on the pitch axis). Lift is
normal to the in-plane relative velocity, drag along it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cases.constants import SLUG_PER_FT3_TO_LB_S2_PER_IN4, knots_to_in_per_s
from cases.schema import Aerodynamics, Operating, Rotor


@dataclass(frozen=True)
class LiftingLine:
    """Panel centers and widths (in) and the linear section coefficients."""

    centers_in: np.ndarray
    widths_in: np.ndarray
    chord_in: float
    lift_slope_per_rad: float
    drag_coefficient: float

    @classmethod
    def from_case(cls, rotor: Rotor, aero: Aerodynamics) -> "LiftingLine":
        edges = np.linspace(aero.root_cutout_r_over_R * rotor.radius_in, rotor.radius_in, aero.panel_count + 1)
        return cls(centers_in=0.5 * (edges[1:] + edges[:-1]), widths_in=np.diff(edges), chord_in=rotor.chord_in,
                   lift_slope_per_rad=aero.lift_slope_per_rad, drag_coefficient=aero.drag_coefficient)

    def section_forces(self, air_velocity, chord_dir, normal_dir, span_dir, density):
        """Force per unit span (lb/in) on sections, all vectors (..., 3) inertial.

        air_velocity: velocity of the air relative to the section's aerodynamic
        center; chord_dir: unit chord toward the leading edge; normal_dir: unit
        normal on the suction side (lift side at positive angle of attack);
        span_dir: unit span. density in lb-s^2/in^4.
        """
        w = air_velocity - np.sum(air_velocity * span_dir, axis=-1, keepdims=True) * span_dir
        u_t = -np.sum(w * chord_dir, axis=-1)       # oncoming flow along the chord, toward the trailing edge
        u_p = np.sum(w * normal_dir, axis=-1)       # flow up through the chord line (positive angle of attack)
        speed_sq = u_t * u_t + u_p * u_p
        speed = np.sqrt(speed_sq)
        # atan2(u_p, u_t) by the half-angle identity, which is complex-analytic (the element groups are
        # differentiated by complex step); it holds everywhere but on reversed flow (u_t < 0, u_p = 0)
        alpha = 2.0 * np.arctan(u_p / (speed + u_t))
        cl = self.lift_slope_per_rad * alpha
        q_c = 0.5 * density * self.chord_in * speed
        lift_dir_times_speed = u_t[..., None] * normal_dir + u_p[..., None] * chord_dir  # (lift unit) * speed
        drag_dir_times_speed = w                                                        # along the relative flow
        return q_c[..., None] * (cl[..., None] * lift_dir_times_speed + self.drag_coefficient * drag_dir_times_speed)


def density_lb_s2_per_in4(operating: Operating) -> float:
    return operating.density_slug_per_ft3 * SLUG_PER_FT3_TO_LB_S2_PER_IN4


def airspeed_in_per_s(speed_kt: float) -> float:
    return knots_to_in_per_s(speed_kt)


def momentum_inflow_in_per_s(thrust_lb: float, airspeed: float, density: float, radius_in: float) -> float:
    """Uniform axial-flight momentum inflow v = T / (2 rho A (V + v)), signed (DESIGN.md).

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
