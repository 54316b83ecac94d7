"""Global residual, tangent matrices and constraint equations assembled from element groups.

For each group: gather its nodes' frame-relative states once, evaluate every
force term for all elements (and, for tangents, all perturbation directions)
in one vectorized call, then scatter all element vectors and matrices into
the global arrays with one sparse COO build (duplicates summed).

Constraints (rigid connector components, super-element attachments) are
equations g(q) = 0 with Lagrange multipliers: the residual gains G^T lambda
and the stiffness the derivative of G^T lambda at fixed lambda, which is the
geometric stiffness of the constraint forces. Nothing is penalized.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp

from solver_fem.fe.differentiation import COMPLEX_STEP, RELATIVE_STEP, batched_jacobian
from solver_fem.fe.kinematics import FrameBlock

if TYPE_CHECKING:
    from collections.abc import Sequence

    from solver_fem.fe.model import Model, State
    from solver_fem.fe.protocols import ElementGroup


@dataclass
class Evaluation:
    """Residual and its derivatives at one state, over all DOFs (fixed ones included).

    residual = internal + inertial - applied + G^T lambda; stiffness,
    damping and mass are its derivatives with respect to the configuration
    increment, the rates and the rate derivatives (stiffness includes the
    constraint-force term); constraint_values g and constraint_jacobian G.
    """

    residual: np.ndarray
    stiffness: sp.csr_matrix
    damping: sp.csr_matrix
    mass: sp.csr_matrix
    constraint_values: np.ndarray
    constraint_jacobian: sp.csr_matrix


def _element_steps(model, group):
    """Central-difference steps per element DOF: element size for translations, 1 for the rest."""
    reference = model.reference_positions[group.node_ids]
    size = np.max(np.linalg.norm(reference[:, :, None] - reference[:, None, :], axis=-1), axis=(1, 2))
    overall = np.ptp(model.reference_positions, axis=0).max() if model.n_nodes > 1 else 1.0
    size = np.where(size > 0.0, size, overall if overall > 0.0 else 1.0)
    n_nodes = group.node_ids.shape[1]
    per_node = np.concatenate([np.ones(3), np.zeros(3)])
    translation = np.tile(per_node, n_nodes)
    scale = translation[None, :] * size[:, None] + (1.0 - translation[None, :])
    scalars = np.ones((group.node_ids.shape[0], group.scalar_ids.shape[1]))
    return RELATIVE_STEP * np.concatenate([scale, scalars], axis=1)


class _Scatter:
    """Collects element vectors and matrices, then builds the global arrays once."""

    def __init__(self, n_dofs):
        self.n_dofs = n_dofs
        self.vector = np.zeros(n_dofs)
        self.rows, self.cols, self.values = {}, {}, {}

    def add_vector(self, dofs, values):
        self.vector += np.bincount(dofs.ravel(), weights=values.ravel(), minlength=self.n_dofs)

    def add_matrix(self, name, row_dofs, col_dofs, values):
        rows = np.broadcast_to(row_dofs[:, :, None], values.shape)
        cols = np.broadcast_to(col_dofs[:, None, :], values.shape)
        self.rows.setdefault(name, []).append(rows.ravel())
        self.cols.setdefault(name, []).append(cols.ravel())
        self.values.setdefault(name, []).append(values.ravel())

    def matrix(self, name, n_rows=None):
        shape = (self.n_dofs if n_rows is None else n_rows, self.n_dofs)
        if name not in self.rows:
            return sp.csr_matrix(shape)
        return sp.coo_matrix(
            (np.concatenate(self.values[name]), (np.concatenate(self.rows[name]), np.concatenate(self.cols[name]))),
            shape=shape,
        ).tocsr()


def _unperturbed(block, element_index, with_rates):
    """The block's unperturbed inertial kinematics of all its elements (element_index = arange), computed once
    per block and kind (with or without rates) and shared by every term, tangent and constraint of the group."""
    cache = block.__dict__.setdefault("_unperturbed_kinematics", {})
    if with_rates not in cache:
        cache[with_rates] = block.to_inertial(element_index, with_rates=with_rates)
    return cache[with_rates]


def _term_in_frame(block, term):
    """The term as a function of frame-relative perturbations, returning frame-coordinate forces (dq, dv, da
    None and element_index all elements: the unperturbed kinematics, shared)."""
    def evaluate_term(dq, dv, da, element_index, unperturbed=False):
        if term.frame_function is not None:
            return term.frame_function(block, element_index, dq, dv, da)
        if unperturbed:
            kinematics = _unperturbed(block, element_index, term.uses_rates)
        else:
            kinematics = block.to_inertial(element_index, dq, dv, da, with_rates=term.uses_rates)
        return block.to_frame(element_index, term.function(kinematics, element_index))

    return evaluate_term


TANGENT_KINDS = ("stiffness", "damping", "mass")


def _add_force_terms(scatter, group, block, dofs, steps, tangents, kinds_wanted=TANGENT_KINDS):
    n_elements, n_dofs_e = dofs.shape
    all_elements = np.arange(n_elements)
    for term in group.terms:
        evaluate_term = _term_in_frame(block, term)
        scatter.add_vector(dofs, evaluate_term(None, None, None, all_elements, unperturbed=True).real)
        if not tangents:
            continue
        kinds = ("stiffness",)
        if term.uses_rates:
            kinds = TANGENT_KINDS if term.uses_rate_derivatives else TANGENT_KINDS[:2]
        if term.frame_tangents is not None:
            exact = term.frame_tangents(_unperturbed(block, all_elements, True), all_elements)
            for kind, matrix in exact.items():
                if kind in kinds_wanted:
                    scatter.add_matrix(kind, dofs, dofs, matrix)
            continue
        if term.tangent is not None:
            exact = term.tangent(_unperturbed(block, all_elements, False), all_elements)
            scatter.add_matrix("stiffness", dofs, dofs, block.matrix_to_frame(all_elements, exact))
            kinds = kinds[1:]
        kinds = [kind for kind in kinds if kind in kinds_wanted]
        for kind in kinds:
            def perturbed(delta, element_index, kind=kind, evaluate_term=evaluate_term):
                arguments = {"stiffness": (delta, None, None), "damping": (None, delta, None),
                             "mass": (None, None, delta)}[kind]
                return evaluate_term(*arguments, element_index)

            jacobian = batched_jacobian(perturbed, n_elements, n_dofs_e, steps, term.complex_analytic)
            scatter.add_matrix(kind, dofs, dofs, jacobian)


def _group_constraint_jacobian(group, block, dq, element_index):
    """G of a constraint group's elements at a perturbation dq (None: unperturbed), in frame coordinates: from
    the group's closed form (complex-analytic, inertial increments mapped by the nodes' frames) or by complex
    step of its constraint function."""
    n_per = group.constraints_per_element
    closed_form = getattr(group, "constraint_derivative", None)
    if closed_form is not None:
        if group.scalar_ids.shape[1]:
            raise ValueError("closed-form constraint derivatives are for node-only groups")
        kinematics = (_unperturbed(block, element_index, False) if dq is None
                      else block.to_inertial(element_index, dq, with_rates=False))
        inertial = closed_form(kinematics, element_index)
        per_node = inertial.reshape(inertial.shape[0], n_per, -1, 3)
        frames = np.repeat(block.frame_orientations[element_index], 2, axis=1)   # translation, rotation blocks
        return np.einsum("bcki,bkij->bckj", per_node, frames).reshape(inertial.shape)
    n_dofs_e = block.element_dof_count
    batch = element_index.shape[0]
    directions = (1j * COMPLEX_STEP) * np.eye(n_dofs_e)
    base = np.zeros((batch, n_dofs_e)) if dq is None else dq
    perturbed = (base[:, None, :] + directions[None]).reshape(-1, n_dofs_e)
    kinematics = block.to_inertial(np.repeat(element_index, n_dofs_e), perturbed, with_rates=False)
    values = group.constraint(kinematics, np.repeat(element_index, n_dofs_e)).imag / COMPLEX_STEP
    return values.reshape(batch, n_dofs_e, n_per).transpose(0, 2, 1)


def _add_constraints(scatter, constraint_scatter, constraint_values, group, block, dofs, steps,
                     multipliers, first_row, tangents):
    """g, G, G^T lambda and (with tangents) d(G^T lambda)/dq at fixed lambda for one group.

    G comes from the group's closed form or a complex step (constraints are complex-analytic); the lambda
    term's derivative is a complex step of the closed form, or else a central difference of the complex-step
    G, whose truncation error scales with the multipliers, like a geometric stiffness.
    """
    n_elements, n_dofs_e = dofs.shape
    n_per = group.constraints_per_element
    all_elements = np.arange(n_elements)
    rows = first_row + np.arange(n_elements * n_per).reshape(n_elements, n_per)
    multipliers = multipliers.reshape(n_elements, n_per)
    kinematics = _unperturbed(block, all_elements, False)
    constraint_values[rows.ravel()] = group.constraint(kinematics, all_elements).real.ravel()
    jacobian_g = _group_constraint_jacobian(group, block, None, all_elements).real
    constraint_scatter.add_matrix("G", rows, dofs, jacobian_g)
    scatter.add_vector(dofs, np.einsum("eci,ec->ei", jacobian_g, multipliers))
    if tangents:
        def constraint_force(dq, element_index):
            return np.einsum("bci,bc->bi", _group_constraint_jacobian(group, block, dq, element_index),
                             multipliers[element_index])

        closed_form = getattr(group, "constraint_derivative", None) is not None
        scatter.add_matrix("stiffness", dofs, dofs, batched_jacobian(constraint_force, n_elements, n_dofs_e,
                                                                     steps, closed_form))


def constraint_jacobian(model: Model, state: State) -> sp.csr_matrix:
    """G alone (sparse, n_constraints x n_dofs): the constraint groups' Jacobians, nothing else assembled."""
    scatter = _Scatter(model.n_dofs)
    frame_data = FrameBlock.frame_data(model, state.time_s)
    for group, first, count in model.constraint_rows:
        block = FrameBlock.gather(model, state, group, frame_data)
        dofs = block.element_dofs(model, group)
        elements = np.arange(dofs.shape[0])
        rows = first + np.arange(count).reshape(dofs.shape[0], -1)
        scatter.add_matrix("G", rows, dofs, _group_constraint_jacobian(group, block, None, elements).real)
    return scatter.matrix("G", n_rows=model.n_constraints)


