"""The elastic blades: yoke, cuff and blade as chains of fe beam elements with the Table 4 sections.

docs/design.md "Conventions of the elastic stage". The beam reference line is the pitch axis, straight and radial
through the hub center; section center of mass, tension center, elastic axis and aerodynamic center lie on it.
- Yoke, hub center to the outer bearing (7.5 in), with a node at the inner bearing (2.5 in): flap and chord EI
  linear in span between the Table 4 end values (sampled at each element's stiffness points), torsion uniform;
  it does not feather: its section axes are fixed to the hub at zero pitch (the only anisotropic member).
- Cuff, inner to outer bearing, and blade, outer bearing to the tip: uniform. The cuff is untwisted; the blade
  carries the built-in twist in its section triads (15 deg at 0.75 R, -40 deg per radius), so its section
  orientation differs from the cuff's by 38.75 deg at their rigid joint, a node they share (the blade's
  first element has its own section triad there).
- The yokes are clamped to the gimbal-fixed hub at the hub center: their first node is the hub node. Precone
  cones every chain's reference line and section axes about the hub center (the yoke's principal axes fixed
  to the hub, coned); undersling moves the hub center along the shaft from the gimbal pivot (rotor_layout).
- EA from the case (assumption A-EA); shear stiffness GA = SHEAR_TO_AXIAL_STIFFNESS EA.
- Mass 0.06 lb/in, 0.03 lb/in on each of yoke and cuff between the bearings; Table 4 section inertias (flap
  about the chord line, chord about the thickness axis), halved there likewise; they turn with the sections
  (pitch, twist and elastic motion), being the beam's own section inertia.
"""

from __future__ import annotations

import dataclasses
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np

import solver_fem.fe as fe
from cases.constants import GRAVITY_IN_PER_S2
from cases.schema import Distribution, FemNumerics, Rotor, SegmentStructure
from solver_fem.fe.beam import stiffness_point_fractions
from solver_fem.rotor_layout import BladeNodes, ElasticMesh, node_stations, section_axes

SHEAR_TO_AXIAL_STIFFNESS = 10.0
"""GA / EA. docs/design.md: shear stiffness large enough to change no frequency by more than 0.01 %. The shear
compliance scales as 1/GA; measured on the Table 4 blade at 742 RPM, GA = 10 EA -> 100 EA raises the
frequencies below 1 kHz by at most 3.3e-5 (lag 2), so GA = 10 EA sits within ~4e-5 of the shear-rigid limit
(GA = EA, the fe default, is 3.7e-4 from it and fails). Stiffer still only loses precision: it widens the
spread of the model's roots (tests/solver_fem/rotor/test_elastic_blades.py checks the 10x step)."""


START_SHEAR_TO_AXIAL_STIFFNESS = 1.0
"""GA / EA while a cold static iteration starts (ElasticBlades.softened_shear). Newton's increments are linear
in the node translations and exponential in the rotations, so a large step (the 5-deg preconed blade flattens
by 3.4 in at the tip, its cuff flapping 4.3 deg and pitching 1.7 deg) leaves a second-order mismatch between
the sections' orientation and the reference line's tangent: chordwise shear strain ~ (flap x pitch) / 2 ~
1e-5, loads of 1e4 lb at GA = 1e9 lb, against the 1e3 lb that move the blade; Newton then diverges (measured:
2.5 and 5 deg precone at 742 RPM, GA = 10 EA and 4 EA) and converges in a few iterations at GA = 1 or 2 EA.
The iteration then continues from that state with the model's own GA (one to three more iterations): the
equilibrium is the model's, only the path to it changes."""


def _at(distribution: Distribution, stations_in):
    return np.interp(stations_in, distribution.station_in, distribution.value)


@dataclass(frozen=True)
class ElasticBlades:
    """The beam elements of all blades (one fe group) and where each blade's elements sit in it."""

    beams: fe.BeamElements
    mesh: ElasticMesh
    first_element: np.ndarray           # (N,) index of each blade's first (yoke root) element

    @property
    def elements_per_blade(self) -> int:
        return self.mesh.element_count

    def blade_point(self, k: int, station_in) -> tuple[np.ndarray, np.ndarray]:
        """(element index in the group, xi in [-1, 1]) of stations on blade k's blade segment (outer bearing
        to tip), by undeformed span."""
        ends = self.mesh.blade_in
        station = np.atleast_1d(np.asarray(station_in, dtype=float))
        j = np.clip(np.searchsorted(ends, station, side="right") - 1, 0, ends.size - 2)
        xi = 2.0 * (station - ends[j]) / (ends[j + 1] - ends[j]) - 1.0
        first_blade_element = self.first_element[k] + self.mesh.yoke_in.size + self.mesh.cuff_in.size - 2
        return first_blade_element + j, xi

    @contextmanager
    def softened_shear(self, shear_to_axial: float = START_SHEAR_TO_AXIAL_STIFFNESS):
        """The beams with GA = shear_to_axial EA inside the block, their own shear stiffness after it."""
        section = self.beams.section
        axial = section.axial_stiffness
        self.beams.set_stiffness(dataclasses.replace(section, chord_shear_stiffness=shear_to_axial * axial,
                                                     flap_shear_stiffness=shear_to_axial * axial))
        try:
            yield self
        finally:
            self.beams.set_stiffness(section)


