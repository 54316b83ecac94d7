"""Synthetic eigenvalue sets with known answers, built through the result schema the solvers use."""

from __future__ import annotations

import math
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from cases import resolve
from cases.results import coordinate_names, root_rows


@dataclass
class SyntheticMode:
    """A root defined by functions of airspeed: frequency (Hz), damping (fraction of critical) and shape."""

    frequency_hz: Callable[[float], float]
    damping_ratio: Callable[[float], float]
    shape: Callable[[float], dict[str, complex]]


def eigenvalue(frequency_hz: float, damping_ratio: float) -> complex:
    """The root with this frequency and damping: imag = 2 pi f, real = -zeta |lambda|."""
    imag = 2 * math.pi * frequency_hz
    magnitude = imag / math.sqrt(1 - damping_ratio ** 2)
    return complex(-damping_ratio * magnitude, imag)


def synthetic_eigen(subcase, modes: list[SyntheticMode], speeds_kt, solver: str = "modal") -> pd.DataFrame:
    """An eigen table in the schema of cases.results: rows sorted by frequency at each speed, as a solver writes
    them."""
    names = coordinate_names(subcase)
    rows = []
    for v in speeds_kt:
        lam = [eigenvalue(m.frequency_hz(v), m.damping_ratio(v)) for m in modes]
        shapes = np.array([[m.shape(v).get(n, 0.0) for m in modes] for n in names], dtype=complex)
        for row in root_rows(lam, shapes, names):
            rows.append({"subcase_id": subcase.id, "case_id": subcase.case_id,
                         "sweep_parameter": subcase.sweep_parameter, "sweep_value": subcase.sweep_value,
                         "solver": solver, "speed_kt": float(v), **row})
    return pd.DataFrame(rows)


@pytest.fixture(scope="session")
def pylon_subcase():
    """A rigid-pylon sub-case: its coordinates are pylon_pitch, gimbal, and blade multiblade coordinates."""
    return resolve("fig03_single_load_path[delta3_deg=-15]")[0]


@pytest.fixture(scope="session")
def wing_subcase():
    """A Table 3 airframe sub-case (wing_beam, wing_chord, wing_torsion, pylon_yaw coordinates)."""
    return resolve("fig06_rigid_rotor_wing[rotor_mass_accounting=remove_lumped_mass]")[0]


@pytest.fixture(scope="session")
def make_eigen():
    return synthetic_eigen


@pytest.fixture(scope="session")
def mode_factory():
    return SyntheticMode


FAKES = Path(__file__).resolve().parent / "fakes"


@pytest.fixture(scope="session")
def fake_modules():
    """Solver modules with known answers (tests/compare/fakes), importable here and in spawned workers."""
    if str(FAKES) not in sys.path:
        sys.path.insert(0, str(FAKES))  # spawned workers and Dask nannies inherit the parent's sys.path
    return {"modal": "fake_modal", "fem": "fake_fem"}
