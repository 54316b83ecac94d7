"""Newton-iteration pieces shared by the static and time-integration solvers: settings, linear solve, convergence.

Each iteration solves the saddle-point system

    [ S   G^T ] [ du      ]     [ r ]
    [ G   0   ] [ dlambda ] = - [ g ]

over the free DOFs (fixed DOFs are eliminated by dropping their rows and
columns), with S the iteration matrix the caller builds. Convergence is
declared on the increment: the largest of (translational correction over
the model size, rotational correction in radians, scalar correction) below
NewtonSettings.increment_tolerance. Failure raises ConvergenceError, which
carries the iteration count and the residual norm; nothing fails silently.
"""

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from solver_fem.fe.model import DOFS_PER_NODE


@dataclass(frozen=True)
class NewtonSettings:
    """increment_tolerance: dimensionless (see module docstring); max_iterations per solve.

    max_rotation_increment_rad: largest nodal rotation one static Newton
    iteration may apply (larger steps are scaled down, see static.py); half a
    radian keeps the iterate where the linearization of a rotation is still
    roughly right (sin 0.5 = 0.96 * 0.5).
    tangent_update (time integration): "iteration" is full Newton; "step"
    builds the iteration matrix at each step's first iteration and reuses
    it within the step (modified Newton); "when_slow" keeps it across steps
    and rebuilds it only when an iteration shrinks the increment by less
    than a factor slow_contraction, which suits motion that changes slowly
    in its frame (a rotor near trim). Reuse converges linearly but each
    reused iteration costs only a residual.
    """

    increment_tolerance: float = 1e-10
    max_iterations: int = 25
    max_rotation_increment_rad: float = 0.5
    tangent_update: str = "iteration"
    slow_contraction: float = 0.2

    def __post_init__(self):
        if self.tangent_update not in ("iteration", "step", "when_slow"):
            raise ValueError(f"tangent_update must be 'iteration', 'step' or 'when_slow', not {self.tangent_update!r}")


class ConvergenceError(RuntimeError):
    """Newton did not converge; iterations and residual_norm say how far it got."""

    def __init__(self, message, iterations, residual_norm):
        super().__init__(f"{message} after {iterations} iterations (residual norm {residual_norm:.3e})")
        self.iterations = iterations
        self.residual_norm = residual_norm


def increment_size(model, increment):
    """Dimensionless size of a global increment: translations over the model size, plus the rest."""
    n_node_dofs = DOFS_PER_NODE * model.n_nodes
    node = increment[:n_node_dofs].reshape(-1, DOFS_PER_NODE)
    size = np.ptp(model.reference_positions, axis=0).max() if model.n_nodes > 1 else 1.0
    size = size if size > 0.0 else 1.0
    parts = [np.abs(node[:, :3]).max(initial=0.0) / size, np.abs(node[:, 3:]).max(initial=0.0),
             np.abs(increment[n_node_dofs:]).max(initial=0.0)]
    return max(parts)


class SaddlePointFactorization:
    """The sparse LU of the saddle-point matrix over the free DOFs, kept for reuse (modified Newton)."""

    def __init__(self, iteration_matrix, constraint_jacobian, free):
        s = iteration_matrix[free][:, free]
        g = constraint_jacobian[:, free]
        n_c = g.shape[0]
        # constraint rows scaled to the iteration matrix (multipliers unscaled on the way out): a very stiff
        # model (EA = 1e12) otherwise meets rows of order one in the pivoting, and the solve loses its digits
        largest_g = abs(g).max() if n_c else 0.0
        self._constraint_scale = abs(s).max() / largest_g if n_c and largest_g > 0.0 else 1.0
        g = self._constraint_scale * g
        system = sp.bmat([[s, g.T], [g, sp.csr_matrix((n_c, n_c))]], format="csc") if n_c else s.tocsc()
        self.free = free
        self.n_dofs = iteration_matrix.shape[0]
        try:
            self._lu = spla.splu(system)
        except RuntimeError as exc:            # exactly singular
            raise ConvergenceError(f"singular iteration matrix ({exc})", 0, float("nan")) from exc

    def solve(self, residual, constraint_values):
        """(du over all DOFs, dlambda)."""
        rhs = -np.concatenate([residual[self.free], self._constraint_scale * constraint_values])
        solution = self._lu.solve(rhs)
        if not np.all(np.isfinite(solution)):
            raise ConvergenceError("singular iteration matrix", 0, float(np.linalg.norm(rhs)))
        du = np.zeros(self.n_dofs)
        du[self.free] = solution[: len(self.free)]
        return du, self._constraint_scale * solution[len(self.free):]


def solve_saddle_point(iteration_matrix, constraint_jacobian, residual, constraint_values, free):
    """(du over all DOFs, dlambda) from the saddle-point system restricted to free DOFs."""
    return SaddlePointFactorization(iteration_matrix, constraint_jacobian, free).solve(residual, constraint_values)
