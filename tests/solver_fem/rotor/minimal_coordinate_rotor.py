"""Test oracle: the minimal-coordinate rigid-rotor model, its trim and its stability analysis.

This was solver_fem's first production structural model (hand-written multibody dynamics in minimal
coordinates: rigid bodies, joints and springs, exact rigid-body inertia by complex-step kinematics,
central-difference linearization, its own generalized-alpha stepper, quasi-static predictor, march,
rotor damping, MBC and averaging; its Floquet option is gone, production's is tested on its own).
solver_fem now assembles the rotor from solver_fem.fe elements; this
independent formulation of the same physics stays here so that tests can compare the two
(test_fe_crosscheck.py). It shares only the lifting line (solver_fem.aero), the pitch-link geometry
(solver_fem.pitch_link), the multiblade transform (solver_fem.mbc) and fe's scheme parameters with
production, plus the scope check and the first-order form of M, C, K. Load it with conftest's `oracle`
fixture (the test tree is not a package).

Sections, in order: stepper, model, perturbation (linearization), damping, trim, stability.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as la

from cases.constants import GRAVITY_IN_PER_S2
from cases.errors import UnsupportedFeature
from cases.loader import SubCase
from cases.results import multiblade_parts, parse_coordinate
from solver_fem import mbc
from solver_fem.aero import LiftingLine, airspeed_in_per_s, density_lb_s2_per_in4, momentum_inflow_in_per_s
from solver_fem.damping import modal_damping  # the damping's definition: shared with production
from solver_fem.fe.integrator import GeneralizedAlpha
from solver_fem.fe.rotations import exp_map
from solver_fem.fe_rotor import check_supported  # the scope check, not physics: shared with production
from solver_fem.pitch_link import PitchLinkGeometry
from solver_fem.rotor_coordinates import CoordinateOrder  # the coordinate order: shared with production
from solver_fem.stability import state_space  # first-order form of M, C, K: shared with production
from solver_fem.trim import TrimResult as ProductionTrimResult  # the trim record: shared with production

# ====================================================================================================
# integrator: Generalized-alpha steps for a residual r(q, q', q'', t) = 0 in minimal coordinates (modified Newton).
# ====================================================================================================

@dataclass
class StepState:
    q: np.ndarray
    v: np.ndarray
    acc: np.ndarray
    aux: np.ndarray
    t: float


class StepFailure(RuntimeError):
    pass


@dataclass(frozen=True)
class Stepper:
    scheme: GeneralizedAlpha
    h: float

    @property
    def beta_prime(self):
        s = self.scheme
        return s.beta * (1.0 - s.alpha_f) / (1.0 - s.alpha_m)

    @property
    def gamma_prime(self):
        s = self.scheme
        return s.gamma * (1.0 - s.alpha_f) / (1.0 - s.alpha_m)

    def iteration_matrix(self, mass, damping, stiffness):
        return mass + self.gamma_prime * self.h * damping + self.beta_prime * self.h**2 * stiffness

    def step(self, residual, state: StepState, lu, tolerance: float, max_iterations: int = 12):
        """One step; residual(q, v, acc, t) -> (r, extra). Returns (new state, iterations, extra)."""
        s, h = self.scheme, self.h
        am, af, beta, gamma = s.alpha_m, s.alpha_f, s.beta, s.gamma
        t1 = state.t + h
        x = state.acc.copy()
        base_q = state.q + h * state.v + h * h * (0.5 - beta) * state.aux
        base_v = state.v + h * (1.0 - gamma) * state.aux
        extra = None
        for iteration in range(1, max_iterations + 1):
            aux1 = (af * state.acc - am * state.aux + (1.0 - af) * x) / (1.0 - am)
            q1 = base_q + h * h * beta * aux1
            v1 = base_v + h * gamma * aux1
            r, extra = residual(q1, v1, x, t1)
            dx = -la.lu_solve(lu, r)
            x = x + dx
            # converged when the configuration correction is below tolerance, or when the acceleration
            # correction is lost in rounding of the acceleration itself (stiff DOFs, large accelerations)
            if (np.max(np.abs(dx)) * self.beta_prime * h * h <= tolerance
                    or np.max(np.abs(dx)) <= 8.0 * np.finfo(float).eps * np.max(np.abs(x))):
                aux1 = (af * state.acc - am * state.aux + (1.0 - af) * x) / (1.0 - am)
                q1 = base_q + h * h * beta * aux1
                v1 = base_v + h * gamma * aux1
                return StepState(q1, v1, x, aux1, t1), iteration, extra
        raise StepFailure(f"Newton did not converge in {max_iterations} iterations at t = {t1:.6g} s")


# ====================================================================================================
# rotor_model: The rigid-rotor multibody model: rigid bodies, joints and springs in minimal coordinates, and its
# nonlinear residual.
# ====================================================================================================

COMPLEX_STEP = 1e-30
SECOND_DERIVATIVE_STEP_S = 1e-6
"""Time step of the central difference of the complex-step velocity giving the q-dot-dependent accelerations.
At 742 rpm, Omega h = 7.8e-5: the truncation (Omega h)^2 / 6 ~ 1e-9 is a smooth relative bias, the rounding
eps / (Omega h) ~ 3e-12 is noise; noise is what the finite-difference linearization amplifies, so the
step is chosen larger than the one that balances the two."""

E_X = np.array([1.0, 0.0, 0.0])
E_Y = np.array([0.0, 1.0, 0.0])
E_Z = np.array([0.0, 0.0, 1.0])

_GAUSS_POINTS = 32


@dataclass(frozen=True)
class Controls:
    """Inputs the residual needs besides the state: collective, flight condition, frozen inflow."""

    collective_rad: float
    airspeed_in_per_s: float
    inflow_in_per_s: float = 0.0
    density_lb_s2_per_in4: float = 0.0
    aero: bool = True


@dataclass(frozen=True)
class BodyInertia:
    mass: float
    first_moment: np.ndarray
    second_moment: np.ndarray


def _segment_inertia(e_r, e_t, start_in, end_in, mass_per_in, flap_inertia, chord_inertia, twist_rad=None):
    """(mass, first moment, second moment) of a straight segment along e_r with section inertias.

    twist_rad(r) gives the nose-up built-in pitch of the section axes; the
    chord (toward the leading edge) is cos(t) e_t - sin(t) e_x and the
    thickness axis -sin(t) e_t - cos(t) e_x.
    """
    if end_in <= start_in:
        return 0.0, np.zeros(3), np.zeros((3, 3))
    nodes, weights = np.polynomial.legendre.leggauss(_GAUSS_POINTS)
    r = 0.5 * (end_in - start_in) * nodes + 0.5 * (end_in + start_in)
    w = 0.5 * (end_in - start_in) * weights
    twist = np.zeros_like(r) if twist_rad is None else twist_rad(r)
    chord = np.cos(twist)[:, None] * e_t - np.sin(twist)[:, None] * E_X
    thick = -np.sin(twist)[:, None] * e_t - np.cos(twist)[:, None] * E_X
    points = r[:, None] * e_r
    mass = mass_per_in * w.sum()
    first = mass_per_in * np.einsum("i,ij->j", w, points)
    second = mass_per_in * np.einsum("i,ij,ik->jk", w, points, points) \
        + chord_inertia * np.einsum("i,ij,ik->jk", w, chord, chord) \
        + flap_inertia * np.einsum("i,ij,ik->jk", w, thick, thick)
    return mass, first, second


@dataclass
class RotorModel(CoordinateOrder):
    """The assembled multibody model of one sub-case (see the module docstring)."""

    subcase_id: str
    blade_count: int
    rotation: int
    omega_rad_per_s: float
    radius_in: float
    airframe_kind: str                       # "rigid_pylon", "modal" or "fixed"
    airframe_names: list[str]
    blade_dof_names: list[str]
    # shaft (airframe) kinematics
    mast_length_in: float = 0.0
    modal_translation: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    modal_rotation: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    airframe_mass: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    airframe_stiffness: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    airframe_damping: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    gimbal_stiffness: float = 0.0
    # per blade geometry (hub axes at zero deflection), shape (N, 3)
    span_dirs: np.ndarray = None
    lead_dirs: np.ndarray = None
    rotation_axes: np.ndarray = None         # (N, nb, 3): rotation vector per unit DOF (0 for translations)
    translation_axes: np.ndarray = None      # (N, nb, 3): displacement per unit DOF (0 for rotations)
    rotation_center: np.ndarray = None       # (N, 3): point the relative rotation turns about
    blade_spring: np.ndarray = None          # (nb,): diagonal springs on the blade DOFs
    inner_bearing: tuple | None = None       # (station, kx, ky, kz) for the dual load path
    # bodies: list in order [mast?, hub, blade 0 .. N-1]
    body_mass: np.ndarray = None
    body_first: np.ndarray = None
    body_second: np.ndarray = None
    # pitch link
    link: PitchLinkGeometry = None
    horn_points: np.ndarray = None           # (N, 3) on the cuff/blade, hub axes at zero deflection
    swash_lateral: np.ndarray = None         # (N, 3) swashplate point minus its axial part
    # aerodynamics
    lifting_line: LiftingLine = None
    panel_points: np.ndarray = None          # (N, P, 3)
    panel_chords: np.ndarray = None          # (N, P, 3)
    panel_normals: np.ndarray = None         # (N, P, 3)
    # structural damping in the rotating frame over rotor DOFs (set after trim)
    rotor_damping: np.ndarray | None = None
    pitch_link_active: bool = True
    pylon_damper: float = 0.0
    pylon_spring: float = 0.0

    # ----- layout -----------------------------------------------------------------------------
    @property
    def gimbal_slice(self) -> slice:
        return slice(self.n_airframe, self.n_airframe + 2)

    @property
    def dofs_per_blade(self) -> int:
        return len(self.blade_dof_names)

    @property
    def n_dofs(self) -> int:
        return self.n_coordinates

    @property
    def rotor_dofs(self) -> np.ndarray:
        """Gimbal and blade DOFs (everything but the airframe)."""
        return np.arange(self.n_airframe, self.n_dofs)

    @property
    def has_mast(self) -> bool:
        return self.airframe_kind == "rigid_pylon"

    @property
    def dof_names(self) -> list[str]:
        names = list(self.airframe_names) + ["gimbal_gamma_y", "gimbal_gamma_z"]
        for k in range(self.blade_count):
            names += [f"blade{k}_{n}" for n in self.blade_dof_names]
        return names

    # ----- kinematics ---------------------------------------------------------------------------
    def shaft_pose(self, q):
        """Orientation (E, 3, 3) and hub-center position (E, 3) of the shaft from the airframe DOFs."""
        e = q.shape[0]
        qa = q[:, : self.n_airframe]
        if self.airframe_kind == "rigid_pylon":
            rot = exp_map(qa[:, 0:1] * E_Y)
            lever = -self.mast_length_in * E_X
            pivot = self.mast_length_in * E_X
            pos = pivot + np.einsum("eij,j->ei", rot, lever)
        elif self.airframe_kind == "modal":
            rot = exp_map(qa @ self.modal_rotation)
            pos = qa @ self.modal_translation
        else:
            rot = np.broadcast_to(np.eye(3, dtype=q.dtype), (e, 3, 3))
            pos = np.zeros((e, 3), dtype=q.dtype)
        return rot, pos

    def poses(self, q, t):
        """Positions (E, B, 3) and orientations (E, B, 3, 3) of all bodies, plus joint quantities."""
        e = q.shape[0]
        shaft, hub_pos = self.shaft_pose(q)
        spin = exp_map((self.rotation * self.omega_rad_per_s * t)[:, None] * E_X)
        gamma = q[:, self.gimbal_slice]
        tilt = exp_map(gamma[:, 0:1] * E_Y + gamma[:, 1:2] * E_Z)
        swash = shaft @ spin
        hub = shaft @ tilt @ spin
        qb = q[:, self.n_airframe + 2 :].reshape(e, self.blade_count, self.dofs_per_blade)
        rho = np.einsum("ekc,kcj->ekj", qb, self.rotation_axes)
        disp = np.einsum("ekc,kcj->ekj", qb, self.translation_axes)
        rel = exp_map(rho)                                                     # (E, N, 3, 3)
        center = self.rotation_center
        offset = center + disp - np.einsum("ekij,kj->eki", rel, center)         # hub axes
        blade_rot = hub[:, None] @ rel
        blade_pos = hub_pos[:, None] + np.einsum("eij,ekj->eki", hub, offset)
        rots = [hub[:, None], blade_rot]
        poss = [hub_pos[:, None], blade_pos]
        if self.has_mast:
            rots.insert(0, shaft[:, None])
            poss.insert(0, hub_pos[:, None])
        return dict(positions=np.concatenate(poss, axis=1), rotations=np.concatenate(rots, axis=1),
                    shaft=shaft, hub_position=hub_pos, swash=swash, relative=rel, displacement=disp,
                    blade_rotations=blade_rot, blade_positions=blade_pos)

    def potential_energy(self, q, pose, collective):
        """Strain energy of every spring (E,), complex-analytic in q."""
        u = np.zeros(q.shape[0], dtype=q.dtype)
        qa = q[:, : self.n_airframe]
        if self.airframe_kind == "rigid_pylon":
            u = u + 0.5 * self.pylon_spring * qa[:, 0] ** 2
        elif self.airframe_kind == "modal":
            u = u + 0.5 * np.einsum("ei,ij,ej->e", qa, self.airframe_stiffness, qa)
        gamma = q[:, self.gimbal_slice]
        u = u + 0.5 * self.gimbal_stiffness * np.sum(gamma * gamma, axis=1)
        qb = q[:, self.n_airframe + 2 :].reshape(q.shape[0], self.blade_count, self.dofs_per_blade)
        u = u + 0.5 * np.einsum("ekc,c->e", qb * qb, self.blade_spring)
        if self.inner_bearing is not None:
            station, kx, ky, kz = self.inner_bearing
            rel, disp = pose["relative"], pose["displacement"]
            point = station * self.span_dirs                                   # (N, 3)
            moved = self.rotation_center + disp + np.einsum("ekij,kj->eki", rel, point - self.rotation_center)
            gap = moved - point
            axial = np.einsum("eki,ki->ek", gap, self.span_dirs)
            lag = -np.einsum("eki,ki->ek", gap, self.lead_dirs)
            flap = -gap[..., 0]
            u = u + 0.5 * np.sum(kx * axial**2 + ky * lag**2 + kz * flap**2, axis=1)
        if not self.pitch_link_active:
            return u
        # pitch link: horn on the cuff/blade, swashplate end on the rotating, untilted swashplate
        horn = pose["blade_positions"] + np.einsum("ekij,kj->eki", pose["blade_rotations"], self.horn_points)
        axial = self.link.swashplate_axial_in(collective)
        swash_local = self.swash_lateral[None] + axial[:, None, None] * E_X
        swash = pose["hub_position"][:, None] + np.einsum("eij,ekj->eki", pose["swash"], swash_local)
        gap = horn - swash
        length = np.sqrt(np.sum(gap * gap, axis=-1))
        u = u + 0.5 * self.link.stiffness_lb_per_in * np.sum((length - self.link.length_in) ** 2, axis=1)
        return u

    # ----- residual -------------------------------------------------------------------------------
    def configuration_terms(self, q, t, collective):
        """dx/dq of every body (p_j, R_j) and the spring forces dU/dq, by complex steps: (B, n, ...)."""
        b, n = q.shape
        h = COMPLEX_STEP
        q_jac = (q[:, None, :] + 1j * h * np.eye(n)[None]).reshape(b * n, n)
        t_jac = np.repeat(t, n).astype(complex)
        thetas = np.repeat(collective, n)
        pose = self.poses(q_jac, t_jac)
        nb = pose["positions"].shape[1]
        p_j = (pose["positions"].imag / h).reshape(b, n, nb, 3)
        r_j = (pose["rotations"].imag / h).reshape(b, n, nb, 3, 3)
        springs = (self.potential_energy(q_jac, pose, thetas).imag / h).reshape(b, n)
        return dict(p_j=p_j, r_j=r_j, springs=springs)

    def mass_matrix(self, config):
        """d r / d q'' (B, n, n): exact, from the body Jacobians."""
        p_j, r_j = config["p_j"], config["r_j"]
        m, s, jj = self.body_mass, self.body_first, self.body_second
        rj_s = np.einsum("bjkxy,ky->bjkx", r_j, s)
        mass = (np.einsum("bjkx,bikx,k->bji", p_j, p_j, m) + np.einsum("bjkx,bikx->bji", p_j, rj_s)
                + np.einsum("bjkx,bikx->bji", rj_s, p_j)
                + np.einsum("bjkxy,bikxz,kyz->bji", r_j, r_j, jj))
        na = self.n_airframe
        if self.airframe_kind == "modal":
            mass[:, :na, :na] += self.airframe_mass
        return mass

    def residual(self, q, v, a, t, controls: Controls, collective=None, with_loads=False, config=None):
        """r(q, v, a, t) for a batch of states (B, n); collective (B,) overrides controls.collective_rad.

        config: configuration_terms of the same q (any leading size that broadcasts), to
        reuse when only rates or accelerations change. Returns r (B, n) and, with
        with_loads, a dict with the rotor thrust (lb, along -X of the shaft), the shaft
        torque (in-lb, aerodynamic moment about the shaft in the direction of rotation)
        and the section forces.
        """
        q = np.atleast_2d(q)
        v = np.atleast_2d(v)
        a = np.atleast_2d(a)
        b, n = q.shape
        t = np.broadcast_to(np.asarray(t, float), (b,))
        theta = np.full(b, controls.collective_rad) if collective is None else np.broadcast_to(collective, (b,))
        if config is None:
            config = self.configuration_terms(q, t, theta)
        p_j = np.broadcast_to(config["p_j"], (b,) + config["p_j"].shape[1:])
        r_j = np.broadcast_to(config["r_j"], (b,) + config["r_j"].shape[1:])
        h = COMPLEX_STEP
        dt2 = SECOND_DERIVATIVE_STEP_S
        q_vel = q + 1j * h * v
        qs = np.concatenate([q_vel, q_vel + dt2 * v, q_vel - dt2 * v])
        ts = np.concatenate([t + 1j * h, t + dt2 + 1j * h, t - dt2 + 1j * h])
        pose = self.poses(qs, ts)
        pos, rot = pose["positions"], pose["rotations"]
        nb = pos.shape[1]
        i_v, i_p, i_m = slice(0, b), slice(b, 2 * b), slice(2 * b, 3 * b)
        p_dd = (pos[i_p].imag - pos[i_m].imag) / (2.0 * h * dt2) + np.einsum("bjkx,bj->bkx", p_j, a)
        r_dd = (rot[i_p].imag - rot[i_m].imag) / (2.0 * h * dt2) + np.einsum("bjkxy,bj->bkxy", r_j, a)
        m, s, jj = self.body_mass, self.body_first, self.body_second
        rdd_s = np.einsum("bkxy,ky->bkx", r_dd, s)
        rj_s = np.einsum("bjkxy,ky->bjkx", r_j, s)
        rdd_j = np.einsum("bkxy,kyz->bkxz", r_dd, jj)
        inertia = (np.einsum("bjkx,bkx,k->bj", p_j, p_dd, m) + np.einsum("bjkx,bkx->bj", p_j, rdd_s)
                   + np.einsum("bjkx,bkx->bj", rj_s, p_dd) + np.einsum("bjkxy,bkxy->bj", r_j, rdd_j))
        r = inertia + config["springs"]
        # viscous: pylon damper, airframe modal damping, rotor structural damping (rotating frame)
        na = self.n_airframe
        if self.airframe_kind == "rigid_pylon":
            r[:, 0] += self.pylon_damper * v[:, 0]
        elif self.airframe_kind == "modal":
            r[:, :na] += v[:, :na] @ self.airframe_damping.T + a[:, :na] @ self.airframe_mass.T
        if self.rotor_damping is not None:
            r[:, na:] += self._rotor_damping_forces(q[:, na:], v[:, na:], t)
        loads = None
        if controls.aero or with_loads:
            forces, loads = self._aero(pose, i_v, controls)
            if controls.aero:
                blade_bodies = slice(nb - self.blade_count, nb)
                f_sum = forces.sum(axis=2)                                        # (B, N, 3)
                f_mom = np.einsum("bkpx,kpy->bkxy", forces, self.panel_points)    # sum F P^T
                q_aero = (np.einsum("bjkx,bkx->bj", p_j[:, :, blade_bodies], f_sum)
                          + np.einsum("bjkxy,bkxy->bj", r_j[:, :, blade_bodies], f_mom))
                r = r - q_aero
        if with_loads:
            return r, loads
        return r

    def _rotor_damping_forces(self, qr, vr, t):
        """T C_r (T^T q' + T'^T q) with T the rotation of the gimbal coordinates into hub axes."""
        psi = self.rotation * self.omega_rad_per_s * t
        c, s_ = np.cos(psi), np.sin(psi)
        g, gd = qr[:, :2], vr[:, :2]
        # gimbal in hub axes: g_h = P^T g, P = [[c, -s], [s, c]]; rate of g_h = P^T g' + (dP^T/dt) g
        w = self.rotation * self.omega_rad_per_s
        gh_rate = np.stack([c * gd[:, 0] + s_ * gd[:, 1] + w * (-s_ * g[:, 0] + c * g[:, 1]),
                            -s_ * gd[:, 0] + c * gd[:, 1] + w * (-c * g[:, 0] - s_ * g[:, 1])], axis=1)
        rates = np.concatenate([gh_rate, vr[:, 2:]], axis=1)
        force = rates @ self.rotor_damping.T
        fg = force[:, :2]
        back = np.stack([c * fg[:, 0] - s_ * fg[:, 1], s_ * fg[:, 0] + c * fg[:, 1]], axis=1)
        return np.concatenate([back, force[:, 2:]], axis=1)

    def _aero(self, pose, i_v, controls: Controls):
        """Section forces (B, N, P, 3) at the panel centers and rotor thrust/torque."""
        h = COMPLEX_STEP
        rot = pose["blade_rotations"][i_v]
        pos = pose["blade_positions"][i_v]
        points = pos.real[:, :, None] + np.einsum("bkij,kpj->bkpi", rot.real, self.panel_points)
        velocity = (pos.imag[:, :, None] + np.einsum("bkij,kpj->bkpi", rot.imag, self.panel_points)) / h
        chord = np.einsum("bkij,kpj->bkpi", rot.real, self.panel_chords)
        normal = np.einsum("bkij,kpj->bkpi", rot.real, self.panel_normals)
        span = np.einsum("bkij,kj->bki", rot.real, self.span_dirs)[:, :, None]
        air = (controls.airspeed_in_per_s + controls.inflow_in_per_s) * E_X - velocity
        per_length = self.lifting_line.section_forces(air, chord, normal, span, controls.density_lb_s2_per_in4)
        forces = per_length * self.lifting_line.widths_in[None, None, :, None]
        shaft = pose["shaft"][i_v].real
        axis = shaft[:, :, 0]                                                    # shaft +X in inertial axes
        hub = pose["hub_position"][i_v].real
        moment = np.cross(points - hub[:, None, None], forces)
        torque = self.rotation * np.einsum("bkpi,bi->b", moment, axis)
        thrust = -np.einsum("bkpi,bi->b", forces, axis)
        return forces, dict(thrust_lb=thrust, torque_in_lb=torque, forces=forces)

    # ----- named measures -------------------------------------------------------------------------
    def blade_measures(self, qb):
        """Tip flap (in, upstream), tip lag (in, opposite to rotation) and pitch (rad, nose up) of blade 0
        relative to the hub, for blade DOFs qb (E, nb), complex-analytic."""
        e = qb.shape[0]
        rho = qb @ self.rotation_axes[0]
        disp = qb @ self.translation_axes[0]
        rel = exp_map(rho)
        center = self.rotation_center[0]
        tip = self.radius_in * self.span_dirs[0]
        moved = center + disp + np.einsum("eij,j->ei", rel, tip - center)
        gap = moved - tip
        flap = -gap[:, 0]
        lag = -gap @ self.lead_dirs[0]
        # nose-up pitch: rotation vector component along the nose-up axis, from the axial
        # part of the relative rotation (exact for a pure pitch rotation)
        pitch_axis = -self.rotation * self.span_dirs[0]
        skew_part = 0.5 * (rel - np.swapaxes(rel, -1, -2))
        axial = np.stack([skew_part[:, 2, 1], skew_part[:, 0, 2], skew_part[:, 1, 0]], axis=1)
        pitch = np.arcsin(axial @ pitch_axis) if e else np.zeros(0)
        return np.stack([flap, lag, pitch], axis=1)


def _blade_axes(rotation, blade_count):
    """Span and lead directions of every blade at zero azimuth offset, hub axes: (N, 3) each."""
    psi = 2.0 * np.pi * np.arange(blade_count) / blade_count
    spans = np.stack([np.zeros_like(psi), -rotation * np.sin(psi), np.cos(psi)], axis=1)
    leads = rotation * np.cross(E_X, spans)
    return spans, leads


def build_model(subcase: SubCase, *, airframe: str = "case", lock_feathering: bool = False,
                section_inertia: bool = True) -> RotorModel:
    """Assemble the model of a sub-case.

    airframe="fixed" puts the shaft on a rigid support (verification set-ups);
    lock_feathering removes the pitch DOF of the single load path and with it the
    pitch link (a locked blade pitch leaves nothing for the link to act on: kept,
    it would be a gimbal spring; ladder level 2);
    section_inertia=False drops the Table 4 section inertias (ladder level 2).
    """
    check_supported(subcase)
    m = subcase.model
    if m.rotor.blade_model != "rigid" or m.aero.loads != "lifting_line":
        raise UnsupportedFeature("minimal-coordinate oracle", subcase.id, "elastic blades or vacuum (rigid rotor only)")
    rotor, op = m.rotor, m.operating
    s = rotor.rotation
    n_blades = rotor.blade_count
    spans, leads = _blade_axes(s, n_blades)
    pitch_axes = -s * spans
    flap_axes = s * leads
    lag_axes = np.broadcast_to(-s * E_X, spans.shape)
    mass_per_in = rotor.weight_per_length_lb_per_in / GRAVITY_IN_PER_S2
    i_flap = rotor.section_flap_inertia_lb_s2 if section_inertia else 0.0
    i_chord = rotor.section_chord_inertia_lb_s2 if section_inertia else 0.0
    twist75 = math.radians(rotor.twist_at_75_percent_deg)
    rate = math.radians(rotor.twist_rate_deg_per_radius)

    def twist(r):
        return twist75 + rate * (r / rotor.radius_in - 0.75)

    if rotor.load_path == "single":
        station = rotor.single_load_path.pitch_bearing_station_in
        names = [] if lock_feathering else ["pitch"]
        rot_axes = np.zeros((n_blades, len(names), 3))
        if names:
            rot_axes[:, 0] = pitch_axes
        trans_axes = np.zeros_like(rot_axes)
        springs = np.array([rotor.single_load_path.feathering_stiffness_in_lb_per_rad] * len(names))
        center = station * spans
        hub_segments = [(0.0, station, 1.0, None)]
        blade_segments = [(station, rotor.radius_in, 1.0, twist)]
        inner = None
    else:
        if lock_feathering:
            raise ValueError("lock_feathering is a single-load-path verification option")
        inner_b, outer_b = rotor.dual_load_path.inner_bearing, rotor.dual_load_path.outer_bearing
        names = ["pitch", "flap_rotation", "lag_rotation", "flap_translation", "lag_translation"]
        rot_axes = np.zeros((n_blades, 5, 3))
        rot_axes[:, 0], rot_axes[:, 1], rot_axes[:, 2] = pitch_axes, flap_axes, lag_axes
        trans_axes = np.zeros((n_blades, 5, 3))
        trans_axes[:, 3] = -E_X
        trans_axes[:, 4] = -leads
        springs = np.array([inner_b.ktheta_x_in_lb_per_rad + outer_b.ktheta_x_in_lb_per_rad,
                            inner_b.ktheta_y_in_lb_per_rad + outer_b.ktheta_y_in_lb_per_rad,
                            inner_b.ktheta_z_in_lb_per_rad + outer_b.ktheta_z_in_lb_per_rad,
                            outer_b.kz_lb_per_in, outer_b.ky_lb_per_in])
        center = outer_b.station_in * spans
        inner = (inner_b.station_in, inner_b.kx_lb_per_in, inner_b.ky_lb_per_in, inner_b.kz_lb_per_in)
        r_in, r_out = inner_b.station_in, outer_b.station_in
        hub_segments = [(0.0, r_in, 1.0, None), (r_in, r_out, 0.5, None)]
        blade_segments = [(r_in, r_out, 0.5, None), (r_out, rotor.radius_in, 1.0, twist)]

    def body(segments, k):
        total_m, total_s, total_j = 0.0, np.zeros(3), np.zeros((3, 3))
        for start, end, share, tw in segments:
            mm, ss, jj = _segment_inertia(spans[k], leads[k], start, end, share * mass_per_in, share * i_flap,
                                          share * i_chord, tw)
            total_m, total_s, total_j = total_m + mm, total_s + ss, total_j + jj
        return total_m, total_s, total_j

    hub_parts = [body(hub_segments, k) for k in range(n_blades)]
    bodies = [(sum(p[0] for p in hub_parts), sum(p[1] for p in hub_parts), sum(p[2] for p in hub_parts))]
    bodies += [body(blade_segments, k) for k in range(n_blades)]

    af = m.airframe
    kind = "fixed" if airframe == "fixed" else af.model
    model = RotorModel(subcase_id=subcase.id, blade_count=n_blades, rotation=s,
                       omega_rad_per_s=op.rotor_speed_rpm * 2.0 * math.pi / 60.0, radius_in=rotor.radius_in,
                       airframe_kind=kind, airframe_names=[], blade_dof_names=names,
                       gimbal_stiffness=rotor.gimbal_spring_in_lb_per_rad)
    if kind == "rigid_pylon":
        pylon = af.rigid_pylon
        model.airframe_names = ["pylon_pitch"]
        model.mast_length_in = pylon.mast_length_in
        model.pylon_spring = pylon.pitch_spring_in_lb_per_rad
        model.pylon_damper = pylon.pitch_damper_in_lb_s_per_rad
        mast_mass_per_in = pylon.mast_weight_per_length_lb_per_in / GRAVITY_IN_PER_S2
        mm, ss, jj = _segment_inertia(E_X, E_Y, 0.0, pylon.mast_length_in, mast_mass_per_in, 0.0, 0.0)
        bodies.insert(0, (mm, ss, jj))
    elif kind == "modal":
        modal = af.modal
        modes = modal.modes
        model.airframe_names = [mode.name for mode in modes]
        phi_t = np.array([[mode.x_in, mode.y_in, mode.z_in] for mode in modes])
        phi_r = np.array([[mode.theta_x_rad, mode.theta_y_rad, mode.theta_z_rad] for mode in modes])
        omega = 2.0 * np.pi * np.array([mode.frequency_hz for mode in modes])
        mass = np.eye(len(modes))
        if modal.rotor_mass_accounting == "remove_lumped_mass":
            mass = mass - (modal.lumped_rotor_weight_lb / GRAVITY_IN_PER_S2) * phi_t @ phi_t.T
        model.modal_translation, model.modal_rotation = phi_t, phi_r
        model.airframe_mass = mass
        model.airframe_stiffness = np.diag(omega**2)
        model.airframe_damping = np.diag(2.0 * modal.structural_damping_ratio * omega)
    model.span_dirs, model.lead_dirs = spans, leads
    model.rotation_axes, model.translation_axes = rot_axes, trans_axes
    model.rotation_center = center
    model.blade_spring = springs
    model.inner_bearing = inner
    model.body_mass = np.array([b_[0] for b_ in bodies])
    model.body_first = np.stack([b_[1] for b_ in bodies])
    model.body_second = np.stack([b_[2] for b_ in bodies])
    link = PitchLinkGeometry.from_case(rotor.pitch_link)
    model.link = link
    model.pitch_link_active = not lock_feathering
    model.horn_points = link.spanwise_in * spans - link.chordwise_in * leads
    model.swash_lateral = model.horn_points.copy()
    line = LiftingLine.from_case(rotor, m.aero)
    model.lifting_line = line
    r = line.centers_in
    tw = twist(r)
    model.panel_points = r[None, :, None] * spans[:, None, :]
    model.panel_chords = np.cos(tw)[None, :, None] * leads[:, None, :] - np.sin(tw)[None, :, None] * E_X
    model.panel_normals = -np.sin(tw)[None, :, None] * leads[:, None, :] - np.cos(tw)[None, :, None] * E_X
    return model


def flight_controls(subcase: SubCase, speed_kt: float, collective_rad: float, inflow_in_per_s: float = 0.0,
                    aero: bool = True) -> Controls:
    return Controls(collective_rad=collective_rad, airspeed_in_per_s=airspeed_in_per_s(speed_kt),
                    inflow_in_per_s=inflow_in_per_s,
                    density_lb_s2_per_in4=density_lb_s2_per_in4(subcase.model.operating),
                    aero=aero)


# ====================================================================================================
# perturbation: Numerical linearization of the full nonlinear residual: K, C, M by central differences, with a
# step-size check.
# ====================================================================================================

@dataclass(frozen=True)
class Linearized:
    """M x'' + C x' + K x = f over the DOFs `dofs` (indices into the model's q)."""

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    dofs: np.ndarray
    step_check: float = float("nan")


def _central(model, q, v, a, t, controls, dofs, step):
    """K and C by central differences (C reusing the configuration terms), M exact."""
    n = q.size
    k = dofs.size
    omega = model.omega_rad_per_s
    scale_q = step * np.maximum(1.0, np.abs(q[dofs]))
    scale_v = step * omega * np.maximum(1.0, np.abs(v[dofs]) / omega)
    delta = np.zeros((2 * k, n))
    delta[np.arange(k), dofs] = 1.0
    delta[k + np.arange(k), dofs] = -1.0
    tt = np.full(2 * k, t)
    dq = delta * np.concatenate([scale_q, scale_q])[:, None]
    r_q = model.residual(q + dq, np.tile(v, (2 * k, 1)), np.tile(a, (2 * k, 1)), tt, controls)[:, dofs]
    config = model.configuration_terms(q[None], np.array([t]), np.array([controls.collective_rad]))
    dv = delta * np.concatenate([scale_v, scale_v])[:, None]
    r_v = model.residual(np.tile(q, (2 * k, 1)), v + dv, np.tile(a, (2 * k, 1)), tt, controls,
                         config=config)[:, dofs]
    stiffness = ((r_q[:k] - r_q[k:]) / (2.0 * scale_q[:, None])).T
    damping = ((r_v[:k] - r_v[k:]) / (2.0 * scale_v[:, None])).T
    mass = model.mass_matrix(config)[0][np.ix_(dofs, dofs)]
    return stiffness, damping, mass


def linearize(model: RotorModel, q, v, a, t, controls: Controls, dofs=None, step: float = 1e-6,
              check: bool = False) -> Linearized:
    """Jacobians of the residual at one state (M exact from the body Jacobians, K and C by central
    differences); with check, repeat K and C at 10x the step and report the largest relative difference
    (normalized by each matrix's largest entry)."""
    dofs = np.arange(model.n_dofs) if dofs is None else np.asarray(dofs)
    k, c, m = _central(model, q, v, a, t, controls, dofs, step)
    diff = float("nan")
    if check:
        k2, c2, _ = _central(model, q, v, a, t, controls, dofs, 10.0 * step)
        diff = max(np.abs(x - y).max() / max(np.abs(x).max(), 1e-300) for x, y in ((k, k2), (c, c2)))
    return Linearized(mass=m, damping=c, stiffness=k, dofs=dofs, step_check=diff)


# ====================================================================================================
# damping: Rotor structural damping: zeta on each in-vacuo rotating rotor mode, as a damping matrix in the
# rotating frame.
# ====================================================================================================

def rotating_rotor_matrices(model: RotorModel, q, collective_rad: float, step: float = 1e-6):
    """(M_r, C_r, K_r) of the rotor DOFs in hub axes, in vacuum, shaft fixed, at configuration q, psi = 0."""
    saved = model.rotor_damping
    model.rotor_damping = None
    try:
        vacuum = Controls(collective_rad=collective_rad, airspeed_in_per_s=0.0, aero=False)
        dofs = model.rotor_dofs
        zero = np.zeros(model.n_dofs)
        lin = linearize(model, q, zero, zero, 0.0, vacuum, dofs=dofs, step=step)
    finally:
        model.rotor_damping = saved
    n = dofs.size
    w = model.rotation * model.omega_rad_per_s
    p1 = np.zeros((n, n))
    p1[:2, :2] = w * np.array([[0.0, -1.0], [1.0, 0.0]])
    p2 = np.zeros((n, n))
    p2[:2, :2] = -w * w * np.eye(2)
    m, c, k = lin.mass, lin.damping, lin.stiffness
    return m, c + 2.0 * m @ p1, k + c @ p1 + m @ p2


def rotor_damping_matrix(model: RotorModel, q, collective_rad: float, zeta: float):
    """The rotating-frame damping matrix over the rotor DOFs and the in-vacuo rotating frequencies (rad/s).

    The last result is kept on the model and reused for the same configuration, collective and zeta
    (the trim march and the stability analysis ask for it at the same converged state)."""
    key = (np.asarray(q, float).tobytes(), float(collective_rad), float(zeta))
    cached = getattr(model, "_damping_cache", None)
    if cached is not None and cached[0] == key:
        return cached[1]
    m, _, k = rotating_rotor_matrices(model, q, collective_rad)
    result = modal_damping(m, k, zeta)            # the damping's definition, imported (its matrices are ours)
    model._damping_cache = (key, result)
    return result


# ====================================================================================================
# trim: Zero-torque trim by direct time integration: quasi-static predictor, generalized-alpha march, collective
# controller.
# ====================================================================================================

INFLOW_TOLERANCE_IN_PER_S = 1e-6
"""Change of the momentum inflow over a revolution that counts as settled: dQ/dv ~ (dQ/dtheta)/(Omega r)
~ 4 in-lb per in/s, so 1e-6 in/s moves the torque by ~4e-6 in-lb, far inside the torque tolerance."""

NEWTON_TOLERANCE = 1e-10
"""Largest correction of a configuration DOF (rad or in) that ends a step's Newton iteration: 1e-10 is
four orders below the periodicity tolerance and above the rounding floor of the residual (~1e-12)."""


def _gimbal_rotation(model, t):
    """T over the rotor DOFs: gimbal tilt from hub axes to shaft axes at time t, identity on blade DOFs."""
    n = model.rotor_dofs.size
    psi = model.rotation * model.omega_rad_per_s * t
    c, s_ = math.cos(psi), math.sin(psi)
    rot = np.eye(n)
    rot[:2, :2] = [[c, -s_], [s_, c]]
    return rot


def _to_hub_axes(model, matrix, t):
    rot = _gimbal_rotation(model, t)
    return rot.T @ matrix @ rot


def _from_hub_axes(model, matrix, t):
    """Modified Newton's iteration matrix at time t from one in hub axes: exact for the mass part; the
    rotating-frame velocity terms it misses are O(Omega h) of the matrix, which Newton tolerates."""
    rot = _gimbal_rotation(model, t)
    return rot @ matrix @ rot.T


@dataclass
class TrimResult(ProductionTrimResult):
    """Production's trim record (the same columns), with this model's last revolution in minimal coordinates
    in place of fe states (`states` stays empty)."""

    newton_iterations: int = 0
    times: np.ndarray = field(default_factory=lambda: np.zeros(0))
    q: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    v: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    acc: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))


