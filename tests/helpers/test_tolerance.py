"""The tolerance helper itself."""

import math

import numpy as np
import pytest
from tolerance import assert_near_equal, near_equal_error


def test_relative_by_default_absolute_at_zero_or_when_asked():
    assert near_equal_error(101.0, 100.0) == pytest.approx(0.01)
    assert near_equal_error(1e-3, 0.0) == 1e-3
    assert near_equal_error(101.0, 100.0, absolute=True) == 1.0
    assert near_equal_error([3.0, 4.0], [0.0, 0.0]) == 5.0
    assert near_equal_error([1.0, math.nan], [1.0, math.nan]) == 0.0
    assert near_equal_error([1.0, math.nan], [1.0, 2.0]) == math.inf


def test_the_message_carries_the_reason_and_a_reason_is_required():
    assert_near_equal(np.array([1.0, 2.0]), [1.0, 2.0 + 1e-15], 1e-14, "rounding")
    with pytest.raises(AssertionError, match=r"relative error 0\.01 exceeds the tolerance 0\.001 \(the model's"):
        assert_near_equal(101.0, 100.0, 1e-3, "the model's stated accuracy")
    with pytest.raises(TypeError, match="reason"):
        assert_near_equal(1.0, 1.0, 1e-3, "")
    with pytest.raises(AssertionError, match="shape"):
        assert_near_equal([1.0], [1.0, 2.0], 1.0, "shapes")
