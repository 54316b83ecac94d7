"""Mass, damping and stiffness matrices about any state, reduced to independent DOFs; eigen-analysis.

The perturbation coordinates are p = (dx, dtheta) of every free DOF in its
node's frame, with the configuration exp(skew(dtheta)) R. Their rates differ
from __future__ import annotations

from the angular velocity perturbation when the node already turns
(omega = omega_0 + dtheta' - omega_0 x dtheta, to first order), which adds
-skew(omega_0) and -skew(alpha_0) terms; about a state at rest in its frame
(steady trim in a rotating frame) they vanish.

Constraints are eliminated, not penalized: a pivoted QR of the constraint
Jacobian G picks dependent DOFs, and the independent DOFs (a subset of the
physical ones, so they keep their meaning: blade DOFs stay blade DOFs in
their frame) parameterize the linearized constraint surface,
p = T z with G T = 0.

method="tangent" uses the assembled tangents; method="perturbation"
differentiates the residual itself by central differences at two step
sizes and refuses the result if they disagree (the step-size check).
"""

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la

from solver_fem.fe.assembly import evaluate
from solver_fem.fe.differentiation import RELATIVE_STEP
from solver_fem.fe.model import DOFS_PER_NODE, Model, State
from solver_fem.fe.rotations import skew


@dataclass
class Linearization:
    """M z'' + C z' + K z = 0 over independent DOFs z.

    dofs: global DOF index of each z; basis: (n_dofs, n_z) map from z to the
    perturbation of all DOFs (zero on fixed DOFs, dependent DOFs from the
    constraints).
    """

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    dofs: np.ndarray
    basis: np.ndarray


@dataclass
class Eigensolution:
    """Finite eigenvalues (1/s) with frequency_hz = |Im|/2pi and damping_ratio = -Re/|lambda|.

    modes: (n_dofs, n_roots) eigenvectors over all DOFs, columns matching
    eigenvalues; sorted by frequency, roots with negative imaginary part
    dropped (real roots kept).
    """

    eigenvalues: np.ndarray
    frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    modes: np.ndarray


class LinearizationError(RuntimeError):
    """The perturbation derivatives failed the step-size check."""


def _rate_transport(model, state):
    """-skew(omega_0) and -skew(alpha_0) on every node's rotational block (dense)."""
    n = model.n_dofs
    rotational = model.node_dofs(np.arange(model.n_nodes))[:, 3:]
    rows, cols = rotational[:, :, None], rotational[:, None, :]
    omega_term, alpha_term = np.zeros((n, n)), np.zeros((n, n))
    omega_term[rows, cols] = -skew(state.velocities[rotational])
    alpha_term[rows, cols] = -skew(state.accelerations[rotational])
    return omega_term, alpha_term


def _perturbed_state(state, kind, dof, amount):
    moved = state.copy()
    if kind == "stiffness":
        increment = np.zeros(state.velocities.shape[0])
        increment[dof] = amount
        moved = state.displaced(increment)
    elif kind == "damping":
        moved.velocities[dof] += amount
    else:
        moved.accelerations[dof] += amount
    return moved


def _perturbation_matrices(model, state, free, step):
    """Central differences of the residual over each free DOF, for the three kinds."""
    size = np.ptp(model.reference_positions, axis=0).max() if model.n_nodes > 1 else 1.0
    scale = np.ones(model.n_dofs)
    translation = ((np.arange(model.n_dofs) % DOFS_PER_NODE < 3)
                   & (np.arange(model.n_dofs) < DOFS_PER_NODE * model.n_nodes))
    scale[translation] = size if size > 0.0 else 1.0
    matrices = {}
    for kind in ("stiffness", "damping", "mass"):
        matrix = np.zeros((model.n_dofs, model.n_dofs))
        for dof in free:
            amount = step * scale[dof]
            plus = evaluate(model, _perturbed_state(state, kind, dof, amount), tangents=False).residual
            minus = evaluate(model, _perturbed_state(state, kind, dof, -amount), tangents=False).residual
            matrix[:, dof] = (plus - minus) / (2.0 * amount)
        matrices[kind] = matrix
    return matrices


def _independent_basis(constraint_jacobian, free, n_dofs):
    """Basis T of the null space of G over the free DOFs, identity on the independent DOFs."""
    g = constraint_jacobian[:, free]
    n_c = g.shape[0]
    basis = np.zeros((n_dofs, len(free) - n_c))
    if n_c == 0:
        basis[free, :] = np.eye(len(free))
        return free, basis
    _, r, pivots = la.qr(g, pivoting=True)
    rank = int(np.sum(np.abs(np.diag(r)) > 1e-12 * np.abs(r[0, 0])))
    if rank < n_c:
        raise LinearizationError(f"redundant constraints: rank {rank} of {n_c} equations")
    dependent, independent = pivots[:n_c], np.sort(pivots[n_c:])
    reduced = np.zeros((len(free), len(independent)))
    reduced[independent, np.arange(len(independent))] = 1.0
    reduced[dependent] = -np.linalg.solve(g[:, dependent], g[:, independent])
    basis[free] = reduced
    return free[independent], basis


