"""Helpers for the solver_fem rotor tests: case variants and the helper modules loaded by path (the test tree is
not a package; conftest.py puts this directory on sys.path, as tests/solver_modal does for modal_testing)."""

from __future__ import annotations

import dataclasses
import importlib.util
import sys
from pathlib import Path

from cases import resolve

HERE = Path(__file__).resolve().parent
ORACLES = HERE.parents[1] / "oracles"


def variant(name, *, fem=None, rotor=None, operating=None, speeds=None):
    """The one sub-case `name` with some rotor, operating or numerics.fem fields replaced (speeds: airspeeds)."""
    (s,) = resolve(name)
    model = s.model
    if rotor:
        model = dataclasses.replace(model, rotor=dataclasses.replace(model.rotor, **rotor))
    if operating:
        model = dataclasses.replace(model, operating=dataclasses.replace(model.operating, **operating))
    if speeds is not None:
        model = dataclasses.replace(model, operating=dataclasses.replace(model.operating, speeds_kt=tuple(speeds)))
    numerics = s.numerics
    if fem:
        numerics = dataclasses.replace(numerics, fem=dataclasses.replace(numerics.fem, **fem))
    return dataclasses.replace(s, model=model, numerics=numerics)


def _load(name: str, path: Path):
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(name, path)
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module          # dataclasses look their module up while the file executes
        spec.loader.exec_module(module)
    return sys.modules[name]


def sibling(name: str):
    """A helper module of this directory (aero_cases, minimal_coordinate_rotor, ...), loaded once by path."""
    return _load(f"solver_fem_rotor_{name}", HERE / f"{name}.py")


def blade_oracle():
    """tests/oracles/rotating_blade_oracle.py, the independent Rayleigh-Ritz rotating blade."""
    return _load("rotating_blade_oracle", ORACLES / "rotating_blade_oracle.py")


def assert_stations_alike(stability, relative: float) -> None:
    """Every azimuth station's fixed-frame M, C, K equal station 0's within ``relative`` of its largest entry (axial
    flow: the multiblade coefficients are constant in azimuth; a periodic term a wrong transformation left would be
    O(1) of the entry)."""
    for which in range(3):
        reference = stability.station_matrices[0][which]
        scale = abs(reference).max()
        for station in stability.station_matrices[1:]:
            assert abs(station[which] - reference).max() <= relative * scale, which
