"""Fake solver that answers like fake_modal but drops its highest airspeed (trim failed there)."""

import dataclasses
import math

from fake_solver_common import analyze_with


def analyze(subcase):
    result = analyze_with(subcase, "modal", frequency_factor=1.0, speed_offset_kt=0.0, refuse_modal_airframe=False)
    top = max(subcase.model.operating.speeds_kt)
    trim = result.trim.copy()
    failed = ["failed: no zero-torque trim", math.nan]
    trim.loc[trim["speed_kt"] == top, ["status", "commanded_collective_deg"]] = failed
    return dataclasses.replace(result, eigen=result.eigen[result.eigen["speed_kt"] != top], trim=trim)
