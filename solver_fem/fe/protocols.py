"""The element-group interface of solver_fem.fe, declared: Model.add and the assembly (assembly.py) read these
attributes of every group (BeamElements, RigidBodies, Connectors, AxialSprings, ModalSuperElement, NodalLoads,
LinearDamping, BeamPointLoads, or a group of one's own)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol, runtime_checkable

import numpy as np

from solver_fem.fe.differentiation import ForceTerm


@runtime_checkable
class ElementGroup(Protocol):
    """A vectorized group of elements of one kind.

    node_ids: (elements, nodes per element) node ids; scalar_ids: (elements, scalars per element) scalar ids,
    shape (elements, 0) for a group without scalar coordinates; terms: the force terms of the group's residual,
    each evaluated for all elements at once (differentiation.ForceTerm)."""

    node_ids: np.ndarray
    scalar_ids: np.ndarray
    terms: Sequence[ForceTerm]


@runtime_checkable
class ConstraintGroup(ElementGroup, Protocol):
    """An element group that also holds constraint equations g(q) = 0, constraints_per_element per element,
    enforced with Lagrange multipliers. constraint(kinematics, element_index) returns g (elements,
    constraints_per_element), complex-analytic (its Jacobian is a complex step unless the group also has a
    closed-form constraint_derivative)."""

    constraints_per_element: int

    def constraint(self, kinematics, element_index: np.ndarray) -> np.ndarray: ...
