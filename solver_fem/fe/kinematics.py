"""Inertial-frame kinematics of element nodes, from frame-relative states and perturbations.

Elements are written once, in the inertial frame: they receive each of their
nodes' inertial position, rotation, velocity, angular velocity, acceleration
and angular acceleration, and return inertial forces and moments. This module
maps frame-relative node states (plus a perturbation of the element's DOFs,
real or complex, used for differentiation) to those quantities, and maps the
element's forces back to frame coordinates. For a frame rotating at constant
Omega about origin o (Lam = frame orientation, all vectors inertial):

    X = o + Lam x                      R_inertial = Lam R
    V = Lam xdot + Omega x (Lam x)     W = Omega + Lam omega
    A = Lam xddot + 2 Omega x (Lam xdot) + Omega x (Omega x (Lam x))
    Alpha = Lam alpha + Omega x (Lam omega)

so centrifugal, Coriolis and gyroscopic forces are exact consequences of the
elements' inertia, not added terms.
"""

from dataclasses import dataclass

import numpy as np

from solver_fem.fe.model import DOFS_PER_NODE
from solver_fem.fe.rotations import cross, exp_map, skew


@dataclass
class ElementKinematics:
    """Inertial kinematics of a batch of elements' nodes and their scalar coordinates.

    Node arrays have shape (batch, n_element_nodes, 3) (rotations: (..., 3, 3));
    scalar arrays (batch, n_element_scalars); frame_orientations are the
    nodes' frame-to-inertial rotations at time_s; frame_rates (batch,
    n_element_nodes, 6) the node rates relative to their frames, in frame
    coordinates (for elements defined in the frame, such as LinearDamping),
    frame_rate_derivatives likewise their rate derivatives (for loads that
    depend on accelerations relative to a frame, such as apparent-mass air
    loads), and frame_angular_velocities (batch, n_element_nodes, 3) the
    frames' inertial angular velocities (for exact tangents); all only with
    rates.
    """

    positions: np.ndarray
    rotations: np.ndarray
    velocities: np.ndarray
    angular_velocities: np.ndarray
    accelerations: np.ndarray
    angular_accelerations: np.ndarray
    scalars: np.ndarray
    scalar_rates: np.ndarray
    scalar_accelerations: np.ndarray
    frame_orientations: np.ndarray
    time_s: float
    frame_rates: np.ndarray = None
    frame_angular_velocities: np.ndarray = None
    frame_rate_derivatives: np.ndarray = None


def _apply(matrix, vector):
    # A complex step through einsum takes its slow mixed-type path (~5x), and complex matmul's small kernels
    # round differently with the arrays' alignment (results would vary from run to run in the last digit):
    # real and imaginary parts as real einsums, the same values
    if np.iscomplexobj(vector) and not np.iscomplexobj(matrix):
        return _apply(matrix, vector.real) + 1j * _apply(matrix, vector.imag)
    if np.iscomplexobj(matrix) and not np.iscomplexobj(vector):
        return _apply(matrix.real, vector) + 1j * _apply(matrix.imag, vector)
    return np.einsum("...ij,...j->...i", matrix, vector)


