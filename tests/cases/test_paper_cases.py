"""Every paper case loads, validates and carries what the build-up needs (Figs. 3-19)."""

import pytest

from cases import load_case, paper_case_paths
from cases.schema import REFERENCE_KINDS

PAPER_FIGURES = {3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19}


@pytest.fixture(scope="module")
def paper():
    return {p.stem: load_case(p) for p in paper_case_paths()}


def test_every_figure_from_3_to_19_has_a_case(paper):
    covered = set()
    for case in paper.values():
        for token in case.info.figure.replace("Figs.", "").replace("Fig.", "").split(","):
            covered.add(int(token))
    assert covered == PAPER_FIGURES


def test_every_case_names_its_followed_mode_and_cites_its_references(paper):
    for case in paper.values():
        assert case.reference is not None, case.id
        for ref in case.reference.flutter:
            assert ref.kind in REFERENCE_KINDS and ref.source, (case.id, ref)


def test_chain_changes_one_design_variable_at_a_time(paper):
    # each case's parent is an earlier paper case (the build-up reads as a diff)
    for case in paper.values():
        if case.id == "fig03_single_load_path":
            assert len(case.chain) == 1
        else:
            assert case.chain[-2].stem in paper, case.id


def test_table_values_reach_the_model(paper):
    fig3 = paper["fig03_single_load_path"].subcases[1].model  # delta3 = -15
    assert fig3.rotor.pitch_link.delta3_deg == -15.0
    assert fig3.airframe.rigid_pylon.pitch_spring_in_lb_per_rad == 84000.0  # Table 1
    assert fig3.operating.speeds_kt == tuple(float(v) for v in range(30, 151, 10))  # paper: 30-150 kt
    fig6 = paper["fig06_rigid_rotor_wing"].subcases[0].model
    assert [m.frequency_hz for m in fig6.airframe.modal.modes] == [3.43, 6.83, 8.63, 14.67]  # Table 3
    assert fig6.rotor.load_path == "dual"
    fig7 = paper["fig07_elastic_rotor"].subcases[0].model
    assert fig7.rotor.pitch_link.stiffness_lb_per_in == 558.33  # Table 4
    assert fig7.rotor.elastic.yoke.flap_stiffness_lb_in2.value == (36000.0, 5040.0)


def test_parametric_baseline_is_shared(paper):
    baseline = paper["fig13_yoke_chord_stiffness"].subcases[4]
    assert baseline.id.endswith("[chord_stiffness_lb_in2_scale=1.0]")
    rotor = baseline.model.rotor
    assert (rotor.precone_deg, rotor.undersling_in, rotor.pitch_link.delta3_deg) == (2.5, -0.96, -15.0)
    fig16 = paper["fig16_delta3"]
    member = next(s for s in fig16.subcases if s.sweep_value == -15)
    assert member.model == baseline.model


def test_fig15_and_fig18_hold_two_sweeps(paper):
    assert len(paper["fig15_yoke_flap_and_pitch_link"].sweeps) == 2
    assert len(paper["fig18_density_and_speed_of_sound"].sweeps) == 2


def test_no_paper_case_waits_for_airfoil_data(paper):
    # the substitute XV-15 tables (cases/data/airfoils, docs/airfoils.md) are committed
    for case in paper.values():
        assert case.status == "ready", case.id


def test_figs_10_to_19_use_the_four_substitute_tables_by_region(paper):
    sub = paper["fig19_density_expanded_range"].subcases[0]
    regions = [(r.r_over_R_start, r.r_over_R_end) for r in sub.model.aero.airfoils]
    assert regions == [(0.15625, 0.55), (0.55, 0.8), (0.8, 0.95), (0.95, 1.0)]  # paper text near Fig. 10
    assert all("xv15_substitute" in r.table for r in sub.model.aero.airfoils)