def evaluate(model: Model, state: State, tangents: bool = True, kinds: Sequence[str] = TANGENT_KINDS,
             groups: Sequence[ElementGroup] | None = None) -> Evaluation:
    """Evaluation of the model at state (tangent matrices only if tangents, and of those only the kinds
    asked for: a static Newton iteration needs the stiffness alone; the others are then zero). groups, if
    given, restricts it to those element groups (the others contribute nothing, their constraint rows stay
    zero): how a load that changes one group changes the residual."""
    scatter = _Scatter(model.n_dofs)
    constraint_scatter = _Scatter(model.n_dofs)
    constraint_values = np.zeros(model.n_constraints)
    rows_of = {id(group): (first, count) for group, first, count in model.constraint_rows}
    frame_data = FrameBlock.frame_data(model, state.time_s)
    for group in model.groups if groups is None else groups:
        block = FrameBlock.gather(model, state, group, frame_data)
        dofs = block.element_dofs(model, group)
        steps = model.group_cache(group, "steps", partial(_element_steps, model, group)) if tangents else None
        _add_force_terms(scatter, group, block, dofs, steps, tangents, kinds)
        if id(group) in rows_of:
            first, count = rows_of[id(group)]
            _add_constraints(scatter, constraint_scatter, constraint_values, group, block, dofs, steps,
                             state.multipliers[first : first + count], first, tangents)
    empty = None if tangents else sp.csr_matrix((model.n_dofs, model.n_dofs))
    return Evaluation(
        residual=scatter.vector,
        stiffness=scatter.matrix("stiffness") if tangents else empty,
        damping=scatter.matrix("damping") if tangents else empty,
        mass=scatter.matrix("mass") if tangents else empty,
        constraint_values=constraint_values,
        constraint_jacobian=constraint_scatter.matrix("G", n_rows=model.n_constraints),
    )
