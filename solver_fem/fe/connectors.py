"""Six-component connectors between two nodes: bearings, hinges, constant-velocity joints.

A connector has a triad E fixed to each side: on side a, E_a = R_a C (C
given in node a's reference triad); on side b, E_b = R_b C_b with C_b chosen
so that E_b = E_a in the reference configuration. Its six relative motions,
all zero in the reference configuration, are

    d   = E_a^T (p_b - p_a) - d_0        (relative translation of the attachment points)
    psi = log(E_a^T E_b) - psi_0         (relative rotation vector)

measured in the side-a connector axes; attachment points p = x + R offset.
d_0 and psi_0 (the rest state) are zero in the reference configuration; `rest_at` moves the elastic
components' rest to their values at a state (the rigid ones stay constraints s_j = 0).
Each component is free, elastic (stiffness, optional viscous damping on its
rate) or rigid. A rigid component (stiffness = numpy.inf) is a constraint
equation s_j = 0 with a Lagrange multiplier, never a large number; its
multiplier is the connector's internal force or moment in that component,
signed as k s_j would be for an elastic one.

A hinge about an axis locks all but the rotation about it (psi parallel to
the axis is exactly a rotation about it); a constant-velocity joint locks the
translations and the rotation about the shaft axis and leaves the two tilts
elastic (psi normal to the shaft is a pure swing, no twist about the shaft).
Relative rotations must stay below pi (the logarithm's range).
"""

import numpy as np

from solver_fem.fe.differentiation import ForceTerm, configuration_jacobian
from solver_fem.fe.rotations import inverse_left_jacobian_factor, log_map, rotation_about_axis, skew
from solver_fem.fe.strain_energy import StrainEnergy


def _apply(matrix, vector):
    return np.einsum("...ij,...j->...i", matrix, vector)


def triad_with_first_axis(axis):
    """A right-handed orthonormal triad (columns) whose first column is along axis."""
    x = np.asarray(axis, float) / np.linalg.norm(axis)
    trial = np.eye(3)[np.argmin(np.abs(x))]
    y = trial - np.dot(trial, x) * x
    y /= np.linalg.norm(y)
    return np.stack([x, y, np.cross(x, y)], axis=1)


