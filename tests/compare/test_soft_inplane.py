"""Labels across the Fig. 13 chord-stiffness sweep: the regressive lag mode stays 'lag_regressive' when the lag
frequency falls below 1/rev (soft in-plane: it is 1/rev - nu there and whirls the other way), and a real root
never takes a blade mode's plain label.

The multiblade shapes are made from blade motions in the rotating frame with the transform of cases.results
(blade k at psi_k = Omega t + 2 pi k / N), not from the label code's whirl convention, so the tests hold the
convention to the physics: the interblade phase +2 pi k / N puts the fixed-frame motion at |nu - 1|/rev (the
regressive branch), -2 pi k / N at (nu + 1)/rev (the progressive one)."""

import math

import numpy as np
import pytest

from cases import resolve
from compare.analysis import analyze_subcase
from compare.labels import ModeCharacter, unique_labels

SOFT = "fig13_yoke_chord_stiffness[chord_stiffness_lb_in2_scale=0.4]"
SPEEDS = [30.0, 60.0, 90.0, 120.0]


def cyclic_lag(nu_per_rev: float, phase_sign: int, blades: int = 3, samples: int = 720):
    """(fixed-frame frequency per rev, complex amplitudes of lag_1c and lag_1s) of the rotating-frame lag
    motion zeta_k = cos(nu Omega t + phase_sign 2 pi k / N), by transforming sampled blade motion (Omega = 1)."""
    omega = abs(nu_per_rev + (-1 if phase_sign > 0 else 1))
    period = 2 * math.pi / omega
    t = np.linspace(0.0, period, samples, endpoint=False)
    k = np.arange(blades)[:, None]
    psi = t[None, :] + 2 * math.pi * k / blades
    zeta = np.cos(nu_per_rev * t[None, :] + phase_sign * 2 * math.pi * k / blades)
    c = (2 / blades) * np.sum(zeta * np.cos(psi), axis=0)
    s = (2 / blades) * np.sum(zeta * np.sin(psi), axis=0)
    fit = lambda x: 2 * np.mean(x * np.exp(-1j * omega * t))    # x(t) = Re(a exp(i omega t))
    a_c, a_s = fit(c), fit(s)
    assert np.allclose(np.real(a_c * np.exp(1j * omega * t)), c, atol=1e-9)   # all of it at omega: the branch
    return omega, a_c, a_s


@pytest.fixture(scope="module")
def soft():
    return resolve(SOFT)[0]


def _labels(subcase, nu_per_rev: float, SyntheticMode, synthetic_eigen):
    rev_hz = subcase.model.operating.rotor_speed_rpm / 60.0
    modes = []
    for sign in (+1, -1):   # regressive, progressive
        omega, a_c, a_s = cyclic_lag(nu_per_rev, sign)
        modes.append(SyntheticMode(frequency_hz=lambda v, f=omega * rev_hz: f * (1 - 1e-4 * v),
                                   damping_ratio=lambda v: 0.05,
                                   shape=lambda v, c=a_c, s=a_s: {"lag_1c": c, "lag_1s": s, "lag_mid_1c": 0.45 * c,
                                                                  "lag_mid_1s": 0.45 * s, "wing_beam": 0.02}))
    modes.append(SyntheticMode(frequency_hz=lambda v: 3.3, damping_ratio=lambda v: 0.01 - 1e-4 * v,
                               shape=lambda v: {"wing_beam": 1.0, "lag_1c": 0.05}))
    modes.append(SyntheticMode(frequency_hz=lambda v: nu_per_rev * rev_hz, damping_ratio=lambda v: 0.02,
                               shape=lambda v: {"lag_0": 1.0, "lag_mid_0": 0.45}))
    eigen = synthetic_eigen(subcase, modes, SPEEDS)
    analysis = analyze_subcase(subcase, {"modal": eigen})
    by_frequency = {round(float(np.nanmean(analysis.series(m, "modal")[1])), 1): m.label for m in analysis.modes}
    return by_frequency, rev_hz


