"""The springs' rest state (rotor.spring_rest, assumption A-SPRINGS) in solver_fem: with "trim" the pitch links and
bearings rest in the baseline trim (fe.AxialSprings free lengths, fe.Connectors rest displacements and rotations),
and the model at rest is trimmed again and linearized there. Where no spring is loaded at the trim the two readings
are one model; where the springs are loaded, the first trim is out of balance by exactly their loads and the second
is balanced; resting the link leaves out the closed form of its preload's geometric stiffness at the first trim."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd
import pytest
from rotor_testing import variant

import solver_fem
import solver_fem.fe as fe
from solver_fem.fe_rotor import build_fe_rotor, stability_state
from solver_fem.stability import reduced_matrices
from solver_fem.trim import trim_with_springs_at_rest, vacuum_equilibrium

FIG3 = "fig03_single_load_path[delta3_deg=-15]"
FIG4 = "fig04_dual_load_path[delta3_deg=-15]"
FIG7 = "fig07_elastic_rotor"
RUN_TO_RUN = 1e-6
"""Two runs of one solver_fem model differ now and then by up to 1.8e-7 of a root (test_readings.py,
assert_same_roots): where nothing is loaded at the trim the rest states it moves are round-off, so the readings
agree to that noise; a preload of 1 lb would move the feathering roots by ~1e-2 relative."""
UNLOADED_STIFFNESS = 1e-6
"""Entries in lb/in, lb and in-lb/rad: measured 2e-8 (the rest states move by ~1e-10 in and rad, the equilibrium's
round-off); a 1 lb preload would leave out ~0.1 (P / L on the 12 in link)."""
CLOSED_FORM = 1e-6
"""The reduced stiffness is assembled from closed-form and complex-step tangents (~1e-10 relative) with the
constraint loads of the trim by least squares on its equilibrium: measured 3e-15 relative of the 17.3 and 60.0 in-lb/rad
left out at 20 and 40 deg; 1e-6 leaves room for other tangents' round-off; a term of the closed form missed shows at
1e-2 or more."""


def with_rest(sc, rest: str):
    return dataclasses.replace(sc, model=dataclasses.replace(
        sc.model, rotor=dataclasses.replace(sc.model.rotor, spring_rest=rest)))


def vacuum(name: str, collective_deg: float, twisted: bool = True):
    """A vacuum set-up on a fixed shaft at a collective (untwisted: no propeller moment on the sections)."""
    sc = variant(name, speeds=[0.0], operating=dict(collective_deg=collective_deg),
                 rotor=None if twisted else dict(twist_at_75_percent_deg=0.0, twist_rate_deg_per_radius=0.0))
    m = sc.model
    return dataclasses.replace(sc, model=dataclasses.replace(m, aero=dataclasses.replace(m.aero, loads="none"),
                                                             airframe=dataclasses.replace(m.airframe, model="fixed")))


@pytest.mark.parametrize("name", [FIG3, FIG4])
def test_with_no_preload_at_the_trim_the_two_rest_states_give_one_result(name):
    """Zero collective, untwisted (no propeller moment), no precone, shaft fixed: nothing is loaded there."""
    sc = vacuum(name, 0.0, twisted=False)
    base, trim = (solver_fem.analyze(with_rest(sc, rest)).eigen for rest in ("undeformed", "trim"))
    roots = ["frequency_hz", "damping_ratio", "real_per_s", "imag_rad_per_s"]
    pd.testing.assert_frame_equal(base[roots], trim[roots], check_exact=False, rtol=RUN_TO_RUN, atol=1e-9)


@pytest.mark.parametrize("name", [FIG3, FIG4, FIG7])
def test_with_no_preload_at_the_trim_the_two_rest_states_give_one_stiffness(name):
    """The same set-ups, the reduced stiffness itself (the elastic rotor's roots come from shift-invert Arnoldi,
    whose roots above ~100 Hz move by up to 1e-5 relative under round-off changes of the matrices, measured:
    so its matrices are compared, not its roots)."""
    sc = vacuum(name, 0.0, twisted=False)
    rotor = build_fe_rotor(sc, airframe="held")
    trim = vacuum_equilibrium(rotor, sc, 0.0)
    assert trim.converged
    state = trim.states[0]
    loads = trim_loads(rotor, state)
    base = stiffness(rotor, state, loads)
    rotor.springs_at_rest(state, trim.collective_rad)
    np.testing.assert_allclose(stiffness(rotor, state, loads), base, rtol=0.0, atol=UNLOADED_STIFFNESS)


def trim_loads(rotor, state: fe.State):
    """The constraint loads (r, G) that balance the trim, found before the springs rest there and then held, so
    that a stiffness difference is the springs' alone."""
    return stability_state(rotor, rotor, state)[1]


