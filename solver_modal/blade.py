"""What the trim and the stability analysis need of a blade model, whatever its structure.

A blade model (rigid_blade.RigidBlade, elastic_blade.ModalBlade) writes its kinematics in the blade
frame (rotating with the shaft, not tilted with the gimbal: x span, y toward the leading edge, z
upstream) as complex-analytic functions of its coordinates q; trim.py and linearization.py take every
derivative they need from those functions (kinematics.py). Points are returned stacked in one array
(..., P + 3 A, 3): the P mass points, the A aerodynamic centres, then the A section chord vectors
(toward the leading edge) and the A section normals.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from .kinematics import rotate_by_vector, rotation_x


@dataclass(frozen=True)
class Mount:
    """Where the blade's own frame sits in the gimbal-fixed hub frame (docs/design.md "Conventions of the elastic
    stage"): coned by the precone about the hub centre (the span x turned toward z, upstream), then moved along
    the shaft by the undersling (negative: downstream). A blade model writes its kinematics in its own frame
    (x along the coned pitch axis) and returns them mounted; the hub frame's directions name the coordinates."""

    precone_rad: float = 0.0
    undersling_in: float = 0.0

    @property
    def rotation(self) -> np.ndarray:
        c, s = math.cos(self.precone_rad), math.sin(self.precone_rad)
        return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])

    @property
    def offset(self) -> np.ndarray:
        return np.array([0.0, 0.0, self.undersling_in])

    @property
    def identity(self) -> bool:
        return self.precone_rad == 0.0 and self.undersling_in == 0.0

    def vectors(self, v: np.ndarray) -> np.ndarray:
        return v if self.identity else np.einsum("ij,...j->...i", self.rotation, v)

    def positions(self, p: np.ndarray) -> np.ndarray:
        return p if self.identity else self.vectors(p) + self.offset

    def frames(self, T: np.ndarray) -> np.ndarray:
        """Triads (..., 3, 3) whose columns are blade-frame vectors."""
        return T if self.identity else np.einsum("ij,...jk->...ik", self.rotation, T)


def mount(case) -> Mount:
    r = case.model.rotor
    return Mount(precone_rad=math.radians(r.precone_deg), undersling_in=r.undersling_in)


@dataclass(frozen=True)
class PitchLink:
    """Horn point and swashplate end at zero collective (docs/design.md pitch-link convention) and the link spring.

    horn_at_zero_collective (rotor.pitch_link.horn_orientation = zero_collective, assumption A-LINK): the
    collective is a built-in rotation between horn and blade, so the horn sits on its body turned back by the
    collective about the span axis and the swashplate end stays at its zero-collective position."""

    horn_pos: np.ndarray        # (3,) horn attachment at zero collective and deflection, blade frame
    swash_pos: np.ndarray       # (3,) swashplate end at zero collective, hub frame (directly aft of the mounted horn)
    length_in: float
    stiffness_lb_per_in: float
    mount: Mount = Mount()
    horn_at_zero_collective: bool = False
    rest_stretch_in: float = 0.0  # the link's rest length less length_in: 0 unstrained at zero collective (A-SPRINGS)

    def on_body(self, arm: np.ndarray, collective) -> np.ndarray:
        """A horn vector (3,) given at zero collective in the axes of the body that carries the horn, as that body
        carries it at the commanded collective (..., 3): unchanged, or turned back by the collective."""
        if not self.horn_at_zero_collective:
            return arm + 0 * np.asarray(collective)[..., None]
        return np.einsum("...ij,j->...i", rotation_x(-np.asarray(collective)), arm)

    def swash_shift(self, collective) -> np.ndarray:
        """Axial shift of the swashplate end that a rigid, unloaded link needs for the commanded collective
        (feathering about the coned pitch axis); none when the horn stays at zero collective."""
        if self.horn_at_zero_collective:
            return 0 * np.asarray(collective)
        horn = self.mount.positions(np.einsum("...ij,j->...i", rotation_x(collective), self.horn_pos))
        d = horn - self.swash_pos
        return d[..., 2] - np.sqrt(self.length_in**2 - d[..., 1]**2 - d[..., 0]**2)

    def stretch(self, horn, tilt, collective):
        """Link stretch (in) from its rest length for horn points (..., 3) of the gimbal-fixed hub frame
        (mounted), gimbal tilt (..., 2) in blade axes: the horn moves with the tilted hub, the swashplate end
        stays in the shaft-rotating frame."""
        tilt3 = np.concatenate([tilt, np.zeros_like(tilt[..., :1])], -1)
        horn = rotate_by_vector(tilt3, horn)
        zero = 0 * np.asarray(collective)
        swash = self.swash_pos + np.stack([zero, zero, self.swash_shift(collective)], -1)
        d = horn - swash
        return np.sqrt(np.sum(d * d, axis=-1)) - self.length_in - self.rest_stretch_in

    def energy(self, horn, tilt, collective):
        """Link energy (in-lb), arguments as for `stretch`."""
        return 0.5 * self.stiffness_lb_per_in * self.stretch(horn, tilt, collective)**2

    def at_rest(self, horn, tilt, collective) -> PitchLink:
        """The same link with its rest length the length it has at this one state (A-SPRINGS "trim")."""
        stretch = float(np.real(self.stretch(horn, tilt, collective)))
        return dataclasses.replace(self, rest_stretch_in=self.rest_stretch_in + stretch)


