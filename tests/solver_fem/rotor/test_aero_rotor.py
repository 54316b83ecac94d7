"""solver_fem's C81 and thin-airfoil models on the rotor: a table encoding the linear model reproduces the
linear Fig. 7 results, the unsteady model leaves the trim unchanged and its states steady in the march, the
states' coupling agrees with fe's own tangents, their roots are counted and stable; slow: the Fig. 9 and
Fig. 10 wing-beam flutter speeds."""

from __future__ import annotations

import dataclasses
import functools
import math
from pathlib import Path

import numpy as np
from rotor_testing import sibling
from tolerance import assert_near_equal

import solver_fem
from solver_fem.fe_rotor import build_fe_rotor, stability_state
from solver_fem.stability import Tangents
from solver_fem.trim import set_flight, zero_torque_trim

H = sibling("aero_cases")
FIG6 = "fig06_rigid_rotor_wing[rotor_mass_accounting=remove_lumped_mass]"
SPEEDS = (60.0, 180.0)          # low and near flutter: the lag/beam veering region and the crossing region


@functools.cache
def linear_fig7():
    return solver_fem.analyze(H.at_speeds("fig07_elastic_rotor", SPEEDS))


@functools.cache
def table_fig7(directory: str):
    table = H.linear_table(Path(directory) / "linear.c81")
    sc = H.at_speeds("fig07_elastic_rotor", SPEEDS)
    return solver_fem.analyze(H.with_tables(sc, [(table, sc.model.aero.root_cutout_r_over_R, 1.0)]))


def _roots(result, speed):
    g = result.eigen[result.eigen["speed_kt"] == speed]
    return g["real_per_s"].to_numpy() + 1j * g["imag_rad_per_s"].to_numpy()


def test_a_table_encoding_the_linear_model_reproduces_fig7(tmp_path_factory):
    linear = linear_fig7()
    table = table_fig7(str(tmp_path_factory.mktemp("c81")))
    assert (table.trim["status"] == "converged").all()
    assert (table.trim["mach_clamped_panels"] == 0).all()       # tip Mach ~0.4 inside the 0-0.9 table
    # 1e-6 relative (the required bound): the table's interpolant is the linear model to rounding (breakpoints
    # every 5 deg of a straight line). Measured: trims within 2e-13; roots within 6e-8 below 100 Hz and 5.6e-7
    # up to the 1-kHz limit (the averaged mass and stiffness matrices agree to 5e-13, the damping to 1.6e-8:
    # its largest entries are the rotor structural damping's, from in-vacuo modes recomputed at each trim,
    # and the Arnoldi roots nearest the limit are the least converged)
    for column in ("commanded_collective_deg", "thrust_lb", "pitch_075_deg", "tip_flap_in"):
        assert H.relative(table.trim[column], linear.trim[column]) < 1e-6, column
    # Above 100 Hz the roots are held to the partial eigen-solution's own accuracy instead, 1e-5 (measured
    # against a dense QR of the same matrices: 7e-6 up to the 1-kHz limit, solver_fem.stability); one run
    # after the undersling/precone merge measured 1.9e-6 there, among the roots nearest the limit.
    for speed in SPEEDS:
        a, b = _roots(table, speed), _roots(linear, speed)
        assert a.size == b.size
        low = np.abs(b) < 2 * np.pi * 100.0
        assert np.max(np.abs(a - b)[low] / np.abs(b)[low]) < 1e-6
        assert np.max(np.abs(a - b)[~low] / np.abs(b)[~low]) < 1e-5


