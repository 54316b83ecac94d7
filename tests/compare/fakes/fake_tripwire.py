"""Fake solver that records that it ran (in the file $WHIRLPAIR_TEST_TRIPWIRE): proves a check came first."""

import os

import fake_modal


def analyze(subcase):
    with open(os.environ["WHIRLPAIR_TEST_TRIPWIRE"], "a") as handle:
        handle.write(f"{subcase.id}\n")
    return fake_modal.analyze(subcase)