def linearize(model: Model, state: State, method: str = "tangent",
              step_check_tolerance: float = 1e-5) -> Linearization:
    """Linearization of the model's equations about state.

    step_check_tolerance (perturbation method): the largest allowed
    difference between the derivatives at steps s and 2 s, relative to the
    largest entry of each matrix; central-difference truncation error grows
    by 4 from s to 2 s, so a larger difference means the step is outside the
    range where the difference quotient is the derivative.
    """
    ev = evaluate(model, state, tangents=(method == "tangent"))
    free = model.free_dofs
    if method == "tangent":
        stiffness = ev.stiffness.toarray()
        damping = ev.damping.toarray()
        mass = ev.mass.toarray()
    elif method == "perturbation":
        fine = _perturbation_matrices(model, state, free, RELATIVE_STEP)
        coarse = _perturbation_matrices(model, state, free, 2.0 * RELATIVE_STEP)
        for kind in fine:
            scale = max(np.abs(fine[kind]).max(), 1e-300)
            difference = np.abs(fine[kind] - coarse[kind]).max() / scale
            if difference > step_check_tolerance:
                raise LinearizationError(f"{kind}: step-size check failed, relative change {difference:.2e}")
        stiffness, damping, mass = fine["stiffness"], fine["damping"], fine["mass"]
    else:
        raise ValueError(f"method must be 'tangent' or 'perturbation', not {method!r}")

    omega_term, alpha_term = _rate_transport(model, state)
    stiffness = stiffness + damping @ omega_term + mass @ alpha_term
    damping = damping + mass @ omega_term

    dofs, basis = _independent_basis(ev.constraint_jacobian.toarray(), free, model.n_dofs)
    return Linearization(
        mass=basis.T @ mass @ basis,
        damping=basis.T @ damping @ basis,
        stiffness=basis.T @ stiffness @ basis,
        dofs=dofs,
        basis=basis,
    )


def _undamped_symmetric_roots(linearization):
    """(eigenvalues, vectors) of K phi = w^2 M phi via eigh(M, K), or None if not applicable.

    For symmetric undamped systems with positive-definite K this is far more
    accurate than the state-space QZ (it never forms the huge-over-tiny
    ratios of stiff, nearly massless DOFs); the roots are +/- i w.
    """
    k, m, c = linearization.stiffness, linearization.mass, linearization.damping
    symmetric = np.allclose(k, k.T, rtol=0, atol=1e-12 * np.abs(k).max()) and np.allclose(m, m.T)
    if np.any(c) or not symmetric:
        return None
    try:
        inverse_squares, vectors = la.eigh(m, k)
    except la.LinAlgError:
        return None
    positive = inverse_squares > 1e-14 * inverse_squares.max()
    omega = 1.0 / np.sqrt(inverse_squares[positive])
    return 1j * omega, vectors[:, positive]


def eigensolution(linearization: Linearization) -> Eigensolution:
    """Eigenvalues of the linearized system (generalized problem: massless DOFs allowed)."""
    roots = _undamped_symmetric_roots(linearization)
    if roots is None:
        n = linearization.mass.shape[0]
        eye, zero = np.eye(n), np.zeros((n, n))
        a = np.block([[zero, eye], [-linearization.stiffness, -linearization.damping]])
        b = np.block([[eye, zero], [zero, linearization.mass]])
        (alpha, beta), vectors = la.eig(a, b, homogeneous_eigvals=True)
        # Massless DOFs give infinite roots, which QZ returns as beta ~ 0
        # (often as huge finite numbers); beyond 1e12 1/s nothing structural
        # remains, so those are dropped.
        finite = np.abs(beta) > 1e-12 * np.abs(alpha)
        values = np.where(finite, alpha / np.where(finite, beta, 1.0), np.inf)
        keep = finite & (values.imag >= -1e-9 * np.maximum(np.abs(values), 1.0))
        values, vectors = values[keep], vectors[:n, keep]
    else:
        values, vectors = roots
    order = np.lexsort((values.real, np.abs(values.imag)))
    values, vectors = values[order], vectors[:, order]
    magnitude = np.abs(values)
    safe = np.where(magnitude > 0.0, magnitude, 1.0)
    return Eigensolution(
        eigenvalues=values,
        frequency_hz=np.abs(values.imag) / (2.0 * np.pi),
        damping_ratio=np.where(magnitude > 0.0, -values.real / safe, 0.0),
        modes=linearization.basis @ vectors,
    )
