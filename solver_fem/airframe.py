"""The airframe the shaft sits on: the rigid pylon, the Table 3 modal wing/pylon, or a fixed support.

- Rigid pylon (Table 1): a fixed pivot node 48 in aft of the hub, an fe.hinge about +Y to the shaft node with
  the pitch spring and damper, the mast as a rigid body on the shaft node.
- Table 3 modes: an fe.ModalSuperElement on the shaft node, unit generalized mass, or I - m Phi_t^T Phi_t
  with `remove_lumped_mass` (assumption A-MASS); stiffness diag(omega^2); modal damping from the case.
- Fixed, or held (rotor-only trim): nothing here; the shaft node is fixed by the caller.

The shaft node carries the rotor's driven joints (rotor_joints), so it moves as the rotor's drive does. With the
rotor speed constant relative to inertial space (operating.rotor_speed_reference = inertial, assumption A-OMEGA)
the drive holds the rotor's azimuth in inertial space: the shaft node follows each mode's hub translation and tilt
but not its roll about X (that column of the shapes is zero on the node), so the roll neither turns the rotor nor
takes its torque. The modal mass and stiffness are the modes' own either way.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

import solver_fem.fe as fe
from cases.constants import GRAVITY_IN_PER_S2
from cases.schema import Airframe
from solver_fem.rotor_bodies import add_mast

E_Y = np.array([0.0, 1.0, 0.0])


@dataclass
class AirframeModel:
    """What the analysis needs to know of the airframe: its kind, coordinate names and modal scalars."""

    kind: str                         # "rigid_pylon", "modal" or "fixed"
    names: list = field(default_factory=list)
    modal_scalars: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))


def airframe_names(airframe: Airframe) -> list:
    if airframe.model == "rigid_pylon":
        return ["pylon_pitch"]
    if airframe.model == "modal":
        return [mode.name for mode in airframe.modal.modes]
    return []


SHAFT_ROLL = 3
"""The hub rotation about X among a mode's six shape components (x, y, z, theta_x, theta_y, theta_z)."""


def add_airframe(model: fe.Model, shaft: int, airframe: Airframe, kind: str, held: bool,
                 rotor_follows_roll: bool = True) -> AirframeModel:
    """The airframe elements on the shaft node (none when held: the trim holds it at zero); rotor_follows_roll
    False: the node does not take the modes' roll about X (rotor speed constant in inertial space)."""
    if held or kind == "fixed":
        return AirframeModel(kind)
    names = airframe_names(airframe)
    if kind == "rigid_pylon":
        pylon = airframe.rigid_pylon
        length = pylon.mast_length_in
        (pivot,) = model.add_nodes([[length, 0.0, 0.0]])
        model.fix(pivot)
        model.add(fe.hinge(model, pivot, shaft, E_Y, pylon.pitch_spring_in_lb_per_rad,
                           pylon.pitch_damper_in_lb_s_per_rad, offset_b=[length, 0.0, 0.0]))
        add_mast(model, shaft, pylon)
        return AirframeModel(kind, names)
    modal = airframe.modal
    phi = np.array([[mode.x_in, mode.y_in, mode.z_in, mode.theta_x_rad, mode.theta_y_rad, mode.theta_z_rad]
                    for mode in modal.modes])
    w = 2.0 * np.pi * np.array([mode.frequency_hz for mode in modal.modes])
    mass = np.eye(len(w))
    if modal.rotor_mass_accounting == "remove_lumped_mass":
        mass = mass - (modal.lumped_rotor_weight_lb / GRAVITY_IN_PER_S2) * phi[:, :3] @ phi[:, :3].T
    on_shaft = phi.copy()
    if not rotor_follows_roll:
        on_shaft[:, SHAFT_ROLL] = 0.0
    element = model.add(fe.ModalSuperElement(model, shaft, w, on_shaft, generalized_mass=mass,
                                             generalized_stiffness=np.diag(w**2),
                                             generalized_damping=np.diag(2.0 * modal.structural_damping_ratio * w)))
    return AirframeModel(kind, names, element.scalar_ids[0])
