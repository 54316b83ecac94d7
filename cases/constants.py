"""Physical constants and unit conversions, defined once for both solvers (docs/design.md)."""

GRAVITY_IN_PER_S2 = 386.0886
"""Standard gravity; Table 1 gives weights, and mass = weight / g."""

FT_PER_S_PER_KT = 1.687810
"""One knot in ft/s."""

IN_PER_FT = 12.0

SLUG_PER_FT3_TO_LB_S2_PER_IN4 = 1.0 / (IN_PER_FT**4)
"""Density conversion: 1 slug/ft^3 = 1 lb-s^2/ft^4 = 1/12^4 lb-s^2/in^4."""


def knots_to_in_per_s(speed_kt: float) -> float:
    """Airspeed in knots to inches per second."""
    return speed_kt * FT_PER_S_PER_KT * IN_PER_FT


def weight_to_mass(weight_lb: float) -> float:
    """Weight (lb) to mass (lb-s^2/in)."""
    return weight_lb / GRAVITY_IN_PER_S2
