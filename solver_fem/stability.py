"""Stability about the periodic trim: linearization at azimuth stations, explicit coordinates, MBC,
averaging, eigen-analysis, Floquet.

The airframe, held at zero in trim, is coupled here: each station's trim state is carried to the model with
the airframe free (fe_rotor.stability_state). fe's assembled tangents give M, C, K over all DOFs (checked
at the first station against central differences of the residual at two steps); the explicit coordinates z
(FeRotor.coordinate_rows: airframe, gimbal tilt relative to the shaft in shaft axes, each blade's motion
relative to the hub in its own axes, identical on every blade) with p = T(t) z, G T = 0, S T = I reduce
them: M_z = T^T M T, C_z = T^T (C T + 2 M T'), K_z = T^T (K T + C T' + M T''). T changes with time where a
driven joint joins the inertial shaft to the rotating hub; T' and T'' by central differences in time. The
rotor structural damping (solver_fem.damping) acts on the rotor coordinates relative to the shaft, in hub
axes: T_r C_r (T_r^T z' + T_r'^T z) with T_r the gimbal's rotation into shaft axes. Blade coordinates go
to multiblade coordinates (solver_fem.mbc), the fixed-frame matrices are averaged (constant-coefficient
approximation; over one 2 pi / N sector of the stations when the blades repeat: averaged_stations), the
inflow stays frozen at its trim value. Floquet (optional): the monodromy matrix of the periodic system in z
over one revolution (fourth-order Magnus steps with the linearization at two Gauss points of each trim step).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as spla

import solver_fem.fe as fe
from cases.loader import SubCase
from cases.results import multiblade_parts, parse_coordinate
from solver_fem import blade_measures, mbc
from solver_fem.damping import rotor_damping
from solver_fem.fe.rotations import skew
from solver_fem.fe_rotor import FeRotor, stability_state
from solver_fem.rotor_coordinates import ConstraintSystem
from solver_fem.trim import TrimResult, set_flight

TIME_STEP_FRACTION = 1e-4
"""Central-difference step in time for dT/dt and d2T/dt2, as a fraction of a radian of rotor azimuth:
truncation (Omega dt)^2 / 12 ~ 1e-9, rounding of the second difference eps / (Omega dt)^2 ~ 2e-8 relative."""

SAME_STATE_TOLERANCE = 1e-10
"""Largest difference (in, rad) between two station configurations for which the tangents of all but the
driven joints are reused: a difference of this size changes the matrices by ~1e-10 of their size, far below
the linearization's own error (~1e-8, the tangent check)."""

SAME_LOADS_TOLERANCE = 1e-8
"""Largest relative difference of the constraint loads for that reuse: the march reproduces the steady
loads to ~3e-10 of the largest (the clamps' centrifugal ~1e3 lb), which this bounds with margin."""

REST_RATE_TOLERANCE = (1e-6, 1e-4)
"""Largest rates over Omega and rate derivatives over Omega^2 (in or rad) of a state counted as at rest in
its frame. The march converges its increments to about 1e-8 in per step, which leaves rate noise of ~1e-8 /
(gamma h) ~ 2e-7 Omega and rate-derivative noise of ~1e-8 / (beta h^2) ~ 4e-6 Omega^2 (measured 3e-9 and
1.6e-6 on the elastic rotor); rates this small change the tangents through their gyroscopic and Coriolis
products by (v / (Omega L)) ~ 2e-8 relative."""

ELASTIC_EIGEN_LIMIT_HZ = 1000.0
"""The elastic rotor's eigen table lists its roots up to 1 kHz. That holds, with margin, every blade mode a
modal model keeps (the paper's 3 flap, 2 lag, 1 torsion: the third flap is the highest, ~600 Hz at 742 RPM)
and all rotor and airframe modes of the paper's figures; above it lie hundreds of stiff beam modes (axial,
shear, high bending, tens of kHz) that no comparison uses, and whose dense eigen-analysis would cost most of
the run (a 900-square nonsymmetric eigenproblem)."""

EIGEN_ROOTS_FIRST_REQUEST = 60
"""Roots asked of the Arnoldi iteration first (doubled until one beyond the limit is found): the elastic
Fig. 7 rotor has ~54 below it (both signs of the frequency). Measured against the dense QR of the same
matrices on the Table 4 fan case: within 7e-6 up to the limit (the dense solution is the less accurate one
for the lowest roots: 1.5e-5 on the regressive gimbal at 0.1 Hz)."""

