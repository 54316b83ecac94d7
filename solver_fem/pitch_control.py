"""Pitch control: a rigid massless horn on each blade's horn node and a pitch-link spring to the swashplate.

Horn and swashplate ends sit on the circle through the paper's horn point at the nominal delta3
(pitch_link.py); the link is an fe.AxialSprings from the horn point (an offset of the horn node: the rigid
blade body, or the elastic cuff at 2.5 in) to the swashplate end (an offset of the swashplate node). The
collective moves every swashplate end along the shaft, keeping the link length (`PitchControl.set_collective`);
delta3, its change with collective and the link's cancellation of the gimbal's turn of each blade about its
span come out of the geometry. Undersling and precone (docs/design.md elastic stage): the horn point lies on the
coned span from the hub center (0.7 in along it, 2.6 in chordwise, delta3 as above), and the swashplate end
directly aft of it along the shaft at zero collective, both moved with the hub center.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import solver_fem.fe as fe
from cases.schema import PitchLink
from solver_fem.pitch_link import PitchLinkGeometry
from solver_fem.rotor_layout import E_X, RotorNodes


@dataclass
class PitchControl:
    """The pitch links and their geometry; the commanded collective is the swashplate position."""

    geometry: PitchLinkGeometry
    links: fe.AxialSprings
    horn_axial_in: np.ndarray            # (N,) each zero-collective horn point's X from the swashplate node

    def set_collective(self, collective_rad: float) -> None:
        """Move every swashplate end along the shaft to the commanded collective (link length kept)."""
        self.links.offset_b[:, 0] = self.horn_axial_in + float(self.geometry.swashplate_axial_in(collective_rad))


def add_pitch_links(model: fe.Model, nodes: RotorNodes, link_case: PitchLink, spans, leads, hub_center,
                    precone_rad: float = 0.0) -> PitchControl:
    geometry = PitchLinkGeometry.from_case(link_case, precone_rad)
    horns = nodes.horns
    horn_points = hub_center + geometry.spanwise_in * spans - geometry.chordwise_in * leads
    # offsets are given in each node's reference triad (the swashplate node's is the hub frame's)
    triads = model.reference_rotations[horns]
    offset_a = np.einsum("kji,kj->ki", triads, horn_points - model.reference_positions[horns])
    relative = horn_points - model.reference_positions[nodes.swashplate]
    offset_b = relative + geometry.length_in * E_X
    links = model.add(fe.AxialSprings(model, [[h, nodes.swashplate] for h in horns], geometry.stiffness_lb_per_in,
                                      offset_a=offset_a, offset_b=offset_b,
                                      free_length=np.full(len(horns), geometry.length_in)))
    return PitchControl(geometry, links, relative[:, 0].copy())
