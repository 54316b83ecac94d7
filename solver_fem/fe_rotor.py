"""The rotor and airframe of a sub-case assembled from solver_fem.fe elements, and what the analysis asks of it.

docs/design.md "solver_fem": every blade explicit, rigid (rigid bodies on the Table 2 bearings) or
elastic (yoke, cuff and blade beam chains, Table 4); hub (gimbal body), swashplate and one or many nodes per
blade in the hub frame, which turns at s Omega about +X; the shaft node in the inertial frame, moving with the
airframe (with the airframe held for the rotor-only trim, or fixed, the shaft and swashplate sit in the hub
frame instead, so nothing depends on time explicitly). The shaft and swashplate nodes sit at the gimbal pivot,
the hub node at the hub center (undersling along the shaft from the pivot); precone cones every blade about
the hub center (rotor_layout). The builders:

    rotor_layout     node roles and mesh stations         rotor_bodies    rigid bodies and mass properties
    elastic_blades   beam chains with Table 4 sections    rotor_joints    gimbal, swashplate, bearings, clamps
    pitch_control    horns and pitch links (collective)   lifting_line    aerodynamic element groups
    airframe         rigid pylon, Table 3 modes, fixed    rotor_coordinates, blade_measures: explicit
                                                          coordinates and named quantities
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, fields

import numpy as np
import scipy.sparse as sp

import solver_fem.fe as fe
from cases.errors import UnsupportedFeature
from cases.loader import SubCase
from solver_fem import blade_measures, rotor_coordinates
from solver_fem.aero import LiftingLine
from solver_fem.airframe import AirframeModel, add_airframe
from solver_fem.elastic_blades import ElasticBlades, add_elastic_blades
from solver_fem.fe.differentiation import COMPLEX_STEP
from solver_fem.fe.kinematics import FrameBlock
from solver_fem.fe.rotations import cross, exp_map
from solver_fem.lifting_line import BeamLiftingLine, RigidBladeLiftingLine
from solver_fem.pitch_control import PitchControl, add_pitch_links
from solver_fem.rotor_bodies import add_rigid_rotor_bodies
from solver_fem.rotor_coordinates import BladeCoordinateLayout, CoordinateOrder
from solver_fem.rotor_joints import (
    DriveJoints,
    add_elastic_blade_bearings,
    add_gimbal_and_swashplate,
    add_rigid_blade_bearings,
)
from solver_fem.rotor_layout import BladeNodes, RotorNodes, blade_directions, hub_center, section_axes


@dataclass
class FeRotor(CoordinateOrder):
    """An fe.Model of one sub-case's rotor and airframe plus the bookkeeping the analysis needs."""

    model: fe.Model
    subcase_id: str
    blade_count: int
    rotation: int
    omega_rad_per_s: float
    radius_in: float
    twist_rad: Callable                   # built-in twist of the blade at a station (in)
    frame: int
    nodes: RotorNodes
    spans: np.ndarray                     # (N, 3) hub axes
    leads: np.ndarray
    airframe: AirframeModel
    airframe_held: bool                   # shaft node fixed (rotor-only trim, fixed support)
    coordinates: BladeCoordinateLayout
    aero: RigidBladeLiftingLine | BeamLiftingLine
    control: PitchControl | None
    elastic: ElasticBlades | None = None
    drive: DriveJoints | None = None      # the driven shaft joints alone (the first constraint rows), or None
    damping_group: fe.LinearDamping | None = None
    collective_rad: float = 0.0
    bearings: tuple = ()                  # the blade bearings' fe.Connectors groups

    def springs_at_rest(self, state: fe.State, collective_rad: float) -> None:
        """Rest every pitch link and blade bearing at a state of this rotor's nodes with the swashplate at a
        collective (rotor.spring_rest = "trim", assumption A-SPRINGS): no spring is loaded there. The gimbal spring,
        untilted in axial flow, and the rigid components keep their rest."""
        self.set_collective(collective_rad)
        springs = list(self.bearings) + ([self.control.links] if self.control is not None else [])
        for group in springs:
            group.rest_at(state.positions, state.rotations)

    # ----- layout ----------------------------------------------------------------------------------------------
    @property
    def airframe_names(self) -> list:
        return [] if self.airframe_held else self.airframe.names

    @property
    def dofs_per_blade(self) -> int:
        return self.coordinates.per_blade

    @property
    def rotor_nodes(self) -> np.ndarray:
        return self.nodes.rotor

    # ----- controls --------------------------------------------------------------------------------------------
    def set_collective(self, collective_rad: float) -> None:
        """Move every swashplate end along the shaft to the commanded collective (link length kept)."""
        self.collective_rad = float(collective_rad)
        if self.control is not None:
            self.control.set_collective(collective_rad)

    def feathering_turn(self, angle_rad: float) -> tuple[np.ndarray, np.ndarray]:
        """(feathering nodes, rotations (n, 3, 3) turning each nose up by angle_rad about its blade's pitch
        axis), to apply on the left of their triads."""
        nodes = [b.feathering for b in self.nodes.blades]
        axes = [np.broadcast_to(-self.rotation * self.spans[k], (n.size, 3)) for k, n in enumerate(nodes)]
        return np.concatenate(nodes), exp_map(angle_rad * np.concatenate(axes))

    def pitched_state(self, collective_rad: float, time_s: float = 0.0) -> fe.State:
        """Reference configuration with every cuff/blade turned nose up by collective_rad about its pitch axis
        (its nodes lie on the axis, so only their triads turn)."""
        state = self.model.initial_state(time_s)
        nodes, turn = self.feathering_turn(collective_rad)
        state.rotations[nodes] = turn @ state.rotations[nodes]
        return state

    # ----- loads -----------------------------------------------------------------------------------------------
    def _loads_about_shaft(self, kinematics, rows, axis, hub):
        """Thrust and torque of each row's panels; axis, hub: the shaft axis and center of each row (b, 3)."""
        points, forces, moments = self.aero.panel_forces(kinematics, rows)
        if not self.aero.flight.enabled:
            forces, moments = np.zeros_like(forces), np.zeros_like(moments)
        thrust = -np.einsum("bpi,bi->b", forces, axis)
        torque = self.rotation * np.einsum("bpi,bi->b", cross(points - hub[:, None], forces) + moments, axis)
        return thrust, torque

    def _shaft(self, state: fe.State, n_rows: int):
        """(axis, center) of the shaft at a state, repeated for n_rows rows."""
        shaft = self.nodes.shaft
        return (np.broadcast_to(state.rotations[shaft][:, 0], (n_rows, 3)),
                np.broadcast_to(state.positions[shaft], (n_rows, 3)))

    def rotor_loads(self, state: fe.State):
        """(thrust along -shaft X, torque about the shaft in the rotation direction), both of the air loads."""
        block = FrameBlock.gather(self.model, state, self.aero)
        rows = np.arange(self.aero.node_ids.shape[0])
        thrust, torque = self._loads_about_shaft(block.to_inertial(rows), rows, *self._shaft(state, rows.size))
        return float(thrust.sum()), float(torque.sum())

    def rotor_loads_at(self, states) -> tuple[np.ndarray, np.ndarray]:
        """rotor_loads at each of several states at the same flight condition, in one evaluation of the lifting
        line over all their rows (a march's steps: one call on 51 rows costs what one on 72 x 51 does)."""
        blocks = [FrameBlock.gather(self.model, state, self.aero) for state in states]
        # the states' times differ: each row carries its own frame orientations, and the air loads use no
        # explicit time (nan would show it if they did)
        stacked = {f.name: np.concatenate([getattr(b, f.name) for b in blocks])
                  for f in fields(FrameBlock) if f.name != "time_s"}
        block = FrameBlock(**stacked, time_s=float("nan"))
        n_rows = self.aero.node_ids.shape[0]
        rows = np.tile(np.arange(n_rows), len(states))
        shafts = [self._shaft(state, n_rows) for state in states]
        axis, hub = (np.concatenate([shaft[i] for shaft in shafts]) for i in range(2))
        thrust, torque = self._loads_about_shaft(block.to_inertial(np.arange(rows.size)), rows, axis, hub)
        return thrust.reshape(len(states), n_rows).sum(axis=1), torque.reshape(len(states), n_rows).sum(axis=1)

    def rotor_load_gradients(self, state: fe.State):
        """d(thrust)/dp and d(torque)/dp over all DOFs (n_dofs,), by complex step over every aero row's DOFs
        (one batch; the shaft is held)."""
        block = FrameBlock.gather(self.model, state, self.aero)
        dofs = block.element_dofs(self.model, self.aero)
        n_rows, n_e = dofs.shape
        rows = np.repeat(np.arange(n_rows), n_e)
        kin = block.to_inertial(rows, dq=np.tile(1j * COMPLEX_STEP * np.eye(n_e), (n_rows, 1)))
        thrust, torque = self._loads_about_shaft(kin, rows, *self._shaft(state, rows.size))
        out = []
        for load in (thrust, torque):
            gradient = np.zeros(self.model.n_dofs)
            np.add.at(gradient, dofs.ravel(), load.imag / COMPLEX_STEP)
            out.append(gradient)
        return out[0], out[1]

    # ----- independent coordinates -----------------------------------------------------------------------------
    def frame_orientation(self, time_s):
        return self.model.frames[self.frame].orientation(time_s)

    def coordinate_rows(self, state: fe.State, gimbal_in_hub_axes: bool = False) -> np.ndarray:
        return rotor_coordinates.coordinate_rows(self, state, gimbal_in_hub_axes)

    def independent_basis(self, state: fe.State, constraint_jacobian=None, gimbal_in_hub_axes=False, columns=None):
        return rotor_coordinates.independent_basis(self, state, constraint_jacobian, gimbal_in_hub_axes, columns)

    def _drive_state(self, state: fe.State) -> fe.State:
        aux = self.drive.model.initial_state(state.time_s)
        aux.positions[:], aux.rotations[:] = state.positions[self.drive.nodes], state.rotations[self.drive.nodes]
        aux.multipliers[:] = state.multipliers[: self.drive.n_constraints]
        return aux

    def _drive_rows(self, matrix) -> sp.csr_matrix:
        """A drive-model matrix (rows, drive DOFs) with its columns moved to the rotor model's DOFs."""
        coo = sp.coo_matrix(matrix)
        dofs = self.drive.dofs(self.model)
        return sp.csr_matrix((coo.data, (coo.row, dofs[coo.col])), shape=(coo.shape[0], self.model.n_dofs))

    def drive_constraint_rows(self, state: fe.State) -> sp.csr_matrix:
        """The driven shaft joints' rows of G at a state (sparse, over all DOFs; none without a drive)."""
        if self.drive is None:
            return sp.csr_matrix((0, self.model.n_dofs))
        return self._drive_rows(fe.constraint_jacobian(self.drive.model, self._drive_state(state)))

    def constraint_jacobian_at(self, state: fe.State, reference_jacobian) -> sp.csr_matrix:
        """G at a state that differs from the reference one only in time (rates zero, configuration equal):
        the reference G with the rows of the explicitly time-dependent driven joints re-evaluated alone."""
        g = sp.csr_matrix(reference_jacobian)
        if self.drive is None:
            return g
        rows = self.drive_constraint_rows(state)
        return sp.vstack([rows, g[rows.shape[0]:]], format="csr")

    def drive_tangents(self, state: fe.State):
        """(M, C, K) contributions (sparse, over all DOFs) of the driven shaft joints (constraints and gimbal
        spring) alone at a state."""
        n = self.model.n_dofs
        if self.drive is None:
            return [sp.csr_matrix((n, n)) for _ in range(3)]
        ev = fe.evaluate(self.drive.model, self._drive_state(state))
        dofs = self.drive.dofs(self.model)
        out = []
        for part in (ev.mass, ev.damping, ev.stiffness):
            coo = sp.coo_matrix(part)
            out.append(sp.csr_matrix((coo.data, (dofs[coo.row], dofs[coo.col])), shape=(n, n)))
        return out

    # ----- named measures ---------------------------------------------------------------------------------------
    def pitch_075_rad(self, state: fe.State) -> float:
        return blade_measures.pitch_at_station_rad(self, state, 0.75 * self.radius_in)


