"""Fake solver that answers like fake_modal after numpy warns (an overflow), as a solver on bad input does."""

import fake_modal
import numpy as np


def analyze(subcase):
    np.exp(np.array([1000.0]))  # RuntimeWarning: overflow encountered in exp
    return fake_modal.analyze(subcase)