def _full(model: RotorModel, rotor_values, rows=None):
    rows = np.atleast_2d(rotor_values)
    out = np.zeros((rows.shape[0], model.n_dofs))
    out[:, model.rotor_dofs] = rows
    return out


def quasi_static_predictor(model: RotorModel, controls: Controls, max_iterations: int = 40,
                           solve_collective: bool = True, start=None):
    """Steady rotating-frame equilibrium with zero torque: (q_rotor, collective, dQ/dtheta, iterations).

    With solve_collective=False the collective stays at controls.collective_rad (vacuum checks);
    start (q_rotor) warm-starts Newton (default: blades at the commanded pitch, everything else zero).
    """
    dofs = model.rotor_dofs
    n = dofs.size
    theta = controls.collective_rad
    x = np.zeros(n)
    pitch = model.blade_dof_names.index("pitch") if "pitch" in model.blade_dof_names else None
    if start is not None:
        x = np.array(start, float)
    elif pitch is not None:
        x[2 + pitch :: model.dofs_per_blade] = theta
    scale = np.concatenate([np.full(n, 1e-7), [1e-7]])
    sensitivity = float("nan")
    for iteration in range(max_iterations):
        states = np.tile(np.concatenate([x, [theta]]), (n + 2, 1))
        states[1 + np.arange(n + 1), np.arange(n + 1)] += scale
        q = _full(model, states[:, :n])
        r, loads = model.residual(q, np.zeros_like(q), np.zeros_like(q), 0.0, controls,
                                  collective=states[:, n], with_loads=True)
        f = np.concatenate([r[:, dofs], loads["torque_in_lb"][:, None]], axis=1)
        jac = ((f[1:] - f[0]) / scale[:, None]).T
        if solve_collective:
            delta = np.linalg.solve(jac, -f[0])
        else:
            delta = np.concatenate([np.linalg.solve(jac[:n, :n], -f[0, :n]), [0.0]])
        x = x + delta[:n]
        theta = theta + delta[n]
        # dQ/dtheta with the blade response: Q_theta - Q_q K^-1 r_theta
        k_qq, r_t, q_q, q_t = jac[:n, :n], jac[:n, n], jac[n, :n], jac[n, n]
        sensitivity = q_t - q_q @ np.linalg.solve(k_qq, r_t) if solve_collective else float("nan")
        if np.max(np.abs(delta[:n])) < 1e-12 and abs(delta[n]) < 1e-12:
            return x, theta, sensitivity, iteration + 1
    raise RuntimeError("quasi-static predictor did not converge")