def check_supported(subcase: SubCase) -> None:
    """Refuse, with UnsupportedFeature, every feature outside solver_fem's scope."""
    m = subcase.model
    refuse = []
    if m.rotor.blade_model == "elastic" and m.rotor.load_path != "dual":
        refuse.append("elastic blades on the single load path (the elastic rotor is dual, Table 4)")
    if m.aero.section_model == "c81" and subcase.missing_airfoil_tables:
        refuse.append(f"aero.airfoils: C81 tables not found: {', '.join(subcase.missing_airfoil_tables)}")
    if m.aero.unsteady_model == "thin_airfoil" and subcase.numerics.fem.floquet:
        refuse.append("numerics.fem.floquet with aero.unsteady_model = 'thin_airfoil' (the monodromy matrix "
                      "holds no aerodynamic states)")
    if m.rotor.hub != "gimballed":
        refuse.append(f"hub = '{m.rotor.hub}'")
    if m.rotor.load_path == "dual":
        inner, outer = m.rotor.dual_load_path.inner_bearing, m.rotor.dual_load_path.outer_bearing
        finite = [inner.kx_lb_per_in, inner.ky_lb_per_in, inner.kz_lb_per_in, inner.ktheta_x_in_lb_per_rad,
                  inner.ktheta_y_in_lb_per_rad, inner.ktheta_z_in_lb_per_rad, outer.ky_lb_per_in,
                  outer.kz_lb_per_in, outer.ktheta_x_in_lb_per_rad, outer.ktheta_y_in_lb_per_rad,
                  outer.ktheta_z_in_lb_per_rad]
        if not math.isinf(outer.kx_lb_per_in) or any(math.isinf(k) for k in finite):
            refuse.append("dual-load-path bearings other than an axially rigid outer bearing with all other "
                          "components finite")
        if not inner.station_in < outer.station_in < m.rotor.radius_in:
            refuse.append("bearing stations out of order")
        if (m.rotor.blade_model == "elastic"
                and not math.isclose(m.aero.root_cutout_r_over_R * m.rotor.radius_in, outer.station_in)):
            refuse.append("an aerodynamic root cutout other than the outer bearing on elastic blades (the panels "
                          "lie on the blade, docs/design.md elastic stage)")
    if m.rotor.blade_count < 3:
        refuse.append(f"{m.rotor.blade_count} blades (the gimballed-rotor MBC here needs N >= 3)")
    if refuse:
        raise UnsupportedFeature("solver_fem", subcase.id, "; ".join(refuse))


