"""The stability average over one 2 pi / N sector of azimuth stations (solver_fem.stability.averaged_stations).

Premise: with identical blades in axial flight and a blade-symmetric periodic trim, the fixed-frame matrices at
psi and psi + 2 pi / N are equal (a blade relabelling), so the sector's stations give the average of all of
them. These tests measure the premise station by station on every station computed, check that the reduced
average gives the full one's matrices and roots, and that a blade-asymmetric trim is caught at run time and
falls back to every station.
"""

from __future__ import annotations

import numpy as np
import pytest
from rotor_testing import variant
from scipy.optimize import linear_sum_assignment

from cases.results import coordinate_names
from solver_fem.fe_rotor import build_fe_rotor
from solver_fem.stability import SECTOR_TOLERANCE, analyze_stability
from solver_fem.trim import zero_torque_trim

# elastic (the coarse 3/1/5 mesh), unsteady aerodynamics (Jones' two lags) and C81 tables: every term of the
# station matrices, including the aerodynamic states' coupling
ELASTIC = ("fig10_xv15_airfoils", dict(elements_yoke=3, elements_cuff=1, elements_blade=5, aero_lag_states=2))
RIGID = ("fig04_dual_load_path[delta3_deg=-15]", {})
SPEED_KT = 150.0


def _stability(case, by_symmetry, perturb_blade=None):
    name, fem = case
    sc = variant(name, fem=fem, speeds=[SPEED_KT])
    held, free = build_fe_rotor(sc, airframe="held"), build_fe_rotor(sc)
    trim = zero_torque_trim(held, sc, SPEED_KT)
    assert trim.converged
    if perturb_blade is not None:
        # blade 1's rigid body moved 1e-3 in along its lag direction at every trim step: the trim is no
        # longer blade-symmetric (the constraint loads and tangents of that blade change at ~1e-3)
        node = held.nodes.blades[perturb_blade].body
        for state in trim.states:
            state.positions[node] += 1e-3 * held.leads[perturb_blade]
    return analyze_stability(held, free, sc, trim, coordinate_names(sc), SPEED_KT, by_symmetry=by_symmetry)


def _relative(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


@pytest.fixture(scope="module")
def elastic():
    return _stability(ELASTIC, by_symmetry=False), _stability(ELASTIC, by_symmetry=True)


@pytest.mark.parametrize("case", [RIGID, ELASTIC], ids=["rigid", "elastic"])
def test_matrices_repeat_every_two_pi_over_n(case, elastic):
    full = elastic[0] if case is ELASTIC else _stability(case, by_symmetry=False)
    stations = full.station_matrices
    assert len(stations) == 12
    sector = 12 // 3
    worst = max(_relative(stations[j + s * sector][i], stations[j][i])
                for j in range(sector) for s in (1, 2) for i in range(3))
    # measured 3.4e-9 (Fig. 4) and 1e-8 (this elastic case; C, the time differences of T); a blade-asymmetric
    # model or trim differs at the size of its asymmetry (5e-4 below)
    assert worst <= SECTOR_TOLERANCE


def test_sector_average_is_the_full_average(elastic):
    full, reduced = elastic
    assert len(reduced.station_matrices) == 4
    np.testing.assert_allclose(reduced.station_azimuths, full.station_azimuths[:4])
    assert reduced.sector_difference <= SECTOR_TOLERANCE
    # the averages differ by less than the stations' own differences (above; measured 3e-9 on C)
    for a, b in ((reduced.mass, full.mass), (reduced.damping, full.damping), (reduced.stiffness, full.stiffness)):
        assert _relative(a, b) <= SECTOR_TOLERANCE
    lam_full, lam_reduced = full.eigenvalues, reduced.eigenvalues
    assert lam_full.size == lam_reduced.size
    rows, cols = linear_sum_assignment(np.abs(lam_full[:, None] - lam_reduced[None, :]))
    lam_full, lam_reduced = lam_full[rows], lam_reduced[cols]
    # measured 1.8e-7 (the roots near 1 kHz; below 100 Hz ~1e-8): the Arnoldi solution of the states' system
    # near the limit moves by up to 5e-7 for matrix changes of 3e-10 (solver_fem/README.md); 1e-5 is still
    # far below a root moved by a sector that stood for the wrong average
    assert (np.abs(lam_full - lam_reduced) / np.abs(lam_full)).max() < 1e-5


def test_blade_asymmetric_trim_uses_every_station():
    full = _stability(RIGID, by_symmetry=False, perturb_blade=1)
    checked = _stability(RIGID, by_symmetry=True, perturb_blade=1)
    assert checked.sector_difference > SECTOR_TOLERANCE
    assert len(checked.station_matrices) == 12
    np.testing.assert_array_equal(checked.stiffness, full.stiffness)
