"""Fig. 7 (elastic rotor on the Table 3 wing/pylon) in solver_modal: the paper's statements that this solver can
check on its own, and the convergence of its discretization and modal truncation."""

from __future__ import annotations

import functools

import numpy as np
import pytest
from modal_testing import variant

import solver_modal
from cases.catalog import resolve
from compare.coordinates import coordinate_scales

FIG7 = "fig07_elastic_rotor"
FIG6 = "fig06_rigid_rotor_wing[rotor_mass_accounting=remove_lumped_mass]"
NEAR_FLUTTER = [170.0, 180.0, 190.0, 200.0]


@functools.cache
def fig7(**numerics):
    (sc,) = resolve(FIG7)
    return solver_modal.analyze(variant(sc, numerics=numerics or None))


@functools.cache
def near_flutter(**numerics):
    (sc,) = resolve(FIG7)
    return solver_modal.analyze(variant(sc, speeds_kt=NEAR_FLUTTER, numerics=numerics or None))


def energy_shares(eigen, subcase, prefixes):
    """Each root's kinetic-energy share (compare.coordinates weights) in the coordinates with these prefixes."""
    scales = coordinate_scales(subcase)
    names = [c[6:-3] for c in eigen.columns if c.startswith("shape_") and c.endswith("_re")]
    amp = np.stack([np.abs(eigen[f"shape_{n}_re"] + 1j * eigen[f"shape_{n}_im"]) * scales[n] for n in names], 1) ** 2
    total = amp.sum(1)
    return {p: amp[:, [i for i, n in enumerate(names) if n.startswith(p)]].sum(1) / total for p in prefixes}


def beam_and_lag(eigen):
    """At each speed, the two lightly damped roots between 1.8 and 4.5 Hz that carry the wing beam and the
    regressive lag (they veer near 50 kt): the one with more wing-beam energy is the beam mode, the other the
    lag mode. Returns {speed: (beam row, lag row)}."""
    (sc,) = resolve(FIG7)
    out = {}
    for speed, g in eigen.groupby("speed_kt"):
        g = g[(g["frequency_hz"] > 1.8) & (g["frequency_hz"] < 4.5) & (g["damping_ratio"] < 0.6)]
        share = energy_shares(g, sc, ("wing_beam", "lag"))
        pair = np.argsort(share["wing_beam"] + share["lag"])[-2:]
        beam, lag = sorted(pair, key=lambda i: -share["wing_beam"][i])
        out[speed] = (g.iloc[beam], g.iloc[lag])
    return out


def crossing(speeds, damping):
    """First stable-to-unstable crossing, linearly interpolated."""
    for i in range(len(speeds) - 1):
        if damping[i] > 0 >= damping[i + 1]:
            return speeds[i] + (speeds[i + 1] - speeds[i]) * damping[i] / (damping[i] - damping[i + 1])
    return None


def beam_flutter(result) -> float:
    branches = beam_and_lag(result.eigen)
    speeds = sorted(branches)
    return crossing(speeds, [branches[v][0]["damping_ratio"] for v in speeds])


def test_fig07_wing_beam_flutter_speed_beside_the_paper():
    result = fig7()
    assert set(result.trim["status"]) == {"converged"}
    speed = beam_flutter(result)
    # paper: 185 kt. The band is the comparison engine's paper band (10 kt): this solver's value is reported,
    # not tuned (187.4 kt measured)
    assert speed is not None and abs(speed - 185.0) < 10.0, speed


def test_fig07_damping_peak_sits_at_the_regressive_lag_crossing():
    branches = beam_and_lag(fig7().eigen)
    speeds = np.array(sorted(branches))
    gap = np.array([abs(branches[v][0]["frequency_hz"] - branches[v][1]["frequency_hz"]) for v in speeds])
    beam_damping = np.array([branches[v][0]["damping_ratio"] for v in speeds])
    closest, peak = speeds[np.argmin(gap)], speeds[np.argmax(beam_damping)]
    # paper: the wing-beam damping peaks where the regressive lag and wing-beam frequencies cross (50 kt);
    # required: the peak within 10 kt of this solver's own crossing (both on the 10-kt grid here)
    assert abs(peak - closest) <= 10.0, (peak, closest)
    assert 30.0 < closest < 80.0, closest


