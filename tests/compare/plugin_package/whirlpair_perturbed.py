"""A third solver for the plug-in tests: solver_modal's result with every root's frequency 3 % higher.

Scaling the eigenvalue (real and imaginary part alike) raises the frequency and keeps the damping ratio, so the
comparison must find exactly +3 % (of the baseline) in frequency, nothing in damping or flutter speed.
"""

import solver_modal
from cases.results import make_result

SOLVER_NAME = "perturbed"
SOLVER_VERSION = "0.1-test"
NUMERICS_SECTION = "modal"
DESCRIPTION = "solver_modal with every frequency raised 3 % (a test plug-in)"
FREQUENCY_FACTOR = 1.03

ID_AND_STAMP_COLUMNS = ("subcase_id", "case_id", "sweep_parameter", "sweep_value", "solver", "model_hash",
                        "solver_hash", "whirlpair_version")


def analyze(subcase):
    result = solver_modal.analyze(subcase)
    eigen = result.eigen.drop(columns=list(ID_AND_STAMP_COLUMNS))
    for column in ("frequency_hz", "real_per_s", "imag_rad_per_s"):
        eigen[column] = FREQUENCY_FACTOR * eigen[column]
    trim = result.trim.drop(columns=list(ID_AND_STAMP_COLUMNS))
    return make_result(subcase, SOLVER_NAME, eigen.to_dict("records"), trim.to_dict("records"),
                       result.coordinates, result.run_time_s, numerics_section=NUMERICS_SECTION)
