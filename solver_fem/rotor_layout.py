"""Where the rotor's nodes sit and what each one is: blade directions, the elastic mesh, named node maps.

The analysis never refers to a node or DOF by position: every node it needs (shaft, swashplate, hub and, per
blade, the rigid blade body or the elastic yoke, cuff and blade chains with their bearing and joint nodes) is
looked up here by its role.

Blade k sits at azimuth psi_k = 2 pi k / N in the direction of rotation, measured from +Z (cases.results):
unconed span e_r0 = (0, -s sin psi_k, cos psi_k), lead (direction of motion) e_t = s e_X x e_r0, s the
rotation sign. Precone beta_p (docs/design.md elastic stage, A-PRECONE: positive upstream) turns the span about
the lead axis toward -X: e_r = cos(beta_p) e_r0 - sin(beta_p) e_X, and the blade's own axial direction with
it, e_x = s e_r x e_t = cos(beta_p) e_X + sin(beta_p) e_r0; e_t stays in the plane of rotation. A blade's
section axes at zero pitch are (e_r, e_t, e_r x e_t = s e_x); nose-up pitch turns them about the (coned)
pitch axis -s e_r (the leading edge goes upstream, toward -e_x).

Undersling (A-UNDERSLING): the blades' reference lines meet at the hub center, `rotor.undersling_in` along
the shaft from the gimbal pivot (the hub-frame origin), negative downstream: hub center = -undersling e_X.
Every blade point sits at hub center + r e_r; the pivot stays at the origin.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from cases.schema import FemNumerics, Rotor

E_X = np.array([1.0, 0.0, 0.0])


def blade_directions(rotation: int, blade_count: int, precone_rad: float = 0.0):
    """(spans (N, 3), leads (N, 3)) in hub axes at zero deflection, the spans coned by precone_rad."""
    psi = 2.0 * np.pi * np.arange(blade_count) / blade_count
    unconed = np.stack([np.zeros_like(psi), -rotation * np.sin(psi), np.cos(psi)], axis=1)
    leads = rotation * np.cross(E_X, unconed)
    spans = np.cos(precone_rad) * unconed - np.sin(precone_rad) * E_X
    return spans, leads


def blade_axial(span, lead, rotation: int):
    """The blade's own axial direction e_x = s e_r x e_t (e_X without precone, coned with the span), (..., 3)."""
    return rotation * np.cross(span, lead)


def hub_center(rotor: Rotor) -> np.ndarray:
    """Where the blades' reference lines meet, in hub axes from the gimbal pivot: undersling along the shaft."""
    return -rotor.undersling_in * E_X


def section_axes(span, lead, rotation: int, pitch_rad=0.0):
    """Section triad (columns: span, chord toward the leading edge, span x chord) turned nose up by pitch_rad.

    pitch_rad may be an array (one triad per value, (..., 3, 3))."""
    t = np.asarray(pitch_rad, dtype=float)[..., None]
    chord = np.cos(t) * lead - np.sin(t) * blade_axial(span, lead, rotation)
    normal = np.cross(span, chord)
    return np.stack([np.broadcast_to(span, chord.shape), chord, normal], axis=-1)


def element_stations(start_in: float, end_in: float, elements: int) -> np.ndarray:
    """Element end stations of a uniform mesh, (elements + 1,)."""
    return np.linspace(start_in, end_in, elements + 1)


def yoke_stations(inner_bearing_in: float, outer_bearing_in: float, elements: int) -> np.ndarray:
    """Yoke element ends from the hub center to the outer bearing, with one at the inner bearing.

    The elements are split between the two stretches in proportion to their lengths (at least one each),
    uniform within each: 4 elements give one of 2.5 in and three of 1.667 in (the split closest to a uniform
    mesh that has the node), 3 give three of 2.5 in."""
    if elements < 2:
        raise ValueError("the yoke needs at least two elements (a node at the inner bearing)")
    inner = min(max(1, round(elements * inner_bearing_in / outer_bearing_in)), elements - 1)
    return np.concatenate([element_stations(0.0, inner_bearing_in, inner)[:-1],
                           element_stations(inner_bearing_in, outer_bearing_in, elements - inner)])


def node_stations(element_ends: np.ndarray) -> np.ndarray:
    """Stations of the 2 n + 1 nodes of three-node elements with the given ends (middle nodes at mid-length)."""
    middles = 0.5 * (element_ends[1:] + element_ends[:-1])
    out = np.empty(2 * element_ends.size - 1)
    out[0::2], out[1::2] = element_ends, middles
    return out


@dataclass(frozen=True)
class ElasticMesh:
    """Element end stations (in, from the hub center) of the yoke, cuff and blade (docs/design.md elastic stage)."""

    yoke_in: np.ndarray
    cuff_in: np.ndarray
    blade_in: np.ndarray

    @classmethod
    def from_case(cls, rotor: Rotor, numerics: FemNumerics) -> ElasticMesh:
        inner = rotor.dual_load_path.inner_bearing.station_in
        outer = rotor.dual_load_path.outer_bearing.station_in
        return cls(yoke_in=yoke_stations(inner, outer, numerics.elements_yoke),
                   cuff_in=element_stations(inner, outer, numerics.elements_cuff),
                   blade_in=element_stations(outer, rotor.radius_in, numerics.elements_blade))

    @property
    def element_count(self) -> int:
        return self.yoke_in.size + self.cuff_in.size + self.blade_in.size - 3


@dataclass(frozen=True)
class BladeNodes:
    """Node ids of one blade by role.

    Rigid blades: `body` is the cuff/blade body node (at the pitch bearing, single load path, or the outer
    bearing, dual); the chains are empty. Elastic blades: `yoke`, `cuff`, `blade` are the nodes of the
    three-node element chains, root to tip, without the nodes they share: the yoke's root is the hub node
    (not listed), the cuff runs from the inner to the outer bearing, the blade's root is the cuff tip (not
    listed again); `inner_yoke` is the yoke node at the inner bearing; `body` is None.
    """

    index: int
    body: int | None = None
    yoke: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    cuff: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    blade: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    inner_yoke: int | None = None

    @property
    def elastic(self) -> bool:
        return self.body is None

    @property
    def horn(self) -> int:
        """The node the rigid pitch horn hangs on (and where pitch is measured): the cuff at 2.5 in."""
        return self.body if not self.elastic else int(self.cuff[0])

    @property
    def feathering(self) -> np.ndarray:
        """Nodes that turn with the collective: the blade body, or the cuff and blade chains."""
        return np.array([self.body]) if not self.elastic else np.concatenate([self.cuff, self.blade])

    @property
    def all(self) -> np.ndarray:
        """Every node of the blade (not the hub)."""
        return np.array([self.body]) if not self.elastic else np.concatenate([self.yoke, self.cuff, self.blade])

    @property
    def tip(self) -> int:
        return int(self.blade[-1])


@dataclass(frozen=True)
class RotorNodes:
    """The rotor's named nodes: shaft, swashplate and hub (the gimbal body) plus each blade's."""

    shaft: int
    swashplate: int
    hub: int
    blades: tuple[BladeNodes, ...]

    @property
    def rotor(self) -> np.ndarray:
        """Hub and every blade node (what the rotor structural damping acts on)."""
        return np.concatenate([[self.hub]] + [b.all for b in self.blades])

    @property
    def horns(self) -> np.ndarray:
        return np.array([b.horn for b in self.blades])

    @property
    def feathering(self) -> np.ndarray:
        return np.concatenate([b.feathering for b in self.blades])
