"""Scale the named coordinates of an eigen table by the square root of their inertia, so MAC and
participation weigh kinetic energy.

The named coordinates (cases.results) come in three units: radians (pylon
pitch, gimbal tilt, blade feathering), inches (blade tip flap and lag) and
airframe modal coordinates (unit generalized mass, Table 3). Correlating them
raw would let whichever unit has the largest numbers dominate, and even in one
unit a radian of gimbal tilt carries some five hundred times the energy of a
radian of blade feathering. Each coordinate is therefore multiplied by the
square root of an estimate of its generalized inertia (lb-in-s^2, per unit of
the coordinate), so the squared scaled amplitude is the kinetic energy over
omega^2 / 2 and MAC is a mass-weighted correlation:

- airframe mode: its generalized mass, 1 (Table 3 is normalized to it);
- rigid pylon pitch: rotor mass at the hub plus the mast, m_rotor L^2 + m_mast L^2 / 3;
- gimbal tilt: N/2 blade flap inertias about the hub, I_b = m' R^3 / 3;
- blade flap or lag displacement (in), at the tip or at mid-span: the same
  rotor inertia per radian of tip displacement over R, (N/2) I_b / R^2;
- blade feathering or elastic twist (rad): N/2 blade feathering inertias, R
  times the section flap plus chord inertia per length, at least the
  chordwise mass spread m' c^2 / 12 (so a case with no section inertia still
  sees its feathering).

These are estimates for weighing, not the solvers' inertias (both solvers of a
sub-case get the same scales, so a MAC between them compares like with like);
a factor of two in any of them moves no label the tests know of.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from cases.constants import weight_to_mass
from cases.loader import SubCase
from cases.results import coordinates


def coordinate_inertias(subcase: SubCase) -> dict[str, float]:
    """Estimated generalized inertia of each named coordinate (lb-in-s^2 per unit coordinate squared)."""
    rotor = subcase.model.rotor
    radius_in = rotor.radius_in
    mass_per_in = weight_to_mass(rotor.weight_per_length_lb_per_in)
    half_rotor = rotor.blade_count / 2.0
    blade_flap_inertia = mass_per_in * radius_in ** 3 / 3.0
    feathering_per_in = max(rotor.section_flap_inertia_lb_s2 + rotor.section_chord_inertia_lb_s2,
                            mass_per_in * rotor.chord_in ** 2 / 12.0)
    airframe = subcase.model.airframe
    inertias: dict[str, float] = {}
    if airframe.model == "rigid_pylon":
        pylon = airframe.rigid_pylon
        mast_in = pylon.mast_length_in
        rotor_mass = rotor.blade_count * mass_per_in * radius_in
        mast_mass = weight_to_mass(pylon.mast_weight_per_length_lb_per_in) * mast_in
        inertias["pylon_pitch"] = rotor_mass * mast_in ** 2 + mast_mass * mast_in ** 2 / 3.0
    elif airframe.model == "modal":
        inertias.update({mode.name: 1.0 for mode in airframe.modal.modes})
    for coordinate in coordinates(subcase):
        if coordinate.kind == "gimbal":
            inertias[coordinate.name] = half_rotor * blade_flap_inertia
        elif coordinate.family in ("flap", "lag"):
            inertias[coordinate.name] = half_rotor * blade_flap_inertia / radius_in ** 2
        elif coordinate.family == "pitch":
            inertias[coordinate.name] = half_rotor * feathering_per_in * radius_in
    return inertias


def coordinate_scales(subcase: SubCase) -> dict[str, float]:
    """Factor for each named coordinate: the square root of its generalized inertia."""
    return {name: math.sqrt(inertia) for name, inertia in coordinate_inertias(subcase).items()}


def shape_columns(eigen: pd.DataFrame) -> list[str]:
    """The named coordinates present in an eigen table, in column order."""
    return [c[len("shape_"):-len("_re")] for c in eigen.columns if c.startswith("shape_") and c.endswith("_re")]


def scaled_shapes(eigen: pd.DataFrame, coordinates: list[str], scales: dict[str, float]) -> np.ndarray:
    """Complex (rows x coordinates) eigenvector matrix in common units; a missing coordinate counts as zero."""
    shapes = np.zeros((len(eigen), len(coordinates)), dtype=complex)
    for j, name in enumerate(coordinates):
        re, im = f"shape_{name}_re", f"shape_{name}_im"
        if re in eigen:
            column = eigen[re].to_numpy(float) + 1j * eigen[im].to_numpy(float)
            shapes[:, j] = np.nan_to_num(column) * scales.get(name, 1.0)
    return shapes


def mac(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Modal assurance criterion between the rows of ``a`` and the rows of ``b`` (complex, scale and phase free).

    MAC_ij = |a_i^H b_j|^2 / ((a_i^H a_i)(b_j^H b_j)); a zero vector correlates with nothing (0).
    """
    cross = np.abs(np.conj(a) @ b.T) ** 2
    norms = np.outer(np.sum(np.abs(a) ** 2, axis=1), np.sum(np.abs(b) ** 2, axis=1))
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(norms > 0, cross / np.where(norms > 0, norms, 1.0), 0.0)
