"""One tolerance assertion for the tests, in the style of OpenMDAO's assert_near_equal: the value, what it should
be, the tolerance and the tolerance's reason, together in one call (and in the failure message).

    assert_near_equal(link_length, 12.0, 1e-14, "the link is rigid: its length is exact to rounding")

The error is relative, |value - expected| / |expected| (2-norms for arrays), unless expected is zero or
absolute=True, when it is |value - expected|. NaN matches only NaN in the same place."""

from __future__ import annotations

import numpy as np


def near_equal_error(value, expected, absolute: bool = False) -> float:
    """The error assert_near_equal compares with its tolerance."""
    v, e = np.asarray(value), np.asarray(expected)
    if v.shape != e.shape:
        raise AssertionError(f"shape {v.shape} where {e.shape} is expected")
    v_nan, e_nan = np.isnan(v), np.isnan(e)
    if (v_nan != e_nan).any():
        return float("inf")
    v, e = np.where(v_nan, 0.0, v), np.where(e_nan, 0.0, e)
    difference, size = float(np.linalg.norm(np.ravel(v - e))), float(np.linalg.norm(np.ravel(e)))
    return difference if absolute or size == 0.0 else difference / size


def assert_near_equal(value, expected, tolerance: float, why: str, *, absolute: bool = False) -> None:
    """Fail unless value is within tolerance of expected (relative, see the module docstring); why says where the
    tolerance comes from (rounding, a convergence criterion, a model difference) and is required."""
    if not why or not why.strip():
        raise TypeError("a tolerance needs its reason (why=...)")
    error = near_equal_error(value, expected, absolute)
    if not error <= tolerance:
        kind = "absolute" if absolute or not np.any(np.asarray(expected)) else "relative"
        raise AssertionError(f"{kind} error {error:.3g} exceeds the tolerance {tolerance:g} ({why}): "
                             f"value {value!r}, expected {expected!r}")