def horn_geometry(pl, delta3_rad: float, where: Mount = Mount()) -> tuple[np.ndarray, np.ndarray]:
    """Horn point (blade frame) on the circle about the pitch axis through the baseline horn point (docs/design.md),
    and the swashplate end (hub frame) directly aft of the mounted horn point: the link is parallel to the shaft
    at zero collective, with precone and undersling too."""
    radius = math.hypot(pl.horn_spanwise_in, pl.horn_chordwise_in)
    horn = np.array([radius * math.sin(-delta3_rad), -radius * math.cos(delta3_rad), 0.0])
    swash = where.positions(horn) + np.array([0.0, 0.0, -pl.swashplate_below_hub_in])
    return horn, swash


def pitch_link(case) -> PitchLink:
    pl = case.model.rotor.pitch_link
    where = mount(case)
    horn, swash = horn_geometry(pl, math.radians(pl.delta3_deg), where)
    return PitchLink(horn_pos=horn, swash_pos=swash, length_in=pl.swashplate_below_hub_in,
                     stiffness_lb_per_in=pl.stiffness_lb_per_in, mount=where,
                     horn_at_zero_collective=pl.horn_orientation == "zero_collective")


class Blade(Protocol):
    """The interface trim.py and linearization.py use."""

    dof_names: tuple[str, ...]
    dof_is_translation: tuple[bool, ...]   # residual scaling: a force (True) or a moment (False) per coordinate
    mass: np.ndarray                       # (P,) lb-s^2/in
    aero_width: np.ndarray                 # (A,) in
    chord_in: float
    twist_075_rad: float                   # built-in twist at 0.75 R (trim starting guess)

    @property
    def n_dof(self) -> int: ...

    def rest(self, collective: float) -> np.ndarray:
        """Coordinates of the undeflected blade at the commanded collective (the trim's starting point)."""

    def points(self, q: np.ndarray, collective: np.ndarray) -> np.ndarray:
        """Stacked (..., P + 3 A, 3) mass points, aerodynamic centres, chord and normal vectors."""

    def spring_energy(self, q: np.ndarray, tilt: np.ndarray, collective: np.ndarray) -> np.ndarray:
        """Elastic energy of the blade (in-lb) with the gimbal tilt (..., 2) in blade axes."""

    def springs_at_rest(self, q: np.ndarray, collective: float) -> Blade:
        """The same blade with its pitch link and bearings at rest at the state q (gimbal untilted) instead of
        at zero collective and zero deflection (rotor.spring_rest = "trim", assumption A-SPRINGS)."""

    def named_rows(self, q: np.ndarray, collective: float) -> dict[str, np.ndarray]:
        """Linearized per-blade named quantities (cases.results.BLADE_QUANTITIES) at q: name -> (n,)."""

    def trim_outputs(self, q: np.ndarray, collective: float) -> dict[str, float]:
        """Steady outputs at a trim state: pitch_075_rad, and for elastic blades the tip deflection columns."""


def split_points(blade: Blade, stacked: np.ndarray, derivative_order: int = 0):
    """(mass points, aerodynamic centres, chord vectors, normals) of a stacked points array, or of its
    derivatives (derivative_order trailing coordinate axes after the vector component)."""
    P, A = blade.mass.size, blade.aero_width.size
    lead = (slice(None),) * (stacked.ndim - 2 - derivative_order)
    return tuple(stacked[lead + (slice(a, b),)] for a, b in ((0, P), (P, P + A), (P + A, P + 2 * A),
                                                             (P + 2 * A, None)))
