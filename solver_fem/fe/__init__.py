"""Structural finite-element library of solver_fem: geometrically exact beams, bodies, joints, integration,
linearization.

The RCAS-style model is assembled from these pieces (see README.md in this
directory for the formulation and a worked example):

- Model, Frame, State (model.py): nodes with six DOFs in steadily rotating
  frames, scalar coordinates, fixed DOFs;
- BeamElements, BeamSection, BeamPointLoads, beam_nodes, element_connectivity
  (beam.py);
- RigidBodies (bodies.py); Connectors, bearing, hinge,
  constant_velocity_joint (connectors.py); AxialSprings (axial_spring.py);
  ModalSuperElement (superelement.py); NodalLoads (loads.py);
  LinearDamping (damping.py);
- evaluate, constraint_jacobian (assembly.py): residual, K, C, M, constraints; G alone;
- solve_static (static.py), integrate / GeneralizedAlpha /
  consistent_accelerations (integrator.py), NewtonSettings and
  ConvergenceError (newton.py);
- linearize, eigensolution (linearize.py); kinetic_energy, strain_energy
  (energy.py);
- ElementGroup, ConstraintGroup (protocols.py): the interface every element
  group offers Model.add and the assembly (node_ids, scalar_ids, terms; and
  the constraint equations).
"""

from solver_fem.fe.assembly import Evaluation, constraint_jacobian, evaluate
from solver_fem.fe.axial_spring import AxialSprings
from solver_fem.fe.beam import BeamElements, BeamPointLoads, BeamSection, beam_nodes, element_connectivity
from solver_fem.fe.bodies import RigidBodies
from solver_fem.fe.connectors import Connectors, bearing, constant_velocity_joint, driven_joint, hinge
from solver_fem.fe.damping import LinearDamping
from solver_fem.fe.energy import kinetic_energy, strain_energy
from solver_fem.fe.integrator import GeneralizedAlpha, consistent_accelerations, integrate
from solver_fem.fe.linearize import Eigensolution, Linearization, LinearizationError, eigensolution, linearize
from solver_fem.fe.loads import NodalLoads
from solver_fem.fe.model import DOFS_PER_NODE, Frame, Model, State
from solver_fem.fe.newton import ConvergenceError, NewtonSettings
from solver_fem.fe.protocols import ConstraintGroup, ElementGroup
from solver_fem.fe.static import solve_static
from solver_fem.fe.superelement import ModalSuperElement

__all__ = [
    "AxialSprings", "BeamElements", "BeamPointLoads", "BeamSection", "ConvergenceError", "Connectors",
    "ConstraintGroup", "DOFS_PER_NODE",
    "Eigensolution", "ElementGroup", "Evaluation", "Frame", "GeneralizedAlpha", "LinearDamping", "Linearization",
    "LinearizationError",
    "ModalSuperElement", "Model", "NewtonSettings", "NodalLoads", "RigidBodies", "State", "beam_nodes",
    "bearing", "consistent_accelerations", "constant_velocity_joint", "constraint_jacobian", "driven_joint",
    "eigensolution",
    "element_connectivity",
    "evaluate", "hinge", "integrate", "kinetic_energy", "linearize", "solve_static", "strain_energy",
]
