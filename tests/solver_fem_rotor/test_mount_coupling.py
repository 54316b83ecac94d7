"""The pitch-lag coupling K_pz of precone (issue 13, Fig. 12's explanation) in solver_fem, beside solver_modal.

Fig. 12's cases use C81 tables and unsteady aerodynamics, which solver_fem does not run yet, so these use the
Fig. 7 model (linear quasi-steady aerodynamics) at 180 kt with the precone set on it. K_pz is the trim column
pitch_lag_coupling (solver_fem.couplings; cases.results for the definition).
"""

from __future__ import annotations

import dataclasses
import functools
import math

import pytest

import solver_modal
from cases import resolve
from solver_fem.blade_measures import steady_elastic_measures
from solver_fem.couplings import pitch_lag_coupling
from solver_fem.fe_rotor import build_fe_rotor
from solver_fem.trim import zero_torque_trim

SPEED = 180.0
PRECONES = (0.0, 2.5, 5.0)


def fig7(precone_deg: float):
    (s,) = resolve("fig07_elastic_rotor")
    rotor = dataclasses.replace(s.model.rotor, precone_deg=precone_deg)
    operating = dataclasses.replace(s.model.operating, speeds_kt=(SPEED,))
    return dataclasses.replace(s, model=dataclasses.replace(s.model, rotor=rotor, operating=operating))


@functools.cache
def fem_trim(precone_deg: float) -> dict:
    sc = fig7(precone_deg)
    held = build_fe_rotor(sc, airframe="held")
    trim = zero_torque_trim(held, sc, SPEED)
    assert trim.converged, trim.status
    return dict(steady_elastic_measures(held, trim.states[0]), collective_deg=math.degrees(trim.collective_rad),
                pitch_lag_coupling=pitch_lag_coupling(held, sc, SPEED, trim))


@functools.cache
def modal_trim(precone_deg: float) -> dict:
    return solver_modal.analyze(fig7(precone_deg)).trim.iloc[0].to_dict()


PARITY = 0.06
"""Relative band of the two solvers' K_pz at zero precone. Measured at Fig. 7, 180 kt: 4.1 % (fem -0.02184,
modal -0.02098). Both are converged (fem 12 vs 24 elements < 0.01 %, GA = EA or 100 EA < 0.01 %; modal 3..8
flap modes and 11..44 elements < 0.1 %), and the difference is a modeling one, localized in the pitch-link
path: it is zero at zero collective, 4.1 % in vacuum at the same 41-deg collective (so not the air loads, nor
the trim), 6.6 % at 10 % rotor speed (so not the centrifugal terms), 0.6 % with the link softened 20x and -4.8
% (sign reversed) with it stiffened 100x. K_pz here is the 2 % pitch component of a cuff rotation of 0.95 rad
per unit lag, and the link's geometric stiffness under its 49-lb preload (vacuum, 41 deg) sets two thirds of
it (without it solver_fem gives -0.068), so a 2 % difference in the second-order kinematics of the horn point
(the composition of pitch and lag of the horn arm under the link load: geometrically exact in solver_fem,
moderate-deflection in solver_modal) accounts for it. 6 % holds the measured difference with a margin; a
wrong horn, link or precone geometry moves K_pz by tens of percent (delta3 0: -0.034)."""


PRECONE_FINDING = (
    "finding (issue 13): with precone the two solvers' K_pz part: fem +0.0193 / +0.0602 at 2.5 / 5 deg against "
    "modal -0.0212 / -0.0216. The yoke flattens the coned blade (coning 0.76 deg at 5 deg precone), so the cuff "
    "sits flapped 4.2 deg below its coned pitch axis; in solver_fem's geometrically exact beam it lags about its "
    "own (flapped) normal, nearly the shaft axis (horn rotation per unit lag: -0.948 about X, -0.0225 about the "
    "span, hub axes), and the horn's rotation measured about the undeformed coned pitch axis (cases.results) "
    "picks up sin(4.2 deg) x 0.948 = 0.07 of lag rotation; solver_modal's second-order kinematics do not (its "
    "lag rotation stays about the coned frame's normal). About the horn's deformed axis fem gives -0.0088 at 5 deg."
)


@pytest.mark.parametrize("precone_deg", [0.0, pytest.param(2.5, marks=pytest.mark.xfail(reason=PRECONE_FINDING,
                                                                                              strict=True)),
                                         pytest.param(5.0, marks=pytest.mark.xfail(reason=PRECONE_FINDING,
                                                                                    strict=True))])
def test_pitch_lag_coupling_agrees_with_solver_modal(precone_deg):
    fem, modal = fem_trim(precone_deg), modal_trim(precone_deg)
    # the same trim: collective to 0.01 deg (measured: 2e-4 deg at 0, 6e-3 deg at 5 deg precone)
    assert fem["collective_deg"] == pytest.approx(modal["commanded_collective_deg"], abs=0.01)
    assert fem["pitch_lag_coupling"] == pytest.approx(modal["pitch_lag_coupling"], rel=PARITY)
    assert fem["pitch_lag_coupling"] < 0.0 and modal["pitch_lag_coupling"] < 0.0
