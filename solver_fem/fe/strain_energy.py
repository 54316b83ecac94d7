"""Force and tangent of a quadratic strain energy U = 1/2 s(q)^T C s(q) in nonlinear strain measures.

Used by every elastic element: beam (section strains at quadrature points,
C including the quadrature weights), connectors (relative displacement and
rotation components), axial springs (stretch). With B = ds/dq from a complex
step (exact):

    force     f = B^T C s
    tangent   K = B^T C B  +  d(B^T sigma)/dq at fixed sigma = C s

The first (material) part is exact; the second (geometric) part is a central
difference of B^T sigma with the stress held fixed, so its truncation error
scales with the stress, not with the stiffness: a stiff component at small
strain (shear of a slender beam) adds no error.

When the strains are linear in the node positions (beam, connector: strains
are rotated position differences), the geometric part has no
translation-translation block and its rotation-translation block is the
transpose of the translation-rotation block (mixed second derivatives of
sigma . s commute), so only the rotational directions are differenced:
half the work.

An element that supplies B in closed form (the beam) skips the complex step
of the strain in the force, and its geometric part is a complex step of that
B^T sigma: exact, like the material part.
"""

import numpy as np

from solver_fem.fe.differentiation import (
    COMPLEX_STEP,
    RELATIVE_STEP,
    ForceTerm,
    configuration_jacobian,
    perturb_configuration,
)
from solver_fem.fe.rotations import skew