def _pitch_075(model: RotorModel, q_rotor, twist_075_rad):
    qb = q_rotor[2 : 2 + model.dofs_per_blade][None]
    return float(model.blade_measures(qb)[0, 2]) + twist_075_rad


def zero_torque_trim(model: RotorModel, subcase: SubCase, speed_kt: float, start=None) -> TrimResult:
    """Trim one airspeed; start=(q_rotor, collective) overrides the quasi-static predictor (for checks)."""
    rotor = subcase.model.rotor
    omega = model.omega_rad_per_s
    twist_075 = math.radians(rotor.twist_at_75_percent_deg)
    v_air = flight_controls(subcase, speed_kt, 0.0).airspeed_in_per_s
    guess = math.atan2(v_air, omega * 0.75 * rotor.radius_in) - twist_075
    controls = flight_controls(subcase, speed_kt, guess)
    uniform = subcase.model.aero.inflow == "uniform"
    density = controls.density_lb_s2_per_in4
    inflow = 0.0
    x = None
    try:
        for _ in range(30):
            x, theta, sensitivity, newton_iterations = quasi_static_predictor(model, controls, start=x)
            if not uniform:
                break
            q = _full(model, x)
            _, loads = model.residual(q, 0 * q, 0 * q, 0.0, controls, with_loads=True)
            new_inflow = momentum_inflow_in_per_s(float(loads["thrust_lb"][0]), v_air, density, rotor.radius_in)
            done = abs(new_inflow - inflow) < INFLOW_TOLERANCE_IN_PER_S
            inflow = new_inflow
            controls = dataclasses.replace(controls, collective_rad=theta, inflow_in_per_s=inflow)
            if done:
                break
    except (RuntimeError, np.linalg.LinAlgError, ValueError) as exc:
        return TrimResult(status=f"failed: predictor ({exc})", speed_kt=speed_kt, collective_rad=float("nan"),
                          inflow_in_per_s=inflow, revolutions=0, periodicity_residual=float("nan"),
                          torque_residual_in_lb=float("nan"), thrust_lb=float("nan"), pitch_075_rad=float("nan"),
                          predictor_collective_rad=float("nan"))
    predictor_theta = theta
    if start is not None:
        x, theta = np.asarray(start[0], float), float(start[1])
    controls = dataclasses.replace(controls, collective_rad=theta, inflow_in_per_s=inflow)
    model.rotor_damping, _ = rotor_damping_matrix(model, _full(model, x)[0], theta, rotor.structural_damping_ratio)
    return _march(model, subcase, speed_kt, controls, x, sensitivity, predictor_theta, newton_iterations,
                  uniform, v_air, twist_075)


