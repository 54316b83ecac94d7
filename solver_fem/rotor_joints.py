"""Joints of the rotor: gimbal and swashplate on the shaft, the Table 2 bearings.

- Gimbal: a constant-velocity joint shaft-hub (translations and the twist about the shaft rigid, both tilts on
  the gimbal spring), driven at s Omega when the shaft is inertial (the hub turns at Omega relative to it).
  The shaft node sits at the pivot and the hub node at the hub center (undersling along the shaft from the
  pivot, rotor_layout): the joint attaches to the hub at the pivot, an offset of the hub node.
- Swashplate: all-rigid shaft-swashplate joint, driven likewise (turns with the shaft, does not tilt with the
  gimbal); with the shaft held in the hub frame it is simply fixed.
- Bearings (Table 2) as six-component connectors; infinite components are constraint equations. Rigid blades
  join the hub (side a) and the cuff/blade body in blade axes (span, lead, span x lead: coned with the
  precone). Elastic blades (docs/design.md
  elastic stage): the inner bearing joins the yoke node at 2.5 in and the cuff root (axially free), the outer
  bearing the yoke tip and the cuff tip at 7.5 in (axially rigid), translations in the yoke's section axes
  there, rotations as the relative rotation vector (equal rotational stiffnesses, so its axes do not matter).

The gimbal and swashplate joints are the first constraint groups, so their rows are the model's first rows;
`DriveJoints` repeats them in a small model of their own (same rows), because they are the only elements
across frames and the only ones that depend on time explicitly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import solver_fem.fe as fe
from cases.schema import Bearing, Rotor
from solver_fem.fe.connectors import triad_with_first_axis
from solver_fem.rotor_layout import E_X, RotorNodes

INF = np.inf
SHAFT_AXES = triad_with_first_axis(E_X)


@dataclass
class DriveJoints:
    """The driven gimbal and swashplate joints alone, for their time derivatives and re-assembly.

    model has three nodes standing for `nodes` = (shaft, swashplate, hub) of the rotor model, in that order,
    and the same constraint rows as the rotor model's first rows."""

    model: fe.Model
    nodes: np.ndarray

    @property
    def n_constraints(self) -> int:
        return self.model.n_constraints

    def dofs(self, rotor_model: fe.Model) -> np.ndarray:
        """The rotor model's DOFs of the drive model's DOFs, in order."""
        return rotor_model.node_dofs(self.nodes).ravel()


def _gimbal_stiffness(rotor: Rotor):
    tilt = rotor.gimbal_spring_in_lb_per_rad
    return [INF, INF, INF, INF, tilt, tilt]


def _pivot_on_hub(model: fe.Model, nodes: RotorNodes) -> np.ndarray:
    """The gimbal pivot (the shaft node's position) as an offset in the hub node's reference triad."""
    hub = nodes.hub
    return model.reference_rotations[hub].T @ (model.reference_positions[nodes.shaft] - model.reference_positions[hub])


def add_gimbal_and_swashplate(model: fe.Model, nodes: RotorNodes, rotor: Rotor, frame: int, drive_rate_rad_per_s: float,
                              held: bool) -> DriveJoints | None:
    """Gimbal (shaft-hub) and swashplate (shaft-swashplate) joints; with a held shaft the swashplate is fixed.
    Returns the drive joints on their own when they are driven (shaft inertial), else None."""
    pivot = _pivot_on_hub(model, nodes)
    model.add(fe.Connectors(model, [[nodes.shaft, nodes.hub]], _gimbal_stiffness(rotor), axes=SHAFT_AXES,
                            offset_b=pivot, drive_rate_rad_per_s=drive_rate_rad_per_s))
    if held:
        model.fix(nodes.swashplate)      # rigid on the held shaft: at rest in the hub frame
        return None
    model.add(fe.Connectors(model, [[nodes.shaft, nodes.swashplate]], [INF] * 6, axes=SHAFT_AXES,
                            drive_rate_rad_per_s=drive_rate_rad_per_s))
    drive = fe.Model()
    drive.add_frame(model.frames[frame].angular_velocity_rad_per_s)
    shaft, swash, hub = 0, 1, 2
    positions = model.reference_positions[[nodes.shaft, nodes.swashplate, nodes.hub]]
    rotations = model.reference_rotations[[nodes.shaft, nodes.swashplate, nodes.hub]]
    drive.add_nodes(positions[:1], rotations[:1])
    drive.add_nodes(positions[1:], rotations[1:], frame=1)
    drive.add(fe.Connectors(drive, [[shaft, hub]], _gimbal_stiffness(rotor), axes=SHAFT_AXES, offset_b=pivot,
                            drive_rate_rad_per_s=drive_rate_rad_per_s))
    drive.add(fe.Connectors(drive, [[shaft, swash]], [INF] * 6, axes=SHAFT_AXES,
                            drive_rate_rad_per_s=drive_rate_rad_per_s))
    return DriveJoints(drive, np.array([nodes.shaft, nodes.swashplate, nodes.hub]))


def _bearing_stiffness(bearing: Bearing):
    return [bearing.kx_lb_per_in, bearing.ky_lb_per_in, bearing.kz_lb_per_in, bearing.ktheta_x_in_lb_per_rad,
            bearing.ktheta_y_in_lb_per_rad, bearing.ktheta_z_in_lb_per_rad]


def add_rigid_blade_bearings(model: fe.Model, nodes: RotorNodes, rotor: Rotor, spans, leads,
                             lock_feathering: bool = False) -> tuple[fe.Connectors, ...]:
    """Hub-to-body bearings of rigid blades: the single load path's pitch bearing (rigid but feathering) or
    the dual load path's inner and outer bearings, in blade axes (span, lead, span x lead); the hub node is
    the hub center, where the spans start. Returns the connector groups."""
    bodies = [b.body for b in nodes.blades]
    pairs = [[nodes.hub, body] for body in bodies]
    axes = np.stack([np.stack([spans[k], leads[k], np.cross(spans[k], leads[k])], axis=1) for k in range(len(bodies))])
    body_at = model.reference_positions[bodies] - model.reference_positions[nodes.hub]
    if rotor.load_path == "single":
        feather = INF if lock_feathering else rotor.single_load_path.feathering_stiffness_in_lb_per_rad
        return (model.add(fe.Connectors(model, pairs, [INF, INF, INF, feather, INF, INF], axes=axes,
                                        offset_a=body_at)),)
    return tuple(model.add(fe.Connectors(model, pairs, _bearing_stiffness(bearing), axes=axes,
                                         offset_a=bearing.station_in * spans,
                                         offset_b=bearing.station_in * spans - body_at))
                 for bearing in (rotor.dual_load_path.inner_bearing, rotor.dual_load_path.outer_bearing))


def add_elastic_blade_bearings(model: fe.Model, nodes: RotorNodes, rotor: Rotor) -> tuple[fe.Connectors, ...]:
    """The inner and outer bearings of elastic blades (the yoke clamp and the cuff/blade joint are shared
    nodes, elastic_blades.py). Returns the connector groups."""
    blades = nodes.blades
    inner, outer = rotor.dual_load_path.inner_bearing, rotor.dual_load_path.outer_bearing
    # side a is the yoke node, whose triad is the yoke's section axes: connector axes = identity in it
    return (model.add(fe.Connectors(model, [[b.inner_yoke, b.cuff[0]] for b in blades], _bearing_stiffness(inner))),
            model.add(fe.Connectors(model, [[b.yoke[-1], b.cuff[-1]] for b in blades], _bearing_stiffness(outer))))
