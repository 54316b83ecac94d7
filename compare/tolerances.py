"""Code-to-code tolerances with their reasons, and the pass/fail tests that use them (docs/design.md, tolerances)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .flutter import CROSSING, STABLE_THROUGHOUT, UNSTABLE_AT_START, UNSTABLE_THROUGHOUT, FlutterResult

PASS, FAIL, NOT_APPLICABLE = "pass", "fail", "not_compared"
"""not_compared: a solver is missing, or the paper states nothing for this sub-case ("n/a" would read back as NaN)."""


@dataclass(frozen=True, kw_only=True)
class Tolerances:
    """How far apart the two solvers may be. Defaults: the paper's two codes agree about that well in its figures."""

    frequency_fraction: float = 0.01
    """Frequencies pass when |difference| <= max(frequency_fraction * mean frequency, frequency_hz)."""
    frequency_hz: float = 0.02
    """Floor of the frequency tolerance, so low (and zero) frequencies are not held to a vanishing 1 %."""
    damping_ratio: float = 0.002
    """0.2 % of critical, absolute."""
    flutter_speed_kt: float = 2.0
    paper_band_kt: float = 10.0
    """Paper reproduction band for a speed the paper states: one step of its 10-kt sweeps, since our model
    rests on documented readings and substitutes (ASSUMPTIONS.md) where the paper is silent."""
    paper_band_approximate_kt: float = 15.0
    """For a speed the paper gives as 'about': it rounds those to 10 kt, so half a step more."""

    def paper_band(self, approximate: bool) -> float:
        return self.paper_band_approximate_kt if approximate else self.paper_band_kt


def verdict(passed: bool) -> str:
    return PASS if passed else FAIL


def frequency_within(modal_hz: np.ndarray, fem_hz: np.ndarray, tolerances: Tolerances) -> np.ndarray:
    """Elementwise frequency verdict (bool)."""
    mean = 0.5 * (np.abs(modal_hz) + np.abs(fem_hz))
    return np.abs(fem_hz - modal_hz) <= np.maximum(tolerances.frequency_fraction * mean, tolerances.frequency_hz)


def damping_within(modal: np.ndarray, fem: np.ndarray, tolerances: Tolerances) -> np.ndarray:
    """Elementwise damping verdict (bool); damping as fraction of critical."""
    return np.abs(fem - modal) <= tolerances.damping_ratio


def flutter_speeds_agree(modal: FlutterResult, fem: FlutterResult, tolerances: Tolerances) -> tuple[float, bool]:
    """(fem - modal flutter speed, agreement) for one mode, categorical results included.

    A crossing agrees with 'stable throughout' only when it lies within the
    tolerance of the top of the speed range (the other code may cross just past
    it), and with 'unstable at the lowest speed' only within the tolerance of
    the bottom.
    """
    tol = tolerances.flutter_speed_kt
    difference = fem.flutter_speed_kt - modal.flutter_speed_kt
    if modal.status == fem.status:
        if np.isnan(modal.flutter_speed_kt) and np.isnan(fem.flutter_speed_kt):
            return np.nan, True
        return difference, bool(abs(difference) <= tol)
    statuses = {modal.status, fem.status}
    crossing = modal if modal.status == CROSSING else fem
    if statuses == {CROSSING, STABLE_THROUGHOUT}:
        return np.nan, bool(crossing.flutter_speed_kt >= crossing.highest_speed_kt - tol)
    if statuses in ({CROSSING, UNSTABLE_AT_START}, {CROSSING, UNSTABLE_THROUGHOUT}):
        return np.nan, bool(crossing.flutter_speed_kt <= crossing.lowest_speed_kt + tol)
    return np.nan, False