@pytest.mark.parametrize("nu_per_rev", [1.29, 1.05, 0.87])   # baseline, 60 % and 40 % chord stiffness (modal)
def test_the_regressive_lag_is_named_regressive_on_both_sides_of_one_per_rev(soft, nu_per_rev, mode_factory,
                                                                              make_eigen):
    labels, rev_hz = _labels(soft, nu_per_rev, mode_factory, make_eigen)
    regressive = round(abs(nu_per_rev - 1) * rev_hz * (1 - 1e-4 * 75), 1)
    progressive = round((nu_per_rev + 1) * rev_hz * (1 - 1e-4 * 75), 1)
    assert labels[regressive] == "lag_regressive"
    assert labels[progressive] == "lag_progressive"
    assert labels[3.3] == "wing_beam"
    assert labels[round(nu_per_rev * rev_hz, 1)] == "lag_collective"


def test_the_regressive_pattern_whirls_the_other_way_below_one_per_rev():
    # what changes at 40 %: the regressive pattern turns from whirling against the rotor to with it
    sense = lambda a_c, a_s: -np.imag(np.conj(a_c) * a_s)     # > 0: the peak advances with the rotor
    _, c_stiff, s_stiff = cyclic_lag(1.29, +1)
    _, c_soft, s_soft = cyclic_lag(0.87, +1)
    assert sense(c_stiff, s_stiff) < 0 < sense(c_soft, s_soft)


def test_a_real_root_does_not_take_the_blade_modes_plain_label():
    # the soft-inplane members have 0 Hz roots carrying lag_0 (modal run of Fig. 13 at 40 %)
    real = ModeCharacter(family="lag_collective", participation=0.23, whirl=None, participation_by_coordinate={},
                         mean_frequency_hz=0.0)
    mode = ModeCharacter(family="lag_collective", participation=0.64, whirl=None, participation_by_coordinate={},
                         mean_frequency_hz=10.74)
    assert unique_labels([real, mode]) == ["lag_collective_2", "lag_collective"]
    second = ModeCharacter(family="lag_collective", participation=0.5, whirl=None, participation_by_coordinate={},
                           mean_frequency_hz=60.0)
    assert unique_labels([second, real, mode]) == ["lag_collective_2", "lag_collective_3", "lag_collective"]


def test_a_lag_passing_below_one_per_rev_within_a_sweep_stays_one_regressive_track(soft, mode_factory, make_eigen):
    # nu falls from 1.037 to 0.911/rev over the speeds: the regressive lag's fixed-frame frequency |nu - 1|/rev goes
    # 0.46 Hz -> 0.06 Hz -> up again, and past 1/rev the table holds the conjugate root, whose shape whirls the
    # other way (MAC about 0 with the shape before): a track that did not expect the reflection broke there
    rev_hz = soft.model.operating.rotor_speed_rpm / 60.0
    nu = lambda v: 1.1 - 0.0021 * v
    sigma = 0.3                                     # 1/s: the lag's decay rate, so damping rises near 0 Hz
    speeds = [30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0]

    def frequency(v):
        return cyclic_lag(nu(v), +1)[0] * rev_hz

    def shape(v):
        _, a_c, a_s = cyclic_lag(nu(v), +1)
        return {"lag_1c": a_c, "lag_1s": a_s, "lag_mid_1c": 0.45 * a_c, "lag_mid_1s": 0.45 * a_s, "wing_beam": 0.02}

    lag = mode_factory(frequency_hz=frequency, shape=shape,
                       damping_ratio=lambda v: sigma / math.hypot(sigma, 2 * math.pi * frequency(v)))
    wing = mode_factory(lambda v: 3.3, lambda v: 0.01, lambda v: {"wing_beam": 1.0, "lag_1c": 0.05})
    analysis = analyze_subcase(soft, {"modal": make_eigen(soft, [lag, wing], speeds)})
    assert sorted(m.label for m in analysis.modes) == ["lag_regressive", "wing_beam"]
    _, tracked_hz, _ = analysis.series(analysis.mode("lag_regressive"), "modal")
    # the track is the lag at every speed (1e-9 Hz: round-off of the eigen round trip)
    np.testing.assert_allclose(tracked_hz, [frequency(v) for v in speeds], atol=1e-9)