ARNOLDI_EXTRA_VECTORS = 60
"""Krylov basis size beyond the roots asked (ARPACK's ncv = k + this; its default 2k + 1 is for hard spectra).
With the aerodynamic states the request is ~315 roots of 1,161: the default basis of 631 vectors made the
Arnoldi solve cost what a dense eigen-solution does (0.79 s), k + 60 converges in one pass (ncv + 1 operator
applications) in 0.34 s with roots equal to 1.4e-12 and eigenvectors to 1e-15 (Fig. 10 at 150 and 190 kt); k +
20 needed restarts (0.48 s). Without states (k = 60) it is ARPACK's default to one vector."""

STEP_CHECK_LIMIT = 1e-4
"""Largest relative difference accepted between the assembled tangent (applied to a direction) and a
central difference of the residual along it at two step sizes: 1e-4 is far above the ~1e-8 measured and far
below anything that would move a root visibly."""


@dataclass
class Stability:
    eigenvalues: np.ndarray
    shapes: np.ndarray
    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    station_matrices: list             # (M, C, K) per station averaged, fixed frame
    step_check: float
    floquet_exponents: np.ndarray | None = None
    aero_roots: np.ndarray | None = None          # the aerodynamic states' own roots (unsteady model), not tabled
    station_azimuths: np.ndarray | None = None    # psi (rad) of the stations averaged
    sector_difference: float = float("nan")       # fixed-frame matrices at psi vs psi + 2 pi / N (averaged_stations)


def _shifted(state: fe.State, dt: float) -> fe.State:
    moved = state.displaced(dt * state.velocities + 0.5 * dt * dt * state.accelerations)
    moved.time_s = state.time_s + dt
    return moved


def _rate_transport(model, state):
    """fe's rate-transport terms (-skew(omega_0), -skew(alpha_0) on rotational blocks, sparse): zero at rest in
    a frame."""
    n = model.n_dofs
    rot = model.node_dofs(np.arange(model.n_nodes))[:, 3:]
    rows = np.broadcast_to(rot[:, :, None], (rot.shape[0], 3, 3)).ravel()
    cols = np.broadcast_to(rot[:, None, :], (rot.shape[0], 3, 3)).ravel()
    w = sp.csr_matrix((-skew(state.velocities[rot]).ravel(), (rows, cols)), shape=(n, n))
    a = sp.csr_matrix((-skew(state.accelerations[rot]).ravel(), (rows, cols)), shape=(n, n))
    return w, a


@dataclass
class Tangents:
    """Assembled M, C, K and G (sparse, all DOFs) of the free model at one state."""

    mass: sp.csr_matrix
    damping: sp.csr_matrix
    stiffness: sp.csr_matrix
    constraint_jacobian: sp.csr_matrix
    state: fe.State
    _drive: list | None = None

    @classmethod
    def assembled(cls, rotor: FeRotor, state: fe.State) -> Tangents:
        ev = fe.evaluate(rotor.model, state)
        return cls(ev.mass, ev.damping, ev.stiffness, ev.constraint_jacobian, state)

    def moved_in_time(self, rotor: FeRotor, state: fe.State, constraint_jacobian=None) -> Tangents | None:
        """The tangents at a state that differs from this one only in time, or None if it differs otherwise.

        At rest in the frames, with the same frame-relative configuration and the same loads in every
        constraint but the driven shaft joints, every element sees the same thing except those joints
        (the only ones across frames, explicitly time-dependent): their contribution is re-assembled, the
        rest kept (constraint_jacobian: G at the state, if already known). Otherwise None (assemble
        everything)."""
        drive_rows = 0 if rotor.drive is None else rotor.drive.n_constraints
        if not _only_time_differs(rotor, state, self.state):
            return None
        rest_now, rest_then = state.multipliers[drive_rows:], self.state.multipliers[drive_rows:]
        if (np.abs(rest_now - rest_then).max(initial=0.0)
                > SAME_LOADS_TOLERANCE * max(np.abs(rest_then).max(initial=0.0), 1.0)):
            return None
        if self._drive is None:
            self._drive = rotor.drive_tangents(self.state)
        then, now = self._drive, rotor.drive_tangents(state)
        if constraint_jacobian is None:
            constraint_jacobian = rotor.constraint_jacobian_at(state, self.constraint_jacobian)
        return Tangents(self.mass - then[0] + now[0], self.damping - then[1] + now[1],
                        self.stiffness - then[2] + now[2], constraint_jacobian, state)


def _at_rest(rotor: FeRotor, state: fe.State) -> bool:
    """Rates and rate derivatives below REST_RATE_TOLERANCE (the march's noise)."""
    omega = rotor.omega_rad_per_s
    return (np.abs(state.velocities).max(initial=0.0) / omega < REST_RATE_TOLERANCE[0]
            and np.abs(state.accelerations).max(initial=0.0) / omega**2 < REST_RATE_TOLERANCE[1])


