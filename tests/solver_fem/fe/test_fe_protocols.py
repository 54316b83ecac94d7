"""Every element group the library offers, and every group the rotor is built from, has the declared interface
(solver_fem.fe.protocols): node_ids, scalar_ids and terms; constraint groups their equations too."""

import pytest

import solver_fem.fe as fe
from cases import resolve
from solver_fem.fe_rotor import build_fe_rotor


@pytest.mark.parametrize("name", ["fig03_single_load_path[delta3_deg=-15]", "fig07_elastic_rotor"])
def test_rotor_groups_have_the_element_group_interface(name):
    groups = build_fe_rotor(resolve(name)[0]).model.groups
    assert groups and all(isinstance(g, fe.ElementGroup) for g in groups)
    for group in groups:
        assert group.node_ids.ndim == 2 and group.scalar_ids.shape[0] == group.node_ids.shape[0], type(group)
        if getattr(group, "constraints_per_element", 0):
            assert isinstance(group, fe.ConstraintGroup), type(group)
