"""Rotor structural damping: zeta on each in-vacuo rotating rotor mode, as a damping matrix in the rotating frame.

docs/design.md "Structural damping": modes of all rotor motions (gimbal tilt and blade coordinates) at the
operating rotor speed and trim configuration, shaft held, no aerodynamics, from the undamped symmetric
problem (centrifugal terms in, Coriolis out). With the shaft held the fe rotor is time-invariant in the hub
frame: the coordinates are the gimbal tilt in hub axes and the blade coordinates (FeRotor.coordinate_rows),
the constraint loads those of the vacuum state (least squares on the free DOFs). Then
C_r = M Phi diag(2 zeta omega_i) Phi^T M with Phi mass-normalized. The march applies it as an
fe.LinearDamping on the hub and blade nodes; the stability analysis adds it in its coordinates, on the
rotor motion relative to the shaft (solver_fem.stability).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp

import solver_fem.fe as fe
from solver_fem.fe_rotor import FeRotor


def rotor_damping(rotor: FeRotor, state: fe.State, zeta: float):
    """C_r over the rotor coordinates [gimbal tilt in hub axes, blade coordinates] and the rotating
    frequencies (rad/s): 2 zeta omega on each in-vacuo rotating mode at the trim configuration, shaft held,
    modes of the undamped symmetric problem (docs/design.md). `rotor` must be the held (trim) model. The last
    result is kept on the model and reused for the same configuration, collective and zeta (the march and
    the stability analysis ask for it at the same converged state)."""
    key = (state.positions.tobytes(), state.rotations.tobytes(), float(rotor.collective_rad), float(zeta))
    cached = getattr(rotor, "_damping_cache", None)
    if cached is not None and cached[0] == key:
        return cached[1]
    f = rotor.aero.flight
    enabled, f.enabled = f.enabled, False
    saved = None
    if rotor.damping_group is not None:
        saved = rotor.damping_group.damping.copy()
        rotor.damping_group.damping[:] = 0.0
    try:
        m = rotor.model
        vac = state.copy()
        vac.velocities[:] = 0.0
        vac.accelerations[:] = 0.0
        ev = fe.evaluate(m, vac, tangents=False)
        free = m.free_dofs
        g = ev.constraint_jacobian[:, free].toarray()
        vac.multipliers = vac.multipliers + np.linalg.lstsq(g.T, -ev.residual[free], rcond=None)[0]
        ev = fe.evaluate(m, vac, kinds=("stiffness", "mass"))
        # T is sparse (a few nonzeros per column): sparse products instead of dense ones of the DOF count
        basis = sp.csc_matrix(rotor.independent_basis(vac, ev.constraint_jacobian, gimbal_in_hub_axes=True))
        mass = (basis.T @ (ev.mass @ basis)).toarray()
        stiff = (basis.T @ (ev.stiffness @ basis)).toarray()
    finally:
        f.enabled = enabled
        if saved is not None:
            rotor.damping_group.damping[:] = saved
    result = modal_damping(mass, stiff, zeta)
    rotor._damping_cache = (key, result)
    return result


MASSLESS_FRACTION = 1e-12
"""Principal masses below this fraction of the largest are zero: a rigid blade without section inertias has no
inertia about its pitch axis, and the assembled rotor mass shows that direction at round-off (measured 6e-16 of
12 lb-s^2-in on Fig. 6, 1e-16 on Fig. 3); the lightest real one, 1.8e-4 lb-s^2-in, is 1.5e-5 of it."""


def modal_damping(mass: np.ndarray, stiffness: np.ndarray, zeta: float) -> tuple[np.ndarray, np.ndarray]:
    """(C, omega): C = M Phi diag(2 zeta omega_i) Phi^T M on the modes of the symmetric parts of M and K (Phi
    mass-normalized), and the modes' frequencies (rad/s, negative eigenvalues clipped to 0). The definition of
    the rotor's structural damping, shared with the minimal-coordinate test oracle.

    A massless direction of M (principal mass below MASSLESS_FRACTION) has no mode of its own: it follows the
    others statically, and the modes are those of the problem condensed on the massive principal directions
    (omega then lists those alone). M is taken with its massless principal masses at zero, so C does not act
    along them."""
    mass = 0.5 * (mass + mass.T)
    stiffness = 0.5 * (stiffness + stiffness.T)
    principal, axes = la.eigh(mass)
    massless = principal <= MASSLESS_FRACTION * principal.max()
    if not massless.any():
        values, shapes = la.eigh(stiffness, mass)
    else:
        heavy, light = axes[:, ~massless], axes[:, massless]
        follow = -np.linalg.solve(light.T @ stiffness @ light, light.T @ stiffness @ heavy)
        along = heavy + light @ follow                    # the massive directions with the massless ones following
        values, reduced = la.eigh(along.T @ stiffness @ along, np.diag(principal[~massless]))
        shapes = along @ reduced
        mass = (heavy * principal[~massless]) @ heavy.T
    omega = np.sqrt(np.clip(values, 0.0, None))
    mp = mass @ shapes
    return (mp * (2.0 * zeta * omega)) @ mp.T, omega


def install_march_damping(rotor: FeRotor, state: fe.State, damping_z: np.ndarray) -> None:
    """The rotating-frame damping as an fe.LinearDamping on the hub and blade nodes (shaft held):
    S^T C_r S over their DOFs, S the rotor coordinate rows."""
    nodes = rotor.rotor_nodes
    rows = rotor.coordinate_rows(state, gimbal_in_hub_axes=True)[:, rotor.model.node_dofs(nodes).ravel()]
    matrix = rows.T @ damping_z @ rows
    if rotor.damping_group is None:
        rotor.damping_group = rotor.model.add(fe.LinearDamping(nodes, matrix))
    else:
        rotor.damping_group.damping[:] = matrix
