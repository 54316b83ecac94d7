"""Axial springs between attachment points offset from two nodes (pitch links, struts).

The attachment points p = x + R offset move with their nodes' rotations; the
spring force k (l - l_0) acts along the line between them, l = |p_b - p_a|,
l_0 the reference length unless given (unstrained in the reference
configuration), or set to the length at a state (`rest_at`).
"""

import numpy as np

from solver_fem.fe.rotations import cross
from solver_fem.fe.strain_energy import StrainEnergy


def _apply(matrix, vector):
    return np.einsum("...ij,...j->...i", matrix, vector)


class AxialSprings:
    """node_ids (n, 2); stiffness (n,); offset_a, offset_b (n, 3) in each node's reference triad."""

    def __init__(self, model, node_ids, stiffness, offset_a=None, offset_b=None, free_length=None):
        self.node_ids = np.asarray(node_ids, dtype=int).reshape(-1, 2)
        n = self.node_ids.shape[0]
        self.scalar_ids = np.zeros((n, 0), dtype=int)
        self.stiffness = np.broadcast_to(np.asarray(stiffness, float), (n,)).copy()
        self.offset_a = (np.zeros((n, 3)) if offset_a is None
                         else np.broadcast_to(np.asarray(offset_a, float), (n, 3)).copy())
        self.offset_b = (np.zeros((n, 3)) if offset_b is None
                         else np.broadcast_to(np.asarray(offset_b, float), (n, 3)).copy())
        self.free_length = np.zeros(n)
        reference = self.length(model.reference_positions[self.node_ids], model.reference_rotations[self.node_ids],
                                np.arange(n))
        if np.any(reference <= 0.0):
            raise ValueError("axial spring attachment points coincide: direction undefined")
        self.free_length = (reference if free_length is None
                            else np.broadcast_to(np.asarray(free_length, float), (n,)).copy())
        self._elastic = StrainEnergy(self._stretch, self.stiffness[:, None, None], jacobian=self._stretch_jacobian)
        self.terms = [self._elastic.as_term()]

    def length(self, positions, rotations, element_index):
        """Distance between the attachment points (complex-analytic: no abs)."""
        point_a = positions[:, 0] + _apply(rotations[:, 0], self.offset_a[element_index])
        point_b = positions[:, 1] + _apply(rotations[:, 1], self.offset_b[element_index])
        gap = point_b - point_a
        return np.sqrt(np.sum(gap * gap, axis=-1))

    def rest_at(self, positions, rotations) -> None:
        """Make every spring's free length its length at these node positions (n_nodes, 3) and rotations
        (n_nodes, 3, 3): unstrained there."""
        ids = self.node_ids
        self.free_length = self.length(positions[ids], rotations[ids], np.arange(ids.shape[0]))

    def _stretch(self, positions, rotations, element_index, time_s=0.0):
        return (self.length(positions, rotations, element_index) - self.free_length[element_index])[:, None]

    def _stretch_jacobian(self, positions, rotations, element_index, time_s=0.0):
        """d(stretch)/dq (batch, 1, 12) in closed form: e . (dp_b - dp_a), e the unit line between the
        attachment points, dp = dx + dtheta x rho with rho = R offset (complex-analytic)."""
        arm_a = _apply(rotations[:, 0], self.offset_a[element_index])
        arm_b = _apply(rotations[:, 1], self.offset_b[element_index])
        gap = positions[:, 1] + arm_b - positions[:, 0] - arm_a
        unit = gap / np.sqrt(np.sum(gap * gap, axis=-1))[:, None]
        return np.concatenate([-unit, -cross(arm_a, unit), unit, cross(arm_b, unit)], axis=-1)[:, None, :]

    def strain_energy(self, kinematics, element_index):
        return self._elastic.energy(kinematics, element_index)
