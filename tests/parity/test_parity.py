"""Parity: on every paper sub-case both solvers support, the two agree within the stated tolerances.

These are the guard later physics changes run against. The default run covers
a representative sub-case of each modeling stage: the rigid pylon with the
single load path (Fig. 3), the rigid dual-load-path rotor on the wing modes
(Fig. 6, which covers the dual load path of Figs. 4-5 too) and the elastic
rotor (Fig. 7, at 8 of its 18 airspeeds: REPRESENTATIVE_SPEEDS_KT). Measured
on two loaded cores: Fig. 3 about 25 s, Fig. 6 about 30 s, Fig. 7 about 140 s
for the whole sweep. Every paper sub-case, whole, is in the slow set
(``pytest -m slow tests/parity``). A sub-case a solver
does not support yet, or whose airfoil tables are missing, is skipped with
that reason: a parity test never passes without comparing.

Tolerances are the docs/design.md defaults (compare.tolerances.Tolerances): the
paper's two codes agree about that well in its figures, and the two solvers
here implement the same shared conventions, so they should do at least as well.

Elastic blades: solver_modal keeps the paper's CAMRAD II modes (3 flap, 2 lag,
1 torsion), solver_fem every beam DOF. Where that truncation is the cause of a
difference outside tolerance, refining the modal basis moves the modal root onto
the FE root; a difference of formulation or convention stays where it is. So an
elastic comparison outside tolerance passes only if it is truncation-explained:
with REFINED_MODAL_BASIS the modal root nearest the FE root is at most
TRUNCATION_SHRINK of the original distance from it (eigenvalues in the complex
plane). Measured on Fig. 7 with 8/6/5 modes: the heavily damped (94 %) gimbal
regressive root, whose damped frequency differs 3.5 % (1.031 vs 1.069 Hz at
30 kt; at that damping a 0.4-point damping change moves the damped frequency
3 %), comes to 0.40 of its distance; the wing-beam damping beyond flutter
(-1.574 vs -1.780 % at 200 kt) to 0.48; the ~930 Hz flap-torsion root (1.2 %
apart) to 0.10.
"""

import cmath
import dataclasses
import math

import numpy as np
import pytest

from cases import paper_cases
from compare.runner import FAILED, SKIPPED, plan, run
from compare.store import outcome_tables
from compare.study import NOT_FOUND, compare_run
from compare.tolerances import FAIL, Tolerances

REPRESENTATIVE = {
    "fig03_single_load_path[delta3_deg=-15]",
    "fig06_rigid_rotor_wing[rotor_mass_accounting=remove_lumped_mass]",
    "fig07_elastic_rotor",
}
SUBCASES = {s.id: s for case in paper_cases() for s in case.subcases}

REFINED_MODAL_BASIS = dict(flap_modes=8, lag_modes=6, torsion_modes=5)
"""A modal basis three times the paper's, enough to show the direction of convergence on every root the parity
suite compares (Fig. 7, 200 kt: wing-beam damping -1.574, -1.683, -1.701 % with 6, 19 and 24 modes, FE -1.780;
24 modes cost twice as much for little more)."""

TRUNCATION_SHRINK = 0.6
"""Largest ratio (refined distance / original distance to the FE root) that counts as truncation-explained.
Refinement to 19 modes brought the Fig. 7 differences to 0.10-0.48 of their size (24 modes: 0.10-0.38); a
difference that refinement does not cut by 40 % is not convergence toward the FE model and fails."""


REPRESENTATIVE_SPEEDS_KT = {"fig07_elastic_rotor": (30.0, 60.0, 100.0, 150.0, 170.0, 180.0, 190.0, 200.0)}
"""The default run's elastic sub-case at 8 of its 18 airspeeds (the full sweep is in the slow set): the ends,
the regressive-lag crossing region and every speed around the wing-beam flutter crossing (180-190 kt), so the
flutter verdict is formed on the same 10-kt grid; the FE sweep costs in proportion to its speeds (~140 s for
all 18 on two loaded cores)."""


def _params():
    return ([pytest.param(i, True, id=f"{i}-representative") for i in sorted(REPRESENTATIVE)]
            + [pytest.param(i, False, id=i, marks=pytest.mark.slow) for i in SUBCASES])