def test_unsteady_model_leaves_the_trim_unchanged_and_its_states_steady():
    """The trim marches with the states at their steady value alpha_34 (solver_fem.lifting_line); at the
    periodic state that is exact if alpha_34 does not change along the revolution (x_j' = r (alpha_34 - x_j)
    = 0), and the trim equals the quasi-steady one (C(0) = 1, no rates relative to the hub)."""
    sc = H.at_speeds("fig09_unsteady_aero", [180.0])
    rotor = build_fe_rotor(sc, airframe="held")
    trim = zero_torque_trim(rotor, sc, 180.0)
    assert trim.converged
    quasi = linear_fig7().trim.set_index("speed_kt").loc[180.0]
    # measured: the same collective to the last digit, thrust within 6e-14 (the march's rate noise alone: the
    # predictor, at zero rates, is the quasi-steady one exactly)
    assert_near_equal(math.degrees(trim.collective_rad), quasi["commanded_collective_deg"], 3e-5,
                      "the trim tolerance: |mean torque| < 1e-3 in-lb with dQ/dtheta ~ 2e3 in-lb/rad leaves the "
                      "collective defined to ~5e-7 rad (3e-5 deg)", absolute=True)
    assert_near_equal(trim.thrust_lb, quasi["thrust_lb"], 1e-6, "the same trim tolerance, on the thrust")
    # alpha_34 at every recorded step of the last revolution: steady to the march's noise (bounded by rates of
    # ~1e-8 Omega: b theta' / U ~ 1e-10 rad; measured 8e-15), a millionth of the angles (up to 0.06 rad)
    angles = np.array([np.real(rotor.aero.steady_loads(rotor.model, s).alpha_34).ravel() for s in trim.states])
    assert np.abs(angles - angles[0]).max() < 5e-8
    assert np.abs(angles[0]).max() > 1e-2                      # the angles themselves are not trivially zero


@functools.cache
def rigid_unsteady_point():
    """Fig. 6 (rigid blades, Table 3 wing) with thin-airfoil aerodynamics at 160 kt: (held, free, subcase,
    trim)."""
    sc = H.at_speeds(FIG6, [160.0])
    sc = dataclasses.replace(sc, model=dataclasses.replace(
        sc.model, aero=dataclasses.replace(sc.model.aero, unsteady_model="thin_airfoil")))
    held, free = build_fe_rotor(sc, airframe="held"), build_fe_rotor(sc)
    trim = zero_torque_trim(held, sc, 160.0)
    assert trim.converged
    return held, free, sc, trim


def test_state_coupling_agrees_with_fe_tangents():
    """With the states slaved (alpha_eff = alpha_34) fe's tangents hold the full d alpha_34 term; with them held,
    the feedthrough part (1/2) only. The difference is the states' force times their inputs, sum_j A_j dL/d
    alpha_eff d alpha_34/d(q, q'): what state_coupling gives, by its own complex steps."""
    held, free, sc, trim = rigid_unsteady_point()
    set_flight(free, sc, 160.0, trim.inflow_in_per_s)
    free.set_collective(trim.collective_rad)
    free.aero.release_states()
    state, _ = stability_state(held, free, trim.states[0])
    slaved = Tangents.assembled(free, state)
    free.aero.hold_states(free.model, state)
    kept = Tangents.assembled(free, state)
    coupling = free.aero.state_coupling(free.model, state)
    free.aero.release_states()
    assert coupling.force.shape[1] == 3 * 17 * 2
    for name, inputs in (("stiffness", coupling.angle), ("damping", coupling.angle_rate)):
        expected = (getattr(slaved, name) - getattr(kept, name)).toarray()
        got = (coupling.force @ inputs).toarray()
        # both complex steps (exact derivatives): agreement to rounding of the largest entry
        assert np.abs(got - expected).max() < 1e-9 * np.abs(expected).max(), name
        assert np.abs(expected).max() > 0.0
    # the apparent mass does not depend on the states
    assert np.abs((slaved.mass - kept.mass).toarray()).max() == 0.0
    # the states' rates (U / b) b_j at trim: positive, the slower lag 0.0455 / 0.3 of the faster
    assert (coupling.rate > 0).all()
    assert_near_equal(coupling.rate[0] / coupling.rate[1], 0.0455 / 0.3, 1e-12,
                      "the same U / b scales both: their ratio is Jones' pole ratio to rounding")


def test_aero_state_roots_are_counted_and_stable():
    held, free, sc, trim = rigid_unsteady_point()
    result = solver_fem.analyze(sc)
    row = result.trim.iloc[0]
    # every state has its own root (3 blades x 17 panels x 2 lags), all well damped (real in the rotating
    # frame; the cyclic ones turn at 1/rev in the fixed frame: damping (U/b) b_j / |.| ~ 0.3 at the least)
    assert row["aero_state_roots"] == 102
    assert 0.1 < row["aero_state_least_damping"] < 1.0
    # the structural roots left in the table are the quasi-steady model's count
    quasi = solver_fem.analyze(H.at_speeds(FIG6, [160.0]))
    assert len(result.eigen) == len(quasi.eigen)
