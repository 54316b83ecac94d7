"""Implicit generalized-alpha time integration (Chung-Hulbert) on the Lie group of node rotations.

Form of Arnold and Bruls (2007) / Bruls and Cardona (2010): the equations of
motion hold at t_{n+1}, with an algorithmic acceleration a:

    (1 - alpha_m) a_{n+1} + alpha_m a_n = (1 - alpha_f) vdot_{n+1} + alpha_f vdot_n
    v_{n+1} = v_n + h (1 - gamma) a_n + h gamma a_{n+1}
    q_{n+1} = q_n "+" u,  u = h v_n + h^2 (1/2 - beta) a_n + h^2 beta a_{n+1}

where "+" adds translations and scalars and composes rotations as
exp(skew(u_rot)) R_n (a finite rotation, not an additive angle update).
rho_infinity in [0, 1] sets the spectral radius at infinite frequency:
alpha_m = (2 rho - 1)/(rho + 1), alpha_f = rho/(rho + 1),
gamma = 1/2 - alpha_m + alpha_f, beta = (1 - alpha_m + alpha_f)^2 / 4, which
is second-order accurate and unconditionally stable for linear problems;
rho_infinity = 1 is the trapezoidal rule (no numerical dissipation).

Newton iterates on u with the iteration matrix
beta h^2 K + gamma h C + (1 - alpha_m)/(1 - alpha_f) M (scaled by beta h^2),
and on scaled constraint multipliers beta h^2 lambda (index-3 constraints).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg as la

from solver_fem.fe.assembly import evaluate
from solver_fem.fe.newton import ConvergenceError, NewtonSettings, SaddlePointFactorization, increment_size

if TYPE_CHECKING:
    from collections.abc import Callable

    from solver_fem.fe.model import Model, State


@dataclass(frozen=True)
class GeneralizedAlpha:
    """Chung-Hulbert parameters for a given spectral radius at infinite frequency."""

    rho_infinity: float = 1.0

    def __post_init__(self):
        if not 0.0 <= self.rho_infinity <= 1.0:
            raise ValueError(f"rho_infinity must lie in [0, 1], got {self.rho_infinity}")

    @property
    def alpha_m(self):
        return (2.0 * self.rho_infinity - 1.0) / (self.rho_infinity + 1.0)

    @property
    def alpha_f(self):
        return self.rho_infinity / (self.rho_infinity + 1.0)

    @property
    def gamma(self):
        return 0.5 - self.alpha_m + self.alpha_f

    @property
    def beta(self):
        return 0.25 * (1.0 - self.alpha_m + self.alpha_f) ** 2


def consistent_accelerations(model: Model, state: State) -> State:
    """State with rate derivatives (and multipliers) that satisfy the equations of motion.

    Solves M vdot + G^T lambda = -r(q, v, 0), G vdot = 0 (constraints at rest
    in the sense that their velocity-dependent acceleration term is taken as
    zero, true when the constrained nodes start from rest). With massless
    DOFs (e.g. beam rotations without section inertia) the system is
    singular: their equations are algebraic and leave their rate derivatives
    open, so the minimum-norm least-squares solution is taken (dense; this
    is done once per march).
    """
    start = state.copy()
    start.accelerations[:] = 0.0
    ev = evaluate(model, start)
    free = model.free_dofs
    g = ev.constraint_jacobian[:, free].toarray()
    n_c = g.shape[0]
    system = np.block([[ev.mass[free][:, free].toarray(), g.T], [g, np.zeros((n_c, n_c))]])
    rhs = -np.concatenate([ev.residual[free], np.zeros(n_c)])
    solution = la.lstsq(system, rhs)[0]
    dvdot = np.zeros(model.n_dofs)
    dvdot[free] = solution[: len(free)]
    multipliers = solution[len(free):]
    start.accelerations = dvdot
    start.multipliers = start.multipliers + multipliers
    return start


@dataclass
class StepStatistics:
    """Newton iterations taken by each step, and how many tangents were assembled."""

    iterations: list
    tangents: int


def integrate(model: Model, state: State, time_step_s: float, n_steps: int,
              scheme: GeneralizedAlpha = GeneralizedAlpha(1.0), settings: NewtonSettings = NewtonSettings(),
              observe: Callable[[State], None] | None = None) -> tuple[State, StepStatistics]:
    """March n_steps from state; returns (final state, StepStatistics).

    state.accelerations must be consistent (see consistent_accelerations).
    observe(state), if given, is called after every step.
    """
    h = time_step_s
    a_m, a_f, gamma, beta = scheme.alpha_m, scheme.alpha_f, scheme.gamma, scheme.beta
    free = model.free_dofs
    fixed = np.setdiff1d(np.arange(model.n_dofs), free)
    current = state.copy()
    algorithmic = current.accelerations.copy()
    statistics = StepStatistics([], 0)
    iteration_matrix = factorization = None
    for step in range(n_steps):
        v_n, vdot_n, a_n = current.velocities, current.accelerations, algorithmic

        def rates(u, v_n=v_n, vdot_n=vdot_n, a_n=a_n):
            a_next = (u - h * v_n - h * h * (0.5 - beta) * a_n) / (beta * h * h)
            v_next = v_n + h * (1.0 - gamma) * a_n + h * gamma * a_next
            vdot_next = ((1.0 - a_m) * a_next + a_m * a_n - a_f * vdot_n) / (1.0 - a_f)
            return a_next, v_next, vdot_next

        # Predictor: rate derivatives unchanged over the step.
        a_pred = (a_f * vdot_n + (1.0 - a_f) * vdot_n - a_m * a_n) / (1.0 - a_m)
        u = h * v_n + h * h * (0.5 - beta) * a_n + h * h * beta * a_pred
        u[fixed] = 0.0
        multipliers = current.multipliers.copy()
        previous_size, slow = np.inf, False
        for iteration in range(1, settings.max_iterations + 1):
            trial = current.displaced(u)
            trial.time_s = current.time_s + h
            _, trial.velocities, trial.accelerations = rates(u)
            trial.multipliers = multipliers
            fresh_tangent = (
                iteration_matrix is None
                or settings.tangent_update == "iteration"
                or (settings.tangent_update == "step" and iteration == 1)
                or (settings.tangent_update == "when_slow" and slow)
            )
            ev = evaluate(model, trial, tangents=fresh_tangent)
            if fresh_tangent:
                statistics.tangents += 1
                iteration_matrix = (beta * h * h) * ev.stiffness + (gamma * h) * ev.damping \
                    + ((1.0 - a_m) / (1.0 - a_f)) * ev.mass
                factorization = SaddlePointFactorization(iteration_matrix, ev.constraint_jacobian, free)
            du, dlam_scaled = factorization.solve(beta * h * h * ev.residual, ev.constraint_values)
            u = u + du
            multipliers = multipliers + dlam_scaled / (beta * h * h)
            size = increment_size(model, du)
            if size <= settings.increment_tolerance:
                break
            slow = size > settings.slow_contraction * previous_size
            previous_size = size
        else:
            residual = np.linalg.norm(np.concatenate([ev.residual[free], ev.constraint_values]))
            raise ConvergenceError(f"generalized-alpha step {step + 1} (t = {trial.time_s:.6g} s)",
                                   iteration, residual)
        current = current.displaced(u)
        current.time_s = trial.time_s
        algorithmic, current.velocities, current.accelerations = rates(u)
        current.multipliers = multipliers
        statistics.iterations.append(iteration)
        if observe is not None:
            observe(current)
    return current, statistics