def _only_time_differs(rotor: FeRotor, state: fe.State, other: fe.State) -> bool:
    """Both states at rest in their frames with the same configuration (to SAME_STATE_TOLERANCE)."""
    return (_at_rest(rotor, state) and _at_rest(rotor, other)
            and np.abs(state.positions - other.positions).max() < SAME_STATE_TOLERANCE
            and np.abs(state.rotations - other.rotations).max() < SAME_STATE_TOLERANCE
            and np.abs(state.scalars - other.scalars).max(initial=0.0) < SAME_STATE_TOLERANCE)


def _reduced_from_reference(matrix, reference_matrix, blade_block, blade_basis, lead_basis, extra):
    """B^T (X B) (+ B^T extra in the lead columns) for B = [lead_basis, blade_basis] from the reference
    station's blade block T_b^T X_ref T_b: the blade block is that plus T_b^T (X - X_ref) T_b, the lead rows
    and columns B^T X L and L^T X T_b computed here (dense, lead_basis (n, l), blade_basis sparse)."""
    lead = lead_basis.shape[1]
    n_z = lead + blade_basis.shape[1]
    out = np.empty((n_z, n_z))
    change = sp.csr_matrix(matrix - reference_matrix)
    change.eliminate_zeros()
    out[lead:, lead:] = blade_block + (blade_basis.T @ (change @ blade_basis)).toarray()
    column = matrix @ lead_basis                                        # X L
    if extra is not None:
        column = column + extra
    out[:lead, :lead] = lead_basis.T @ column
    out[lead:, :lead] = blade_basis.T @ column
    out[:lead, lead:] = (blade_basis.T @ (matrix.T @ lead_basis)).T     # L^T X T_b
    return out


def _add_rotor_damping(rotor: FeRotor, state: fe.State, damping_z: np.ndarray, cz: np.ndarray, kz: np.ndarray):
    """cz, kz += the rotor damping in z, in place, on the rotor coordinates after the airframe's: T_r C_r T_r^T
    and T_r C_r T_r'^T, with T_r the gimbal's rotation into shaft axes (identity on the blade coordinates), so
    only the gimbal rows and columns differ from C_r and the rest is added without copies."""
    psi = rotor.rotation * rotor.omega_rad_per_s * state.time_s
    c, s_ = math.cos(psi), math.sin(psi)
    turn = np.array([[c, -s_], [s_, c]])
    turn_rate = rotor.rotation * rotor.omega_rad_per_s * np.array([[-s_, -c], [c, -s_]])
    r = slice(rotor.n_airframe, rotor.n_airframe + damping_z.shape[0])
    left_lead = damping_z[:, :2].copy()
    left_lead[:2] = turn @ damping_z[:2, :2]                            # (T_r C_r)[:, :2]
    c_block, k_block = cz[r, r], kz[r, r]                               # views
    c_block[:2, 2:] += turn @ damping_z[:2, 2:]                         # T_r C_r T_r^T: gimbal rows ...
    c_block[2:, 2:] += damping_z[2:, 2:]
    c_block[:, :2] += left_lead @ turn.T                                # ... and columns
    k_block[:, :2] += left_lead @ turn_rate.T                           # T_r C_r T_r'^T


@dataclass
class StationReference:
    """What the first station leaves for the others when they differ from it only in time: its constraint
    system (the time-invariant rows), the blade columns of its T (sparse; time-invariant too), its rate
    transport terms, its tangents with them (mass, damping, stiffness) and their blade-blade blocks in z
    (T_b^T X T_b: T' and T'' have no blade columns, so these are the blade blocks of M_z, C_z, K_z)."""

    system: ConstraintSystem
    blade_basis: sp.csc_matrix
    rate_transport: tuple = None
    tangents: tuple = None
    blade_blocks: tuple = None