def _march(model, subcase, speed_kt, controls, x0, sensitivity, predictor_theta, newton_iterations, uniform,
           v_air, twist_075):
    numerics = subcase.numerics.fem
    rotor = subcase.model.rotor
    steps = numerics.trim_steps_per_rev
    period = 2.0 * math.pi / model.omega_rad_per_s
    stepper = Stepper(GeneralizedAlpha(numerics.rho_infinity), period / steps)
    dofs = model.rotor_dofs
    n = dofs.size
    density = controls.density_lb_s2_per_in4
    theta_old = theta_new = controls.collective_rad
    inflow_old = inflow_new = controls.inflow_in_per_s
    ramping = False

    def residual_at(theta, inflow):
        ctrl = dataclasses.replace(controls, collective_rad=theta, inflow_in_per_s=inflow)

        def f(q, v, acc, t):
            full = [_full(model, y) for y in (q, v, acc)]
            r, loads = model.residual(full[0], full[1], full[2], t, ctrl, with_loads=True)
            return r[0, dofs], (float(loads["torque_in_lb"][0]), float(loads["thrust_lb"][0]))
        return f

    state = StepState(x0.copy(), np.zeros(n), np.zeros(n), np.zeros(n), 0.0)
    base_matrix = None
    failed = None
    periodicity = torque = thrust = float("nan")
    record = None
    for revolution in range(1, numerics.max_trim_revolutions + 1):
        start = state
        torques, thrusts, applied = [], [], []
        record = ([state.t], [state.q], [state.v], [state.acc])
        try:
            for i in range(steps):
                if ramping:
                    blend = 0.5 * (1.0 - math.cos(math.pi * (i + 1) / steps))
                    theta = theta_old + blend * (theta_new - theta_old)
                    inflow = inflow_old + blend * (inflow_new - inflow_old)
                else:
                    theta, inflow = theta_new, inflow_new
                if base_matrix is None:
                    ctrl = dataclasses.replace(controls, collective_rad=theta, inflow_in_per_s=inflow)
                    lin = linearize(model, _full(model, state.q)[0], _full(model, state.v)[0],
                                    _full(model, state.acc)[0], state.t, ctrl, dofs=dofs)
                    base_matrix = _to_hub_axes(model, stepper.iteration_matrix(lin.mass, lin.damping, lin.stiffness),
                                               state.t)
                lu = la.lu_factor(_from_hub_axes(model, base_matrix, state.t + stepper.h))
                try:
                    state, _, (tq, tt) = stepper.step(residual_at(theta, inflow), state, lu, NEWTON_TOLERANCE)
                except StepFailure:
                    ctrl = dataclasses.replace(controls, collective_rad=theta, inflow_in_per_s=inflow)
                    lin = linearize(model, _full(model, state.q)[0], _full(model, state.v)[0],
                                    _full(model, state.acc)[0], state.t, ctrl, dofs=dofs)
                    matrix = stepper.iteration_matrix(lin.mass, lin.damping, lin.stiffness)
                    base_matrix = _to_hub_axes(model, matrix, state.t)
                    state, _, (tq, tt) = stepper.step(residual_at(theta, inflow), state, la.lu_factor(matrix),
                                                      NEWTON_TOLERANCE, max_iterations=30)
                torques.append(tq)
                applied.append(theta)
                thrusts.append(tt)
                if i < steps - 1:
                    for lst, val in zip(record, (state.t, state.q, state.v, state.acc)):
                        lst.append(val)
        except (StepFailure, np.linalg.LinAlgError, ValueError) as exc:
            failed = f"failed: march ({exc})"
            break
        if not np.all(np.isfinite(state.q)):
            failed = "failed: march diverged"
            break
        torque = float(np.mean(torques))
        thrust = float(np.mean(thrusts))
        scale = np.concatenate([start.q, start.v / model.omega_rad_per_s])
        change = np.concatenate([state.q - start.q, (state.v - start.v) / model.omega_rad_per_s])
        periodicity = float(np.linalg.norm(change) / max(np.linalg.norm(scale), 1e-3))
        was_ramping = ramping
        ramping = False
        theta_old, inflow_old = theta_new, inflow_new
        new_inflow = inflow_new
        if uniform:
            new_inflow = momentum_inflow_in_per_s(thrust, v_air, density, rotor.radius_in)
        settled = abs(new_inflow - inflow_new) < INFLOW_TOLERANCE_IN_PER_S
        if (not was_ramping and periodicity < numerics.periodicity_tolerance
                and abs(torque) < numerics.torque_tolerance_in_lb and settled):
            times = np.array(record[0])
            return TrimResult(status="converged", speed_kt=speed_kt, collective_rad=theta_new,
                              inflow_in_per_s=inflow_new, revolutions=revolution, periodicity_residual=periodicity,
                              torque_residual_in_lb=torque, thrust_lb=thrust,
                              pitch_075_rad=_pitch_075(model, start.q, twist_075),
                              predictor_collective_rad=predictor_theta, newton_iterations=newton_iterations,
                              times=times, q=_full(model, np.array(record[1])),
                              v=_full(model, np.array(record[2])), acc=_full(model, np.array(record[3])))
        if abs(torque) >= numerics.torque_tolerance_in_lb or not settled:
            # the revolution's mean torque belongs to its mean collective, not to the collective it
            # ended at: refer it to the end value with the quasi-static sensitivity (no lag in the loop)
            torque_at_end = torque + sensitivity * (theta_old - float(np.mean(applied)))
            theta_new = theta_old - torque_at_end / sensitivity
            inflow_new = new_inflow
            ramping = True
    status = failed or f"failed: not periodic after {numerics.max_trim_revolutions} revolutions"
    return TrimResult(status=status, speed_kt=speed_kt, collective_rad=theta_new, inflow_in_per_s=inflow_new,
                      revolutions=revolution, periodicity_residual=periodicity, torque_residual_in_lb=torque,
                      thrust_lb=thrust, pitch_075_rad=float("nan"), predictor_collective_rad=predictor_theta,
                      newton_iterations=newton_iterations)