def _twist(rotor_case):
    radius = rotor_case.radius_in
    twist75 = math.radians(rotor_case.twist_at_75_percent_deg)
    rate = math.radians(rotor_case.twist_rate_deg_per_radius)

    def twist(r):
        return twist75 + rate * (np.asarray(r) / radius - 0.75)

    return twist


def _rigid_lifting_line(model, rotor_case, line, nodes: RotorNodes, spans, leads, twist):
    r = line.centers_in
    tw = twist(r)
    points = hub_center(rotor_case) + r[None, :, None] * spans[:, None, :]
    triads = np.stack([section_axes(spans[k], leads[k], rotor_case.rotation, tw) for k in range(len(spans))])
    chords = triads[..., 1]
    normals = -rotor_case.rotation * triads[..., 2]
    bodies = [b.body for b in nodes.blades]
    return model.add(RigidBladeLiftingLine(bodies, model.reference_positions[bodies], line, points, chords,
                                           normals, spans))


def _beam_lifting_line(model, rotor_case, line, elastic: ElasticBlades):
    elements, xis = [], []
    for k in range(rotor_case.blade_count):
        element, xi = elastic.blade_point(k, line.centers_in)
        elements.append(element)
        xis.append(xi)
    widths = np.tile(line.widths_in, rotor_case.blade_count)
    panels = np.tile(np.arange(line.centers_in.size), rotor_case.blade_count)
    return model.add(BeamLiftingLine(elastic.beams, np.concatenate(elements), np.concatenate(xis), widths, line,
                                     rotor_case.rotation, panels))


