"""The regressive-lag parity failures of Figs. 13-18 traced to the rotating lag frequency under precone, and closed.

docs/parity-diagnosis.md has the in-flight measurements. In vacuum (no air loads, so no modal truncation of the
aerodynamics), on the softest failing member (Fig. 13, yoke chord stiffness x 0.6): with 2.5 deg precone
solver_modal's second-order beam put the rotating collective lag 0.05 % below solver_fem's (0.23 % at 5 deg);
without precone, or with the yoke 10x stiffer in flap (so the centrifugal force hardly bends it back from the
precone), the two agreed to 0.01 %. The fixed-frame regressive lag sits at the small difference
|omega_lag - Omega| (0.3 Hz), so that 0.05 % (0.006 Hz) was 2 % of its frequency: at 38 % critical the damping
ratios differed by 0.6 points although the decay rates agreed to 0.05 %. The gap was the yoke's static bending
seen through slope^2 terms the second-order beam left out: the foreshortening's -s^4/8 (3.5e-4 of the 2.5 deg
gap on a converged mesh) and the bending angle arcsin(s) taken as s (2.6e-4). With both exact (solver_modal/beam.py)
the precone moves the two solvers' lag alike, and the regressive lag's damping ratio differs as without precone.
"""

import dataclasses

import pytest

from cases import paper_cases
from compare.runner import HAS_RESULTS, plan, run
from compare.store import outcome_tables
from compare.study import compare_run

MEMBER = "fig13_yoke_chord_stiffness[chord_stiffness_lb_in2_scale=0.6]"
SPEED_KT = (60.0,)
"""Airspeed is unused in vacuum; one station keeps the run short."""

AGREED_GAP = 2e-4
"""Relative lag-frequency difference counted as agreement: measured 1.1e-4 without precone and 1.0e-4 with the
stiff yoke (both solvers' own discretizations: refining solver_modal's beam 4x moves its lag by 0.8e-4)."""
PRECONE_AGREEMENT = 2e-5
"""How far the precone may move the two solvers' lag frequencies apart (the gap with precone less the gap without):
measured -2e-6 at 2.5 deg and -8e-6 at 5 deg; the second-order beam left -6.0e-4 and -2.4e-3."""
DECAY_RATE_AGREEMENT = 2e-3
"""Relative difference of the regressive lag's decay rates (real parts): measured 1.7e-4; the structural damping
that sets them is one definition in both solvers (docs/design.md)."""
DAMPING_RATIO_AGREEMENT = 1e-3
"""How far the precone may move the regressive lag's damping ratios apart: measured 0.0002 at 2.5 deg (differences
-0.0015 with, -0.0013 without) and 0.0004 at 5 deg; the second-order beam left 0.0078 at 2.5 deg."""


def _vacuum(subcase, precone_deg=None, yoke_flap_scale=1.0):
    model = subcase.model
    aero = dataclasses.replace(model.aero, loads="none", section_model="linear", airfoils=(),
                               unsteady_model="quasi_steady", inflow="none")
    yoke = model.rotor.elastic.yoke
    yoke = dataclasses.replace(yoke, flap_stiffness_lb_in2=yoke.flap_stiffness_lb_in2.scaled(yoke_flap_scale))
    rotor = dataclasses.replace(model.rotor, elastic=dataclasses.replace(model.rotor.elastic, yoke=yoke),
                                precone_deg=model.rotor.precone_deg if precone_deg is None else precone_deg)
    operating = dataclasses.replace(model.operating, speeds_kt=SPEED_KT)
    return dataclasses.replace(subcase, model=dataclasses.replace(model, aero=aero, rotor=rotor, operating=operating))


def _roots(subcase, executor, cache):
    """{(solver, mode label): root} of the vacuum set-up."""
    outcomes = run(plan([subcase], ["modal", "fem"]), executor=executor, cache=cache, progress=False)
    assert all(o.status in HAS_RESULTS for o in outcomes), [o.reason for o in outcomes]
    eigen = compare_run(outcome_tables(outcomes, {subcase.id: subcase})).eigen
    eigen = eigen[eigen["mode_label"].isin(["lag_collective", "lag_regressive"])]
    roots = {(row.solver, row.mode_label): complex(row.real_per_s, row.imag_rad_per_s) for row in eigen.itertuples()}
    assert len(roots) == 4, sorted(roots)
    return roots


def _lag_gap(roots):
    """(modal - fem) / fem of the rotating collective lag frequency."""
    modal, fem = roots["modal", "lag_collective"].imag, roots["fem", "lag_collective"].imag
    return (modal - fem) / fem


def _damping_ratio_gap(roots):
    """modal - fem damping ratio of the regressive lag."""
    modal, fem = roots["modal", "lag_regressive"], roots["fem", "lag_regressive"]
    return -modal.real / abs(modal) + fem.real / abs(fem)


@pytest.mark.slow
def test_precone_moves_both_solvers_lag_alike(parity_executor, parity_cache):
    subcase = {s.id: s for case in paper_cases() for s in case.subcases}[MEMBER]
    assert subcase.model.rotor.precone_deg == 2.5
    flat = _roots(_vacuum(subcase, precone_deg=0.0), parity_executor, parity_cache)
    stiff = _roots(_vacuum(subcase, yoke_flap_scale=10.0), parity_executor, parity_cache)
    assert abs(_lag_gap(flat)) < AGREED_GAP
    assert abs(_lag_gap(stiff)) < AGREED_GAP

    for precone_deg in (2.5, 5.0):
        coned = _roots(_vacuum(subcase, precone_deg=precone_deg), parity_executor, parity_cache)
        assert abs(_lag_gap(coned) - _lag_gap(flat)) < PRECONE_AGREEMENT, precone_deg
        modal, fem = coned["modal", "lag_regressive"], coned["fem", "lag_regressive"]
        assert abs(modal.real - fem.real) < DECAY_RATE_AGREEMENT * abs(fem.real)
        assert abs(_damping_ratio_gap(coned) - _damping_ratio_gap(flat)) < DAMPING_RATIO_AGREEMENT, precone_deg
