"""Kinetic and strain energy of a model state (for conservation checks and diagnostics).

Kinetic energy uses inertial velocities (so in a rotating frame it contains
the frame's spin); strain energy sums every elastic element's 1/2 s^T C s.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from solver_fem.fe.kinematics import FrameBlock

if TYPE_CHECKING:
    from solver_fem.fe.model import Model, State


def _sum(model, state, method):
    total = 0.0
    for group in model.groups:
        if hasattr(group, method):
            block = FrameBlock.gather(model, state, group)
            elements = np.arange(group.node_ids.shape[0])
            total += float(np.sum(getattr(group, method)(block.to_inertial(elements), elements)))
    return total


def kinetic_energy(model: Model, state: State) -> float:
    """Sum of the kinetic energies of all groups that carry inertia."""
    return _sum(model, state, "kinetic_energy")


def strain_energy(model: Model, state: State) -> float:
    """Sum of the strain energies of all elastic groups."""
    return _sum(model, state, "strain_energy")