def build_fe_rotor(subcase: SubCase, *, airframe: str = "case", lock_feathering: bool = False,
                   section_inertia: bool = True) -> FeRotor:
    """Assemble the fe model of a sub-case.

    airframe: "case" (the case's rigid pylon or Table 3 modes, free; a fixed airframe is held), "held" (the
    case's airframe held at zero: the shaft node fixed, for the rotor-only trim; same nodes and rotor
    constraint rows as "case"), "fixed" (rigid support, verification). lock_feathering (rigid single load path)
    makes the pitch bearing rigid and drops the pitch link; section_inertia=False drops the Table 4 section
    inertias (ladder level 2).
    """
    check_supported(subcase)
    m = subcase.model
    rotor, op = m.rotor, m.operating
    s, n = rotor.rotation, rotor.blade_count
    elastic_blades = rotor.blade_model == "elastic"
    if lock_feathering and (rotor.load_path != "single" or elastic_blades):
        raise ValueError("lock_feathering is a rigid single-load-path verification option")
    omega = op.rotor_speed_rpm * 2.0 * math.pi / 60.0
    spans, leads = blade_directions(s, n, math.radians(rotor.precone_deg))
    center = hub_center(rotor)
    twist = _twist(rotor)
    kind = "fixed" if airframe == "fixed" else m.airframe.model
    held = airframe in ("held", "fixed") or kind == "fixed"

    model = fe.Model()
    frame = model.add_frame([s * omega, 0.0, 0.0])
    # A held shaft sits in the hub frame (then no joint crosses frames and nothing depends on time
    # explicitly); a free one in the inertial frame, joined to the rotor by driven joints.
    (shaft,) = model.add_nodes(np.zeros((1, 3)), frame=frame if held else 0)
    (swash,) = model.add_nodes(np.zeros((1, 3)), frame=frame)
    (hub,) = model.add_nodes(center[None, :], frame=frame)
    elastic = None
    if elastic_blades:
        blades, elastic = add_elastic_blades(model, frame, int(hub), rotor, subcase.numerics.fem, spans, leads,
                                             twist, section_inertia)
    else:
        station = (rotor.single_load_path.pitch_bearing_station_in if rotor.load_path == "single"
                   else rotor.dual_load_path.outer_bearing.station_in)
        bodies = model.add_nodes(center + station * spans, frame=frame)
        blades = tuple(BladeNodes(index=k, body=int(b)) for k, b in enumerate(bodies))
        add_rigid_rotor_bodies(model, rotor, hub, bodies, spans, leads, twist, section_inertia)
    nodes = RotorNodes(shaft=int(shaft), swashplate=int(swash), hub=int(hub), blades=blades)

    # joints: the driven shaft joints first (rotor constraint rows first, airframe rows after them)
    drive = add_gimbal_and_swashplate(model, nodes, rotor, frame, 0.0 if held else s * omega, held)
    bearings = (add_elastic_blade_bearings(model, nodes, rotor) if elastic_blades
                else add_rigid_blade_bearings(model, nodes, rotor, spans, leads, lock_feathering))
    control = None if lock_feathering else add_pitch_links(model, nodes, rotor.pitch_link, spans, leads, center,
                                                           math.radians(rotor.precone_deg), s)
    line = LiftingLine.from_case(rotor, m.aero, op, subcase.numerics.fem.aero_lag_states)
    aero = (_beam_lifting_line(model, rotor, line, elastic) if elastic_blades
            else _rigid_lifting_line(model, rotor, line, nodes, spans, leads, twist))
    airframe_model = add_airframe(model, nodes.shaft, m.airframe, kind, held,
                                  rotor_follows_roll=op.rotor_speed_reference == "shaft")
    if held:
        model.fix(nodes.shaft)
    return FeRotor(model=model, subcase_id=subcase.id, blade_count=n, rotation=s, omega_rad_per_s=omega,
                   radius_in=rotor.radius_in, twist_rad=twist, frame=frame, nodes=nodes, spans=spans, leads=leads,
                   airframe=airframe_model, airframe_held=held,
                   coordinates=BladeCoordinateLayout.of(blades, rotor.load_path, lock_feathering),
                   aero=aero, control=control, elastic=elastic, drive=drive, bearings=bearings)


