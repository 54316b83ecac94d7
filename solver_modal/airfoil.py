"""Section coefficients cl, cd, cm of every aerodynamic panel as functions of angle of attack and Mach number:
the linear model of Table 1, or the case's C81 tables by radial region, with the slopes the linearization uses.

C81 tables (docs/design.md "Airfoil tables"): linear interpolation in angle of attack and Mach, the Mach number
clamped to the table's range (counted, for the trim table's warning column), nothing else. The slope of the
interpolant is taken analytically in its cell; exactly at a breakpoint (angle or Mach) it is the mean of the two
one-sided slopes. "Exactly" is to BREAKPOINT_TOLERANCE of the neighbouring cell width: a trimmed state only
lands on a breakpoint to the trim's tolerance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cases.c81 import AirfoilTable, CoefficientTable, read_c81

BREAKPOINT_TOLERANCE = 1e-9
"""Fraction of the neighbouring cell width within which a point counts as on a breakpoint."""


@dataclass(frozen=True)
class Coefficients:
    """cl, cd, cm at every panel, and their derivatives in angle of attack (per rad) and Mach number."""

    cl: np.ndarray
    cd: np.ndarray
    cm: np.ndarray
    cl_alpha: np.ndarray
    cd_alpha: np.ndarray
    cm_alpha: np.ndarray
    cl_mach: np.ndarray
    cd_mach: np.ndarray
    cm_mach: np.ndarray
    clamped: np.ndarray        # panels whose Mach number lies outside their table (0 or 1)


@dataclass(frozen=True)
class LinearSection:
    """Table 1: cl = lift_slope alpha, cd and cm constant."""

    lift_slope: float
    drag: float
    moment: float

    def __call__(self, alpha: np.ndarray, mach: np.ndarray) -> Coefficients:
        zero = np.zeros_like(alpha)
        return Coefficients(cl=self.lift_slope * alpha, cd=zero + self.drag, cm=zero + self.moment,
                            cl_alpha=zero + self.lift_slope, cd_alpha=zero, cm_alpha=zero, cl_mach=zero,
                            cd_mach=zero, cm_mach=zero, clamped=zero)


def _cell(axis: np.ndarray, x: np.ndarray):
    """Cell index, weight in it, clamped flag and on-breakpoint flag of points x on an increasing axis."""
    lo, hi = axis[0], axis[-1]
    clamped = (x < lo) | (x > hi)
    xc = np.clip(x, lo, hi)
    if axis.size == 1:
        zero = np.zeros(x.shape, dtype=int)
        return zero, np.zeros_like(xc), clamped, np.zeros(x.shape, dtype=bool), np.ones_like(xc)
    i = np.clip(np.searchsorted(axis, xc, side="right") - 1, 0, axis.size - 2)
    width = axis[i + 1] - axis[i]
    t = (xc - axis[i]) / width
    # interior breakpoints: at the left end of cell i (i > 0) or the right end of the last cell is an end point
    near_left = (np.abs(xc - axis[i]) <= BREAKPOINT_TOLERANCE * width) & (i > 0)
    near_right = (np.abs(xc - axis[i + 1]) <= BREAKPOINT_TOLERANCE * width) & (i + 1 < axis.size - 1)
    return i, t, clamped, near_left | near_right, width


def interpolate(table: CoefficientTable, alpha_deg: np.ndarray, mach: np.ndarray):
    """Value, d/dalpha (per deg) and d/dMach of the bilinear interpolant (Mach clamped), with the breakpoint rule."""
    A, M, V = table.alpha_deg, table.mach, table.values
    ia, ta, _, on_a, wa = _cell(A, alpha_deg)
    im, tm, clamped, on_m, wm = _cell(M, mach)
    j1 = np.minimum(im + 1, M.size - 1)

    def at(i, j):
        return V[i, j]

    def along_alpha(i, j):                               # slope in alpha of cell i at Mach column j
        return (at(i + 1, j) - at(i, j)) / (A[i + 1] - A[i])

    v00, v10, v01, v11 = at(ia, im), at(ia + 1, im), at(ia, j1), at(ia + 1, j1)
    value = (1 - ta) * ((1 - tm) * v00 + tm * v01) + ta * ((1 - tm) * v10 + tm * v11)
    d_alpha = (1 - tm) * along_alpha(ia, im) + tm * along_alpha(ia, j1)
    if np.any(on_a):
        # on an angle breakpoint: the mean of the slopes of the cells on either side
        left = np.where(np.abs(alpha_deg - A[ia]) <= BREAKPOINT_TOLERANCE * wa, ia - 1, ia)
        right = left + 1
        left, right = np.clip(left, 0, A.size - 2), np.clip(right, 0, A.size - 2)
        both = 0.5 * ((1 - tm) * (along_alpha(left, im) + along_alpha(right, im))
                      + tm * (along_alpha(left, j1) + along_alpha(right, j1)))
        d_alpha = np.where(on_a, both, d_alpha)
    if M.size == 1:
        d_mach = np.zeros_like(value)
    else:
        def along_mach(j):                              # slope in Mach of column cell j, at the angle weight
            return (((1 - ta) * (at(ia, j + 1) - at(ia, j)) + ta * (at(ia + 1, j + 1) - at(ia + 1, j)))
                    / (M[j + 1] - M[j]))

        d_mach = along_mach(im)
        if np.any(on_m):
            left = np.where(np.abs(mach - M[im]) <= BREAKPOINT_TOLERANCE * wm, im - 1, im)
            left = np.clip(left, 0, M.size - 2)
            right = np.clip(left + 1, 0, M.size - 2)
            d_mach = np.where(on_m, 0.5 * (along_mach(left) + along_mach(right)), d_mach)
        d_mach = np.where(clamped, 0.0, d_mach)
    return value, d_alpha, d_mach, clamped


@dataclass(frozen=True)
class TableSection:
    """C81 tables by radial region: panel p reads tables[region[p]]."""

    tables: tuple[AirfoilTable, ...]
    region: np.ndarray

    def __call__(self, alpha: np.ndarray, mach: np.ndarray) -> Coefficients:
        alpha_deg = np.degrees(np.angle(np.exp(1j * alpha)))          # wrapped to (-180, 180]
        alpha_deg, mach = np.broadcast_arrays(alpha_deg, mach)
        out = {k: np.zeros(alpha_deg.shape) for k in ("cl", "cd", "cm", "cl_alpha", "cd_alpha", "cm_alpha",
                                                        "cl_mach", "cd_mach", "cm_mach", "clamped")}
        per_rad = 180.0 / math.pi
        for r, airfoil in enumerate(self.tables):
            panels = self.region == r
            if not panels.any():
                continue
            a, m = alpha_deg[..., panels], mach[..., panels]
            for name, table in (("cl", airfoil.lift), ("cd", airfoil.drag), ("cm", airfoil.moment)):
                value, d_alpha, d_mach, clamped = interpolate(table, a, m)
                out[name][..., panels] = value
                out[f"{name}_alpha"][..., panels] = d_alpha * per_rad
                out[f"{name}_mach"][..., panels] = d_mach
                out["clamped"][..., panels] = np.maximum(out["clamped"][..., panels], clamped)
        return Coefficients(**out)


def section_model(case, panel_centres_in: np.ndarray):
    """The case's section model for panels at these radial stations."""
    a = case.model.aero
    if a.section_model == "linear":
        return LinearSection(a.lift_slope_per_rad, a.drag_coefficient, a.moment_coefficient)
    R = case.model.rotor.radius_in
    regions = sorted(a.airfoils, key=lambda region: region.r_over_R_start)
    ends = np.array([reg.r_over_R_end for reg in regions]) * R
    index = np.minimum(np.searchsorted(ends, panel_centres_in, side="left"), len(regions) - 1)
    return TableSection(tables=tuple(read_c81(reg.table) for reg in regions), region=index)