def test_fig07_regressive_lag_damping_rises_with_speed():
    branches = beam_and_lag(fig7().eigen)
    speeds = sorted(branches)
    lag = np.array([branches[v][1]["damping_ratio"] for v in speeds])
    # paper: "the regressive lag mode damping keeps increasing"
    assert np.all(np.diff(lag) > 0), lag


def test_fig07_flutter_speed_is_above_the_rigid_rotor_fig06():
    (sc,) = resolve(FIG6)
    rigid = solver_modal.analyze(sc).eigen
    beam = []
    for speed, g in rigid.groupby("speed_kt"):
        share = energy_shares(g, sc, ("wing_beam",))["wing_beam"]
        beam.append((speed, g.iloc[int(np.argmax(share))]["damping_ratio"]))
    rigid_flutter = crossing([b[0] for b in beam], [b[1] for b in beam])
    # paper: "whirl flutter speed increased from 155 to 185 kt", attributed to the elastic in-plane mode
    assert beam_flutter(fig7()) > rigid_flutter + 10.0, (beam_flutter(fig7()), rigid_flutter)


def test_fig07_floquet_equals_constant_coefficients():
    (sc,) = resolve(FIG7)
    e = solver_modal.analyze(variant(sc, speeds_kt=[60.0, 180.0], numerics=dict(floquet=True))).eigen
    cc = e["real_per_s"].to_numpy() + 1j * e["imag_rad_per_s"].to_numpy()
    fl = e["floquet_real_per_s"].to_numpy() + 1j * e["floquet_imag_rad_per_s"].to_numpy()
    # paper: Floquet "produced results identical to the constant-coefficient approximation" in axial flow; the
    # Magnus monodromy (144 steps per revolution) carries ~1e-7 of the spectral radius
    np.testing.assert_allclose(fl, cc, atol=1e-6 * np.max(np.abs(cc)))


def test_fig07_nine_elements_reproduce_eleven():
    # paper: "models with nine nonlinear beam elements (3 yoke, 1 cuff, 5 blade) exactly reproduced the results"
    assert beam_flutter(near_flutter(beam_elements_blade=5)) == pytest.approx(beam_flutter(near_flutter()), abs=0.5)


TORSION_TRUNCATION = ("the exact curvature's kinematic torsion 1/2 (w' v'' - v' w'') couples the trimmed blade's "
                      "bending to torsion, so one torsion mode no longer suffices: a second moves the flutter speed "
                      "-0.12 kt (+0.02 with the second-order curvature) and the 10 modes -0.54 kt (was -0.41); the "
                      "same with the cuff/blade mesh 4x finer, so not locking")


@pytest.mark.parametrize("modes", [dict(flap_modes=4, lag_modes=3), pytest.param(
    dict(flap_modes=5, lag_modes=3, torsion_modes=2), marks=pytest.mark.xfail(strict=True, reason=TORSION_TRUNCATION))])
def test_fig07_more_modes_move_the_flutter_speed_by_under_half_a_knot(modes):
    # the convergence criterion: 6 modes against 8 and 10 within 0.5 kt (measured 0.12 and 0.54 kt)
    assert beam_flutter(near_flutter(**modes)) == pytest.approx(beam_flutter(near_flutter()), abs=0.5)


def test_fig07_reference_basis_converges_toward_the_trimmed_state_basis():
    # one basis at zero collective misses what the modes do at 40 deg: measured 190.3 kt with 6 modes, 189.0
    # with 10, against 187.4 with the modes about the trimmed state. More modes must close the gap.
    trimmed = beam_flutter(near_flutter())
    six = beam_flutter(near_flutter(mode_basis="reference"))
    ten = beam_flutter(near_flutter(mode_basis="reference", flap_modes=5, lag_modes=3, torsion_modes=2))
    assert abs(ten - trimmed) < abs(six - trimmed), (trimmed, six, ten)
