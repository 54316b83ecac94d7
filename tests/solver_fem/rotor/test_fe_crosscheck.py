"""Cross-check of the production rotor (assembled from solver_fem.fe elements) against the independent
minimal-coordinate oracle (tests/solver_fem/rotor/minimal_coordinate_rotor.py, the former production model).

Same physics, two formulations: fe nodes with six DOFs, rigid components as constraints eliminated with
explicit coordinates, assembled tangents, fe's generalized-alpha march; against hand-written rigid-body
dynamics in minimal coordinates, complex-step kinematics, central-difference linearization and its own
stepper. Compared: the rotating-frame eigenvalues of the rotor spinning in vacuum on a fixed shaft (single
and dual load path, both rotation directions), the zero-torque trim, and the coupled fixed-frame
eigenvalues with the airframe (rigid pylon and Table 3 modes).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from cases import resolve
from cases.results import coordinate_names
from solver_fem.damping import rotor_damping
from solver_fem.fe_rotor import build_fe_rotor
from solver_fem.stability import analyze_stability, state_space
from solver_fem.trim import quasi_static_predictor, set_flight, zero_torque_trim


def _finite_sorted(values):
    values = np.asarray(values)
    values = values[np.isfinite(values)]
    values = values[values.imag >= 0]
    return values[np.lexsort((values.real, np.round(values.imag, 6)))]


def _with(subcase, rotation=None, speeds=None):
    model = subcase.model
    if rotation is not None:
        model = dataclasses.replace(model, rotor=dataclasses.replace(model.rotor, rotation=rotation))
    if speeds is not None:
        model = dataclasses.replace(model, operating=dataclasses.replace(model.operating, speeds_kt=tuple(speeds)))
    return dataclasses.replace(subcase, model=model)


def _fe_rotating_matrices(subcase):
    """(M, K) of the fe rotor in vacuum, shaft held, hub-axes coordinates, at its feathering equilibrium."""
    held = build_fe_rotor(subcase, airframe="fixed")
    set_flight(held, subcase, 0.0, 0.0, aero=False)
    state, *_ = quasi_static_predictor(held, subcase, 0.0, 0.0, solve_collective=False)
    import solver_fem.fe as fe

    ev = fe.evaluate(held.model, state)
    basis = held.independent_basis(state, ev.constraint_jacobian, gimbal_in_hub_axes=True)
    return held, state, [basis.T @ getattr(ev, k).toarray() @ basis for k in ("mass", "damping", "stiffness")]


@pytest.mark.parametrize("name", ["fig03_single_load_path[delta3_deg=-15]", "fig04_dual_load_path[delta3_deg=-30]"])
@pytest.mark.parametrize("rotation", [1, -1])
def test_rotating_frame_eigenvalues_agree_with_the_minimal_coordinate_oracle(name, rotation, oracle):
    (subcase,) = resolve(name)
    subcase = _with(subcase, rotation=rotation)
    held, _, (m, c, k) = _fe_rotating_matrices(subcase)
    fe_roots = _finite_sorted(np.linalg.eigvals(state_space(m, c, k)))

    minimal = oracle.build_model(subcase, airframe="fixed")
    vacuum = oracle.Controls(collective_rad=0.0, airspeed_in_per_s=0.0, aero=False)
    x, _, _, _ = oracle.quasi_static_predictor(minimal, vacuum, solve_collective=False)
    mo, co, ko = oracle.rotating_rotor_matrices(minimal, oracle._full(minimal, x)[0], 0.0)
    ours = _finite_sorted(np.linalg.eigvals(state_space(mo, co, ko)))

    # 5 roots single (gimbal pair + 3 feathering), 17 dual; the fe model has 6 nodes and 31 or 19
    # constraint equations on the rotor, the oracle that many coordinates
    assert ours.size == fe_roots.size == minimal.rotor_dofs.size == held.n_coordinates
    # Two formulations of the same rigid-body physics; their linearizations differ by central-difference
    # and complex-step rounding (~1e-7 relative on the stiff bearing roots). 1e-5 of each root's magnitude.
    assert np.abs(ours - fe_roots).max() / np.abs(fe_roots).max() < 1e-5
    for a, b in zip(ours, fe_roots):
        assert abs(a - b) <= 1e-5 * abs(b) + 1e-6


def test_rotor_damping_frequencies_agree_with_the_oracle(oracle):
    # the in-vacuo rotating modes behind the 1 % structural damping, at a trim collective of 20 deg
    (subcase,) = resolve("fig04_dual_load_path[delta3_deg=-15]")
    held = build_fe_rotor(subcase, airframe="held")
    set_flight(held, subcase, 0.0, 0.0, aero=False)
    theta = math.radians(20.0)
    state, *_ = quasi_static_predictor(held, subcase, 0.0, theta, solve_collective=False)
    _, omega_fe = rotor_damping(held, state, 0.01)
    minimal = oracle.build_model(subcase)
    vacuum = oracle.Controls(collective_rad=theta, airspeed_in_per_s=0.0, aero=False)
    x, _, _, _ = oracle.quasi_static_predictor(minimal, vacuum, solve_collective=False)
    _, omega_min = oracle.rotor_damping_matrix(minimal, oracle._full(minimal, x)[0], theta, 0.01)
    # same symmetric eigenproblem in two coordinate sets; central-difference noise of the oracle ~1e-7
    assert np.sort(omega_fe) == pytest.approx(np.sort(omega_min), rel=1e-5, abs=1e-4)


@pytest.mark.parametrize("name,speed", [("fig03_single_load_path[delta3_deg=-15]", 120.0),
                                        ("fig04_dual_load_path[delta3_deg=-30]", 90.0),
                                        ("fig06_rigid_rotor_wing[rotor_mass_accounting=remove_lumped_mass]", 160.0)])
def test_trim_and_coupled_eigenvalues_agree_with_the_oracle(name, speed, oracle):
    (subcase,) = resolve(name)
    subcase = _with(subcase, speeds=[speed])
    held, free = build_fe_rotor(subcase, airframe="held"), build_fe_rotor(subcase)
    trim = zero_torque_trim(held, subcase, speed)
    stability = analyze_stability(held, free, subcase, trim, coordinate_names(subcase), speed)

    minimal = oracle.build_model(subcase)
    reference = oracle.zero_torque_trim(minimal, subcase, speed)
    controls = oracle.flight_controls(subcase, speed, reference.collective_rad, reference.inflow_in_per_s)
    expected = oracle.analyze_stability(minimal, subcase, reference, controls, coordinate_names(subcase))

    assert trim.converged and reference.converged
    # both trims converge to 1e-3 in-lb of torque over dQ/dtheta ~ 5e4 in-lb/rad: 1e-7 rad of collective
    assert trim.collective_rad == pytest.approx(reference.collective_rad, abs=1e-6)
    assert trim.thrust_lb == pytest.approx(reference.thrust_lb, rel=1e-6, abs=1e-5)
    assert trim.inflow_in_per_s == pytest.approx(reference.inflow_in_per_s, rel=1e-6, abs=1e-6)
    assert trim.pitch_075_rad == pytest.approx(reference.pitch_075_rad, abs=1e-6)
    ours, theirs = _finite_sorted(stability.eigenvalues), _finite_sorted(expected.eigenvalues)
    assert ours.size == theirs.size
    # the oracle's central differences (relative step 1e-6) carry ~1e-7 of the largest root; 1e-6 of it
    assert np.abs(ours - theirs).max() <= 1e-6 * np.abs(theirs).max()