class Connectors:
    """A group of connectors sharing one pattern of rigid components.

    node_ids (n, 2); stiffness (n, 6) or (6,): per component, 0 for free,
    numpy.inf for rigid (the same components rigid in every connector of the
    group); damping (n, 6) viscous on the component rates; axes (n, 3, 3) or
    (3, 3): connector triad C in node a's reference triad, columns are the
    component axes (default: node a's triad); offset_a, offset_b (n, 3):
    attachment points in each node's reference triad. drive_rate_rad_per_s
    turns the side-b reference triad about the first connector axis at
    that rate (a driven shaft: psi is then measured from
    exp(t rate e_1), so a rigid rotation component makes a motor).
    """

    def __init__(self, model, node_ids, stiffness, damping=None, axes=None, offset_a=None, offset_b=None,
                 drive_rate_rad_per_s=0.0):
        self.node_ids = np.asarray(node_ids, dtype=int).reshape(-1, 2)
        n = self.node_ids.shape[0]
        self.scalar_ids = np.zeros((n, 0), dtype=int)
        stiffness = np.broadcast_to(np.asarray(stiffness, float), (n, 6))
        rigid = np.isinf(stiffness)
        if np.any(rigid != rigid[0]):
            raise ValueError("all connectors of one group must have the same rigid components")
        if np.any(stiffness < 0.0):
            raise ValueError("connector stiffness must be non-negative (numpy.inf for rigid)")
        self.rigid = rigid[0]
        self.stiffness = np.where(rigid, 0.0, stiffness)
        self.damping = (np.zeros((n, 6)) if damping is None
                        else np.broadcast_to(np.asarray(damping, float), (n, 6)).copy())
        self.drive_rate_rad_per_s = float(drive_rate_rad_per_s)
        if self.drive_rate_rad_per_s and np.any(self.damping[:, 3:]):
            # The damper rates below omit the drive's explicit time derivative.
            raise ValueError("rotational damping on a driven connector is not supported")
        axes = np.eye(3) if axes is None else np.asarray(axes, float)
        self.axes_a = np.broadcast_to(axes, (n, 3, 3)).copy()
        self.offset_a = (np.zeros((n, 3)) if offset_a is None
                         else np.broadcast_to(np.asarray(offset_a, float), (n, 3)).copy())
        self.offset_b = (np.zeros((n, 3)) if offset_b is None
                         else np.broadcast_to(np.asarray(offset_b, float), (n, 3)).copy())

        rotations = model.reference_rotations[self.node_ids]
        # C_b = R_b0^T R_a0 C, so the two connector triads coincide initially.
        self.axes_b = np.swapaxes(rotations[:, 1], -1, -2) @ rotations[:, 0] @ self.axes_a
        # Measure the reference gap with a zero gap subtracted, then keep it.
        self.reference_gap = np.zeros((n, 3))
        self.rest_rotation = np.zeros((n, 3))
        positions = model.reference_positions[self.node_ids]
        self.reference_gap = self._relative_motion(positions, rotations, np.arange(n))[:, :3]

        self.constraints_per_element = int(self.rigid.sum())
        self._elastic = StrainEnergy(self._relative_motion, self.stiffness[:, :, None] * np.eye(6),
                                     linear_in_positions=True, jacobian=self._relative_motion_jacobian,
                                     strain_and_jacobian=self._motion_and_jacobian)
        self._last = None
        # an all-rigid connector has no elastic energy: its loads are its constraints' alone
        self.terms = [self._elastic.as_term()] if np.any(self.stiffness) else []
        if np.any(self.damping):
            self.terms.append(ForceTerm(self._damping_forces, uses_rates=True, complex_analytic=False))

    def _relative_motion(self, positions, rotations, element_index, time_s=0.0):
        """(d, psi) of each connector, (batch, 6)."""
        triad_a = rotations[:, 0] @ self.axes_a[element_index]
        triad_b = rotations[:, 1] @ self.axes_b[element_index]
        point_a = positions[:, 0] + _apply(rotations[:, 0], self.offset_a[element_index])
        point_b = positions[:, 1] + _apply(rotations[:, 1], self.offset_b[element_index])
        gap = np.einsum("bji,bj->bi", triad_a, point_b - point_a) - self.reference_gap[element_index]
        relative = np.swapaxes(triad_a, -1, -2) @ triad_b
        if self.drive_rate_rad_per_s:
            relative = rotation_about_axis([1.0, 0.0, 0.0], -self.drive_rate_rad_per_s * time_s) @ relative
        turn = log_map(relative) - self.rest_rotation[element_index]
        return np.concatenate([gap, turn], axis=-1)

    def rest_at(self, positions, rotations, time_s=0.0) -> None:
        """Move the rest state of every elastic component to its value at these node positions (n_nodes, 3) and
        rotations (n_nodes, 3, 3), so the connectors are unloaded there; rigid and free components keep theirs."""
        ids = self.node_ids
        motion = self._relative_motion(positions[ids], rotations[ids], np.arange(ids.shape[0]), time_s)
        elastic = self.stiffness > 0.0
        self.reference_gap = self.reference_gap + np.where(elastic[:, :3], motion[:, :3], 0.0)
        self.rest_rotation = self.rest_rotation + np.where(elastic[:, 3:], motion[:, 3:], 0.0)
        self._last = None

    def _relative_motion_jacobian(self, positions, rotations, element_index, time_s=0.0):
        """d(d, psi)/dq (see _relative_motion_and_jacobian)."""
        return self._relative_motion_and_jacobian(positions, rotations, element_index, time_s)[1]

    def _relative_motion_and_jacobian(self, positions, rotations, element_index, time_s=0.0):
        """((d, psi) as _relative_motion gives them, d(d, psi)/dq (batch, 6, 12)) in closed form (complex-analytic),
        q = (dx_a, dtheta_a, dx_b, dtheta_b)
        spatial increments: with g = p_b - p_a, rho = R offset and dp = dx + dtheta x rho,
        dd = E_a^T (dp_b - dp_a) + E_a^T skew(g) dtheta_a and dpsi = J_l(psi)^-1 D E_a^T (dtheta_b - dtheta_a)
        (D the drive's turn, a left factor of E_a^T E_b)."""
        triad_a = rotations[:, 0] @ self.axes_a[element_index]
        triad_b = rotations[:, 1] @ self.axes_b[element_index]
        arm_a = _apply(rotations[:, 0], self.offset_a[element_index])
        arm_b = _apply(rotations[:, 1], self.offset_b[element_index])
        gap = positions[:, 1] + arm_b - positions[:, 0] - arm_a
        triad_a_t = np.swapaxes(triad_a, -1, -2)
        relative = triad_a_t @ triad_b
        drive = np.eye(3)
        if self.drive_rate_rad_per_s:
            drive = rotation_about_axis([1.0, 0.0, 0.0], -self.drive_rate_rad_per_s * time_s)
            relative = drive @ relative
        psi = log_map(relative)
        psi_hat = skew(psi)
        c3 = inverse_left_jacobian_factor(np.sum(psi * psi, axis=-1))
        turn = (np.eye(3) - 0.5 * psi_hat + c3[..., None, None] * (psi_hat @ psi_hat)) @ drive @ triad_a_t
        out = np.zeros(positions.shape[:1] + (6, 12), dtype=np.result_type(positions, rotations))
        out[:, :3, 0:3] = -triad_a_t
        out[:, :3, 3:6] = triad_a_t @ (skew(gap) + skew(arm_a))
        out[:, :3, 6:9] = triad_a_t
        out[:, :3, 9:12] = -triad_a_t @ skew(arm_b)
        out[:, 3:, 3:6] = -turn
        out[:, 3:, 9:12] = turn
        gap_a = np.einsum("bij,bj->bi", triad_a_t, gap) - self.reference_gap[element_index]
        return np.concatenate([gap_a, psi - self.rest_rotation[element_index]], axis=-1), out

    def _motion_and_jacobian(self, positions, rotations, element_index, time_s=0.0):
        """_relative_motion_and_jacobian, remembered for the last real configuration: one evaluation of a
        connector group asks for it three times at the same configuration (elastic force, constraint values,
        constraint Jacobian); a repeat with equal inputs returns the same arrays (read-only use)."""
        real = not (np.iscomplexobj(positions) or np.iscomplexobj(rotations))
        last = self._last
        if (real and last is not None and last[3] == time_s and np.array_equal(last[2], element_index)
                and np.array_equal(last[0], positions) and np.array_equal(last[1], rotations)):
            return last[4]
        result = self._relative_motion_and_jacobian(positions, rotations, element_index, time_s)
        if real:
            self._last = (positions.copy(), rotations.copy(), np.array(element_index, copy=True), time_s, result)
        return result

    def constraint_derivative(self, kinematics, element_index):
        """d(rigid components)/dq in closed form (batch, n_rigid, 12), q the inertial increments."""
        return self._motion_and_jacobian(kinematics.positions, kinematics.rotations, element_index,
                                         kinematics.time_s)[1][:, self.rigid]

    def _damping_forces(self, kinematics, element_index):
        # Component rates s' = B (V, W) from the inertial velocities; a rigid
        # co-rotation of both sides gives s' = 0 because s is objective.
        b = configuration_jacobian(self._relative_motion, kinematics.positions, kinematics.rotations, element_index,
                                   kinematics.time_s)
        velocity = np.concatenate([kinematics.velocities, kinematics.angular_velocities], axis=-1).reshape(-1, 12)
        rate = np.einsum("bsi,bi->bs", b, velocity)
        return np.einsum("bsi,bs->bi", b, self.damping[element_index] * rate)

    def constraint(self, kinematics, element_index):
        """Rigid components of the relative motion, (batch, constraints_per_element)."""
        if np.iscomplexobj(kinematics.positions) or np.iscomplexobj(kinematics.rotations):
            return self._relative_motion(kinematics.positions, kinematics.rotations, element_index,
                                         kinematics.time_s)[:, self.rigid]
        return self._motion_and_jacobian(kinematics.positions, kinematics.rotations, element_index,
                                         kinematics.time_s)[0][:, self.rigid]

    def strain_energy(self, kinematics, element_index):
        return self._elastic.energy(kinematics, element_index)

    def relative_motion(self, kinematics, element_index):
        """Public view of (d, psi) for reporting (e.g. zero on rigid components)."""
        return self._relative_motion(kinematics.positions, kinematics.rotations, element_index, kinematics.time_s)


