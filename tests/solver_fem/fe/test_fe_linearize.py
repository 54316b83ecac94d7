"""Linearization: assembled tangents against checked central differences of the residual; constraint elimination."""

import numpy as np
import pytest

from solver_fem.fe.bodies import RigidBodies
from solver_fem.fe.connectors import Connectors, hinge
from solver_fem.fe.linearize import LinearizationError, linearize
from solver_fem.fe.model import Model
from solver_fem.fe.static import solve_static


def _spinning_blade(cantilever):
    """A twisted, offset, pre-stressed blade in a rotating frame, with a tip body on a bearing."""
    model, nodes = cantilever(
        1, 1.0, frame_speed_rad_per_s=6.0, axial_stiffness=1e3, torsion_stiffness=0.5, chord_bending_stiffness=8.0,
        flap_inertia_per_length=2e-3, chord_inertia_per_length=5e-3, center_of_mass_offset_chord=0.02,
        elastic_axis_offset_chord=-0.01, elastic_axis_offset_flap=0.005,
    )
    frame = model.node_frames[nodes[-1]]
    tip = model.add_nodes([[1.0, 0.0, 0.0]], frame=frame)
    model.add(RigidBodies(tip, 0.1, np.diag([1e-3, 2e-3, 3e-3]), [0.0, 0.05, 0.0]))
    model.add(Connectors(model, [[nodes[-1], tip[0]]], [np.inf, 50.0, 60.0, 2.0, np.inf, 4.0],
                         damping=[0.0, 0.1, 0.0, 0.02, 0.0, 0.0]))
    return model


def test_tangent_matrices_match_checked_central_differences(cantilever):
    # About the spinning equilibrium, then with nonzero rates and rate
    # derivatives (so Coriolis, gyroscopic and constraint-force terms are all
    # active). The perturbation path differences the full residual at two
    # steps and refuses results that disagree by more than 1e-5; its own
    # truncation error is ~1e-10 relative (measured agreement 1e-11), so the
    # two paths must agree to 1e-8 of each matrix's largest entry. (This test
    # caught a wrong composition of complex steps on finite rotations in the
    # constraint-force stiffness, an error of 2e-6.)
    model = _spinning_blade(cantilever)
    state = solve_static(model)
    rng = np.random.default_rng(3)
    moving = state.copy()
    moving.velocities = 0.1 * rng.standard_normal(model.n_dofs)
    moving.accelerations = 0.1 * rng.standard_normal(model.n_dofs)
    for linearization_state in (state, moving):
        exact = linearize(model, linearization_state, method="tangent")
        numerical = linearize(model, linearization_state, method="perturbation")
        for kind in ("mass", "damping", "stiffness"):
            a, b = getattr(exact, kind), getattr(numerical, kind)
            assert np.abs(a - b).max() <= 1e-8 * np.abs(a).max(), kind


def test_spinning_blade_has_gyroscopic_coupling(cantilever):
    # At the spinning equilibrium the damping matrix (no dampers but the
    # connector's) carries the Coriolis terms 2 m Omega: its skew part is
    # nonzero, while the mass matrix is symmetric (to rounding).
    model = _spinning_blade(cantilever)
    lin = linearize(model, solve_static(model))
    skew_part = 0.5 * (lin.damping - lin.damping.T)
    assert np.abs(skew_part).max() > 1e-3
    assert np.abs(lin.mass - lin.mass.T).max() < 1e-12 * np.abs(lin.mass).max()


def test_step_size_check_refuses_inconsistent_differences(cantilever):
    # A tolerance of zero cannot be met by two different steps: the check
    # must refuse rather than return a matrix silently.
    model, _ = cantilever(1, 1.0)
    with pytest.raises(LinearizationError, match="step-size check"):
        linearize(model, model.initial_state(), method="perturbation", step_check_tolerance=0.0)


def test_constraints_are_eliminated_onto_physical_dofs():
    # A hinge (5 rigid components) between a fixed node and a body leaves one
    # independent DOF, and it is one of the body's own DOFs (rotation about
    # the hinge axis y: DOF 6 + 4), not a mixture.
    model = Model()
    ground = model.add_nodes([[0.0, 0.0, 0.0]])
    body = model.add_nodes([[0.0, 0.0, 0.0]])
    model.add(RigidBodies(body, 1.0, np.eye(3), [1.0, 0.0, 0.0]))
    model.add(hinge(model, ground[0], body[0], [0.0, 1.0, 0.0], stiffness=3.0))
    model.fix(ground)
    lin = linearize(model, model.initial_state())
    assert list(lin.dofs) == [10]
    np.testing.assert_allclose(lin.basis[6:12, 0], [0.0, 0.0, 0.0, 0.0, 1.0, 0.0], atol=1e-14)
    # The single equation: (J_y + m l^2) theta'' + k theta = 0.
    assert lin.mass[0, 0] == pytest.approx(2.0, rel=1e-12)
    assert lin.stiffness[0, 0] == pytest.approx(3.0, rel=1e-12)
