"""Fake solver that takes two minutes (for Ctrl-C): it writes its pid to $WHIRLPAIR_TEST_STARTED first."""

import os
import time

import fake_fem


def analyze(subcase):
    with open(os.path.join(os.environ["WHIRLPAIR_TEST_STARTED"], f"{os.getpid()}.pid"), "w") as handle:
        handle.write(subcase.id)
    time.sleep(120.0)
    return fake_fem.analyze(subcase)
