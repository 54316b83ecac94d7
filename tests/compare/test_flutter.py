"""Flutter-speed extraction: exact linear interpolation and the categorical results.

Linear interpolation is exact when the damping is linear between the bracketing
speeds, so every abs=1e-9 kt below only allows floating-point round-off.
"""

import numpy as np
import pytest

from compare.flutter import (
    CROSSING,
    STABLE_THROUGHOUT,
    UNSTABLE_AT_START,
    UNSTABLE_THROUGHOUT,
    FlutterResult,
    flutter_speed,
    lowest_boundary,
)

SPEEDS = np.arange(30.0, 160.0, 10.0)


def test_linear_damping_crossing_is_exact():
    # damping linear in speed with its zero at 117.3 kt: linear interpolation is exact, so only
    # round-off (1e-9 kt) separates the answer from the known zero
    result = flutter_speed(SPEEDS, 0.04 * (117.3 - SPEEDS) / 100)
    assert result.status == CROSSING
    assert result.flutter_speed_kt == pytest.approx(117.3, abs=1e-9)


def test_crossing_between_samples_of_a_curve_uses_the_bracketing_points():
    damping = 0.01 - 1e-6 * SPEEDS ** 2  # zero at 100 kt, a sampled point
    assert flutter_speed(SPEEDS, damping).flutter_speed_kt == pytest.approx(100.0, abs=1e-9)
    damping = 0.012 - 1e-6 * SPEEDS ** 2  # zero at 109.54 kt, between 100 and 110 kt
    d100, d110 = 0.012 - 0.01, 0.012 - 0.0121
    expected = 100 + d100 / (d100 - d110) * 10
    assert flutter_speed(SPEEDS, damping).flutter_speed_kt == pytest.approx(expected, abs=1e-9)


def test_stable_and_unstable_throughout():
    stable = flutter_speed(SPEEDS, np.full(SPEEDS.size, 0.02))
    unstable = flutter_speed(SPEEDS, np.full(SPEEDS.size, -0.01))
    assert stable.status == STABLE_THROUGHOUT and np.isnan(stable.flutter_speed_kt)
    assert unstable.status == UNSTABLE_THROUGHOUT and np.isnan(unstable.flutter_speed_kt)
    assert stable.highest_speed_kt == 150.0 and stable.lowest_speed_kt == 30.0


def test_mode_that_starts_unstable_restabilizes_then_crosses_again():
    # unstable at 30 kt, stable from 50 kt, unstable again past 125 kt: the first + to - crossing
    damping = np.interp(SPEEDS, [30, 50, 120, 130, 150], [-0.01, 0.01, 0.005, -0.005, -0.02])
    result = flutter_speed(SPEEDS, damping)
    assert result.status == UNSTABLE_AT_START
    assert result.flutter_speed_kt == pytest.approx(125.0, abs=1e-9)


def test_zero_damping_counts_as_stable_and_gaps_are_skipped():
    damping = np.array([0.02, 0.0, -0.01, np.nan])
    result = flutter_speed(np.array([30.0, 40.0, 50.0, 60.0]), damping)
    assert result.flutter_speed_kt == 40.0 and result.highest_speed_kt == 50.0


def test_lowest_boundary_prefers_unstable_at_start_then_lowest_crossing():
    crossing = lambda v: FlutterResult(status=CROSSING, flutter_speed_kt=v, lowest_speed_kt=30, highest_speed_kt=150)
    stable = FlutterResult(status=STABLE_THROUGHOUT, flutter_speed_kt=np.nan, lowest_speed_kt=30, highest_speed_kt=150)
    assert lowest_boundary([stable, crossing(140), crossing(120)])[0] == 2
    assert lowest_boundary([stable, stable]) == (None, None)
    early = FlutterResult(status=UNSTABLE_THROUGHOUT, flutter_speed_kt=np.nan, lowest_speed_kt=30, highest_speed_kt=150)
    assert lowest_boundary([crossing(40), early])[0] == 1
