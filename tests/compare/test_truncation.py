"""compare.truncation: a failing modal/FE difference counts as truncation-explained only when the refined modal
run comes at least 40 % closer to the FE root (or flutter speed)."""

import dataclasses
import math

import pandas as pd
import pytest

from cases import resolve
from compare.truncation import FINEST_SUFFIX, TRUNCATION_SHRINK, applies, explained, finest_modal, refined_modal


def root(frequency_hz, damping_percent):
    """The eigenvalue of a damped frequency (Hz) and damping ratio (% critical): real = -zeta |lambda|."""
    zeta, imag = damping_percent / 100.0, 2 * math.pi * frequency_hz
    return complex(-zeta * imag / math.sqrt(1.0 - zeta * zeta), imag)


def _pair(speed_kt, modal, fem, mode="lag_regressive"):
    """Frequency and damping rows of one mode at one speed, modal the baseline, and the oscillating roots among the
    two (CellRoots): modal and fem as (Hz, % critical) or as roots."""
    as_values = lambda z: (abs(z.imag) / (2 * math.pi), 100 * -z.real / abs(z))  # noqa: E731
    modal, fem = (as_values(v) if isinstance(v, complex) else v for v in (modal, fem))
    ids = {"solver": "fem", "baseline": "modal", "mode_label": mode, "speed_kt": speed_kt}
    rows = [{**ids, "quantity": "frequency", "modal": modal[0], "fem": fem[0], "difference": fem[0] - modal[0]},
            {**ids, "quantity": "damping", "modal": modal[1], "fem": fem[1], "difference": fem[1] - modal[1]}]
    roots = {(solver, mode, speed_kt): root(*values) for solver, values in (("modal", modal), ("fem", fem))
             if values[1] < 100.0}
    return rows, roots


def _eigen(speed_kt, *roots):
    return pd.DataFrame({"speed_kt": speed_kt, "real_per_s": [r.real for r in roots],
                         "imag_rad_per_s": [r.imag for r in roots]})


def test_a_damping_difference_is_explained_when_the_refined_root_comes_closer_by_the_shrink_factor():
    rows, roots = _pair(200.0, modal=(3.0, 56.7), fem=(3.0, 56.4))
    fem, modal = root(3.0, 56.4), root(3.0, 56.7)
    distance = abs(modal - fem)
    closer = fem + 0.5 * (modal - fem)            # refined halfway: 0.5 <= 0.6
    not_enough = fem + 0.7 * (modal - fem)        # refined only 30 % closer
    failing = [rows[1]]
    assert explained(failing, roots, _eigen(200.0, closer, 10j), []) == [True]
    assert explained(failing, roots, _eigen(200.0, not_enough, 10j), []) == [False]
    assert abs(not_enough - fem) > TRUNCATION_SHRINK * distance
    assert explained(failing, roots, _eigen(190.0, closer), []) == [False]      # no refined root at that speed
    assert explained(failing, {}, _eigen(200.0, closer, 10j), []) == [False]   # no roots of the mode there


def test_a_real_root_against_an_oscillating_one_is_compared_as_roots():
    # Fig. 11, +4 % R oversling, 140 kt (measured): the heavily damped regressive gimbal just past critical damping
    # in solver_fem (two real roots, -30.668 and -27.813, tracked apart) and just short of it in solver_modal
    # (-28.904 +- 0.526i): frequency 0 against 0.084 Hz. Refined, solver_modal's pair splits into -30.470 and
    # -27.724: 0.20 from the FE root, 0.11 of the original 1.84
    fem, modal = complex(-30.668, 0.0), complex(-28.904, 0.526)
    rows, _ = _pair(140.0, modal=modal, fem=fem, mode="gimbal_regressive")
    roots = {("modal", "gimbal_regressive", 140.0): modal, ("fem", "gimbal_regressive", 140.0): fem}
    assert rows[0]["fem"] == 0.0 and rows[1]["fem"] == pytest.approx(100.0)   # the row alone holds no FE root
    refined = _eigen(140.0, complex(-30.470, 0.0), complex(-27.724, 0.0))
    assert explained([rows[0]], roots, refined, []) == [True]
    assert explained([rows[0]], roots, _eigen(140.0, complex(-29.0, 0.5)), []) == [False]


def test_a_flutter_speed_difference_is_explained_by_the_refined_flutter_speed_of_the_same_mode():
    row = {"solver": "fem", "baseline": "modal", "mode_label": "wing_beam", "speed_kt": math.nan,
           "quantity": "flutter_speed", "modal": 196.29, "fem": 194.23, "difference": -2.06}
    refined = [{**row, "difference": -1.2}]                 # 0.58 of the original
    assert explained([row], {}, pd.DataFrame(), refined) == [True]
    assert explained([row], {}, pd.DataFrame(), [{**row, "difference": -1.5}]) == [False]
    assert explained([row], {}, pd.DataFrame(), [{**row, "mode_label": "pylon_yaw"}]) == [False]