# ====================================================================================================
# stability: linearization at azimuth stations, MBC, averaging, eigen-analysis.
# ====================================================================================================

STEP_CHECK_LIMIT = 1e-4
"""Largest relative change of the linearized matrices between the step and 10x the step that is accepted:
the truncation error of a central difference grows 100x with 10x the step, so agreement to 1e-4 means the
chosen step is inside the region where neither truncation nor rounding matters at plotting accuracy."""


@dataclass
class Stability:
    eigenvalues: np.ndarray
    shapes: np.ndarray                 # named coordinates x roots
    mass: np.ndarray                   # averaged fixed-frame matrices
    damping: np.ndarray
    stiffness: np.ndarray
    station_matrices: list             # (M, C, K) per station, fixed frame
    step_check: float


def _controls(subcase_controls: Controls, trim: TrimResult) -> Controls:
    return dataclasses.replace(subcase_controls, collective_rad=trim.collective_rad,
                               inflow_in_per_s=trim.inflow_in_per_s, aero=subcase_controls.aero)


def named_projection(model: RotorModel, trim_q_rotor_blade, coordinate_names):
    """Matrix from fixed-frame (MBC) displacement DOFs to the named coordinates of cases.results."""
    n = model.n_dofs
    na, nb, nblades = model.n_airframe, model.dofs_per_blade, model.blade_count
    labels = multiblade_parts(nblades)
    h = 1e-30
    base = np.asarray(trim_q_rotor_blade, float)
    d = np.zeros((3, nb))
    if nb:
        probes = base[None] + 1j * h * np.eye(nb)
        d = (model.blade_measures(probes).imag / h).T                        # (3 measures, nb)
    rows = []
    for name in coordinate_names:
        row = np.zeros(n)
        coordinate = parse_coordinate(name)
        if coordinate.kind == "airframe":
            row[model.airframe_names.index(name)] = 1.0
        elif name == "gimbal_1c":
            row[na] = -1.0
        elif name == "gimbal_1s":
            row[na + 1] = -float(model.rotation)
        else:
            measure = ("flap", "lag", "pitch").index(coordinate.quantity)
            j = labels.index(coordinate.part)
            for dof in range(nb):
                row[na + 2 + dof * nblades + j] = d[measure, dof]
        rows.append(row)
    return np.array(rows)