def reduced_matrices(rotor: FeRotor, state: fe.State, damping_z=None, evaluation=None,
                     reference: StationReference | None = None, basis_rate: bool = False):
    """(M_z, C_z, K_z, T, StationReference) over the explicit coordinates at a state of the free model (see the
    module docstring); T sparse; with basis_rate, T' (sparse) after them.

    Only the airframe and gimbal columns of T depend on time (the blade columns move blade nodes alone,
    relative to a hub and shaft at rest, through constraints that do not involve time), and only through the
    driven joints' rows of G and the gimbal rows of S: from [G; S] T = [0; I], T' = -[G; S]^-1 [G; S]' T and
    T'' = -[G; S]^-1 ([G; S]'' T + 2 [G; S]' T') on those columns, [G; S]' and [G; S]'' by central differences
    of those rows in time; the blade columns' derivatives are zero. reference, from a station this state
    differs from only in time (at rest), gives the time-invariant rows and blade columns."""
    ev = Tangents.assembled(rotor, state) if evaluation is None else evaluation
    mass, damp, stiff = ev.mass, ev.damping, ev.stiffness
    m = rotor.model
    moved = reference is not None and reference.tangents is not None and _at_rest(rotor, state)
    # at a station that differs from the reference one only in time, its rate transport terms too (rates
    # below the march's noise, like the element tangents kept from there: fe's -skew(omega) terms of rates
    # ~1e-9 Omega)
    w, a = reference.rate_transport if moved else _rate_transport(m, state)
    stiff = stiff + damp @ w + mass @ a
    damp = damp + mass @ w
    dt = TIME_STEP_FRACTION / rotor.omega_rad_per_s
    lead = rotor.n_airframe + 2
    later, earlier = _shifted(state, dt), _shifted(state, -dt)
    n_z = rotor.n_coordinates
    if _at_rest(rotor, state):
        if reference is None:
            system = ConstraintSystem(rotor, state, ev.constraint_jacobian)
            basis = sp.csc_matrix(system.basis())
            reference = StationReference(system, basis[:, lead:])
        else:
            n_drive = 0 if rotor.drive is None else rotor.drive.n_constraints
            system = reference.system.at(state, sp.csr_matrix(ev.constraint_jacobian)[:n_drive])
            basis = sp.hstack([sp.csc_matrix(system.basis(np.arange(lead))), reference.blade_basis], format="csc")
        later_system = system.at(later, rotor.drive_constraint_rows(later), factorize=False)
        earlier_system = system.at(earlier, rotor.drive_constraint_rows(earlier), factorize=False)
        first = (later_system.matrix - earlier_system.matrix) / (2 * dt)
        second = (later_system.matrix - 2 * system.matrix + earlier_system.matrix) / (dt * dt)
        now = basis[:, :lead].toarray()
        free = system.free
        rate_lead = system.solve(-(first @ now[free]))
        acceleration_lead = system.solve(-(second @ now[free] + 2 * (first @ rate_lead[free])))
    else:
        basis = sp.csc_matrix(rotor.independent_basis(state, ev.constraint_jacobian))
        lead = n_z
        tp = rotor.independent_basis(later)
        tm = rotor.independent_basis(earlier)
        rate_lead = (tp - tm) / (2 * dt)
        acceleration_lead = (tp - 2 * basis.toarray() + tm) / (dt * dt)

    def padded(block):
        return sp.hstack([sp.csc_matrix(block), sp.csc_matrix((block.shape[0], n_z - lead))], format="csc")

    rate, acceleration = padded(rate_lead), padded(acceleration_lead)
    if moved:
        # only the lead (airframe and gimbal) columns of T, T', T'' and the driven joints' tangents differ
        # from the reference station: its blade blocks plus T_b^T (X - X_ref) T_b (X - X_ref: the driven
        # joints' DOFs alone), the lead rows and columns anew
        lead_now = basis[:, :lead].toarray()
        tb = reference.blade_basis
        matrices = (mass, damp, stiff)
        extras = (None, 2 * (mass @ rate_lead), damp @ rate_lead + mass @ acceleration_lead)
        mz, cz, kz = (_reduced_from_reference(x, x_ref, block, tb, lead_now, extra)
                      for x, x_ref, block, extra in zip(matrices, reference.tangents, reference.blade_blocks,
                                                         extras))
    else:
        mz = (basis.T @ (mass @ basis)).toarray()
        cz = (basis.T @ (damp @ basis + 2 * (mass @ rate))).toarray()
        kz = (basis.T @ (stiff @ basis + damp @ rate + mass @ acceleration)).toarray()
        if reference is not None and reference.tangents is None and _at_rest(rotor, state):
            reference.rate_transport = (w, a)
            reference.tangents = (mass, damp, stiff)
            reference.blade_blocks = tuple(x[lead:, lead:].copy() for x in (mz, cz, kz))
    if damping_z is not None:
        _add_rotor_damping(rotor, state, damping_z, cz, kz)
    if basis_rate:
        return mz, cz, kz, basis, reference, rate
    return mz, cz, kz, basis, reference


