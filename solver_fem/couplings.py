"""Couplings read off the linearized fe rotor: the effective pitch-lag coupling the paper invokes for Fig. 12.

K_pz = -d theta_horn / d zeta (cases.results "pitch_lag_coupling"), in solver_fem's own terms: at the trim
state of the held rotor, with the lifting line switched off, the reduced stiffness K_z of
stability.reduced_matrices (elastic and geometric stiffness, the centrifugal and rate-transport terms of the
rotating hub frame) restricted to blade 0's explicit coordinates, which holds the hub, gimbal and swashplate;
the blade is deflected statically to a tip lag of zeta R (blade_measures "lag": positive lag back) at least
stiffness, and theta_horn is blade_measures "pitch" (the horn node's rotation about the pitch axis).
Positive: lag back, pitch down. Minimizing 1/2 z^T K z with l . z = zeta R gives the bordered system below.
"""

from __future__ import annotations

import numpy as np

from cases.loader import SubCase
from solver_fem import blade_measures
from solver_fem.fe_rotor import FeRotor
from solver_fem.stability import reduced_matrices
from solver_fem.trim import TrimResult, set_flight


def pitch_lag_coupling(held: FeRotor, subcase: SubCase, speed_kt: float, trim: TrimResult) -> float:
    nb = held.dofs_per_blade
    if held.elastic is None or nb == 0:
        return float("nan")                      # rigid blades: the lag is a hinge, no tip deflection to impose
    state = trim.states[0]
    set_flight(held, subcase, speed_kt, trim.inflow_in_per_s, aero=False)
    try:
        _, _, kz, basis, _ = reduced_matrices(held, state)
    finally:
        set_flight(held, subcase, speed_kt, trim.inflow_in_per_s, aero=True)
    first = held.n_airframe + 2
    blade0 = slice(first, first + nb)
    columns = basis[:, blade0].toarray()
    lag, pitch = blade_measures.measure_rows(held, state, 0, ["lag", "pitch"]) @ columns
    stiffness = kz[blade0, blade0]
    bordered = np.block([[stiffness, lag[:, None]], [lag[None, :], np.zeros((1, 1))]])
    load = np.zeros(nb + 1)
    load[-1] = held.radius_in
    deflection = np.linalg.solve(bordered, load)[:nb]
    return float(-pitch @ deflection)
