"""Fig. 7 from solver_fem (elastic rotor on the Table 3 wing/pylon): the wing-beam flutter speed beside the
paper's 185 kt, the checks the paper's text allows a solver to make on itself, and the numerical ones.

The wing-beam and regressive-lag roots are told apart by their kinetic-energy shares in the named
coordinates (compare.coordinates' generalized inertias): at each speed, of the lightly damped roots between
1.8 and 4.5 Hz, the pair with the most wing-beam plus lag energy; the one with more wing-beam energy is the
beam mode (they veer near 50 kt, where their shares are about equal). Nothing here is tuned toward the
paper; the measured numbers are in solver_fem/README.md.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np
import pytest
from rotor_testing import assert_stations_alike

import solver_fem
from cases import resolve
from cases.results import coordinate_names
from solver_fem.fe_rotor import build_fe_rotor
from solver_fem.stability import analyze_stability
from solver_fem.trim import zero_torque_trim

FIG7 = "fig07_elastic_rotor"
FIG6 = "fig06_rigid_rotor_wing[rotor_mass_accounting=remove_lumped_mass]"
NEAR_FLUTTER_KT = (180.0, 190.0)        # the sweep's interval holding the crossing (measured 185.9 kt)


def fig7(speeds=None, **fem):
    (sc,) = resolve(FIG7)
    model = sc.model
    if speeds is not None:
        model = dataclasses.replace(model, operating=dataclasses.replace(model.operating, speeds_kt=tuple(speeds)))
    numerics = dataclasses.replace(sc.numerics, fem=dataclasses.replace(sc.numerics.fem, **fem))
    return dataclasses.replace(sc, model=model, numerics=numerics)


@functools.cache
def near_flutter(elements=(4, 3, 5)):
    """solver_fem.analyze of Fig. 7 at the two speeds around the crossing, cached (two tests share it)."""
    yoke, cuff, blade = elements
    return solver_fem.analyze(fig7(NEAR_FLUTTER_KT, elements_yoke=yoke, elements_cuff=cuff, elements_blade=blade))


def beam_and_lag(result):
    """{speed: (beam row, lag row)} of the eigen table (see the module docstring)."""
    from compare.coordinates import coordinate_scales

    (sc,) = resolve(FIG7)
    scales = coordinate_scales(sc)
    names = coordinate_names(sc)
    out = {}
    for speed, g in result.eigen.groupby("speed_kt"):
        g = g[(g["frequency_hz"] > 1.8) & (g["frequency_hz"] < 4.5) & (g["damping_ratio"] < 0.6)]
        energy = np.stack([np.abs(g[f"shape_{n}_re"] + 1j * g[f"shape_{n}_im"]) ** 2 * scales[n] ** 2
                           for n in names], axis=1)
        share = energy / energy.sum(axis=1, keepdims=True)
        beam = share[:, names.index("wing_beam")]
        lag = share[:, [i for i, n in enumerate(names) if n.startswith("lag")]].sum(axis=1)
        pair = np.argsort(beam + lag)[-2:]
        first, second = sorted(pair, key=lambda i: -beam[i])
        out[float(speed)] = (g.iloc[first], g.iloc[second])
    return out


def crossing(speeds, values):
    """First sign change from positive to non-positive, linearly interpolated (None if none)."""
    for v0, v1, z0, z1 in zip(speeds, speeds[1:], values, values[1:]):
        if z0 > 0.0 >= z1:
            return v0 + (v1 - v0) * z0 / (z0 - z1)
    return None


def beam_flutter_speed(result):
    branches = beam_and_lag(result)
    speeds = sorted(branches)
    return crossing(speeds, [branches[v][0]["damping_ratio"] for v in speeds])


def test_fig07_wing_beam_flutter_speed_beside_the_paper():
    result = near_flutter()
    assert (result.trim["status"] == "converged").all(), result.trim["status"].tolist()
    speed = beam_flutter_speed(result)
    # paper: "Whirl flutter speed increased from 155 to 185 kt". Shown, not tuned: the band is the sweep's
    # interval around it, wide enough for the modelling readings the paper leaves open (A-MASS, A-EA, ...)
    # and narrow enough to catch a wrong coupling (the rigid rotor flutters 24 kt lower).
    assert speed is not None and 175.0 < speed < 195.0, speed


def test_fig07_nine_elements_reproduce_twelve():
    # paper: "Both CAMRAD II and RCAS models with nine nonlinear beam elements (three elements for yoke, one
    # element for cuff, and five elements for blade) exactly reproduced the results shown here". Issue:
    # within 0.5 kt of the flutter speed.
    # Measured 185.820 against 185.792 kt.
    twelve = beam_flutter_speed(near_flutter())
    nine = beam_flutter_speed(near_flutter((3, 1, 5)))
    assert abs(nine - twelve) < 0.5, (nine, twelve)


def test_fig07_mbc_matrices_are_the_same_at_every_station():
    # axial flow: the multiblade coefficient matrices are constant in azimuth (docs/design.md ladder 2); a
    # periodic coefficient left by a wrong transformation would be O(1) of the entry. Measured 3e-9 of the
    # largest entry (the time-derivative differencing of T and the reuse of the first station's tangents,
    # both ~1e-8); 1e-6 leaves room without hiding a 1/rev term.
    sc = fig7((150.0,))
    held, free = build_fe_rotor(sc, airframe="held"), build_fe_rotor(sc)
    trim = zero_torque_trim(held, sc, 150.0)
    result = analyze_stability(held, free, sc, trim, coordinate_names(sc), 150.0, by_symmetry=False)
    assert len(result.station_matrices) == 12
    assert_stations_alike(result, 1e-6)


def test_linearization_step_is_read():
    # numerics.fem.linearization_step is the step of the tangent check: at the default 1e-6 it passes
    # (measured 3e-9 to 6e-9 across Fig. 7), and a step far outside the range where a central difference is
    # a derivative (0.1: a tenth of an inch and of a radian) fails it, which makes the row a failure.
    base = near_flutter()
    assert (base.trim["linearization_step_check"] < 1e-7).all()
    coarse = solver_fem.analyze(fig7((180.0,), linearization_step=0.1))
    assert coarse.trim["status"].iloc[0].startswith("failed: stability")
    assert coarse.trim["linearization_step_check"].isna().all() and len(coarse.eigen) == 0


@pytest.mark.slow   # ~20 revolutions of the elastic march (~2 min)
def test_march_from_a_perturbed_start_reaches_the_same_trim_on_the_elastic_rotor():
    # The predictor only starts the march: from a start off by 0.02 deg in collective and with every cuff and
    # blade turned 0.02 deg nose up about its pitch axis (rigidly: node positions and triads, so the deflected
    # beams keep their strains and only the bearings and the link feel it), the march and the collective
    # controller must come back to the same periodic zero-torque solution. The rotor's collective modes are
    # lightly damped (the collective lag 1.3 % at 60 kt): the transient shrinks by only ~0.8 per revolution,
    # so the default periodicity (1e-6 of the state) takes over 60 revolutions (measured: not met in 60, the
    # collective then back to 4e-10 rad). This check asks for 1e-4 instead, which the march meets in ~20,
    # and compares what the march converged to: the collective to 1e-6 rad (both trims hold torque to 1e-3
    # in-lb, ~1e-7 rad) and the deflected blade to 1e-4 in (the periodicity's own level: ~1e-4 of a state
    # whose norm is ~1).
    speed = 60.0
    sc = fig7((speed,), periodicity_tolerance=1e-4)
    held = build_fe_rotor(sc, airframe="held")
    reference = zero_torque_trim(held, sc, speed)
    start = reference.states[0].copy()
    kick = math.radians(0.02)
    nodes, turn = held.feathering_turn(kick)
    start.rotations[nodes] = turn @ start.rotations[nodes]
    start.positions[nodes] = np.einsum("nij,nj->ni", turn, start.positions[nodes])   # pitch axes through the hub
    trim = zero_torque_trim(held, sc, speed, start=(start, reference.collective_rad + kick))
    assert trim.converged and trim.revolutions > 2, trim.status
    assert trim.collective_rad == pytest.approx(reference.collective_rad, abs=1e-6)
    assert abs(trim.torque_residual_in_lb) < sc.numerics.fem.torque_tolerance_in_lb
    worst = np.abs(trim.states[0].positions - reference.states[0].positions).max()
    assert worst < 1e-4, worst


# ----- the whole sweep (slow) -------------------------------------------------------------------------------------
@pytest.mark.slow   # the 18-speed sweep
def test_fig07_damping_peak_sits_at_the_regressive_lag_crossing(tools):
    # paper: "The peak damping occurs where the frequencies of the blade regressive lag mode and wing beam mode
    # cross" (about 50 kt). Checked on the solver's own crossing: within 10 kt of it.
    branches = beam_and_lag(tools.analyzed(FIG7))
    speeds = sorted(branches)
    beam_damping = [branches[v][0]["damping_ratio"] for v in speeds]
    peak = speeds[int(np.argmax(beam_damping))]
    cross = crossing(speeds, [branches[v][1]["frequency_hz"] - branches[v][0]["frequency_hz"] for v in speeds])
    assert cross is not None and abs(peak - cross) <= 10.0, (peak, cross)


@pytest.mark.slow
def test_fig07_regressive_lag_damping_rises_with_speed(tools):
    # paper: "The regressive lag mode damping keeps increasing" (Fig. 7(d)), at every speed of the sweep
    branches = beam_and_lag(tools.analyzed(FIG7))
    speeds = sorted(branches)
    lag = np.array([branches[v][1]["damping_ratio"] for v in speeds])
    assert np.all(np.diff(lag) > 0.0), lag


@pytest.mark.slow
def test_fig07_flutter_speed_is_above_the_rigid_rotor_fig06(tools):
    # paper: the elastic rotor "resulting whirl flutter speed was higher than for the rigid rotor ... from
    # 155 to 185 kt", attributed to the elastic in-plane mode
    elastic = beam_flutter_speed(tools.analyzed(FIG7))
    rigid = tools.flutter_speed(tools.follow(tools.analyzed(FIG6), "wing_beam"))
    assert elastic is not None and rigid is not None and elastic > rigid + 10.0, (elastic, rigid)
