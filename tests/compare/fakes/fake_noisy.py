"""Fake solver that answers like fake_modal after numpy warns (an overflow), as a solver on bad input does."""

import numpy as np

import fake_modal


def analyze(subcase):
    np.exp(np.array([1000.0]))  # RuntimeWarning: overflow encountered in exp
    return fake_modal.analyze(subcase)