def named_projection(rotor: FeRotor, state: fe.State, coordinate_names, basis=None):
    """Matrix from fixed-frame (MBC) coordinates to the named coordinates of cases.results.

    Blade quantities (solver_fem.blade_measures) are linear functionals of the DOF increment; through the
    basis T (p = T z, default: the state's) their sensitivities to blade 0's coordinates follow, the same on
    every blade, so a quantity's multiblade part j is sum over blade coordinates d of sensitivity_d z_(d, j)."""
    n = rotor.n_coordinates
    na, nb, nblades = rotor.n_airframe, rotor.dofs_per_blade, rotor.blade_count
    parts = multiblade_parts(nblades)
    coordinates = [parse_coordinate(name) for name in coordinate_names]
    quantities = list(dict.fromkeys(c.quantity for c in coordinates if c.kind == "blade"))
    sensitivity = np.zeros((len(quantities), nb))
    if quantities and nb:
        basis = rotor.independent_basis(state) if basis is None else basis
        first = na + 2
        blade0 = basis[:, first : first + nb]
        blade0 = blade0.toarray() if sp.issparse(blade0) else blade0
        sensitivity = blade_measures.measure_rows(rotor, state, 0, quantities) @ blade0
    rows = []
    for coordinate in coordinates:
        row = np.zeros(n)
        if coordinate.kind == "airframe":
            row[rotor.airframe_names.index(coordinate.name)] = 1.0
        elif coordinate.name == "gimbal_1c":
            row[na] = -1.0
        elif coordinate.name == "gimbal_1s":
            row[na + 1] = -float(rotor.rotation)
        else:
            j = parts.index(coordinate.part)
            row[na + 2 + np.arange(nb) * nblades + j] = sensitivity[quantities.index(coordinate.quantity)]
        rows.append(row)
    return np.array(rows)


def eigen_roots(mass, damping, stiffness, frequency_limit_hz=None, states=None):
    """(eigenvalues, displacement parts of the eigenvectors) of M x'' + C x' + K x = 0, or, with states =
    (F, E_d, E_v, A) (first-order aerodynamic states s), of M x'' + C x' + K x + F s = 0, s' = A s + E_d x +
    E_v x'.

    Without a limit: every root, from the dense first-order form. With one: every root of magnitude up to
    2 pi frequency_limit_hz, by shift-invert Arnoldi about zero on the same first-order operator (its inverse
    needs only an LU of K, or of [K F; E_d A] with states: A^-1 [u; w; c] = [y; u; s] with [K F; E_d A] [y; s] =
    [-(C u + M w); c - E_v u]), asking for more roots until one beyond the limit has been found."""
    n = mass.shape[0]
    n_s = 0 if states is None else states[3].shape[0]
    size = 2 * n + n_s
    if frequency_limit_hz is None or size <= 2 * EIGEN_ROOTS_FIRST_REQUEST:
        values, vectors = np.linalg.eig(state_space(mass, damping, stiffness, states))
        keep = (np.ones(values.size, dtype=bool) if frequency_limit_hz is None
                else np.abs(values) <= 2 * math.pi * frequency_limit_hz)
        return values[keep], vectors[:n, keep]
    # coordinates scaled to unit mass (x = D y, D = diag(M)^-1/2): the stiff beam coordinates (shear, axial)
    # and the soft ones (gimbal, flexure) then meet the LU on comparable terms; unscaled, the roots near the
    # limit lost up to 1.5e-4 relative (measured against the dense solution on the Table 4 fan case)
    scale = 1.0 / np.sqrt(np.abs(np.diag(mass)))
    mass, damping, stiffness = (scale[:, None] * a * scale[None, :] for a in (mass, damping, stiffness))
    if states is None:
        lu = la.lu_factor(stiffness)

        def inverse(x):
            u, w = x[:n], x[n:]
            return np.concatenate([-la.lu_solve(lu, damping @ u + mass @ w), u])
    else:
        force, angle, angle_rate, own = states
        force = scale[:, None] * force
        angle, angle_rate = angle * scale[None, :], angle_rate * scale[None, :]
        lu = la.lu_factor(np.block([[stiffness, force], [angle, own]]))

        def inverse(x):
            u, w, c = x[:n], x[n:2 * n], x[2 * n:]
            solved = la.lu_solve(lu, np.concatenate([-(damping @ u + mass @ w), c - angle_rate @ u]))
            return np.concatenate([solved[:n], u, solved[n:]])

    operator = spla.LinearOperator((size, size), matvec=inverse, dtype=float)
    limit = 2 * math.pi * frequency_limit_hz
    wanted = EIGEN_ROOTS_FIRST_REQUEST + n_s
    start = np.full(size, 1.0 / math.sqrt(size))            # a fixed start: the same roots on every run
    while True:
        k = min(wanted, size - 2)
        inverse_values, vectors = spla.eigs(operator, k=k, ncv=min(k + ARNOLDI_EXTRA_VECTORS, size - 1), which="LM",
                                            v0=start)
        values = 1.0 / inverse_values
        keep = np.abs(values) <= limit
        if not keep.all() or k == size - 2:
            return values[keep], scale[:, None] * vectors[:n, keep]
        wanted *= 2


