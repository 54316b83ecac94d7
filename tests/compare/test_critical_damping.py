"""A mode whose complex pair crosses critical damping: it becomes two real roots (0 Hz) and comes back. The track,
the label and the comparison must stay with the mode, and no other root may take its place or its name.

The synthetic mode is a collective flap mode of natural frequency 10 Hz whose damping rises from 65 % through
critical to 125 % at 90 kt and falls back: its roots are -zeta omega +- i omega sqrt(1 - zeta^2) below critical
and the two real roots -omega (zeta +- sqrt(zeta^2 - 1)) above, each real root with a real shape of its own (the
two differ a little, as a coupled mode's do). Blade tip displacements are in inches: 10 in of flap carries some
four times the energy of 0.2 of the wing chord mode (compare.coordinates)."""

import math

import numpy as np
import pandas as pd
import pytest

from cases.results import coordinate_names, root_rows
from compare.analysis import CROSSED_CRITICAL, analyze_subcase, difference_rows, labelled_eigen
from compare.tolerances import Tolerances

SPEEDS = np.arange(30.0, 160.0, 10.0)
OMEGA = 2 * math.pi * 10.0
OVERDAMPED_KT = (70.0, 80.0, 90.0, 100.0, 110.0)


def flap_damping(v: float) -> float:
    return 1.25 - 0.01 * abs(v - 90.0)


def flap_roots(zeta: float) -> list[tuple[complex, dict]]:
    """The flap mode's root(s) with a non-negative imaginary part, each with its shape."""
    if zeta < 1.0:
        return [(complex(-zeta * OMEGA, OMEGA * math.sqrt(1 - zeta ** 2)), {"flap_0": 10.0, "wing_chord": 0.2 + 0.03j})]
    spread = math.sqrt(zeta ** 2 - 1)
    return [(complex(-OMEGA * (zeta - spread), 0.0), {"flap_0": 10.0, "wing_chord": 0.2}),
            (complex(-OMEGA * (zeta + spread), 0.0), {"flap_0": 10.0, "wing_chord": 0.26})]


def other_roots(v: float) -> list[tuple[complex, dict]]:
    """A wing beam, a lag collective near the flap mode's natural frequency (another shape) and a lone real root."""
    oscillating = lambda f, zeta: complex(-zeta * 2 * math.pi * f / math.sqrt(1 - zeta ** 2), 2 * math.pi * f)
    return [(oscillating(3.3, 0.02 - 1e-4 * v), {"wing_beam": 1.0, "flap_0": 0.05}),
            (oscillating(10.5, 0.02), {"lag_0": 10.0}),
            (complex(-50.0, 0.0), {"wing_torsion": 1.0})]


def eigen_table(subcase, solver: str, damping) -> pd.DataFrame:
    names = coordinate_names(subcase)
    rows = []
    for v in SPEEDS:
        roots = flap_roots(damping(v)) + other_roots(v)
        shapes = np.array([[shape.get(n, 0.0) for _, shape in roots] for n in names], dtype=complex)
        rows += [{"subcase_id": subcase.id, "case_id": subcase.case_id, "sweep_parameter": subcase.sweep_parameter,
                  "sweep_value": subcase.sweep_value, "solver": solver, "speed_kt": float(v), **row}
                 for row in root_rows([lam for lam, _ in roots], shapes, names)]
    return pd.DataFrame(rows)


@pytest.fixture(scope="module")
def modal(wing_subcase):
    return eigen_table(wing_subcase, "modal", flap_damping)


def test_the_real_pair_continues_the_track_and_keeps_the_label(wing_subcase, modal):
    analysis = analyze_subcase(wing_subcase, {"modal": modal})
    flap = analysis.mode("flap_collective")
    tracks, t = analysis.tracks["modal"], flap.track["modal"]
    assert tracks.present()[:, t].all(), "the mode's track broke where it crossed critical damping"
    np.testing.assert_array_equal(tracks.overdamped()[:, t], np.isin(SPEEDS, OVERDAMPED_KT))
    # natural frequency and equivalent damping are the pair's, exact up to the round trip through the table
    np.testing.assert_allclose(tracks.natural_frequency_hz[:, t], 10.0, rtol=1e-12)
    np.testing.assert_allclose(tracks.equivalent_damping[:, t], [flap_damping(v) for v in SPEEDS], rtol=1e-12)
    # every other root keeps its own name: the lone real root is no part of the pair, nothing is left over
    assert sorted(m.label for m in analysis.modes) == ["flap_collective", "lag_collective", "wing_beam",
                                                        "wing_torsion"]
    labelled = labelled_eigen(analysis, {"modal": modal})
    pair = labelled[labelled["speed_kt"].isin(OVERDAMPED_KT) & (labelled["real_per_s"] != -50.0)
                    & (labelled["frequency_hz"] == 0.0)]
    assert len(pair) == 2 * len(OVERDAMPED_KT) and set(pair["mode_label"]) == {"flap_collective"}


def test_a_pair_against_an_oscillating_root_is_compared_as_roots_and_says_so(wing_subcase, modal):
    # solver_fem's mode stays underdamped (75 % of the modal damping: 94 % at most)
    fem = eigen_table(wing_subcase, "fem", lambda v: 0.75 * flap_damping(v))
    analysis = analyze_subcase(wing_subcase, {"modal": modal, "fem": fem})
    assert set(analysis.mode("flap_collective").track) == {"modal", "fem"}
    rows = pd.DataFrame(difference_rows(analysis, Tolerances()))
    flap = rows[(rows["mode_label"] == "flap_collective") & (rows["quantity"] != "flutter_speed")]
    crossed = flap[flap["note"] == CROSSED_CRITICAL]
    assert set(crossed["speed_kt"]) == set(OVERDAMPED_KT)
    frequency = crossed[crossed["quantity"] == "frequency"]
    # both sides give the natural frequency there (10 Hz, the same mode): it passes, round-off only
    np.testing.assert_allclose(frequency[["modal", "fem"]].to_numpy(float), 10.0, rtol=1e-12)
    assert (frequency["verdict"] == "pass").all()
    damping = crossed[crossed["quantity"] == "damping"]
    expected = np.array([[100 * flap_damping(v), 75 * flap_damping(v)] for v in damping["speed_kt"]])
    np.testing.assert_allclose(damping[["modal", "fem"]].to_numpy(float), expected, rtol=1e-12)
    assert (damping["verdict"] == "fail").all(), "a real pair against a 79-94 % damped pair passed silently"
    # where both oscillate the rows compare damped frequency and damping ratio, as everywhere else
    assert set(flap[flap["note"] == ""]["speed_kt"]) == set(SPEEDS) - set(OVERDAMPED_KT)
