"""A normal-modes result as plain arrays, and its hub motion turned into airframe modes (paper Table 3 layout).

The renormalization: a mode read with generalized mass ``m`` (file units,
mass x length^2; the file's normalization may be MAX, POINT or MASS) has, in
inch-lb-s, generalized mass ``M = m * c_mass * c_len**2``. Dividing the vector
by ``sqrt(M)`` gives unit generalized mass (1 lb-in-s^2): the hub translations
become ``t * c_len / sqrt(M)`` inches and the rotations ``r / sqrt(M)`` radians
per unit modal coordinate. The frequency does not change.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import CaseError
from ..schema import AirframeMode
from .units import Units

AXIS_NAMES = ("x", "y", "z")


@dataclass(frozen=True)
class NormalModes:
    """Real normal modes as a NASTRAN result gives them, in the model's own units."""

    path: Path
    mode: np.ndarray               # (n,) mode numbers as in the file
    frequency_hz: np.ndarray       # (n,)
    generalized_mass: np.ndarray   # (n,) mass x length^2 in the file's units and normalization
    grid: np.ndarray               # (g,) grid ids, in the order of the vectors
    vectors: np.ndarray            # (n, g, 6) T1 T2 T3 R1 R2 R3 of each grid, in its output coordinate system

    def hub(self, grid: int) -> np.ndarray:
        """The six components of every mode at one grid, (n, 6)."""
        where = np.flatnonzero(self.grid == grid)
        if where.size == 0:
            shown = ", ".join(str(g) for g in self.grid[:12]) + (", ..." if self.grid.size > 12 else "")
            raise CaseError(self.path, "grid", f"grid {grid} has no eigenvector in this result "
                            f"(the eigenvectors cover grids {shown})")
        return self.vectors[:, where[0], :]


def parse_axes(text: str) -> np.ndarray:
    """'X,Y,Z' of the rotor frame as signed axes of the hub grid's system, e.g. '-y,x,z'; rows of the rotation."""
    parts = [p.strip().lower() for p in text.split(",")]
    rows = []
    for part in parts:
        sign, name = (-1.0, part[1:]) if part.startswith("-") else (1.0, part.removeprefix("+"))
        if name not in AXIS_NAMES:
            rows = None
            break
        row = np.zeros(3)
        row[AXIS_NAMES.index(name)] = sign
        rows.append(row)
    if rows is None or len(rows) != 3:
        raise CaseError(None, "axes", f"expected three signed axes of the model for rotor X (aft), Y (outboard) "
                        f"and Z (up), e.g. '-y,x,z'; found {text!r}")
    return check_axes(np.array(rows))


def check_axes(axes: Sequence[Sequence[float]]) -> np.ndarray:
    """The rotation from the hub grid's system to the rotor frame: rows are rotor X, Y, Z; orthonormal, right-handed."""
    matrix = np.asarray(axes, dtype=float)
    if matrix.shape != (3, 3) or not np.allclose(matrix @ matrix.T, np.eye(3), atol=1e-6):
        raise CaseError(None, "axes", f"the rotor axes must be three orthonormal vectors, found {matrix.tolist()}")
    if np.linalg.det(matrix) < 0:
        raise CaseError(None, "axes", "the rotor axes (X aft, Y outboard, Z up) must be right-handed; "
                        f"{matrix.tolist()} is a reflection")
    return matrix


def describe_axes(matrix: np.ndarray) -> str:
    """'X = -y, Y = +x, Z = +z' for signed model axes, else the rows of the matrix."""
    parts = []
    for rotor, row in zip("XYZ", matrix):
        big = int(np.argmax(np.abs(row)))
        if not np.isclose(abs(row[big]), 1.0):
            return f"rows X, Y, Z = {matrix.tolist()}"
        parts.append(f"{rotor} = {'+' if row[big] > 0 else '-'}{AXIS_NAMES[big]}")
    return ", ".join(parts)


def select(result: NormalModes, keep: Sequence[int] | None) -> np.ndarray:
    """Indices of the kept mode numbers (every mode when ``keep`` is None), in the order given."""
    if keep is None:
        return np.arange(result.mode.size)
    numbers = list(result.mode)
    missing = [k for k in keep if k not in numbers]
    if missing or len(set(keep)) != len(keep) or not keep:
        raise CaseError(result.path, "modes", f"expected distinct mode numbers of this result "
                        f"({numbers[0]}-{numbers[-1]}), found {list(keep)}")
    return np.array([numbers.index(k) for k in keep])


def hub_modes(result: NormalModes, grid: int, units: Units, axes: Sequence[Sequence[float]] | None = None,
              keep: Sequence[int] | None = None, names: Sequence[str] | None = None) -> tuple[AirframeMode, ...]:
    """The kept modes' hub motion in the rotor frame (``axes``: rows rotor X, Y, Z in the hub grid's system,
    identity when None), inch-lb-s, unit generalized mass; names given, or ``mode_<number>``."""
    rotation = check_axes(np.eye(3) if axes is None else axes)
    index = select(result, keep)
    names = [f"mode_{n}" for n in result.mode[index]] if names is None else list(names)
    if len(names) != index.size or len(set(names)) != len(names) or not all(n.isidentifier() for n in names):
        raise CaseError(None, "names", f"expected {index.size} distinct identifiers (one per kept mode; they name "
                        f"coordinates), found {names}")
    hub = result.hub(grid)
    modes = []
    for name, i in zip(names, index):
        frequency, mass = float(result.frequency_hz[i]), float(result.generalized_mass[i])
        if not frequency > 0.0:
            raise CaseError(result.path, "modes", f"mode {result.mode[i]} has frequency {frequency} Hz (a rigid-body "
                            "mode); keep only elastic modes")
        if not mass > 0.0:
            raise CaseError(result.path, "modes", f"mode {result.mode[i]} has generalized mass {mass}; expected > 0")
        scale = math.sqrt(mass * units.lb_s2_per_in_per_mass * units.in_per_length**2)
        translation = rotation @ hub[i, :3] * units.in_per_length / scale
        rotation_rad = rotation @ hub[i, 3:] / scale
        modes.append(AirframeMode(name=name, frequency_hz=frequency, x_in=float(translation[0]),
                                  y_in=float(translation[1]), z_in=float(translation[2]),
                                  theta_x_rad=float(rotation_rad[0]), theta_y_rad=float(rotation_rad[1]),
                                  theta_z_rad=float(rotation_rad[2])))
    return tuple(modes)