def _axes_in_node_triad(model, node, axis):
    """Connector triad with first axis along axis (node's frame coordinates), in the node's triad."""
    return model.reference_rotations[node].T @ triad_with_first_axis(axis)


def bearing(model, node_a, node_b, stiffness, damping=None, axes=None):
    """Six-component spring (translations then rotations) between two nodes."""
    return Connectors(model, [[node_a, node_b]], stiffness, damping, axes)


def hinge(model, node_a, node_b, axis, stiffness=0.0, damping=0.0, offset_a=None, offset_b=None):
    """Revolute joint about axis (frame coordinates) with a torsional spring and damper."""
    rigid = np.inf
    return Connectors(
        model, [[node_a, node_b]], [rigid, rigid, rigid, stiffness, rigid, rigid],
        [0.0, 0.0, 0.0, damping, 0.0, 0.0], _axes_in_node_triad(model, node_a, axis), offset_a, offset_b,
    )


def constant_velocity_joint(model, node_a, node_b, shaft_axis, tilt_stiffness=0.0, tilt_damping=0.0):
    """Constant-velocity joint (gimbal): torque and forces transmitted, tilts on springs."""
    rigid = np.inf
    return Connectors(
        model, [[node_a, node_b]], [rigid, rigid, rigid, rigid, tilt_stiffness, tilt_stiffness],
        [0.0, 0.0, 0.0, 0.0, tilt_damping, tilt_damping], _axes_in_node_triad(model, node_a, shaft_axis),
    )


def driven_joint(model, node_a, node_b, axis, rate_rad_per_s):
    """Shaft bearing with a motor: node b turns about axis at a prescribed rate relative to node a.

    All six components rigid; the rotation multiplier is the drive torque.
    Lets a rotor spin in the inertial frame on a moving hub (the blade DOFs
    are then inertial; rotate them into blade axes with the azimuth).
    """
    rigid = np.inf
    return Connectors(model, [[node_a, node_b]], [rigid] * 6, axes=_axes_in_node_triad(model, node_a, axis),
                      drive_rate_rad_per_s=rate_rad_per_s)