def _at_speeds(subcase, speeds_kt):
    operating = dataclasses.replace(subcase.model.operating, speeds_kt=tuple(speeds_kt))
    return dataclasses.replace(subcase, model=dataclasses.replace(subcase.model, operating=operating))


def test_representative_subset_names_real_subcases():
    assert REPRESENTATIVE <= set(SUBCASES)
    for subcase_id, speeds in REPRESENTATIVE_SPEEDS_KT.items():
        assert set(speeds) <= set(SUBCASES[subcase_id].model.operating.speeds_kt), subcase_id


@pytest.mark.parametrize("subcase_id,representative", _params())
def test_solvers_agree(subcase_id, representative, parity_cache, parity_executor):
    subcase = SUBCASES[subcase_id]
    if representative and subcase_id in REPRESENTATIVE_SPEEDS_KT:
        subcase = _at_speeds(subcase, REPRESENTATIVE_SPEEDS_KT[subcase_id])
    outcomes = run(plan([subcase], ["modal", "fem"]), executor=parity_executor, cache=parity_cache, progress=False)
    crashed = [f"{o.solver}: {o.reason}" for o in outcomes if o.status == FAILED]
    assert not crashed, "solver failed: " + "; ".join(crashed)
    skipped = [f"{o.solver}: {o.reason}" for o in outcomes if o.status == SKIPPED]
    if skipped:
        pytest.skip("not comparable yet: " + "; ".join(skipped))

    comparison = compare_run(outcome_tables(outcomes, {subcase.id: subcase}), Tolerances())
    summary = comparison.summary.iloc[0]
    followed = summary["followed_mode"]
    assert summary["modal_status"] != NOT_FOUND and summary["fem_status"] != NOT_FOUND, \
        f"followed mode {followed} not found (modal: {summary['modal_status']}, fem: {summary['fem_status']})"
    differences = comparison.differences
    assert not differences.empty, "no mode matched between the solvers"
    failing = differences[differences["verdict"] == FAIL]
    if not failing.empty and subcase.model.rotor.blade_model == "elastic":
        failing = _not_truncation_explained(subcase, failing, differences, parity_executor, parity_cache)
    detail = failing[["mode_label", "speed_kt", "quantity", "modal", "fem", "difference", "tolerance"]].head(12)
    assert failing.empty, f"{len(failing)} of {len(differences)} comparisons outside tolerance:\n{detail.to_string()}"


def _root(frequency_hz: float, damping_percent: float) -> complex:
    """The eigenvalue (1/s) of a root given as damped frequency and damping ratio (-real / |root|)."""
    zeta = damping_percent / 100.0
    imag = 2.0 * math.pi * frequency_hz
    return complex(-zeta * imag / math.sqrt(1.0 - zeta * zeta) if abs(zeta) < 1.0 else -math.inf, imag)


def _not_truncation_explained(subcase, failing, differences, executor, cache):
    """The failing rows whose FE root the refined modal basis does not approach (see the module docstring)."""
    modal = subcase.numerics.modal
    refined = dataclasses.replace(subcase, numerics=dataclasses.replace(
        subcase.numerics, modal=dataclasses.replace(modal, **REFINED_MODAL_BASIS)))
    (outcome,) = run(plan([refined], ["modal"]), executor=executor, cache=cache, progress=False)
    assert outcome.status not in (FAILED, SKIPPED), f"refined modal run: {outcome.reason}"
    eigen = outcome.result.eigen
    unexplained = []
    for index, row in failing.iterrows():
        pair = differences[(differences["mode_label"] == row["mode_label"])
                           & (differences["speed_kt"] == row["speed_kt"])]
        value = {q: pair[pair["quantity"] == q].iloc[0] for q in ("frequency", "damping")}
        fem = _root(value["frequency"]["fem"], value["damping"]["fem"])
        original = abs(_root(value["frequency"]["modal"], value["damping"]["modal"]) - fem)
        at_speed = eigen[eigen["speed_kt"] == row["speed_kt"]]
        roots = at_speed["real_per_s"].to_numpy() + 1j * at_speed["imag_rad_per_s"].to_numpy()
        closest = float(np.min(np.abs(roots - fem))) if len(roots) else math.inf
        if not (cmath.isfinite(fem) and closest <= TRUNCATION_SHRINK * original):
            unexplained.append(index)
    return failing.loc[unexplained]
