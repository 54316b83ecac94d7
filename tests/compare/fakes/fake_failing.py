"""Fake solver whose every trim fails: trim rows with a failed status, no roots (as with an infinite air density)."""

import math

from cases.results import coordinate_names, make_result


def analyze(subcase, solver="modal"):
    trim = [{"speed_kt": float(v), "status": "failed: non-finite residual", "commanded_collective_deg": math.nan,
             "pitch_075_deg": math.nan, "thrust_lb": math.nan, "torque_residual_in_lb": math.nan,
             "inflow_ft_per_s": math.nan} for v in subcase.model.operating.speeds_kt]
    return make_result(subcase, solver, [], trim, coordinate_names(subcase), run_time_s=0.01)