def station_indices(steps_per_rev: int, stations: int) -> np.ndarray:
    if steps_per_rev % stations:
        raise ValueError(f"{stations} azimuth stations do not fall on the {steps_per_rev} trim steps")
    return np.arange(stations) * (steps_per_rev // stations)


def analyze_stability(model: RotorModel, subcase: SubCase, trim: TrimResult, controls: Controls,
                      coordinate_names) -> Stability:
    numerics = subcase.numerics.fem
    zeta = subcase.model.rotor.structural_damping_ratio
    ctrl = _controls(controls, trim)
    model.rotor_damping, _ = rotor_damping_matrix(model, trim.q[0], trim.collective_rad, zeta)
    n_fixed = model.n_airframe + 2
    omega = model.omega_rad_per_s
    stations = []
    worst = 0.0
    for j, index in enumerate(station_indices(numerics.trim_steps_per_rev, numerics.stability_azimuths)):
        t = trim.times[index]
        lin = linearize(model, trim.q[index], trim.v[index], trim.acc[index], t, ctrl,
                        step=numerics.linearization_step, check=j == 0)
        if j == 0:
            worst = lin.step_check
        psi = omega * t
        stations.append(mbc.transform_matrices(lin.mass, lin.damping, lin.stiffness, n_fixed, model.blade_count,
                                               model.dofs_per_blade, psi, omega))
    if worst > STEP_CHECK_LIMIT:
        raise ArithmeticError(f"linearization step-size check failed: matrices change by {worst:.2e} "
                              f"between steps {numerics.linearization_step:g} and 10x")
    m = np.mean([s[0] for s in stations], axis=0)
    c = np.mean([s[1] for s in stations], axis=0)
    k = np.mean([s[2] for s in stations], axis=0)
    values, vectors = np.linalg.eig(state_space(m, c, k))
    blade0 = trim.q[0, n_fixed : n_fixed + model.dofs_per_blade]
    projection = named_projection(model, blade0, coordinate_names)
    shapes = projection @ vectors[: m.shape[0]]
    return Stability(values, shapes, m, c, k, stations, worst)
