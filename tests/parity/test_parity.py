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
1 torsion), solver_fem every beam DOF. An elastic comparison outside tolerance
passes only if it is truncation-explained: refining solver_modal's
discretization moves its root onto the FE root (compare.truncation, the rule
and its measurements; the same rule forms the report's parity verdicts).
"""

import dataclasses

import pytest

from cases import paper_cases
from compare.known_differences import load_known_differences
from compare.runner import FAILED, SKIPPED, plan, run
from compare.store import outcome_tables
from compare.study import EXPLAINED_BY, NOT_FOUND, compare_run
from compare.tolerances import FAIL, Tolerances

REPRESENTATIVE = {
    "fig03_single_load_path[delta3_deg=-15]",
    "fig06_rigid_rotor_wing[rotor_mass_accounting=remove_lumped_mass]",
    "fig07_elastic_rotor",
    "fig10_xv15_airfoils",
}
SUBCASES = {s.id: s for case in paper_cases() for s in case.subcases}

REPRESENTATIVE_SPEEDS_KT = {"fig07_elastic_rotor": (30.0, 60.0, 100.0, 150.0, 170.0, 180.0, 190.0, 200.0),
                            "fig10_xv15_airfoils": (30.0, 100.0, 150.0, 160.0, 170.0, 180.0, 190.0, 200.0)}
"""The default run's elastic sub-cases at 8 of their 18 airspeeds (the full sweeps are in the slow set): Fig. 7
(quasi-steady) at the ends, the regressive-lag crossing region and every speed around the wing-beam flutter
crossing (180-190 kt); Fig. 10 (unsteady aerodynamics, C81 tables: the whole aerodynamic model of Figs. 10-19)
at every speed around its three crossings (wing torsion ~175, wing beam ~182, wing chord ~187 kt). The
flutter verdicts are formed on the same 10-kt grid as the full sweeps; the FE sweeps cost in proportion to
their speeds."""


KNOWN_DIFFERENCES = {sub: known.cause for sub, known in load_known_differences(known_subcases=set(SUBCASES)).items()}
"""Sub-cases whose all-modes parity fails for a cause found and stated (cases/data/paper/known_differences.toml);
strict, so a fix shows as XPASS."""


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
    assert_parity(subcase, parity_executor, parity_cache)


def assert_parity(subcase, executor, cache):
    """Both solvers run the sub-case (skipped with the reason where one cannot), have the followed mode, and agree
    on every matched root and flutter speed, or differ only where solver_modal's truncation explains it
    (compare.truncation: the report's parity verdict is the same rule)."""
    outcomes = run(plan([subcase], ["modal", "fem"]), executor=executor, cache=cache, progress=False)
    crashed = [f"{o.solver}: {o.reason}" for o in outcomes if o.status == FAILED]
    assert not crashed, "solver failed: " + "; ".join(crashed)
    skipped = [f"{o.solver}: {o.reason}" for o in outcomes if o.status == SKIPPED]
    if skipped:
        pytest.skip("not comparable yet: " + "; ".join(skipped))

    def refine(solver, refined):  # the refined runs compare.truncation asks for
        outcomes = run(plan(refined, [solver]), executor=executor, cache=cache, progress=False)
        assert all(o.status not in (FAILED, SKIPPED) for o in outcomes), [o.reason for o in outcomes]
        return outcome_tables(outcomes, {s.id: s for s in refined}).eigen

    comparison = compare_run(outcome_tables(outcomes, {subcase.id: subcase}), Tolerances(), refine=refine,
                             ran={subcase.id: subcase})
    summary = comparison.summary.iloc[0]
    followed = summary["followed_mode"]
    assert summary["modal_status"] != NOT_FOUND and summary["fem_status"] != NOT_FOUND, \
        f"followed mode {followed} not found (modal: {summary['modal_status']}, fem: {summary['fem_status']})"
    differences = comparison.differences
    assert not differences.empty, "no mode matched between the solvers"
    failing = differences[(differences["verdict"] == FAIL) & (differences[EXPLAINED_BY] == "")]
    detail = failing[["mode_label", "speed_kt", "quantity", "modal", "fem", "difference", "tolerance"]].head(12)
    assert failing.empty, f"{len(failing)} of {len(differences)} comparisons outside tolerance and not explained by " \
        f"refining the discretizations:\n{detail.to_string()}"
    assert summary["parity_verdict"] == "pass"     # the report's verdict is the same rule