def stiffness(rotor, state: fe.State, loads) -> np.ndarray:
    """The reduced stiffness at a state with these constraint loads."""
    carried, _ = stability_state(rotor, rotor, state, loads)
    return reduced_matrices(rotor, carried)[2]


def feathering_stiffness(rotor, state: fe.State, loads) -> float:
    """Blade 0's feathering entry of the reduced stiffness at a state."""
    first = rotor.n_airframe + 2
    return float(stiffness(rotor, state, loads)[first, first])


def link_closed_form(rotor, state: fe.State) -> tuple[float, float]:
    """(P, P l'') of blade 0's link, l = |p - s| the distance from the horn point p to the swashplate end s, in
    the blade's feathering about its pitch axis a through the hub center c: l'' = (|p'|^2 - (n . p')^2) / l
    + n . p'' with p' = a x (p - c), p'' = a x (a x (p - c)): the transverse projector and the horn's curvature."""
    links = rotor.control.links
    horn, swash = links.node_ids[0]
    p = state.positions[horn] + state.rotations[horn] @ links.offset_a[0]
    s = state.positions[swash] + state.rotations[swash] @ links.offset_b[0]
    c = rotor.model.reference_positions[rotor.nodes.hub]
    a = rotor.spans[0] / np.linalg.norm(rotor.spans[0])
    d = p - s
    length = float(np.linalg.norm(d))
    n = d / length
    dp = np.cross(a, p - c)
    ddp = np.cross(a, dp)
    force = links.stiffness[0] * (length - links.free_length[0])
    return force, force * ((dp @ dp - (n @ dp) ** 2) / length + n @ ddp)


@pytest.mark.parametrize("collective_deg", [20.0, 40.0])
def test_the_link_preload_stiffness_left_out_is_its_closed_form(collective_deg):
    sc = vacuum(FIG3, collective_deg)
    rotor = build_fe_rotor(sc, airframe="held")
    trim = vacuum_equilibrium(rotor, sc, 0.0)
    assert trim.converged
    state = trim.states[0]
    force, expected = link_closed_form(rotor, state)
    assert abs(force) > 5.0                          # the propeller moment loads the link (lb)
    loads = trim_loads(rotor, state)
    loaded = feathering_stiffness(rotor, state, loads)
    rotor.springs_at_rest(state, trim.collective_rad)
    assert link_closed_form(rotor, state)[0] == pytest.approx(0.0, abs=1e-9)      # unloaded there
    assert loaded - feathering_stiffness(rotor, state, loads) == pytest.approx(expected, rel=CLOSED_FORM)


def spring_loads(rotor, state: fe.State) -> np.ndarray:
    """The elastic forces of the pitch links and blade bearings alone at a state (constraint loads left out: the
    rigid bearing components stay constraints whatever the rest)."""
    elastic = state.copy()
    elastic.multipliers[:] = 0.0
    return fe.evaluate(rotor.model, elastic, tangents=False, groups=[*rotor.bearings, rotor.control.links]).residual


def free_residual(rotor, state: fe.State) -> np.ndarray:
    return fe.evaluate(rotor.model, state, tangents=False).residual[rotor.model.free_dofs]


