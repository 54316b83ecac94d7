"""Jacobians by complex-step or central differences, vectorized over elements and directions.

A force term is a function of its elements' DOF perturbations (configuration
dq, rates dv, rate derivatives da). Its Jacobian with respect to each
perturbation is obtained by evaluating it once for every (element, direction)
pair in one batch:

- complex step, for terms that are complex-analytic in their inputs:
  J = Im f(x + i h e_j) / h, exact to rounding for any tiny h (no
  subtractive cancellation);
- central differences, for terms that are not (those that use a complex
  step internally, such as an energy gradient): J = (f(x + e_j s_j) -
  f(x - e_j s_j)) / 2 s_j with s_j = RELATIVE_STEP * scale_j, scale_j being
  the element's length for translations and 1 for rotations and scalars.
"""

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from solver_fem.fe.rotations import exp_map, skew

COMPLEX_STEP = 1e-30
# Cube root of machine epsilon balances O(s^2) truncation against
# O(eps / s) rounding in a central difference: both ~1e-11 relative.
RELATIVE_STEP = 6e-6


@dataclass(frozen=True)
class ForceTerm:
    """One contribution to an element group's residual.

    function(kinematics, element_index) returns inertial-frame generalized
    forces (batch, element_dof_count): per node (force, moment), then one per
    scalar. The residual convention is r = internal + inertial - applied, so
    r = 0 is equilibrium. uses_rates says whether it depends on rates or rate
    derivatives; complex_analytic whether a complex step differentiates it.
    tangent, if given, returns the term's exact inertial-frame stiffness
    (batch, n, n) for a term that depends on the configuration only, and is
    used instead of numerical differentiation. frame_tangents, if given,
    returns all of a term's exact derivatives at once, already in frame
    coordinates (the frame components of the force with respect to the
    frame-relative DOF increments, rates and rate derivatives): a dict with
    any of "stiffness", "damping", "mass", each (batch, n, n), missing kinds
    being zero. uses_rate_derivatives=False (with uses_rates) says the term
    depends on rates but not on their derivatives (no mass contribution).
    frame_function, if given, replaces function: frame_function(block, element_index, dq, dv, da) returns the
    frame components directly from the kinematics.FrameBlock and the perturbations (each None or (batch,
    element_dof_count)), for a term defined in frame coordinates (no round trip through inertial ones).
    """

    function: Callable | None
    uses_rates: bool
    complex_analytic: bool
    tangent: Callable | None = None
    frame_tangents: Callable | None = None
    uses_rate_derivatives: bool = True
    frame_function: Callable | None = None


def batched_jacobian(function, n_elements, n_inputs, steps, complex_analytic):
    """Jacobian (n_elements, n_outputs, n_inputs) of function(perturbation, element_index).

    function takes a perturbation array (batch, n_inputs) and the element
    index of each batch row and returns (batch, n_outputs); steps
    (n_elements, n_inputs) are the central-difference steps (unused for a
    complex step).
    """
    element_index = np.repeat(np.arange(n_elements), n_inputs)
    unit = np.tile(np.eye(n_inputs), (n_elements, 1))
    if complex_analytic:
        values = function(1j * COMPLEX_STEP * unit, element_index).imag / COMPLEX_STEP
    else:
        step = steps.reshape(-1, 1)
        plus = function(unit * step, element_index)
        minus = function(-unit * step, element_index)
        values = (plus - minus) / (2.0 * step)
    return values.reshape(n_elements, n_inputs, -1).transpose(0, 2, 1)


def perturb_configuration(positions, rotations, dq):
    """Node configurations moved by dq (batch, 6 * n_nodes): x + dx, exp(skew(dtheta)) R."""
    node_dq = dq.reshape(dq.shape[0], positions.shape[1], 6)
    return positions + node_dq[..., :3], exp_map(node_dq[..., 3:]) @ rotations


def configuration_jacobian(function, positions, rotations, element_index, time_s):
    """d function / d q by complex step, (batch, n_outputs, 6 * n_nodes).

    function(positions, rotations, element_index, time_s) -> (batch,
    n_outputs) must be complex-analytic; the configuration is perturbed in
    the coordinates the arrays are given in (inertial, for element
    kinematics).
    """
    batch, n_nodes = positions.shape[:2]
    n_dirs = 6 * n_nodes
    unit = (1j * COMPLEX_STEP) * np.eye(n_dirs).reshape(n_dirs, n_nodes, 6)
    moved_positions = (positions[:, None] + unit[None, :, :, :3]).reshape(-1, n_nodes, 3)
    # exp(skew(i h e)) = I + i h skew(e) up to h^2 = 1e-60: exact for a complex step.
    turned = rotations[:, None] + skew(unit[..., 3:])[None] @ rotations[:, None]
    moved_rotations = turned.reshape(-1, n_nodes, 3, 3)
    values = function(moved_positions, moved_rotations, np.repeat(element_index, n_dirs), time_s)
    return (values.imag / COMPLEX_STEP).reshape(batch, n_dirs, -1).transpose(0, 2, 1)
