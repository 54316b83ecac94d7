"""Static (in a rotating frame: steady relative) equilibrium by Newton iteration with load stepping.

Rates and rate derivatives stay zero, so in a rotating frame the inertial
terms still supply the centrifugal loads: the result is the steady
equilibrium of a spinning structure. Applied loads (groups with a
load_factor attribute, e.g. NodalLoads) are ramped linearly over load_steps.

Newton steps whose largest rotational increment exceeds
NewtonSettings.max_rotation_increment_rad are scaled down to it (a trust
region on rotations): far from equilibrium, stiff extension and shear can
answer a large predicted rotation with a wild next iterate; near
equilibrium the limit is inactive and convergence is quadratic.
"""

from __future__ import annotations

import numpy as np

from solver_fem.fe.assembly import evaluate
from solver_fem.fe.model import DOFS_PER_NODE, Model, State
from solver_fem.fe.newton import ConvergenceError, NewtonSettings, increment_size, solve_saddle_point


def _rotation_limited_scale(model, du, limit_rad):
    node = du[: DOFS_PER_NODE * model.n_nodes].reshape(-1, DOFS_PER_NODE)
    largest = np.abs(node[:, 3:]).max(initial=0.0)
    return 1.0 if largest <= limit_rad else limit_rad / largest


def solve_static(model: Model, state: State | None = None, load_steps: int = 1,
                 settings: NewtonSettings = NewtonSettings()) -> State:
    """Equilibrium state, starting from state (default: the reference configuration)."""
    state = model.initial_state() if state is None else state.copy()
    state.velocities[:] = 0.0
    state.accelerations[:] = 0.0
    loads = [group for group in model.groups if hasattr(group, "load_factor")]
    free = model.free_dofs
    for step in range(1, load_steps + 1):
        for group in loads:
            group.load_factor = step / load_steps
        for iteration in range(1, settings.max_iterations + 1):  # noqa: B007 (the for-else reports it)
            ev = evaluate(model, state, kinds=("stiffness",))
            du, dlam = solve_saddle_point(ev.stiffness, ev.constraint_jacobian, ev.residual,
                                          ev.constraint_values, free)
            scale = _rotation_limited_scale(model, du, settings.max_rotation_increment_rad)
            state = state.displaced(scale * du)
            state.multipliers = state.multipliers + scale * dlam
            if scale == 1.0 and increment_size(model, du) <= settings.increment_tolerance:
                break
        else:
            residual = np.linalg.norm(np.concatenate([ev.residual[free], ev.constraint_values]))
            raise ConvergenceError(f"static equilibrium, load step {step}/{load_steps}", iteration, residual)
    return state