def test_the_rule_applies_to_the_modal_fem_pair_on_elastic_blades_only():
    elastic, rigid = resolve("fig07_elastic_rotor")[0], resolve("fig06_rigid_rotor_wing")[0]
    pair = {"solver": "fem", "baseline": "modal"}
    assert applies(elastic, pair) and applies(elastic, {"solver": "modal", "baseline": "fem"})
    assert not applies(rigid, pair) and not applies(elastic, {"solver": "perturbed", "baseline": "modal"})


def test_the_refined_sub_case_changes_only_solver_modals_discretization():
    unsteady = resolve("fig09_unsteady_aero")[0]
    refined = refined_modal(unsteady)
    assert (refined.numerics.modal.flap_modes, refined.numerics.modal.lag_modes,
            refined.numerics.modal.torsion_modes, refined.numerics.modal.aero_states) == (8, 6, 5, 6)
    assert refined.model == unsteady.model and refined.numerics.fem == unsteady.numerics.fem
    quasi_steady = refined_modal(resolve("fig07_elastic_rotor")[0])
    assert quasi_steady.numerics.modal.aero_states == resolve("fig07_elastic_rotor")[0].numerics.modal.aero_states


def test_the_finest_sub_case_refines_solver_modal_further_at_the_airspeeds_asked_under_its_own_id():
    unsteady = resolve("fig09_unsteady_aero")[0]
    finest = finest_modal(unsteady, [30.0, 190.0])
    modal, own = finest.numerics.modal, unsteady.numerics.modal
    assert (modal.flap_modes, modal.lag_modes, modal.torsion_modes, modal.aero_states) == (12, 10, 8, 6)
    assert (modal.beam_elements_yoke, modal.beam_elements_cuff, modal.beam_elements_blade) == (
        2 * own.beam_elements_yoke, 2 * own.beam_elements_cuff, 2 * own.beam_elements_blade)
    assert finest.model.operating.speeds_kt == (30.0, 190.0) and finest.id == unsteady.id + FINEST_SUFFIX
    assert dataclasses.replace(finest.model, operating=unsteady.model.operating) == unsteady.model
    assert finest.numerics.fem == unsteady.numerics.fem


def test_report_reads_the_refined_runs_its_directory_holds_and_names_the_missing_ones(tmp_path, capsys):
    from cases.results import write_table
    from compare.commands import REFINED_TABLE, _stored_refined
    from compare.outputs import Staging

    elastic = resolve("fig07_elastic_rotor")[0]
    other = resolve("fig09_unsteady_aero")[0]
    stored = _eigen(170.0, root(3.0, 50.0)).assign(subcase_id=elastic.id, solver="modal")
    write_table(stored, tmp_path, REFINED_TABLE)
    staging = Staging(tmp_path / "out", force=False, command="report")
    try:
        rows = _stored_refined(tmp_path, staging)("modal", [elastic, other])
        assert rows.equals(stored) and (staging.path / f"{REFINED_TABLE}.parquet").is_file()   # kept in the output
    finally:
        staging.discard()
    note = capsys.readouterr().err
    assert "no refined modal run of 1 sub-cases" in note and other.id in note and elastic.id not in note


def test_a_root_difference_both_refined_realizations_remove_is_explained_by_them():
    # Fig. 16 (delta3 -45 deg), 120 kt, gimbal regressive (measured): modal -46.350+37.144i, FE -47.744+41.098i;
    # refined modal -45.090+38.980i (0.81 of the distance: not truncation), FE with 6 lags -44.862+39.369i: the
    # refined pair 0.45 apart, 0.11 of the original
    from compare.truncation import explained_by_realization

    modal, fem = complex(-46.350, 37.144), complex(-47.744, 41.098)
    rows, roots = _pair(120.0, modal=modal, fem=fem, mode="gimbal_regressive")
    refined_modal, refined_fem = _eigen(120.0, complex(-45.090, 38.980)), _eigen(120.0, complex(-44.862, 39.369), 5j)
    assert explained_by_realization([rows[0]], roots, refined_modal, refined_fem) == [True]
    far_fem = _eigen(120.0, complex(-47.0, 41.5))         # the FE realization did not move toward the modal root
    assert explained_by_realization([rows[0]], roots, refined_modal, far_fem) == [False]
    assert explained_by_realization([rows[0]], roots, refined_modal, _eigen(110.0, fem)) == [False]
