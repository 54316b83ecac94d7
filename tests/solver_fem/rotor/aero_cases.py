"""Test-side helpers for solver_fem's aerodynamics tests: C81 files written from arrays (read back with the
shared cases.c81 parser), and paper sub-cases with their section model, airfoil regions or speeds replaced."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np

from cases import resolve
from cases.schema import AirfoilRegion


def write_c81(path: Path, alpha_deg, mach, lift, drag, moment, name="TEST TABLE") -> Path:
    """A whitespace-layout C81 file with the same axes for all three coefficients (values (n_alpha, n_mach))."""
    alpha_deg, mach = np.asarray(alpha_deg, float), np.asarray(mach, float)
    lines = [f"{name} " + " ".join(f"{n}" for n in (mach.size, alpha_deg.size) * 3)]
    for values in (lift, drag, moment):
        values = np.broadcast_to(np.asarray(values, float), (alpha_deg.size, mach.size))
        lines.append(" ".join(f"{m:.17g}" for m in mach))
        for a, row in zip(alpha_deg, values):
            lines.append(f"{a:.17g} " + " ".join(f"{v:.17g}" for v in row))
    path.write_text("\n".join(lines) + "\n")
    return path


def linear_table(path: Path, lift_slope_per_rad=5.7, drag=0.0095, alpha_deg=None) -> Path:
    """A table encoding the linear section model: cl = slope alpha, cd and cm constant, flat in Mach (0-0.9)."""
    alpha_deg = np.linspace(-180.0, 180.0, 73) if alpha_deg is None else np.asarray(alpha_deg, float)
    cl = lift_slope_per_rad * np.radians(alpha_deg)[:, None] * np.ones((1, 2))
    return write_c81(path, alpha_deg, [0.0, 0.9], cl, drag, 0.0)


def with_tables(subcase, regions):
    """The sub-case with section_model c81 and these (table path, r/R start, r/R end) regions."""
    aero = dataclasses.replace(subcase.model.aero, section_model="c81", airfoils=tuple(
        AirfoilRegion(table=str(t), r_over_R_start=s, r_over_R_end=e) for t, s, e in regions))
    return dataclasses.replace(subcase, model=dataclasses.replace(subcase.model, aero=aero))


def at_speeds(subcase_or_id, speeds):
    subcase = resolve(subcase_or_id)[0] if isinstance(subcase_or_id, str) else subcase_or_id
    operating = dataclasses.replace(subcase.model.operating, speeds_kt=tuple(float(v) for v in speeds))
    return dataclasses.replace(subcase, model=dataclasses.replace(subcase.model, operating=operating))


def panel_edges_r_over_R(subcase) -> np.ndarray:
    a = subcase.model.aero
    return np.linspace(a.root_cutout_r_over_R, 1.0, a.panel_count + 1)


def relative(a, b) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


DEG = math.pi / 180.0
