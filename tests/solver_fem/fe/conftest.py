"""Shared builders for the solver_fem.fe tests: uniform cantilevers and mode classification."""

import numpy as np
import pytest

from solver_fem.fe.beam import BeamElements, BeamSection, beam_nodes, element_connectivity
from solver_fem.fe.model import Model


def build_cantilever(n_elements, length=1.0, frame_speed_rad_per_s=None, **section):
    """(model, node ids) of a uniform beam along x, clamped at x = 0.

    section: BeamSection keywords; unset stiffnesses and inertias get unit
    (or zero) values. With frame_speed_rad_per_s the beam is in a frame
    spinning about z through the root (rotor blade with no hub offset).
    """
    model = Model()
    frame = 0
    if frame_speed_rad_per_s is not None:
        frame = model.add_frame([0.0, 0.0, frame_speed_rad_per_s])
    properties = dict(axial_stiffness=1e7, torsion_stiffness=1.0, flap_bending_stiffness=1.0,
                      chord_bending_stiffness=1.0, mass_per_length=1.0)
    properties.update(section)
    nodes = beam_nodes(model, [0.0, 0.0, 0.0], [length, 0.0, 0.0], n_elements, frame=frame)
    model.add(BeamElements(model, element_connectivity(nodes), BeamSection(**properties)))
    model.fix(nodes[0])
    return model, nodes


_FAMILY_OF_COMPONENT = np.array(["axial", "lag", "flap", "torsion", "flap", "lag"])


def mode_families(modes):
    """'axial', 'lag', 'flap' or 'torsion' for each mode shape (columns) of a beam along x.

    Flap motion is z translation with rotation about y, lag is y translation
    with rotation about z; the family is that of the component with the
    largest summed amplitude (translations and rotations are both O(1) per
    unit modal amplitude for the unit-length beams of these tests).
    """
    node_part = np.abs(modes[: 6 * (modes.shape[0] // 6)]).reshape(-1, 6, modes.shape[1])
    return _FAMILY_OF_COMPONENT[np.argmax(node_part.sum(axis=0), axis=0)]


@pytest.fixture
def cantilever():
    """The build_cantilever builder."""
    return build_cantilever


@pytest.fixture
def families():
    """The mode_families classifier."""
    return mode_families
