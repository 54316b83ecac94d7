"""The closed form both solvers' rotor-speed readings are tested against (assumption A-OMEGA): a rotor on one
airframe mode that only rolls the shaft about its own axis.

With the spin following the shaft, the roll carries the rotor's polar inertia J about the shaft:
omega^2 = K / (1 + J) (unit generalized mass); held in inertial space, the rotor does not turn with the roll:
omega^2 = K. Untwisted blades at zero collective in vacuum have no feathering or flap coupling to the spin, so
both are exact. J = N (m R^3 / 3 + I_chord R): the line mass from the hub centre to the tip and the chordwise
section inertia (the flapwise one lies along the shaft and adds nothing)."""

from __future__ import annotations

import math

import numpy as np

from cases.constants import GRAVITY_IN_PER_S2
from cases.schema import Airframe, AirframeMode, ModalAirframe

ROLL_HZ = 2.0


def roll_spring_airframe() -> Airframe:
    """One mode rolling the shaft about its own axis: 1 rad per unit coordinate, unit generalized mass, ROLL_HZ."""
    mode = AirframeMode(name="shaft_roll", frequency_hz=ROLL_HZ, x_in=0.0, y_in=0.0, z_in=0.0, theta_x_rad=1.0,
                        theta_y_rad=0.0, theta_z_rad=0.0)
    return Airframe(model="modal", modal=ModalAirframe(modes_file="(in the test)", modes=(mode,)))


def roll_frequencies(rotor) -> tuple[float, float]:
    """(rad/s) of the roll mode with the spin following the shaft, and held in inertial space."""
    polar = rotor.blade_count * (rotor.weight_per_length_lb_per_in / GRAVITY_IN_PER_S2 * rotor.radius_in**3 / 3.0
                                 + rotor.section_chord_inertia_lb_s2 * rotor.radius_in)
    stiffness = (2.0 * math.pi * ROLL_HZ) ** 2
    return math.sqrt(stiffness / (1.0 + polar)), math.sqrt(stiffness)


def roll_root(result) -> complex:
    """The root with the largest roll component (every other root's is zero to rounding)."""
    eigen = result.eigen
    share = np.hypot(eigen["shape_shaft_roll_re"], eigen["shape_shaft_roll_im"])
    row = eigen.loc[share.idxmax()]
    return complex(row["real_per_s"], row["imag_rad_per_s"])
