"""Figs. 9 and 10 from solver_fem (slow: two 18-speed sweeps of the elastic rotor with 102 aerodynamic states,
~3.5 min each): the wing-beam flutter speeds, beside the paper's and the solver's own quasi-steady Fig. 7.

Measured (solver_fem/README.md): Fig. 9 192.2 kt (paper 177, solver_modal 193.4), Fig. 10 182.7 kt (paper 174,
solver_modal 184.0). Both solvers put Fig. 9 above Fig. 7 (185.8 here) where the paper puts it 8 kt below: the
gap to the paper is shared and is a reading of the model (the paper does not give its unsteady settings), not
tuned here. The bands below guard the measured numbers against silent drift: the follower's linear
interpolation between the 10-kt speeds moves by well under 0.1 kt for root changes of 1e-4 (the roots' own
reproducibility is 1e-7), so 1 kt is a change of the model, not noise.
"""

from __future__ import annotations

import pytest

pytestmark = pytest.mark.slow

FIG7 = "fig07_elastic_rotor"
FIG9 = "fig09_unsteady_aero"
FIG10 = "fig10_xv15_airfoils"


def test_fig09_wing_beam_flutter_speed(tools):
    result = tools.analyzed(FIG9)
    assert (result.trim["status"] == "converged").all()
    assert (result.trim["aero_state_roots"] == 102).all()
    assert (result.trim["aero_state_least_damping"] > 0.1).all()
    speed = tools.flutter_speed(tools.follow(result, "wing_beam"))
    assert speed == pytest.approx(192.2, abs=1.0)
    # the unsteady model raises the FE flutter speed over the quasi-steady one (both solvers; the paper: -8 kt)
    assert speed > tools.flutter_speed(tools.follow(tools.analyzed(FIG7), "wing_beam"))


def test_fig10_wing_beam_flutter_speed(tools):
    result = tools.analyzed(FIG10)
    assert (result.trim["status"] == "converged").all()
    assert (result.trim["mach_clamped_panels"] == 0).all()       # tip Mach ~0.4, tables to 0.8
    assert tools.flutter_speed(tools.follow(result, "wing_beam")) == pytest.approx(182.7, abs=1.0)
    # the tables lower it below Fig. 9 (the paper: 177 -> 174 kt; here 192.2 -> 182.7)
    assert (tools.flutter_speed(tools.follow(result, "wing_beam"))
            < tools.flutter_speed(tools.follow(tools.analyzed(FIG9), "wing_beam")))
