"""The named per-blade quantities of cases.results, measured on the fe rotor: linearized (for eigenvector
projections) and steady (the elastic trim columns).

All in the gimbal-fixed hub frame (the hub node's axes), relative to the hub's rigid motion:
- flap, lag: displacement of the pitch-axis point at the tip (flap_mid, lag_mid: at 0.5 R) along -e_X
  (upstream) and -e_t (opposite to rotation); on an elastic blade the point is interpolated within its beam
  element by the element's shape functions, on a rigid blade it moves with the body;
- pitch: rotation of the horn node (the cuff at 2.5 in) about its own span axis at the state (the pitch axis
  -s e_r carried by the node's turn from its reference triad), or of the rigid body about the pitch axis;
- twist: the same rotation of the tip node minus that of the horn node (elastic blades).
Rotation measures are linearized as e . (delta theta_node - delta theta_hub) with e that axis in hub axes. The
section's own axis matters with precone: the yoke flattens the coned blade, and a cuff flapped 4 deg below its
coned pitch axis lags about its flapped normal, which about the undeformed axis would read as 0.07 rad of
feathering per unit lag.
With precone (docs/design.md elastic stage) flap and lag keep these hub-frame directions, the pitch axis is the
coned span, and displacements are measured from the undeformed coned blade (whose points lie at the hub
center + r e_r); the steady coning is the tip tangent's angle from the plane of rotation, precone included.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

import solver_fem.fe as fe
from solver_fem.fe.beam import shape_functions
from solver_fem.fe.rotations import log_map, skew
from solver_fem.rotor_layout import E_X, blade_axial, section_axes

MID_SPAN_FRACTION = 0.5
"""flap_mid / lag_mid are measured at 0.5 R (cases.results)."""


def _point(rotor, k: int, station_in: float):
    """(node ids, shape-function weights, position now) of the pitch-axis point at station_in on blade k.

    Rigid blades: the body node with weight 1 (the point moves with the body, see _point_rows)."""
    blade = rotor.nodes.blades[k]
    if not blade.elastic:
        return np.array([blade.body]), np.ones(1)
    element, xi = rotor.elastic.blade_point(k, station_in)
    n, _ = shape_functions(xi)
    return rotor.elastic.beams.node_ids[element[0]], n[0]


def _point_position(rotor, state: fe.State, k: int, station_in: float) -> np.ndarray:
    nodes, weights = _point(rotor, k, station_in)
    blade = rotor.nodes.blades[k]
    if not blade.elastic:
        body = blade.body
        arm = (rotor.model.reference_positions[rotor.nodes.hub] + station_in * rotor.spans[k]
               - rotor.model.reference_positions[body])
        return state.positions[body] + state.rotations[body] @ rotor.model.reference_rotations[body].T @ arm
    return weights @ state.positions[nodes]


def _point_rows(rotor, state: fe.State, k: int, station_in: float) -> np.ndarray:
    """(3, n_dofs): the point's displacement relative to the hub's rigid motion, in hub axes."""
    m = rotor.model
    hub = rotor.nodes.hub
    nodes, weights = _point(rotor, k, station_in)
    rows = np.zeros((3, m.n_dofs))
    position = _point_position(rotor, state, k, station_in)
    for node, w in zip(nodes, weights):
        dofs = m.node_dofs(node)
        rows[:, dofs[:3]] += w * np.eye(3)
        if not rotor.nodes.blades[k].elastic:       # a point of the rigid body: dx + dtheta x (P - x_node)
            rows[:, dofs[3:]] -= skew(position - state.positions[node])
    hub_dofs = m.node_dofs(hub)
    rows[:, hub_dofs[:3]] -= np.eye(3)
    rows[:, hub_dofs[3:]] += skew(position - state.positions[hub])
    return state.rotations[hub].T @ rows


def _rotation_rows(rotor, state: fe.State, node: int) -> np.ndarray:
    """(3, n_dofs): the node's rotation increment relative to the hub's, in hub axes."""
    m = rotor.model
    rows = np.zeros((3, m.n_dofs))
    rows[:, m.node_dofs(node)[3:]] = np.eye(3)
    rows[:, m.node_dofs(rotor.nodes.hub)[3:]] -= np.eye(3)
    return state.rotations[rotor.nodes.hub].T @ rows


def _feathering_rows(rotor, state: fe.State, node: int, pitch_axis: np.ndarray, elastic: bool) -> np.ndarray:
    """(n_dofs,): the node's rotation increment relative to the hub about the section's span axis: on an
    elastic blade its own span axis now (the pitch axis carried by the node's turn from its reference triad),
    on a rigid blade the undeformed pitch axis (cases.results "pitch"), in hub axes."""
    axis = _turn_from_reference(rotor, state, node) @ pitch_axis if elastic else pitch_axis
    return axis @ _rotation_rows(rotor, state, node)


def measure_rows(rotor, state: fe.State, k: int, quantities) -> np.ndarray:
    """(len(quantities), n_dofs): the linearized blade-k quantities (cases.results names: flap, lag, pitch,
    flap_mid, lag_mid, twist) as functionals of the DOF increment."""
    blade = rotor.nodes.blades[k]
    pitch_axis = -rotor.rotation * rotor.spans[k]
    flap_lag = np.stack([-E_X, -rotor.leads[k]])
    out = []
    for q in quantities:
        if q in ("flap", "lag", "flap_mid", "lag_mid"):
            station = rotor.radius_in * (MID_SPAN_FRACTION if q.endswith("_mid") else 1.0)
            out.append(flap_lag[0 if q.startswith("flap") else 1] @ _point_rows(rotor, state, k, station))
        elif q == "pitch":
            out.append(_feathering_rows(rotor, state, blade.horn, pitch_axis, blade.elastic))
        elif q == "twist":
            out.append(_feathering_rows(rotor, state, blade.tip, pitch_axis, blade.elastic)
                       - _feathering_rows(rotor, state, blade.horn, pitch_axis, blade.elastic))
        else:
            raise ValueError(f"unknown blade quantity {q!r}")
    return np.array(out)


def _turn_from_reference(rotor, state: fe.State, node: int) -> np.ndarray:
    """The node's rotation from its reference triad, in hub axes."""
    hub = state.rotations[rotor.nodes.hub]
    return hub.T @ state.rotations[node] @ rotor.model.reference_rotations[node].T @ hub


def steady_elastic_measures(rotor, state: fe.State, k: int = 0) -> dict:
    """The elastic trim columns of blade k (cases.results.ELASTIC_TRIM_COLUMNS) at a steady state."""
    blade = rotor.nodes.blades[k]
    hub_r, hub_at = state.rotations[rotor.nodes.hub], state.positions[rotor.nodes.hub]
    # the hub node is the hub center, where the undeformed blade starts
    tip = hub_r.T @ (state.positions[blade.tip] - hub_at) - rotor.radius_in * rotor.spans[k]
    element, _ = rotor.elastic.blade_point(k, rotor.radius_in)
    _, dn = shape_functions(np.array([1.0]))
    tangent = hub_r.T @ (dn[0] @ state.positions[rotor.elastic.beams.node_ids[element[0]]])
    tangent /= np.linalg.norm(tangent)
    relative = _turn_from_reference(rotor, state, blade.tip) @ _turn_from_reference(rotor, state, blade.horn).T
    twist = float(log_map(relative) @ (-rotor.rotation * rotor.spans[k]))
    return {"coning_deg": math.degrees(math.asin(-tangent @ E_X)), "tip_flap_in": float(-tip @ E_X),
            "tip_lag_in": float(-tip @ rotor.leads[k]), "tip_twist_deg": math.degrees(twist)}


def pitch_at_station_rad(rotor, state: fe.State, station_in: float, k: int = 0) -> float:
    """Actual pitch of blade k's section at station_in (built-in twist, collective and elastic twist), from the
    section's chord in hub axes: atan2(-chord . e_x, chord . e_t), about the (coned) pitch axis (e_x the
    blade's own axial direction, rotor_layout)."""
    blade = rotor.nodes.blades[k]
    if blade.elastic:
        element, xi = rotor.elastic.blade_point(k, station_in)
        nodes = rotor.elastic.beams.node_ids[element]
        kin = SimpleNamespace(positions=state.positions[nodes], rotations=state.rotations[nodes],
                              velocities=None, angular_velocities=None)
        _, triad, _, _ = rotor.elastic.beams.section_at(kin, xi, element)
        chord = triad[0][:, 1]
    else:
        reference = section_axes(rotor.spans[k], rotor.leads[k], rotor.rotation, rotor.twist_rad(station_in))
        body = blade.body
        chord = (state.rotations[body] @ rotor.model.reference_rotations[body].T @ reference)[:, 1]
    chord = state.rotations[rotor.nodes.hub].T @ chord
    axial = blade_axial(rotor.spans[k], rotor.leads[k], rotor.rotation)
    return math.atan2(-chord @ axial, chord @ rotor.leads[k])
