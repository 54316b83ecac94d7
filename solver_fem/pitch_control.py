"""Pitch control: a rigid massless horn on each blade's horn node and a pitch-link spring to the swashplate.

Horn and swashplate ends sit on the circle through the paper's horn point at the nominal delta3
(pitch_link.py); the link is an fe.AxialSprings from the horn point (an offset of the horn node: the rigid
blade body, or the elastic cuff at 2.5 in) to the swashplate end (an offset of the swashplate node). The
collective moves every swashplate end along the shaft, keeping the link length (`PitchControl.set_collective`);
delta3, its change with collective and the link's cancellation of the gimbal's turn of each blade about its
span come out of the geometry. Undersling and precone (docs/design.md elastic stage): the horn point lies on the
coned span from the hub center (0.7 in along it, 2.6 in chordwise, delta3 as above), and the swashplate end
directly aft of it along the shaft at zero collective, both moved with the hub center.

With rotor.pitch_link.horn_orientation = zero_collective (assumption A-LINK) the collective is a built-in rotation
between horn and blade instead: the swashplate ends stay where they are at zero collective, and each horn point is
re-attached to its node turned back by the collective about the blade's pitch axis, so that with the blade at the
commanded pitch the horn is where it is at zero collective and the link geometry never changes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import solver_fem.fe as fe
from cases.schema import PitchLink
from solver_fem.fe.rotations import exp_map
from solver_fem.pitch_link import PitchLinkGeometry
from solver_fem.rotor_layout import E_X, RotorNodes


@dataclass
class HornMounts:
    """Where each horn point sits on its node: the zero-collective arm from the node (hub axes), the node's
    reference triad and its nose-up pitch axis (-s times the span)."""

    arms: np.ndarray                     # (N, 3)
    triads: np.ndarray                   # (N, 3, 3)
    nose_up_axes: np.ndarray             # (N, 3)

    def offsets(self, built_in_rotation_rad: float) -> np.ndarray:
        """Offsets in each node's reference triad of the arms turned by built_in_rotation_rad nose up."""
        arms = np.einsum("kij,kj->ki", exp_map(built_in_rotation_rad * self.nose_up_axes), self.arms)
        return np.einsum("kji,kj->ki", self.triads, arms)


@dataclass
class PitchControl:
    """The pitch links and their geometry; the commanded collective is the swashplate position, or (horn held at
    zero collective) a built-in rotation between each horn and its blade."""

    geometry: PitchLinkGeometry
    links: fe.AxialSprings
    horn_axial_in: np.ndarray            # (N,) each zero-collective horn point's X from the swashplate node
    horns_at_zero_collective: HornMounts | None = None

    def set_collective(self, collective_rad: float) -> None:
        """Move every swashplate end along the shaft to the commanded collective (link length kept), or keep it
        and turn every horn back on its blade by the collective."""
        if self.horns_at_zero_collective is None:
            self.links.offset_b[:, 0] = self.horn_axial_in + float(self.geometry.swashplate_axial_in(collective_rad))
            return
        self.links.offset_a[:] = self.horns_at_zero_collective.offsets(-float(collective_rad))


def add_pitch_links(model: fe.Model, nodes: RotorNodes, link_case: PitchLink, spans, leads, hub_center,
                    precone_rad: float = 0.0, rotation: int = 1) -> PitchControl:
    geometry = PitchLinkGeometry.from_case(link_case, precone_rad)
    horns = nodes.horns
    horn_points = hub_center + geometry.spanwise_in * spans - geometry.chordwise_in * leads
    # offsets are given in each node's reference triad (the swashplate node's is the hub frame's)
    mounts = HornMounts(horn_points - model.reference_positions[horns], model.reference_rotations[horns],
                        -rotation * np.asarray(spans, float))
    relative = horn_points - model.reference_positions[nodes.swashplate]
    offset_b = relative + geometry.length_in * E_X
    links = model.add(fe.AxialSprings(model, [[h, nodes.swashplate] for h in horns], geometry.stiffness_lb_per_in,
                                      offset_a=mounts.offsets(0.0), offset_b=offset_b,
                                      free_length=np.full(len(horns), geometry.length_in)))
    held = mounts if link_case.horn_orientation == "zero_collective" else None
    return PitchControl(geometry, links, relative[:, 0].copy(), held)
