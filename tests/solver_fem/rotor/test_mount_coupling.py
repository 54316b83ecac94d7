"""The pitch-lag coupling K_pz of precone (Fig. 12's explanation) in solver_fem, beside solver_modal.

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


PARITY_ABS = 0.0015
"""Band (rad/rad) of the two solvers' K_pz at each precone. Measured at Fig. 7, 180 kt, feathering about the horn
section's own span axis (cases.results "pitch"): fem -0.02134 / -0.01502 / -0.00882 against modal -0.02033 /
-0.01405 / -0.00800 at 0 / 2.5 / 5 deg, a nearly constant offset (1.0e-3, 0.97e-3, 0.82e-3). Both are
converged (fem 12 vs 24 elements < 0.01 %, GA = EA or 100 EA < 0.01 %; modal 3..8 flap modes and 11..44
elements < 0.1 %); the offset is a modeling one, localized in the pitch-link path at zero precone: it is zero
at zero collective, the same in vacuum at the 41-deg collective (so not the air loads, nor the trim), present
at 10 % rotor speed (so not the centrifugal terms), 0.6 % with the link softened 20x and sign-reversed with it
stiffened 100x. K_pz is the 2 % pitch component of a cuff rotation of 0.95 rad per unit lag, and the link's
geometric stiffness under its 49-lb preload sets two thirds of it, so a 2 % difference in the second-order
kinematics of the horn arm under the link load (geometrically exact in solver_fem, moderate-deflection in
solver_modal) accounts for it. 1.5e-3 holds that offset with a margin; a wrong horn, link or precone geometry
moves K_pz by 1e-2 or more (delta3 0: -0.034)."""

PRECONE_EFFECT = 0.05
"""Relative band of the precone's effect K_pz(5 deg) - K_pz(0): measured +0.01252 (fem) and +0.01233 (modal),
1.5 % apart: the link-path offset above cancels in the difference, leaving two formulations' flattened-blade
kinematics, which should agree as well as their coning does (0.762 vs 0.750 deg at 5 deg, 1.6 %)."""


@pytest.mark.parametrize("precone_deg", PRECONES)
def test_pitch_lag_coupling_agrees_with_solver_modal(precone_deg):
    fem, modal = fem_trim(precone_deg), modal_trim(precone_deg)
    # the same trim: collective to 0.01 deg (measured: 2e-4 deg at 0, 6e-3 deg at 5 deg precone)
    assert fem["collective_deg"] == pytest.approx(modal["commanded_collective_deg"], abs=0.01)
    assert fem["pitch_lag_coupling"] == pytest.approx(modal["pitch_lag_coupling"], abs=PARITY_ABS)
    assert fem["pitch_lag_coupling"] < 0.0 and modal["pitch_lag_coupling"] < 0.0


def test_precone_changes_the_pitch_lag_coupling_alike_in_both_solvers():
    """Precone raises K_pz in both (toward lag back, pitch down), against the hinge mechanism the paper invokes
    (tests/solver_modal/test_modal_hub_geometry.py derives it): the finding is the model's, not one
    formulation's."""
    fem = fem_trim(5.0)["pitch_lag_coupling"] - fem_trim(0.0)["pitch_lag_coupling"]
    modal = modal_trim(5.0)["pitch_lag_coupling"] - modal_trim(0.0)["pitch_lag_coupling"]
    assert fem > 0 and modal > 0
    assert fem == pytest.approx(modal, rel=PRECONE_EFFECT)
