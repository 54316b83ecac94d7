"""The airframe from a NASTRAN normal-modes result: a SOL 103 OP2 file turned into an airframe modal table.

Paper Table 3 is what a NASTRAN modes run of the wing/pylon prints at the rotor
hub. ``airframe_from_nastran`` reads such a run (the OP2 file, through
pyNastran: the optional ``nastran`` extra, imported only when a file is read)
and writes the table that ``airframe.modal.modes_file`` names, in the layout of
``cases/data/airframe/table3_nastran_wing_pylon.toml``:

- the frequency and six hub components (x_in .. theta_z_rad) of each kept mode,
  taken at the hub grid from the eigenvectors, turned into the rotor frame
  (+X aft, +Y outboard, +Z up) by ``axes``: its rows are the rotor X, Y and Z
  axes written in the hub grid's output coordinate system (the basic system
  unless the grid has a CD system or PARAM OUGCORD says otherwise);
- converted from the model's units (``length``, and ``mass`` or ``force``; see
  ``units.py``) to inch-lb-s;
- renormalized to unit generalized mass (1 lb-in-s^2) with the generalized masses
  of the file's own eigenvalue table, so the file's normalization (MAX, POINT or
  MASS) does not matter (``modes.py`` gives the formula);
- named ``mode_<number>`` unless names are given (they become coordinate names).

The table says nothing about the rotor mass the NASTRAN model lumps at the hub:
a case that uses it sets ``airframe.modal.lumped_rotor_weight_lb`` to that weight
(and ``rotor_mass_accounting``) itself.

Repeated frequencies (a round wing section, an axisymmetric pylon) give modes
whose vectors NASTRAN picks arbitrarily within their pair; the table keeps the
pair as the file has it, and any basis of it describes the same airframe.

Command line: ``whirlpair airframe-from-nastran RESULT.op2 --grid 11 --out wing.toml``.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..airframe_table import read_modes, write_modes
from ..errors import CaseError
from ..schema import AirframeMode
from .modes import NormalModes, check_axes, describe_axes, hub_modes, parse_axes
from .op2 import INSTALL_HINT, read_op2
from .units import Units, model_units

__all__ = ["INSTALL_HINT", "NormalModes", "Units", "airframe_from_nastran", "check_axes", "hub_modes",
           "model_units", "parse_axes", "read_op2"]


def airframe_from_nastran(result: str | Path, grid: int, out: str | Path, *, units: Units | None = None,
                          axes: Sequence[Sequence[float]] | None = None, keep: Sequence[int] | None = None,
                          names: Sequence[str] | None = None) -> tuple[AirframeMode, ...]:
    """Write the airframe modal table of one SOL 103 OP2 result; return the modes as the case loader reads them.

    ``units`` default to in-lbf-s (``model_units()``), ``axes`` to the identity (the model already in the rotor
    frame), ``keep`` (mode numbers of the file) to every mode.
    """
    out = Path(out)
    if not out.parent.is_dir():
        raise CaseError(out, None, "the output directory does not exist")
    units = model_units() if units is None else units
    axes = check_axes(np.eye(3) if axes is None else axes)
    normal = read_op2(result)
    modes = hub_modes(normal, grid, units, axes, keep, names)
    numbers = [int(n) for n in (normal.mode if keep is None else keep)]
    notes = [f"Airframe modes at hub grid {grid} of the NASTRAN SOL 103 result {normal.path.name} (modes {numbers}).",
             f"Model units: {units.describe()}. Written in inches and radians per unit modal coordinate,",
             "renormalized to unit generalized mass (lb-in-s^2) with the result's own generalized masses.",
             f"Rotor frame +X aft, +Y outboard, +Z up from the hub grid's axes: {describe_axes(axes)}.",
             "A case using this table sets airframe.modal.lumped_rotor_weight_lb to the rotor weight that",
             "the NASTRAN model lumps at the hub."]
    write_modes(out, modes, f"NASTRAN {normal.path.name}, grid {grid}, modes {numbers}", notes)
    return read_modes(out)
