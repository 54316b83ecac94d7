"""Figs. 9 and 10 from solver_fem (slow: two 18-speed sweeps of the elastic rotor with 255 aerodynamic states,
~3.5 min each): the wing-beam flutter speeds, beside the paper's and the solver's own quasi-steady Fig. 7, and
the convergence of the flutter crossings in the number of lagged angles per panel (numerics.fem.aero_lag_states).

Measured (solver_fem/README.md): Fig. 9 192.2 kt (paper 177, solver_modal 193.4), Fig. 10 182.4 kt (paper 174,
solver_modal 184.0). Both solvers put Fig. 9 above Fig. 7 (185.8 here) where the paper puts it 8 kt below: the
gap to the paper is shared and is a reading of the model (the paper does not give its unsteady settings), not
tuned here. The bands below guard the measured numbers against silent drift: the follower's linear
interpolation between the 10-kt speeds moves by well under 0.1 kt for root changes of 1e-4 (the roots' own
reproducibility is 1e-7), so 1 kt is a change of the model, not noise.
"""

from __future__ import annotations

import multiprocessing
from concurrent.futures import ProcessPoolExecutor

import pytest
from rotor_testing import variant

pytestmark = pytest.mark.slow

FIG7 = "fig07_elastic_rotor"
FIG9 = "fig09_unsteady_aero"
FIG10 = "fig10_xv15_airfoils"


def test_fig09_wing_beam_flutter_speed(tools):
    result = tools.analyzed(FIG9)
    assert (result.trim["status"] == "converged").all()
    assert (result.trim["aero_state_roots"] == 3 * 17 * 5).all()       # blades x panels x default lags
    assert (result.trim["aero_state_least_damping"] > 0.0).all()     # the slowest lag: ~0.02 (test_aero_rotor)
    speed = tools.flutter_speed(tools.follow(result, "wing_beam"))
    assert speed == pytest.approx(192.2, abs=1.0)
    # the unsteady model raises the FE flutter speed over the quasi-steady one (both solvers; the paper: -8 kt)
    assert speed > tools.flutter_speed(tools.follow(tools.analyzed(FIG7), "wing_beam"))


def test_fig10_wing_beam_flutter_speed(tools):
    result = tools.analyzed(FIG10)
    assert (result.trim["status"] == "converged").all()
    assert (result.trim["mach_clamped_panels"] == 0).all()       # tip Mach ~0.4, tables to 0.8
    assert tools.flutter_speed(tools.follow(result, "wing_beam")) == pytest.approx(182.4, abs=1.0)
    # the tables lower it below Fig. 9 (the paper: 177 -> 174 kt; here 192.2 -> 182.4)
    assert (tools.flutter_speed(tools.follow(result, "wing_beam"))
            < tools.flutter_speed(tools.follow(tools.analyzed(FIG9), "wing_beam")))


def _analyze(subcase):
    import solver_fem

    return solver_fem.analyze(subcase)


CROSSING_SPEEDS_KT = (160.0, 170.0, 180.0, 190.0, 200.0)
"""The 10-kt grid around every crossing of Figs. 9 and 10 (wing torsion ~175, wing beam 182-192, wing chord
~187 kt): the crossings interpolate between the same speeds as in the full sweep."""


def test_flutter_crossings_converge_in_the_lag_count(tools):
    """Five lags (the default) against six, the most fitted: every flutter crossing of Figs. 9 and 10 within
    0.5 kt (measured on the full sweeps: Fig. 9 wing beam 192.19 / 192.23 kt; Fig. 10 wing beam 182.40 / 182.47,
    wing torsion 174.76 / 174.59, wing chord 186.98 / 186.78). Jones' two lags are not converged: they put the
    Fig. 10 wing-torsion crossing at 167.9 kt, 6.9 kt below five lags, because their 1.45 % error in C(k) moves
    its shallow damping (0.02-0.1 % critical) at 0.018 %/kt."""
    runs = [(case, lags) for case in ("fig09_unsteady_aero", "fig10_xv15_airfoils") for lags in (2, 5, 6)
            if not (case == "fig09_unsteady_aero" and lags == 2)]
    subcases = [variant(case, fem=dict(aero_lag_states=lags), speeds=CROSSING_SPEEDS_KT) for case, lags in runs]
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("fork")) as pool:
        results = dict(zip(runs, pool.map(_analyze, subcases)))

    def crossing(case, lags, mode):
        speed = tools.flutter_speed(tools.follow(results[case, lags], mode))
        assert speed is not None, f"{case} with {lags} lags: no {mode} crossing in {CROSSING_SPEEDS_KT} kt"
        return speed

    modes = {"fig09_unsteady_aero": ("wing_beam",), "fig10_xv15_airfoils": ("wing_beam", "wing_torsion", "wing_chord")}
    for case, followed in modes.items():
        for mode in followed:
            assert crossing(case, 5, mode) == pytest.approx(crossing(case, 6, mode), abs=0.5), (case, mode)
    assert crossing("fig10_xv15_airfoils", 5, "wing_torsion") - crossing("fig10_xv15_airfoils", 2, "wing_torsion") > 5.0
