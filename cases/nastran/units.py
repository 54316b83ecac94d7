"""The units of a NASTRAN model, as factors to the project's inch-lb-s (mass in lb-s^2/in).

NASTRAN has no units of its own: a deck is consistent in some length, mass (or
force) and seconds, and its results come out in the same ones. The user names
the length unit and either the mass unit or the force unit (the mass unit is
then force-s^2/length, e.g. N with mm gives tonnes, lbf with in gives lb-s^2/in).
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import CaseError

KG_PER_LBM = 0.45359237
"""The international avoirdupois pound, exactly."""

IN_PER_M = 1.0 / 0.0254
"""The international inch is 25.4 mm exactly."""

STANDARD_GRAVITY_IN_PER_S2 = 9.80665 * IN_PER_M
"""9.80665 m/s^2 exactly (386.08858 in/s^2; cases.constants rounds it to 386.0886 for the paper's weights)."""

LENGTH_IN = {"in": 1.0, "ft": 12.0, "m": IN_PER_M, "cm": IN_PER_M / 100.0, "mm": IN_PER_M / 1000.0}
"""Inches per unit of length."""

LB_S2_PER_IN_PER_LBM = 1.0 / STANDARD_GRAVITY_IN_PER_S2
"""One pound (mass) weighs 1 lb, so its mass is 1/g lb-s^2/in."""

MASS_LB_S2_PER_IN = {
    "kg": LB_S2_PER_IN_PER_LBM / KG_PER_LBM,
    "g": LB_S2_PER_IN_PER_LBM / KG_PER_LBM / 1000.0,
    "t": LB_S2_PER_IN_PER_LBM / KG_PER_LBM * 1000.0,
    "lbm": LB_S2_PER_IN_PER_LBM,
    "slug": 1.0 / 12.0,
    "lb-s^2/in": 1.0,
}
"""lb-s^2/in per unit of mass ("t" is the tonne, "lb-s^2/in" the slinch of an in-lbf-s deck)."""

LBF_PER_N = 1.0 / (KG_PER_LBM * 9.80665)
"""1 lbf = 1 lbm x standard gravity = 0.45359237 kg x 9.80665 m/s^2 = 4.4482216 N."""

FORCE_LB = {"lbf": 1.0, "kip": 1000.0, "N": LBF_PER_N, "kN": 1000.0 * LBF_PER_N}
"""lb (force) per unit of force."""


@dataclass(frozen=True)
class Units:
    """The units of one NASTRAN result, with the factors to inch and lb-s^2/in."""

    length: str
    mass: str
    in_per_length: float
    lb_s2_per_in_per_mass: float

    def describe(self) -> str:
        return f"length {self.length}, mass {self.mass}, time s"


def model_units(length: str = "in", mass: str | None = None, force: str | None = None) -> Units:
    """The units named by a length and one of mass or force (an inch model without either: force lbf)."""
    if length not in LENGTH_IN:
        raise CaseError(None, "length", f"unknown length unit {length!r}; expected one of {sorted(LENGTH_IN)}")
    if mass is not None and force is not None:
        raise CaseError(None, "mass", "give the mass unit or the force unit, not both (the other follows)")
    in_per_length = LENGTH_IN[length]
    if mass is not None:
        if mass not in MASS_LB_S2_PER_IN:
            raise CaseError(None, "mass", f"unknown mass unit {mass!r}; expected one of {sorted(MASS_LB_S2_PER_IN)}")
        return Units(length=length, mass=mass, in_per_length=in_per_length,
                     lb_s2_per_in_per_mass=MASS_LB_S2_PER_IN[mass])
    if force is None and length != "in":
        raise CaseError(None, "mass", f"the mass unit must be given, or the force unit, for a model in {length} "
                        "(only an inch model defaults to lbf)")
    force = "lbf" if force is None else force
    if force not in FORCE_LB:
        raise CaseError(None, "force", f"unknown force unit {force!r}; expected one of {sorted(FORCE_LB)}")
    return Units(length=length, mass=f"{force}-s^2/{length}", in_per_length=in_per_length,
                 lb_s2_per_in_per_mass=FORCE_LB[force] / in_per_length)