@dataclass
class FrameBlock:
    """Frame-relative states of one group's element nodes, gathered from the global state."""

    positions: np.ndarray
    rotations: np.ndarray
    rates: np.ndarray
    rate_derivatives: np.ndarray
    frame_orientations: np.ndarray
    frame_angular_velocities: np.ndarray
    frame_origins: np.ndarray
    scalars: np.ndarray
    scalar_rates: np.ndarray
    scalar_accelerations: np.ndarray
    time_s: float

    @property
    def element_dof_count(self):
        return DOFS_PER_NODE * self.positions.shape[1] + self.scalars.shape[1]

    @staticmethod
    def frame_data(model, time_s):
        """(orientations, angular velocities, origins) of all the model's frames at time_s, stacked."""
        omegas, orientations, origins = model.frame_constants()
        # Frame.orientation for every frame in one call
        return exp_map(time_s * omegas) @ orientations, omegas, origins

    @classmethod
    def gather(cls, model, state, group, frame_data=None):
        """The group's node states; frame_data (from FrameBlock.frame_data at the state's time) saves
        recomputing the frames when many groups are gathered at once."""
        nodes = group.node_ids
        node_dofs, scalar_dofs, frames = model.group_cache(group, "state indices", lambda: (
            model.node_dofs(nodes), model.scalar_dofs(group.scalar_ids), model.node_frames[nodes]))
        orientations, omegas, origins = cls.frame_data(model, state.time_s) if frame_data is None else frame_data
        return cls(
            positions=state.positions[nodes],
            rotations=state.rotations[nodes],
            rates=state.velocities[node_dofs],
            rate_derivatives=state.accelerations[node_dofs],
            frame_orientations=orientations[frames],
            frame_angular_velocities=omegas[frames],
            frame_origins=origins[frames],
            scalars=state.scalars[group.scalar_ids],
            scalar_rates=state.velocities[scalar_dofs],
            scalar_accelerations=state.accelerations[scalar_dofs],
            time_s=state.time_s,
        )

    def element_dofs(self, model, group):
        """Global DOF index of every element DOF, (n_elements, element_dof_count)."""
        def build():
            node_dofs = model.node_dofs(group.node_ids).reshape(group.node_ids.shape[0], -1)
            return np.concatenate([node_dofs, model.scalar_dofs(group.scalar_ids)], axis=1)

        return model.group_cache(group, "element dofs", build)

    def to_inertial(self, element_index, dq=None, dv=None, da=None, with_rates=True):
        """ElementKinematics of elements element_index after perturbing their DOFs.

        dq perturbs the configuration (translations add, rotations compose as
        exp(skew(d)) R), dv the rates, da the rate derivatives; each is
        (batch, element_dof_count) or None. With with_rates=False only
        positions, rotations and scalars are filled (the velocity fields are
        None), for configuration-only terms.
        """
        n_nodes = self.positions.shape[1]
        n_node_dofs = DOFS_PER_NODE * n_nodes
        x = self.positions[element_index]
        rotation = self.rotations[element_index]
        rates = self.rates[element_index]
        rate_derivatives = self.rate_derivatives[element_index]
        scalars = self.scalars[element_index]
        scalar_rates = self.scalar_rates[element_index]
        scalar_accelerations = self.scalar_accelerations[element_index]
        if dq is not None:
            node_dq = dq[:, :n_node_dofs].reshape(-1, n_nodes, DOFS_PER_NODE)
            x = x + node_dq[..., :3]
            turn = node_dq[..., 3:]
            if turn.real.any():                 # a pure complex step has none: exp(0) R = R exactly
                rotation = exp_map(turn.real) @ rotation
            if np.iscomplexobj(turn):
                # A complex step's imaginary part is an infinitesimal increment
                # applied after the real one: exp(i h d) exp(a) R, with
                # exp(i h d) = I + i h skew(d) to O(h^2). Adding it to the
                # rotation vector instead, exp(a + i h d), would differentiate
                # along dexp_a(d) and spoil differences of such derivatives.
                rotation = rotation + skew(1j * turn.imag) @ rotation
            scalars = scalars + dq[:, n_node_dofs:]
        if dv is not None:
            rates = rates + dv[:, :n_node_dofs].reshape(-1, n_nodes, DOFS_PER_NODE)
            scalar_rates = scalar_rates + dv[:, n_node_dofs:]
        if da is not None:
            rate_derivatives = rate_derivatives + da[:, :n_node_dofs].reshape(-1, n_nodes, DOFS_PER_NODE)
            scalar_accelerations = scalar_accelerations + da[:, n_node_dofs:]

        lam = self.frame_orientations[element_index]
        lam_x = _apply(lam, x)
        if not with_rates:
            return ElementKinematics(self.frame_origins[element_index] + lam_x, lam @ rotation, None, None,
                                     None, None, scalars, None, None, lam, self.time_s)
        omega_frame = self.frame_angular_velocities[element_index]
        lam_xdot = _apply(lam, rates[..., :3])
        lam_omega = _apply(lam, rates[..., 3:])
        omega_frame = np.broadcast_to(omega_frame, lam_x.shape)
        return ElementKinematics(
            positions=self.frame_origins[element_index] + lam_x,
            rotations=lam @ rotation,
            velocities=lam_xdot + cross(omega_frame, lam_x),
            angular_velocities=omega_frame + lam_omega,
            accelerations=_apply(lam, rate_derivatives[..., :3])
            + 2.0 * cross(omega_frame, lam_xdot)
            + cross(omega_frame, cross(omega_frame, lam_x)),
            angular_accelerations=_apply(lam, rate_derivatives[..., 3:]) + cross(omega_frame, lam_omega),
            scalars=scalars,
            scalar_rates=scalar_rates,
            scalar_accelerations=scalar_accelerations,
            frame_orientations=lam,
            time_s=self.time_s,
            frame_rates=rates,
            frame_angular_velocities=omega_frame,
            frame_rate_derivatives=rate_derivatives,
        )

    def to_frame(self, element_index, inertial_forces):
        """Map element forces (batch, element_dof_count) from inertial to frame coordinates.

        Virtual work: an inertial force F does work F . Lam dx, so its frame
        components are Lam^T F (likewise moments); scalar forces are unchanged.
        """
        n_nodes = self.positions.shape[1]
        n_node_dofs = DOFS_PER_NODE * n_nodes
        node_forces = inertial_forces[:, :n_node_dofs].reshape(-1, n_nodes, 2, 3)
        lam = self.frame_orientations[element_index]
        # rows (Lam^T F)^T = F^T Lam, as real matmuls (complex ones may round with alignment, see _apply)
        in_frame = node_forces @ lam if not np.iscomplexobj(node_forces) else \
            (node_forces.real @ lam) + 1j * (node_forces.imag @ lam)
        return np.concatenate(
            [in_frame.reshape(-1, n_node_dofs), inertial_forces[:, n_node_dofs:]], axis=1
        )

    def matrix_to_frame(self, element_index, inertial_matrix):
        """Map a configuration-only stiffness (batch, n, n) over node DOFs to frame coordinates.

        For a term that depends on the configuration alone, dX = Lam dx and
        dtheta = Lam dtheta_frame, so K_frame = T^T K T with T = blockdiag(Lam);
        scalar rows and columns (none for such terms) are padded with zeros.
        """
        n_nodes = self.positions.shape[1]
        lam = self.frame_orientations[element_index]
        blocks = inertial_matrix.reshape(-1, n_nodes, 2, 3, n_nodes, 2, 3)
        # two batched products (a three-operand einsum is ~10x slower): each column block by its node's Lam,
        # then each row block by Lam^T
        right = blocks @ lam[:, None, None, None]                                # (b, n, p, j, m, q, l)
        rows = right.reshape(right.shape[:4] + (-1,))                             # (b, n, p, j, m q l)
        in_frame = (np.swapaxes(lam, -1, -2)[:, :, None] @ rows).reshape(right.shape)
        n_node_dofs = DOFS_PER_NODE * n_nodes
        full = np.zeros((in_frame.shape[0], self.element_dof_count, self.element_dof_count))
        full[:, :n_node_dofs, :n_node_dofs] = in_frame.reshape(-1, n_node_dofs, n_node_dofs)
        return full
