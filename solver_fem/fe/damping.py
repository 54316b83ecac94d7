"""Linear viscous damping on frame-relative node rates (e.g. a rotating-frame structural damping matrix).

Force = C v over the listed nodes' DOFs, v their rates relative to their
frames, in frame coordinates: a rigid spin of the frame costs nothing, and a
damping matrix built from rotating modes acts in the rotating frame, as
docs/design.md's structural damping (2 zeta omega on each in-vacuo rotating mode)
requires.
"""

import numpy as np

from solver_fem.fe.differentiation import ForceTerm


class LinearDamping:
    """node_ids (k,); damping (6k, 6k) over their DOFs in node order (translations, rotations per node)."""

    def __init__(self, node_ids, damping):
        self.node_ids = np.asarray(node_ids, dtype=int).reshape(1, -1)
        self.scalar_ids = np.zeros((1, 0), dtype=int)
        n_dofs = 6 * self.node_ids.shape[1]
        self.damping = np.asarray(damping, float)
        if self.damping.shape != (n_dofs, n_dofs):
            raise ValueError(f"damping must be ({n_dofs}, {n_dofs}) for {n_dofs // 6} nodes, got {self.damping.shape}")
        self.terms = [ForceTerm(None, uses_rates=True, complex_analytic=True, frame_tangents=self._tangents,
                                frame_function=self._frame_forces)]

    def _tangents(self, kinematics, element_index):
        # the frame force is C v exactly: no configuration or acceleration dependence
        return {"damping": np.broadcast_to(self.damping, (element_index.shape[0],) + self.damping.shape)}

    def _frame_forces(self, block, element_index, dq, dv, da):
        """C v in frame coordinates, v the frame-relative rates (perturbed by dv)."""
        rates = block.rates[element_index].reshape(element_index.shape[0], -1)
        return (rates if dv is None else rates + dv) @ self.damping.T
