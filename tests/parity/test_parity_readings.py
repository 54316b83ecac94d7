"""Parity under the model options of three readings (assumptions A-LINK, A-OMEGA and A-SPRINGS), with the baseline's
tolerances and test (test_parity.test_solvers_agree, whose truncation rule applies to the elastic rotor): the pitch
horn held at its zero-collective orientation on Fig. 3 (rigid pylon, single load path; the largest collectives of
the rigid rotor, 32 deg at 140 kt) and on the elastic Fig. 7 rotor at the speeds around its crossings; the rotor
speed constant in inertial space on Fig. 6 (the rigid rotor on the Table 3 wing modes, whose hub rotations about X
it changes); the springs at rest in the trim on Fig. 3, Fig. 6 and Fig. 7 (strict xfails on the dual load path:
NOT_AN_EQUILIBRIUM). Measured on the shared two cores under load (load average 7): 42 s (Fig. 3), 36 s (Fig. 7,
5 speeds) and 50 s (Fig. 6); the same models take 7-12 s on quiet cores in test_parity."""

import dataclasses
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
from test_parity import SUBCASES, _at_speeds, assert_parity  # noqa: E402

FIG7_SPEEDS_KT = (100.0, 150.0, 170.0, 180.0, 190.0)
"""Fig. 7 around its regressive-lag and wing-beam crossings (180-190 kt), where the collective is 25-40 deg."""


def held_horn(subcase):
    rotor = subcase.model.rotor
    pitch_link = dataclasses.replace(rotor.pitch_link, horn_orientation="zero_collective")
    return dataclasses.replace(subcase, model=dataclasses.replace(
        subcase.model, rotor=dataclasses.replace(rotor, pitch_link=pitch_link)))


def springs_at_trim(subcase):
    rotor = dataclasses.replace(subcase.model.rotor, spring_rest="trim")
    return dataclasses.replace(subcase, model=dataclasses.replace(subcase.model, rotor=rotor))


def inertial_rotor_speed(subcase):
    operating = dataclasses.replace(subcase.model.operating, rotor_speed_reference="inertial")
    return dataclasses.replace(subcase, model=dataclasses.replace(subcase.model, operating=operating))


CASES = {
    "fig03[-15]-held_horn": lambda: held_horn(SUBCASES["fig03_single_load_path[delta3_deg=-15]"]),
    "fig03[-45]-held_horn": lambda: held_horn(SUBCASES["fig03_single_load_path[delta3_deg=-45]"]),
    "fig07-held_horn": lambda: held_horn(_at_speeds(SUBCASES["fig07_elastic_rotor"], FIG7_SPEEDS_KT)),
    "fig06-inertial": lambda: inertial_rotor_speed(
        SUBCASES["fig06_rigid_rotor_wing[rotor_mass_accounting=remove_lumped_mass]"]),
    "fig03[-15]-springs_at_trim": lambda: springs_at_trim(SUBCASES["fig03_single_load_path[delta3_deg=-15]"]),
    "fig06-springs_at_trim": lambda: springs_at_trim(
        SUBCASES["fig06_rigid_rotor_wing[rotor_mass_accounting=remove_lumped_mass]"]),
    "fig07-springs_at_trim": lambda: springs_at_trim(_at_speeds(SUBCASES["fig07_elastic_rotor"], FIG7_SPEEDS_KT)),
}
SLOW = {"fig03[-45]-held_horn"}
"""The second delta3 of Fig. 3 repeats the rigid-pylon check: in the slow set."""
NOT_AN_EQUILIBRIUM = (
    "A-SPRINGS 'trim' linearizes about a state the relaxed springs no longer balance: the loads they carried there "
    "act unbalanced, and a linearization away from equilibrium depends on each solver's rotation coordinates "
    "(the load times their second derivative). Fig. 4 at 100 kt: resting the inner bearing, whose 52.05 lb "
    "flap shear makes 260.25 in-lb about the outer bearing, changes solver_fem's nodal stiffness by up to 260 "
    "in-lb/rad, its antisymmetric part half the moment (130.13: rotation increments away from equilibrium), and "
    "solver_modal's spring Hessian by 0.04 at most (its feathering inside the bending rotation); gimbal "
    "regressive +0.062 vs 0.000 Hz from the bearings alone. Fig. 6 at 160 kt: wing beam damping 0.06 vs "
    "-0.50 % (baseline 0.31 % both), flutter speed 160.4 vs 155.4 kt; Fig. 7: 182.7 vs 174.9 kt. The single load "
    "path, whose relaxed springs act on the feathering about one axis, agrees (Fig. 3)")
"""Diagnosed, not fixed: the reading as decided (trim unchanged) is formulation-dependent wherever the springs
carry loads that a rotation of the body moves (ASSUMPTIONS.md A-SPRINGS); strict, so a change shows as XPASS."""
DIFFER = {"fig06-springs_at_trim", "fig07-springs_at_trim"}


def _marks(name):
    return (([pytest.mark.slow] if name in SLOW else [])
            + ([pytest.mark.xfail(strict=True, reason=NOT_AN_EQUILIBRIUM)] if name in DIFFER else []))


@pytest.mark.parametrize("name", [pytest.param(n, marks=_marks(n)) for n in CASES])
def test_solvers_agree_under_the_reading(name, parity_cache, parity_executor):
    assert_parity(CASES[name](), parity_executor, parity_cache)
