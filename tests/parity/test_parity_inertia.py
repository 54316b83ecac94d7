"""Parity with the section inertias off on the rigid blades (assumption A-INERTIA, off_on_rigid_blades: the
feathering massless, condensed by solver_modal and dropped as infinite roots by solver_fem), with the baseline's
tolerances and test (test_parity.test_solvers_agree): Fig. 3 (rigid pylon, single load path) and Fig. 6 (the dual
load path on the Table 3 wing modes), the sub-cases made by the sensitivity study's own path (cases.assumptions)."""

import sys
from pathlib import Path

import pytest

from cases import load_case
from cases.assumptions import alternatives, apply, load_assumptions
from cases.catalog import case_path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from test_parity import assert_parity  # noqa: E402

LABEL = "A-INERTIA:off_on_rigid_blades"


def without_section_inertias(case_id: str, subcase_id: str):
    (alternative,) = [a for a in alternatives(load_assumptions()) if a.label == LABEL]
    (found,) = [s for s in apply(alternative, load_case(case_path(case_id))).subcases if s.id == subcase_id]
    assert found.model.rotor.section_flap_inertia_lb_s2 == found.model.rotor.section_chord_inertia_lb_s2 == 0.0
    return found


CASES = {
    "fig03[-15]": ("fig03_single_load_path", "fig03_single_load_path[delta3_deg=-15]"),
    "fig03[-45]": ("fig03_single_load_path", "fig03_single_load_path[delta3_deg=-45]"),
    "fig06[remove_lumped_mass]": ("fig06_rigid_rotor_wing",
                                  "fig06_rigid_rotor_wing[rotor_mass_accounting=remove_lumped_mass]"),
    "fig06[add_on_top]": ("fig06_rigid_rotor_wing", "fig06_rigid_rotor_wing[rotor_mass_accounting=add_on_top]"),
}
SLOW = {"fig03[-45]", "fig06[add_on_top]"}
"""The second member of each case repeats its model's check: in the slow set."""


@pytest.mark.parametrize("name", [pytest.param(n, marks=[pytest.mark.slow] if n in SLOW else []) for n in CASES])
def test_solvers_agree_without_section_inertias(name, parity_cache, parity_executor):
    assert_parity(without_section_inertias(*CASES[name]), parity_executor, parity_cache)