def state_space(mass, damping, stiffness, states=None):
    minv_k = np.linalg.solve(mass, stiffness)
    minv_c = np.linalg.solve(mass, damping)
    n = mass.shape[0]
    if states is None:
        return np.block([[np.zeros((n, n)), np.eye(n)], [-minv_k, -minv_c]])
    force, angle, angle_rate, own = states
    n_s = own.shape[0]
    return np.block([[np.zeros((n, n)), np.eye(n), np.zeros((n, n_s))],
                     [-minv_k, -minv_c, -np.linalg.solve(mass, force)],
                     [angle, angle_rate, own]])


def aero_state_roots(eigenvalues: np.ndarray, state_matrix: np.ndarray) -> np.ndarray:
    """Which eigenvalues are the aerodynamic states' own: one-to-one, nearest in the complex plane, to the
    roots of the states alone (the structure held, A's eigenvalues: -(U/b) b_j on the collective states,
    -(U/b) b_j +/- i n Omega on the cyclic ones), among those within the computed set's magnitude."""
    from scipy.optimize import linear_sum_assignment

    own = np.linalg.eigvals(state_matrix)
    if eigenvalues.size:
        own = own[np.abs(own) <= np.abs(eigenvalues).max() * (1 + 1e-9)]
    if own.size > eigenvalues.size:
        raise ArithmeticError(f"{own.size} aerodynamic-state roots expected among {eigenvalues.size} computed")
    rows, cols = linear_sum_assignment(np.abs(own[:, None] - eigenvalues[None, :]))
    out = np.zeros(eigenvalues.size, dtype=bool)
    out[cols] = True
    return out


def tangent_step_check(rotor: FeRotor, state: fe.State, evaluation, step: float) -> float:
    """The assembled stiffness and damping applied to one direction of the free DOFs vs central
    differences of the residual along it (the case's linearization_step, relative: inches and radians for
    the configuration, that times Omega for the rates): the larger relative difference."""
    m = rotor.model
    free = m.free_dofs
    rng = np.random.default_rng(5)
    direction = np.zeros(m.n_dofs)
    direction[free] = rng.standard_normal(free.size)
    worst = 0.0
    for kind in ("stiffness", "damping"):
        exact = getattr(evaluation, kind) @ direction
        if kind == "stiffness":
            plus, minus, scale = state.displaced(step * direction), state.displaced(-step * direction), step
        else:
            scale = step * rotor.omega_rad_per_s
            plus, minus = state.copy(), state.copy()
            plus.velocities += scale * direction
            minus.velocities -= scale * direction
        diff = (fe.evaluate(m, plus, False).residual - fe.evaluate(m, minus, False).residual) / (2 * scale)
        worst = max(worst, np.abs(diff[free] - exact[free]).max() / max(np.abs(exact[free]).max(), 1e-300))
    return float(worst)


SECTOR_TOLERANCE = 1e-6
"""Largest difference, relative to each matrix's largest entry, between the fixed-frame matrices at psi and at
psi + 2 pi / N for which the stations of one 2 pi / N sector stand for all of them. Measured over whole sweeps
(station 0 against station 4 of 12): Fig. 7 8e-9 to 1.8e-8, Fig. 10 1.1e-9, Fig. 4 3.4e-9, Fig. 6 4.8e-10 (C:
the time differences of T), Fig. 3 1.1e-7 to 1.5e-7 (K: the rigid pylon's rate-step rounding, which makes its
stations differ by that much within a sector too, tests/solver_fem/rotor/test_ladder.py); M to 3e-15. A
difference below the tolerance moves the average by less than itself (Fig. 3 at 1.3e-7: K's average by 2.3e-8,
the roots by 5.5e-8 relative), below the roots' run-to-run noise (2e-6); a blade-asymmetric trim or model
differs at the size of its asymmetry (5e-4 for one rigid blade moved 1e-3 in, test_station_symmetry.py)."""


