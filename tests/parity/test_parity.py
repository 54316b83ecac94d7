"""Parity: on every paper sub-case both solvers support, the two agree within the stated tolerances.

These are the guard later physics changes run against. The default run covers
a representative sub-case of each modeling stage: the rigid pylon with the
single load path (Fig. 3), the rigid dual-load-path rotor on the wing modes
(Fig. 6, which covers the dual load path of Figs. 4-5 too), the elastic
rotor (Fig. 7) and the elastic rotor with unsteady aerodynamics and airfoil
tables (Fig. 10), each elastic one at 8 of its 18 airspeeds
(REPRESENTATIVE_SPEEDS_KT). Measured on two quiet cores: Fig. 3 about 7 s, Fig. 6
about 9 s, Fig. 7 about 12 s, Fig. 10 about 21 s. Every paper sub-case, whole, is in the slow set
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
with REFINED_MODAL_BASIS (and, with unsteady aerodynamics, REFINED_MODAL_AERO:
the two C(k) realizations are discretizations of one function too) the modal
root nearest the FE root is at most TRUNCATION_SHRINK of the original distance
from it (eigenvalues in the complex plane), or for a flutter speed, the refined
modal flutter speed of the same mode is. Measured on Fig. 7 with 8/6/5 modes:
the heavily damped (94 %) gimbal regressive root, whose damped frequency differs
3.5 % (1.031 vs 1.069 Hz at 30 kt; at that damping a 0.4-point damping change
moves the damped frequency 3 %), comes to 0.40 of its distance; the wing-beam
damping beyond flutter (-1.574 vs -1.780 % at 200 kt) to 0.48; the ~930 Hz
flap-torsion root (1.2 % apart) to 0.10. Figs. 9-12: Fig. 9's regressive lag at
190-200 kt (55-57 % critical, 0.30 points apart) to 0.43; the wing-beam flutter
speed at -2 % R undersling (196.29 vs 194.23 kt) to 0.58 (8/6/5 modes and 6
aero states: 195.42 kt); the pylon-yaw flutter speed at +4 % R oversling (178.91
vs 176.29 kt) to 0.47.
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
    "fig10_xv15_airfoils",
}
SUBCASES = {s.id: s for case in paper_cases() for s in case.subcases}

REFINED_MODAL_BASIS = dict(flap_modes=8, lag_modes=6, torsion_modes=5)
"""A modal basis three times the paper's, enough to show the direction of convergence on every root the parity
suite compares (Fig. 7, 200 kt: wing-beam damping -1.574, -1.683, -1.701 % with 6, 19 and 24 modes, FE -1.780;
24 modes cost twice as much for little more)."""

REFINED_MODAL_AERO = dict(aero_states=6)
"""With thin-airfoil aerodynamics the refined modal run also takes solver_modal's most accurate C(k) fit (6
states, error 0.00025, against the default 4 states' 0.0017 and solver_fem's default 5 lags' 0.0006): the two
realizations' error is a discretization of the same function, like the modal truncation. Measured on Fig. 9's
regressive lag at 200 kt (56 % critical): modal 56.713, FE 56.406 %; refined basis 56.631, refined basis and 6
states 56.540 (the distance to FE 0.31 -> 0.22 -> 0.13 points)."""

TRUNCATION_SHRINK = 0.6
"""Largest ratio (refined distance / original distance to the FE root) that counts as truncation-explained.
Refinement to 19 modes brought the Fig. 7 differences to 0.10-0.48 of their size (24 modes: 0.10-0.38); a
difference that refinement does not cut by 40 % is not convergence toward the FE model and fails."""


REPRESENTATIVE_SPEEDS_KT = {"fig07_elastic_rotor": (30.0, 60.0, 100.0, 150.0, 170.0, 180.0, 190.0, 200.0),
                            "fig10_xv15_airfoils": (30.0, 100.0, 150.0, 160.0, 170.0, 180.0, 190.0, 200.0)}
"""The default run's elastic sub-cases at 8 of their 18 airspeeds (the full sweeps are in the slow set): Fig. 7
(quasi-steady) at the ends, the regressive-lag crossing region and every speed around the wing-beam flutter
crossing (180-190 kt); Fig. 10 (unsteady aerodynamics, C81 tables: the whole aerodynamic model of Figs. 10-19)
at every speed around its three crossings (wing torsion ~175, wing beam ~182, wing chord ~187 kt). The
flutter verdicts are formed on the same 10-kt grid as the full sweeps; the FE sweeps cost in proportion to
their speeds."""


KNOWN_DIFFERENCES = {
    "fig12_precone[precone_deg=5.0]": (
        "5 deg precone on the elastic blade: the regressive lag 0.04 Hz (1-2 %) and the second cyclic flap 1.4 % "
        "apart at every speed, and 2.5 points of damping where the lag crosses the wing beam (30-40 kt); the "
        "refined modal basis does not move them (a formulation difference, not truncation). In vacuum at 742 RPM "
        "5 deg precone lowers the first flap frequency 0.54 % in solver_modal and 0.11 % in solver_fem (a rigid "
        "hinged blade: 0.01 %): the centrifugal force bends the yoke back to 0.75-0.76 deg coning (tip 3.4 in "
        "below the coned line), and the gap follows that static deflection, not the precone: with the yoke 10x "
        "stiffer in flap (coning 3.07 deg) the two agree to 0.06 % (-0.66 / -0.61 %), at half the rotor speed "
        "(coning 2.11 deg) to 0.1 %. solver_modal's second-order (moderate-deflection) beam leaves out terms of "
        "relative size slope^2 ~ 0.5 % at a 0.07-rad static slope; solver_fem's beams are geometrically exact. "
        "Flutter speeds agree (181.4 / 180.9 kt)."),
}
"""Sub-cases whose all-modes parity fails for a cause found and stated; strict, so a fix shows as XPASS."""


def _params():
    def marks(subcase_id):
        known = KNOWN_DIFFERENCES.get(subcase_id)
        return [pytest.mark.slow] + ([pytest.mark.xfail(strict=True, reason=known)] if known else [])

    return ([pytest.param(i, True, id=f"{i}-representative") for i in sorted(REPRESENTATIVE)]
            + [pytest.param(i, False, id=i, marks=marks(i)) for i in SUBCASES])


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
        failing = _not_truncation_explained(subcase, outcomes, failing, differences, parity_executor, parity_cache)
    detail = failing[["mode_label", "speed_kt", "quantity", "modal", "fem", "difference", "tolerance"]].head(12)
    assert failing.empty, f"{len(failing)} of {len(differences)} comparisons outside tolerance:\n{detail.to_string()}"


def _root(frequency_hz: float, damping_percent: float) -> complex:
    """The eigenvalue (1/s) of a root given as damped frequency and damping ratio (-real / |root|)."""
    zeta = damping_percent / 100.0
    imag = 2.0 * math.pi * frequency_hz
    return complex(-zeta * imag / math.sqrt(1.0 - zeta * zeta) if abs(zeta) < 1.0 else -math.inf, imag)


def _refined_modal(subcase):
    """The sub-case with solver_modal's refined discretization (REFINED_MODAL_BASIS, and REFINED_MODAL_AERO with
    unsteady aerodynamics)."""
    refined = dict(REFINED_MODAL_BASIS)
    if subcase.model.aero.unsteady_model == "thin_airfoil":
        refined.update(REFINED_MODAL_AERO)
    modal = dataclasses.replace(subcase.numerics.modal, **refined)
    return dataclasses.replace(subcase, numerics=dataclasses.replace(subcase.numerics, modal=modal))


def _not_truncation_explained(subcase, outcomes, failing, differences, executor, cache):
    """The failing rows that the refined modal discretization does not bring toward solver_fem (module
    docstring): for a root, the refined modal root nearest the FE root must lie within TRUNCATION_SHRINK of the
    original distance; for a flutter speed, the refined modal flutter speed of the same mode likewise."""
    (outcome,) = run(plan([_refined_modal(subcase)], ["modal"]), executor=executor, cache=cache, progress=False)
    assert outcome.status not in (FAILED, SKIPPED), f"refined modal run: {outcome.reason}"
    eigen = outcome.result.eigen
    fem = [o for o in outcomes if o.solver == "fem"]
    refined = compare_run(outcome_tables([outcome, *fem], {subcase.id: subcase}), Tolerances()).differences
    refined_flutter = refined[refined["quantity"] == "flutter_speed"].set_index("mode_label")["difference"]
    unexplained = []
    for index, row in failing.iterrows():
        if row["quantity"] == "flutter_speed":
            closer = refined_flutter.get(row["mode_label"], math.nan)
            if not abs(closer) <= TRUNCATION_SHRINK * abs(row["difference"]):
                unexplained.append(index)
            continue
        pair = differences[(differences["mode_label"] == row["mode_label"])
                           & (differences["speed_kt"] == row["speed_kt"])]
        value = {q: pair[pair["quantity"] == q].iloc[0] for q in ("frequency", "damping")}
        fem_root = _root(value["frequency"]["fem"], value["damping"]["fem"])
        original = abs(_root(value["frequency"]["modal"], value["damping"]["modal"]) - fem_root)
        at_speed = eigen[eigen["speed_kt"] == row["speed_kt"]]
        roots = at_speed["real_per_s"].to_numpy() + 1j * at_speed["imag_rad_per_s"].to_numpy()
        closest = float(np.min(np.abs(roots - fem_root))) if len(roots) else math.inf
        if not (cmath.isfinite(fem_root) and closest <= TRUNCATION_SHRINK * original):
            unexplained.append(index)
    return failing.loc[unexplained]
