"""fake_failing in the FE solver's name."""

import fake_failing


def analyze(subcase):
    return fake_failing.analyze(subcase, "fem")