class _Stations:
    """Linearizes the trim at its azimuth stations on demand: the fixed-frame (M, C, K) and, with unsteady
    aerodynamics, the states' fixed-frame terms of station j. The first station linearized is station 0; what
    it leaves (tangents, constraint loads, the reduction's time-invariant parts, the states' coupling) is
    reused at every station that differs from it only in time."""

    def __init__(self, trim_rotor: FeRotor, free_rotor: FeRotor, trim: TrimResult, stations: int, damping_z,
                 unsteady: bool, check_step: float | None):
        steps = len(trim.states)
        if steps % stations:
            raise ValueError(f"{stations} azimuth stations do not fall on the {steps} trim steps")
        self.trim_rotor, self.rotor, self.trim = trim_rotor, free_rotor, trim
        self.stride, self.damping_z, self.unsteady, self.check_step = steps // stations, damping_z, unsteady, check_step
        self.step_check = float("nan")
        self.first = self.first_state = self.first_loads = self.first_basis = self.reference = None
        self.coupling = None

    def at(self, j: int):
        """(psi, (M, C, K) fixed frame, state terms or None) at station j."""
        rotor = self.rotor
        held_state = self.trim.states[j * self.stride]
        reuse = self.first is not None and _only_time_differs(rotor, held_state, self.trim.states[0])
        state, loads = stability_state(self.trim_rotor, rotor, held_state, self.first_loads if reuse else None)
        if self.first is None:
            self.first_loads = loads
        if self.unsteady and not (reuse and self.coupling is not None):
            # the states held at their trim values (steady: alpha_34); fe's tangents are then at constant
            # states, and their coupling is the rest (same at every station that differs only in time)
            rotor.aero.hold_states(rotor.model, state)
            self.coupling = rotor.aero.state_coupling(rotor.model, state)
        ev = self.first.moved_in_time(rotor, state, loads[1]) if reuse else None
        if ev is None:
            ev = Tangents.assembled(rotor, state)
        first = self.first is None
        if first:
            self.first, self.first_state = ev, state
            if self.check_step is not None:
                self.step_check = tangent_step_check(rotor, state, ev, self.check_step)
        mz, cz, kz, basis, reference, basis_rate = reduced_matrices(rotor, state, self.damping_z, ev,
                                                                    self.reference if reuse else None,
                                                                    basis_rate=True)
        if first:
            self.first_basis, self.reference = basis, reference
        omega = rotor.omega_rad_per_s
        psi = omega * state.time_s
        matrices = mbc.transform_matrices(mz, cz, kz, rotor.n_airframe + 2, rotor.blade_count, rotor.dofs_per_blade,
                                          psi, omega)
        terms = _state_terms(rotor, state, self.coupling, basis, basis_rate, psi) if self.unsteady else None
        return psi, matrices, terms


def sector_difference(station, image) -> float:
    """Largest relative difference between two stations' fixed-frame matrices (and state terms), each matrix
    relative to its largest entry at the first."""
    pairs = list(zip(station[1], image[1])) + (list(zip(station[2], image[2])) if station[2] is not None else [])
    return max(float(np.abs(a - b).max() / max(np.abs(a).max(), 1e-300)) for a, b in pairs)


def averaged_stations(linearize, stations: int, blade_count: int, by_symmetry: bool = True):
    """(stations averaged, sector difference) for the average over `stations` equally spaced stations.

    With identical blades in axial flight and a trim converged to blade-symmetric periodicity, the
    configuration at psi + 2 pi / N is the one at psi with every blade's role passed to the next, so the
    fixed-frame matrices at the two are equal and the stations of one 2 pi / N sector, each standing for its N
    images, give the same average. The premise is measured at run time on station 0 and its first image: within
    SECTOR_TOLERANCE the sector's stations are returned; otherwise (or when the stations do not fall into N
    equal sectors, or by_symmetry is off) every station. The difference is nan when not measured."""
    sector = stations // blade_count if by_symmetry and stations % blade_count == 0 else stations
    computed = [linearize(j) for j in range(sector)]
    if sector == stations:
        return computed, float("nan")
    image = linearize(sector)
    difference = sector_difference(computed[0], image)
    if difference <= SECTOR_TOLERANCE:
        return computed, difference
    return computed + [image] + [linearize(j) for j in range(sector + 1, stations)], difference


def analyze_stability(trim_rotor: FeRotor, free_rotor: FeRotor, subcase: SubCase, trim: TrimResult, coordinate_names,
                      speed_kt: float, aero: bool = True, check: bool = True, floquet: bool | None = None,
                      by_symmetry: bool = True) -> Stability:
    """Constant-coefficient stability at the trim (see the module docstring); trim_rotor is the held model
    the trim was marched with, free_rotor the model with the airframe free. by_symmetry: average over one
    2 pi / N sector of the stations when the run-time check allows it (averaged_stations), else over all."""
    numerics = subcase.numerics.fem
    zeta = subcase.model.rotor.structural_damping_ratio
    for rotor in (trim_rotor, free_rotor):
        set_flight(rotor, subcase, speed_kt, trim.inflow_in_per_s, aero)
        rotor.set_collective(trim.collective_rad)
    damping_z, _ = rotor_damping(trim_rotor, trim.states[0], zeta)
    unsteady = free_rotor.aero.line.unsteady and aero
    free_rotor.aero.release_states()          # constraint loads of the trim state with its steady states
    linearizer = _Stations(trim_rotor, free_rotor, trim, numerics.stability_azimuths, damping_z, unsteady,
                           numerics.linearization_step if check else None)
    averaged, difference = averaged_stations(linearizer.at, numerics.stability_azimuths, free_rotor.blade_count,
                                             by_symmetry)
    free_rotor.aero.release_states()
    worst = linearizer.step_check
    if check and worst > STEP_CHECK_LIMIT:
        raise ArithmeticError(f"tangent check failed: relative difference {worst:.2e}")
    stations = [s[1] for s in averaged]
    m_, c_, k_ = (np.mean([s[i] for s in stations], axis=0) for i in range(3))
    states = tuple(np.mean([s[2][i] for s in averaged], axis=0) for i in range(4)) if unsteady else None
    limit = ELASTIC_EIGEN_LIMIT_HZ if free_rotor.elastic is not None else None
    values, vectors = eigen_roots(m_, c_, k_, limit, states)
    aero_roots = None
    if unsteady:
        own = aero_state_roots(values, states[3])
        aero_roots, values, vectors = values[own], values[~own], vectors[:, ~own]
    projection = named_projection(free_rotor, linearizer.first_state, coordinate_names, linearizer.first_basis)
    shapes = projection @ vectors
    result = Stability(values, shapes, m_, c_, k_, stations, worst, aero_roots=aero_roots,
                       station_azimuths=np.array([s[0] for s in averaged]), sector_difference=difference)
    if numerics.floquet if floquet is None else floquet:
        result.floquet_exponents = floquet_exponents(trim_rotor, free_rotor, trim, damping_z)
    return result