def _segment_sections(structure: SegmentStructure, element_ends, mass_per_in, flap_inertia, chord_inertia):
    """Per-element section arrays of one segment: stiffnesses at the stiffness points, the rest per element."""
    stations = element_ends[:-1, None] + stiffness_point_fractions()[None, :] * np.diff(element_ends)[:, None]
    axial = _at(structure.axial_stiffness_lb, stations)
    n = element_ends.size - 1
    return dict(axial_stiffness=axial, torsion_stiffness=_at(structure.torsion_stiffness_lb_in2, stations),
                flap_bending_stiffness=_at(structure.flap_stiffness_lb_in2, stations),
                chord_bending_stiffness=_at(structure.chord_stiffness_lb_in2, stations),
                chord_shear_stiffness=SHEAR_TO_AXIAL_STIFFNESS * axial,
                flap_shear_stiffness=SHEAR_TO_AXIAL_STIFFNESS * axial,
                mass_per_length=np.broadcast_to(mass_per_in, (n,)),
                flap_inertia_per_length=np.broadcast_to(flap_inertia, (n,)),
                chord_inertia_per_length=np.broadcast_to(chord_inertia, (n,)))


def add_elastic_blades(model: fe.Model, frame: int, hub: int, rotor: Rotor, numerics: FemNumerics, spans, leads,
                       twist_rad, section_inertia: bool = True) -> tuple[tuple[BladeNodes, ...], ElasticBlades]:
    """Nodes and beam elements of every blade's yoke, cuff and blade, in the hub frame. The yokes' root node
    is the hub node (clamped: the gimbal-fixed hub carries them) and each blade's root node is its cuff's tip
    (joined rigidly), each element with its own section triads there. The hub node is the hub center; every
    blade point lies at it + r span (spans coned by the precone)."""
    mesh = ElasticMesh.from_case(rotor, numerics)
    s = rotor.rotation
    mass = rotor.weight_per_length_lb_per_in / GRAVITY_IN_PER_S2
    i_f = rotor.section_flap_inertia_lb_s2 if section_inertia else 0.0
    i_c = rotor.section_chord_inertia_lb_s2 if section_inertia else 0.0
    inner = rotor.dual_load_path.inner_bearing.station_in
    elastic = rotor.elastic
    # the yoke carries the full mass inboard of the inner bearing and half of it beside the cuff
    yoke_inboard = mesh.yoke_in[1:] <= inner + 1e-12
    yoke = _segment_sections(elastic.yoke, mesh.yoke_in, np.where(yoke_inboard, mass, mass / 2),
                             np.where(yoke_inboard, i_f, i_f / 2), np.where(yoke_inboard, i_c, i_c / 2))
    cuff = _segment_sections(elastic.cuff, mesh.cuff_in, mass / 2, i_f / 2, i_c / 2)
    blade = _segment_sections(elastic.blade, mesh.blade_in, mass, i_f, i_c)
    one_blade = {name: np.concatenate([yoke[name], cuff[name], blade[name]]) for name in yoke}
    center = model.reference_positions[hub]

    nodes, connectivity, triads, first = [], [], [], []
    for k in range(rotor.blade_count):
        yoke_r, cuff_r, blade_r = (node_stations(e) for e in (mesh.yoke_in, mesh.cuff_in, mesh.blade_in))
        untwisted = section_axes(spans[k], leads[k], s, 0.0)
        yoke_nodes = model.add_nodes(center + yoke_r[1:, None] * spans[k],
                                     np.broadcast_to(untwisted, (yoke_r.size - 1, 3, 3)), frame=frame)
        cuff_nodes = model.add_nodes(center + cuff_r[:, None] * spans[k],
                                     np.broadcast_to(untwisted, (cuff_r.size, 3, 3)), frame=frame)
        blade_triads = section_axes(spans[k], leads[k], s, twist_rad(blade_r))
        blade_nodes = model.add_nodes(center + blade_r[1:, None] * spans[k], blade_triads[1:], frame=frame)
        # the yoke root is the hub node, the blade root the cuff tip: their elements carry their own section
        # triads (the yoke's fixed to the hub; the blade's turned by the built-in twist from the cuff's)
        chains = ((np.concatenate([[hub], yoke_nodes]), np.broadcast_to(untwisted, (yoke_r.size, 3, 3))),
                  (cuff_nodes, np.broadcast_to(untwisted, (cuff_r.size, 3, 3))),
                  (np.concatenate([[cuff_nodes[-1]], blade_nodes]), blade_triads))
        first.append(sum(c.shape[0] for c in connectivity))
        for chain, chain_triads in chains:
            connectivity.append(fe.element_connectivity(chain))
            triads.append(np.stack([chain_triads[0:-1:2], chain_triads[1::2], chain_triads[2::2]], axis=1))
        inner_index = 2 * int(np.flatnonzero(np.isclose(mesh.yoke_in, inner))[0]) - 1
        nodes.append(BladeNodes(index=k, yoke=yoke_nodes, cuff=cuff_nodes, blade=blade_nodes,
                                inner_yoke=int(yoke_nodes[inner_index])))
    section = fe.BeamSection(**{name: np.concatenate([value] * rotor.blade_count, axis=0)
                                for name, value in one_blade.items()})
    beams = model.add(fe.BeamElements(model, np.concatenate(connectivity), section,
                                      section_triads=np.concatenate(triads)))
    return tuple(nodes), ElasticBlades(beams=beams, mesh=mesh, first_element=np.array(first))