def _steps(positions, n_dirs):
    """Central-difference steps: element size for translations, 1 (radian) for rotations."""
    real = positions.real
    size = np.max(np.linalg.norm(real[:, :, None] - real[:, None, :], axis=-1), axis=(1, 2))
    size = np.where(size > 0.0, size, 1.0)
    is_translation = np.tile(np.r_[np.ones(3), np.zeros(3)], n_dirs // 6)
    return RELATIVE_STEP * (is_translation[None] * size[:, None] + (1.0 - is_translation[None]))


class StrainEnergy:
    """U = 1/2 s^T C s for strains s = strain(positions, rotations, element_index, time_s).

    stiffness: (n_elements, n_strains, n_strains), symmetric;
    linear_in_positions: the strains are linear in the node positions;
    jacobian: optionally B = ds/dq in closed form, same arguments, complex-analytic. It replaces the complex
    step of the strain (one evaluation instead of one per DOF), and the geometric stiffness becomes a complex
    step of B^T sigma itself (exact, instead of a central difference). strain_and_jacobian: optionally (s, B) in
    one evaluation; strain_and_transposed_jacobian: optionally (s, sigma -> B^T sigma) without forming B, what
    the force needs (a residual has no use for B).
    """

    def __init__(self, strain, stiffness, linear_in_positions=False, jacobian=None, strain_and_jacobian=None,
                 strain_and_transposed_jacobian=None):
        self.strain = strain
        self.stiffness = np.asarray(stiffness, float)
        self.linear_in_positions = linear_in_positions
        self.closed_form_jacobian = jacobian
        self.strain_and_jacobian = strain_and_jacobian
        self.strain_and_transposed_jacobian = strain_and_transposed_jacobian

    def _strain_and_jacobian(self, positions, rotations, element_index, time_s):
        """(s, B) at real configurations: from the element's fused closed form when it has one (the strain and
        its Jacobian share the rotation field, one evaluation instead of two), else separately."""
        if self.strain_and_jacobian is not None:
            s, b = self.strain_and_jacobian(positions, rotations, element_index, time_s)
            return s.real, b
        s = self.strain(positions, rotations, element_index, time_s).real
        return s, self._jacobian(positions, rotations, element_index, time_s)

    def energy(self, kinematics, element_index):
        s = self.strain(kinematics.positions, kinematics.rotations, element_index, kinematics.time_s).real
        return 0.5 * np.einsum("bi,bij,bj->b", s, self.stiffness[element_index], s)

    def _jacobian(self, positions, rotations, element_index, time_s):
        if self.closed_form_jacobian is not None:
            return self.closed_form_jacobian(positions, rotations, element_index, time_s)
        return configuration_jacobian(self.strain, positions, rotations, element_index, time_s)

    def force(self, kinematics, element_index):
        positions, rotations, time_s = kinematics.positions.real, kinematics.rotations.real, kinematics.time_s
        if self.strain_and_transposed_jacobian is not None:
            s, transposed = self.strain_and_transposed_jacobian(positions, rotations, element_index, time_s)
            return transposed(np.einsum("bst,bt->bs", self.stiffness[element_index], s.real))
        s, b = self._strain_and_jacobian(positions, rotations, element_index, time_s)
        stress = np.einsum("bst,bt->bs", self.stiffness[element_index], s)
        return np.einsum("bsi,bs->bi", b, stress)

    def tangent(self, kinematics, element_index):
        positions, rotations, time_s = kinematics.positions.real, kinematics.rotations.real, kinematics.time_s
        batch, n_nodes = positions.shape[:2]
        n_dirs = 6 * n_nodes
        stiffness = self.stiffness[element_index]
        s, b = self._strain_and_jacobian(positions, rotations, element_index, time_s)
        material = np.swapaxes(b, 1, 2) @ (stiffness @ b)     # B^T C B (a three-operand einsum is ~50x slower)
        stress = np.einsum("bst,bt->bs", stiffness, s)

        steps = _steps(positions, n_dirs)
        is_rotation = np.tile(np.r_[np.zeros(3), np.ones(3)], n_nodes).astype(bool)
        differenced = np.flatnonzero(is_rotation) if self.linear_in_positions else np.arange(n_dirs)
        n_diff = differenced.size
        unit = np.tile(np.eye(n_dirs)[differenced], (batch, 1)) * steps[:, differenced].reshape(-1, 1)
        repeated_index = np.repeat(element_index, n_diff)
        repeated_stress = np.repeat(stress, n_diff, axis=0)

        def stressed_b(sign):
            moved = perturb_configuration(
                np.repeat(positions, n_diff, axis=0), np.repeat(rotations, n_diff, axis=0), sign * unit
            )
            b_moved = self._jacobian(*moved, repeated_index, time_s)
            return np.einsum("bsi,bs->bi", b_moved, repeated_stress)

        if self.closed_form_jacobian is not None:
            # complex step of B^T sigma: exp(skew(i h e)) = I + i h skew(e) exactly to rounding
            directions = np.tile(np.eye(n_dirs)[differenced], (batch, 1)) * (1j * COMPLEX_STEP)
            moved = (np.repeat(positions, n_diff, axis=0) + directions.reshape(-1, n_nodes, 6)[..., :3],
                     np.repeat(rotations, n_diff, axis=0)
                     + skew(directions.reshape(-1, n_nodes, 6)[..., 3:]) @ np.repeat(rotations, n_diff, axis=0))
            if self.strain_and_transposed_jacobian is not None:             # B^T sigma without B
                _, transposed = self.strain_and_transposed_jacobian(*moved, repeated_index, time_s)
                difference = transposed(repeated_stress).imag / COMPLEX_STEP
            else:
                b_moved = self.closed_form_jacobian(*moved, repeated_index, time_s)
                difference = np.einsum("bsi,bs->bi", b_moved, repeated_stress).imag / COMPLEX_STEP
        else:
            difference = (stressed_b(1.0) - stressed_b(-1.0)) / (2.0 * steps[:, differenced].reshape(-1, 1))
        geometric = np.zeros((batch, n_dirs, n_dirs))
        geometric[:, :, differenced] = difference.reshape(batch, n_diff, n_dirs).transpose(0, 2, 1)
        if self.linear_in_positions:
            translation = np.flatnonzero(~is_rotation)
            geometric[:, differenced[:, None], translation] = np.swapaxes(
                geometric[:, translation[:, None], differenced], 1, 2)
        return material + geometric

    def as_term(self):
        return ForceTerm(self.force, uses_rates=False, complex_analytic=False, tangent=self.tangent)