def _state_terms(rotor: FeRotor, state: fe.State, coupling, basis, basis_rate, psi):
    """The aerodynamic states' fixed-frame terms at one station: the coupling over all DOFs (lifting_line
    StateCoupling) reduced with p = T z (p' = T z' + T' z; fe's rate-transport term on the rotations, zero at
    rest, carried as in reduced_matrices), then the multiblade transform."""
    w, _ = _rate_transport(rotor.model, state)
    rate = sp.diags(coupling.rate)
    force = (basis.T @ coupling.force).toarray()
    angle = (rate @ ((coupling.angle + coupling.angle_rate @ w) @ basis + coupling.angle_rate @ basis_rate)).toarray()
    angle_rate = (rate @ (coupling.angle_rate @ basis)).toarray()
    own = -np.diag(coupling.rate)
    per_blade = coupling.rate.size // rotor.blade_count
    return mbc.transform_state_terms(force, angle, angle_rate, own, rotor.n_airframe + 2, rotor.blade_count,
                                     rotor.dofs_per_blade, per_blade, psi, rotor.omega_rad_per_s)


def floquet_exponents(trim_rotor: FeRotor, free_rotor: FeRotor, trim: TrimResult, damping_z) -> np.ndarray:
    """Characteristic exponents ln(mu)/T (principal branch) of the periodic linearized system in z.

    Fourth-order Magnus steps over the trim steps, the system at the two Gauss points of each step; the
    state there from the step's state by its rates (second-order Taylor in time; exact for the axial-flow
    trim, which is at rest in the hub frame)."""
    steps = len(trim.states)
    period = 2.0 * math.pi / free_rotor.omega_rad_per_s
    h = period / steps
    gauss = (0.5 - math.sqrt(3) / 6, 0.5 + math.sqrt(3) / 6)
    monodromy = np.eye(2 * free_rotor.n_coordinates)
    first = first_held = loads = None
    for i in range(steps):
        a = []
        for g in gauss:
            held_state = _shifted(trim.states[i], g * h)
            reuse = first is not None and _only_time_differs(free_rotor, held_state, first_held)
            state, step_loads = stability_state(trim_rotor, free_rotor, held_state, loads if reuse else None)
            tangents = first.moved_in_time(free_rotor, state) if reuse else None
            if tangents is None:
                tangents = Tangents.assembled(free_rotor, state)
            if first is None:
                first, first_held, loads = tangents, held_state, step_loads
            a.append(state_space(*reduced_matrices(free_rotor, state, damping_z, tangents)[:3]))
        omega_step = 0.5 * h * (a[0] + a[1]) + (math.sqrt(3) / 12.0) * h * h * (a[1] @ a[0] - a[0] @ a[1])
        monodromy = la.expm(omega_step) @ monodromy
    return np.log(np.linalg.eigvals(monodromy).astype(complex)) / period


def match_floquet(eigenvalue: complex, exponents: np.ndarray, period: float) -> complex:
    """The Floquet exponent (with its frequency branch) closest to a constant-coefficient eigenvalue."""
    multipliers = np.exp(exponents * period)
    target = np.exp(eigenvalue * period)
    j = int(np.argmin(np.abs(multipliers - target)))
    base = exponents[j]
    branch = round((eigenvalue.imag - base.imag) / (2.0 * math.pi / period))
    return complex(base.real, base.imag + branch * 2.0 * math.pi / period)