def stability_state(trim_model: FeRotor, free_model: FeRotor, state: fe.State, reference=None):
    """A trim state of the held model carried to the model with the airframe free: (state, (r, G)).

    Node states are the same (same node numbering, the shaft at rest at its reference in both; the pivot,
    if any, at its reference); modal coordinates zero (held at zero in trim). The multipliers are the
    constraint loads that balance every node equation except the airframe's own coordinate (the pylon
    pitch row, which the trim does not balance; modal rows are scalar rows): least squares, exact where
    the nodes are in equilibrium. reference, the (r, G) of a state that differs from this one only in
    time (rates zero), reuses its residual without constraint loads (time-invariant: every element but
    the driven joints sees the same frame-relative state, and those carry no load without multipliers)
    and re-evaluates only the driven joints' rows of G.
    """
    m = free_model.model
    out = m.initial_state(state.time_s)
    n = trim_model.model.n_nodes
    out.positions[:n], out.rotations[:n] = state.positions, state.rotations
    out.velocities[: 6 * n] = state.velocities[: 6 * n]
    out.accelerations[: 6 * n] = state.accelerations[: 6 * n]
    if reference is None:
        ev = fe.evaluate(m, out, tangents=False)
        residual, jacobian = ev.residual, ev.constraint_jacobian
    else:
        residual, jacobian = reference[0], free_model.constraint_jacobian_at(out, reference[1])
    rows = np.intersect1d(m.free_dofs, np.arange(6 * m.n_nodes))
    if free_model.airframe.kind == "rigid_pylon" and not free_model.airframe_held:
        rows = rows[rows != m.node_dofs(free_model.nodes.shaft)[4]]
    out.multipliers = np.linalg.lstsq(jacobian[:, rows].toarray().T, -residual[rows], rcond=None)[0]
    return out, (residual, jacobian)