def test_the_second_equilibrium_balances_the_model_at_rest_and_the_first_does_not():
    """Fig. 3 in vacuum at 20 deg: resting the springs in the first equilibrium leaves the loads they carried there
    unbalanced, exactly: the residual there becomes the baseline's less the springs' elastic forces (the springs at
    rest have none there, nothing else changes; measured 7e-15 on loads up to 40 lb, in-lb). The second
    equilibrium, of the model at rest, balances it again (residuals measured 7e-12 at the first, 6e-12 at the
    second; 1e-9 lb, in-lb is nothing against the 40 carried), with the link loaded again by its new deflection
    (17.89 lb at the first, 9.75 lb at the second: the propeller moment stiffens the feathering too)."""
    sc = with_rest(vacuum(FIG3, 20.0), "trim")
    rotor = build_fe_rotor(sc, airframe="held")
    first = vacuum_equilibrium(rotor, sc, 0.0)
    assert first.converged
    state = first.states[0]
    baseline = free_residual(rotor, state)
    assert np.abs(baseline).max() < 1e-9
    carried = spring_loads(rotor, state)[rotor.model.free_dofs]
    assert np.abs(carried).max() > 5.0                              # the link's load (lb) and its moments
    second = trim_with_springs_at_rest(rotor, rotor, sc, first)
    np.testing.assert_allclose(free_residual(rotor, state), baseline - carried, rtol=0.0, atol=1e-9)
    assert second.converged
    assert np.abs(free_residual(rotor, second.states[0])).max() < 1e-9
    assert abs(link_closed_form(rotor, second.states[0])[0]) > 1.0     # lb: loaded again


def test_the_connector_rest_rotation_unloads_its_elastic_components_only():
    """fe.Connectors.rest_at: after it, the elastic components of a bearing read zero at that state, the rigid
    ones keep measuring from the reference (they stay constraints)."""
    model = fe.Model()
    model.add_nodes(np.zeros((2, 3)))
    bearing = model.add(fe.Connectors(model, [[0, 1]], [np.inf, 5.0, 7.0, 3.0, np.inf, 2.0]))
    positions = np.array([[0.0, 0.0, 0.0], [0.1, 0.2, 0.3]])
    rotations = np.stack([np.eye(3), fe.rotations.exp_map(np.array([0.3, 0.2, 0.1]))])
    ids = bearing.node_ids

    def motion():
        return bearing._relative_motion(positions[ids], rotations[ids], np.arange(1))[0]

    before = motion()
    bearing.rest_at(positions, rotations)
    after = motion()
    elastic = np.array([False, True, True, True, False, True])
    np.testing.assert_allclose(after[elastic], 0.0, atol=1e-15)
    np.testing.assert_array_equal(after[~elastic], before[~elastic])
    assert math.isfinite(after[0]) and abs(after[0]) > 0.05


def test_a_loaded_connectors_rotation_stiffness_is_unsymmetric_by_half_its_moment():
    """Why the springs-at-trim reading depends on the coordinates (docs/design.md "Springs"): fe's tangents take
    rotation increments, in which a loaded element's stiffness has the antisymmetric part -1/2 skew(m) on each
    node's rotations, m its moment there. At an equilibrium the nodes' moments sum to zero and so do these parts;
    at the trim with the springs at rest they are the unbalanced moments'. Closed form: measured 7e-16 on moments of
    1 to 3 in-lb (the closed-form connector tangents); 1e-9 leaves round-off room, a missed term shows at ~1."""
    model = fe.Model()
    model.add_nodes(np.array([[0.0, 0.0, 0.0], [2.0, 0.0, 0.0]]))
    spring = model.add(fe.Connectors(model, [[0, 1]], [5.0, 7.0, 3.0, 2.0, 4.0, 6.0],
                                     offset_a=[[1.0, 0.5, 0.0]], offset_b=[[-1.0, 0.0, 0.3]]))
    state = model.initial_state(0.0)
    state.positions[1] += [0.1, -0.2, 0.3]
    state.rotations[1] = fe.rotations.exp_map(np.array([0.3, -0.2, 0.1]))
    evaluation = fe.evaluate(model, state, groups=[spring])
    stiffness, residual = evaluation.stiffness.toarray(), evaluation.residual
    for node in (0, 1):
        rotation = model.node_dofs(node)[3:]
        moment = residual[rotation]
        assert np.abs(moment).max() > 0.1                                 # loaded
        block = stiffness[np.ix_(rotation, rotation)]
        np.testing.assert_allclose(0.5 * (block - block.T), -0.5 * fe.rotations.skew(moment), atol=1e-9)
