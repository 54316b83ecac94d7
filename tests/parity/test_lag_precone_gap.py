"""The regressive-lag parity failures of Figs. 13-18 traced to the rotating lag frequency under precone.

docs/parity-diagnosis.md has the in-flight measurements. In vacuum (no air loads, so no modal truncation of the
aerodynamics), on the softest failing member (Fig. 13, yoke chord stiffness x 0.6): with 2.5 deg precone
solver_modal's rotating collective lag frequency lies 0.05 % below solver_fem's; without precone, or with the
yoke 10x stiffer in flap (so the centrifugal force hardly bends it back from the precone), the two agree to
0.01 %. The same static-deflection gap as the 5 deg precone known difference (tests/parity/test_parity.py). The
fixed-frame regressive lag sits at the small difference |omega_lag - Omega| (0.3 Hz), so that 0.05 % (0.006 Hz)
is 2 % of its frequency: at 38 % critical the damping ratios differ by 0.6 points although the decay rates
agree to 0.05 %, which is why these roots fail the damping tolerance with the frequency tolerance met.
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
"""Relative lag-frequency difference counted as agreement: measured 1.1e-4 without precone and 0.75e-4 with the
stiff yoke (both solvers' own discretizations: refining solver_modal's beam moves its lag by 1e-4)."""
PRECONE_GAP = 3e-4
"""Smallest gap that shows the precone effect: measured 4.9e-4 (modal below fem) with 2.5 deg precone."""
DECAY_RATE_AGREEMENT = 2e-3
"""Relative difference of the regressive lag's decay rates (real parts): measured 5e-4; the structural damping
that sets them is one definition in both solvers (docs/design.md)."""
DAMPING_RATIO_GAP = 0.004
"""Smallest regressive-lag damping-ratio difference the frequency gap gives: measured 0.0066 (38.8 vs 38.2 %)."""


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


@pytest.mark.slow
def test_lag_frequency_gap_follows_the_precone_deflection(parity_executor, parity_cache):
    subcase = {s.id: s for case in paper_cases() for s in case.subcases}[MEMBER]
    assert subcase.model.rotor.precone_deg == 2.5
    coned = _roots(_vacuum(subcase), parity_executor, parity_cache)
    flat = _roots(_vacuum(subcase, precone_deg=0.0), parity_executor, parity_cache)
    stiff = _roots(_vacuum(subcase, yoke_flap_scale=10.0), parity_executor, parity_cache)

    assert abs(_lag_gap(flat)) < AGREED_GAP
    assert abs(_lag_gap(stiff)) < AGREED_GAP
    assert _lag_gap(coned) < -PRECONE_GAP

    modal, fem = coned["modal", "lag_regressive"], coned["fem", "lag_regressive"]
    assert abs(modal.real - fem.real) < DECAY_RATE_AGREEMENT * abs(fem.real)
    assert -modal.real / abs(modal) - (-fem.real / abs(fem)) > DAMPING_RATIO_GAP
