"""Modal super-element: a structure given by modal frequencies and hub mode shapes.

Each mode contributes one scalar coordinate eta_j with generalized mass M
(default identity: unit generalized mass), stiffness diag(omega_j^2) M-scaled
(M omega^2 for unit mass) and optional damping; the hub node's motion is tied
to the modes by six constraint equations (Lagrange multipliers, so the hub
load enters the modal equations as Phi^T F):

    x_hub - x_hub,0 = Phi_translation eta,   log(R_hub R_hub,0^T) = Phi_rotation eta

Shapes are per unit modal coordinate, in the hub node's frame coordinates
(Table 3 of the paper: inches and radians at the hub). The hub node must be
in a non-rotating frame (an airframe).
"""

import numpy as np

from solver_fem.fe.differentiation import ForceTerm
from solver_fem.fe.rotations import log_map


class ModalSuperElement:
    """frequencies_rad_per_s (n,); shapes (n, 6): 3 translations + 3 rotations per unit coordinate.

    generalized_mass (n, n) defaults to identity (then stiffness is
    diag(omega^2)); otherwise stiffness is diag(omega^2) @ generalized_mass
    only when it is diagonal, so give stiffness explicitly for a coupled mass.
    """

    def __init__(self, model, hub_node, frequencies_rad_per_s, shapes, generalized_mass=None,
                 generalized_stiffness=None, generalized_damping=None):
        frequencies = np.asarray(frequencies_rad_per_s, float)
        n_modes = frequencies.shape[0]
        frame = model.frames[model.node_frames[hub_node]]
        if np.any(frame.angular_velocity_rad_per_s):
            raise ValueError("the super-element's hub node must be in a non-rotating frame")
        self.node_ids = np.array([[hub_node]])
        self.scalar_ids = model.add_scalars(n_modes)[None, :]
        self.shapes = np.asarray(shapes, float).reshape(n_modes, 6)
        self.mass = np.eye(n_modes) if generalized_mass is None else np.asarray(generalized_mass, float)
        if generalized_stiffness is None:
            if np.any(self.mass != np.diag(np.diag(self.mass))):
                raise ValueError("give generalized_stiffness explicitly for a non-diagonal generalized mass")
            generalized_stiffness = np.diag(frequencies**2 * np.diag(self.mass))
        self.stiffness = np.asarray(generalized_stiffness, float)
        self.damping = (np.zeros((n_modes, n_modes)) if generalized_damping is None
                        else np.asarray(generalized_damping, float))
        lam = frame.orientation(0.0)
        self._hub_position = frame.origin + lam @ model.reference_positions[hub_node]
        self._hub_rotation = lam @ model.reference_rotations[hub_node]
        self._frame_orientation = lam
        self.constraints_per_element = 6
        self.terms = [ForceTerm(self._modal_forces, uses_rates=True, complex_analytic=True)]

    def _modal_forces(self, kinematics, element_index):
        eta, rate, accel = kinematics.scalars, kinematics.scalar_rates, kinematics.scalar_accelerations
        modal = accel @ self.mass.T + rate @ self.damping.T + eta @ self.stiffness.T
        return np.concatenate([np.zeros((eta.shape[0], 6), dtype=modal.dtype), modal], axis=1)

    def constraint(self, kinematics, element_index):
        lam_t = self._frame_orientation.T
        displacement = (kinematics.positions[:, 0] - self._hub_position) @ lam_t.T
        turn = log_map(kinematics.rotations[:, 0] @ self._hub_rotation.T) @ lam_t.T
        expected = kinematics.scalars @ self.shapes
        return np.concatenate([displacement, turn], axis=1) - expected

    def kinetic_energy(self, kinematics, element_index):
        rate = kinematics.scalar_rates
        return 0.5 * np.einsum("bi,ij,bj->b", rate, self.mass, rate)

    def strain_energy(self, kinematics, element_index):
        eta = kinematics.scalars
        return 0.5 * np.einsum("bi,ij,bj->b", eta, self.stiffness, eta)
