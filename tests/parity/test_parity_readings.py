"""Parity under the model options of three readings (assumptions A-LINK, A-OMEGA and A-SPRINGS), with the baseline's
tolerances and test (test_parity.test_solvers_agree, whose truncation rule applies to the elastic rotor): the pitch
horn held at its zero-collective orientation on Fig. 3 (rigid pylon, single load path; the largest collectives of
the rigid rotor, 32 deg at 140 kt) and on the elastic Fig. 7 rotor at the speeds around its crossings; the rotor
speed constant in inertial space on Fig. 6 (the rigid rotor on the Table 3 wing modes, whose hub rotations about X
it changes); the springs at rest in the baseline trim on Fig. 3, Fig. 6 and Fig. 7 (each solver trims that model
again and linearizes about its own equilibrium: on the dual load path the solvers parted by 5.0 and 7.8 kt when the
linearization was about the baseline trim, out of balance; now they agree like the baseline). Measured on the
shared two cores under load (load average 7): 42 s (Fig. 3), 36 s (Fig. 7, 5 speeds) and 50 s (Fig. 6); the same
models take 7-12 s on quiet cores in test_parity."""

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
def _marks(name):
    return [pytest.mark.slow] if name in SLOW else []


@pytest.mark.parametrize("name", [pytest.param(n, marks=_marks(n)) for n in CASES])
def test_solvers_agree_under_the_reading(name, parity_cache, parity_executor):
    assert_parity(CASES[name](), parity_executor, parity_cache)
