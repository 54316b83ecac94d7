"""Zero-torque trim by harmonic balance: Newton iteration on blade equilibrium, gimbal equilibrium,
rotor torque (collective) and uniform momentum inflow, with the airframe held at zero deflection.

Unknowns: the harmonics 0..H of the reference blade's degrees of freedom (every blade
has the same response shifted by 2 pi k / N), the fixed-frame gimbal tilt, the commanded
collective and the uniform induced velocity. The blade and gimbal equations are
evaluated at `trim_azimuths` stations and projected on the same harmonics.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import aero
from . import kinematics as kin
from .blade import split_points
from .geometry import SystemModel

CHORD_CONTRACTION = 5.0
"""A step with a reused Jacobian must shrink the residual this many times, or the Jacobian is refreshed:
Newton's own contraction near the solution is far larger, a stale Jacobian's much smaller."""
FD_STEP = 1e-6
"""Newton Jacobian step (rad, in; in/s for the inflow times 1e3): the residual is computed with
complex-step derivatives, so a central difference of it is accurate to ~1e-10 relative."""


@dataclass(frozen=True)
class Trim:
    status: str
    speed_in_per_s: float
    collective_rad: float          # commanded collective (rigid, unloaded link)
    harmonics: np.ndarray          # (2H+1, n_dof) reference blade: constant, cos 1, sin 1, ...
    gimbal: np.ndarray             # (2,) gimbal_1c, gimbal_1s
    inflow_in_per_s: float
    thrust_lb: float
    torque_in_lb: float
    pitch_075_rad: float
    iterations: int
    residual: float
    unknowns: np.ndarray | None = None
    jacobian: np.ndarray | None = None
    outputs: dict | None = None            # the blade's steady outputs (trim_outputs)

    @property
    def converged(self) -> bool:
        return self.status == "converged"

    @property
    def q_mean(self) -> np.ndarray:
        return self.harmonics[0]


def harmonic_basis(psi: np.ndarray, max_harmonic: int):
    """Basis (Na, 2H+1) and its first and second azimuth derivatives."""
    cols, d1, d2 = [np.ones_like(psi)], [np.zeros_like(psi)], [np.zeros_like(psi)]
    for n in range(1, max_harmonic + 1):
        c, s = np.cos(n * psi), np.sin(n * psi)
        cols += [c, s]
        d1 += [-n * s, n * c]
        d2 += [-n * n * c, -n * n * s]
    return np.stack(cols, 1), np.stack(d1, 1), np.stack(d2, 1)


class TrimProblem:
    """The harmonic-balance residual of one operating point, vectorized over a batch of unknown vectors."""

    def __init__(self, model: SystemModel, speed_in_per_s: float, max_harmonic: int, azimuths: int,
                 fixed_collective: float | None = None):
        self.model = model
        r = model.rotor
        self.blade = r.blade
        self.V = speed_in_per_s
        self.H = max_harmonic
        if azimuths < 2 * max_harmonic + 1:
            raise ValueError(f"trim_azimuths = {azimuths} cannot resolve {max_harmonic} harmonics")
        self.psi = 2 * math.pi * np.arange(azimuths) / azimuths
        self.basis, self.basis_d1, self.basis_d2 = harmonic_basis(self.psi, max_harmonic)
        weights = np.where(np.arange(2 * max_harmonic + 1) == 0, 1.0, 2.0) / azimuths
        self.projector = self.basis.T * weights[:, None]            # (2H+1, Na)
        self.n = self.blade.n_dof
        self.nh = 2 * max_harmonic + 1
        self.aero_on = r.density > 0.0
        self.fixed_collective = fixed_collective if fixed_collective is not None \
            else (None if self.aero_on else r.collective_in_vacuum_rad)
        self.solve_inflow = self.aero_on and r.inflow == "uniform"
        m_line = float(np.sum(self.blade.mass)) / r.radius_in
        self.force_ref = m_line * r.omega**2 * r.radius_in**2
        self.moment_ref = self.force_ref * r.radius_in
        self.blade_scale = np.where(self.blade.dof_is_translation, self.force_ref, self.moment_ref) \
            if self.n else np.zeros(0)
        self.aero_scale = 0.5 * r.density * self.blade.chord_in * self.blade.aero_width

    # unknown vector layout ------------------------------------------------------------------
    @property
    def n_unknowns(self) -> int:
        return self.n * self.nh + 2 + (self.fixed_collective is None) + self.solve_inflow

    def unpack(self, y):
        k = self.n * self.nh
        harm = y[..., :k].reshape(y.shape[:-1] + (self.nh, self.n))
        gimbal = y[..., k:k + 2]
        k += 2
        if self.fixed_collective is None:
            collective = y[..., k]
            k += 1
        else:
            collective = np.full(y.shape[:-1], self.fixed_collective)
        inflow = y[..., k] if self.solve_inflow else np.zeros(y.shape[:-1])
        return harm, gimbal, collective, inflow

    def initial(self) -> np.ndarray:
        r = self.model.rotor
        phi = math.atan2(self.V, r.omega * 0.75 * r.radius_in)
        collective = (phi - self.blade.twist_075_rad) if self.fixed_collective is None else self.fixed_collective
        y = np.zeros(self.n_unknowns)
        y[:self.n] = self.blade.rest(collective)                      # constant harmonic: the undeflected blade
        if self.fixed_collective is None:
            y[self.n * self.nh + 2] = collective
        return y

    # the physics ------------------------------------------------------------------------------
    def blade_state(self, harm, collective):
        """Blade response along the azimuth grid: q, dq/dt, d2q/dt2, each (B, Na, n)."""
        om = self.model.rotor.omega
        # with only the constant harmonic the blade state is the same at every station: keep one
        # station and let broadcasting carry it to the azimuth-dependent (gimbal, inflow) terms
        rows = slice(0, 1) if self.H == 0 else slice(None)
        q = np.einsum("ih,bhn->bin", self.basis[rows], harm)
        qd = om * np.einsum("ih,bhn->bin", self.basis_d1[rows], harm)
        qdd = om**2 * np.einsum("ih,bhn->bin", self.basis_d2[rows], harm)
        return q, qd, qdd

    def evaluate(self, y: np.ndarray):
        """Residuals and outputs for a batch of unknown vectors y (B, n_unknowns).

        With only the constant harmonic, a member whose gimbal tilt is zero (below 1e-12 rad, whose
        effect on any residual is below 1e-11 of the trim tolerance's scale) is axisymmetric: every
        station gives the same blade residual, so one station is computed and broadcast."""
        if self.H == 0:
            gimbal = y[:, self.n * self.nh: self.n * self.nh + 2]
            axisym = np.all(np.abs(gimbal) <= 1e-12, axis=1)
            if axisym.any():
                y_axi = y.copy()
                y_axi[:, self.n * self.nh: self.n * self.nh + 2] = 0.0
                if axisym.all():
                    return self._evaluate(y_axi, self.psi[:1])
                ra, oa = self._evaluate(y_axi[axisym], self.psi[:1])
                rg, og = self._evaluate(y[~axisym], self.psi)
                res = np.empty((y.shape[0], ra.shape[1]))
                res[axisym], res[~axisym] = ra, rg
                out = {}
                for key in oa:
                    out[key] = np.empty(y.shape[0])
                    out[key][axisym], out[key][~axisym] = oa[key], og[key]
                return res, out
        return self._evaluate(y, self.psi)

    def _kinematics(self, q, qd, qdd, collective):
        """Points (B, I, N, 3) of the blade layout, their Jacobians (B, I, N, 3, n) and, for a moving blade,
        their velocities and accelerations in the blade frame."""
        b = self.blade
        lock = np.broadcast_to(collective[:, None], q.shape[:-1])

        def points(x):
            return b.points(x, np.broadcast_to(lock.reshape(lock.shape + (1,) * (x.ndim - 1 - lock.ndim)),
                                               x.shape[:-1]))

        pts, jac = kin.value_and_jacobian(points, q)
        if self.H == 0 or not self.n:                # a steady state in the rotating frame: no relative rates
            return pts, jac, np.zeros_like(pts), np.zeros_like(pts)
        vel = np.einsum("...pcn,...n->...pc", jac, qd)
        # acceleration: J q'' plus the second directional derivative along q' (central difference of J q')
        scale = 1e-6 / max(1e-12, float(np.max(np.abs(qd))))
        jp = kin.complex_jacobian(points, q + scale * qd)
        jm = kin.complex_jacobian(points, q - scale * qd)
        acc = np.einsum("...pcn,...n->...pc", jac, qdd) + np.einsum("...pcn,...n->...pc", (jp - jm) / (2 * scale), qd)
        return pts, jac, vel, acc

    def _evaluate(self, y: np.ndarray, stations: np.ndarray):
        r = self.model.rotor
        b = self.blade
        om, N = r.omega, r.blade_count
        harm, gimbal, collective, inflow = self.unpack(y)
        q, qd, qdd = self.blade_state(harm, collective)
        na = stations.size
        pts, jac, vel_all, acc_all = self._kinematics(q, qd, qdd, collective)
        rho, rho_p, chord, normal = split_points(b, pts)
        J_m, J_p, J_c = split_points(b, jac, 1)[:3]
        vel, vel_p = split_points(b, vel_all)[:2]
        acc = split_points(b, acc_all)[0]

        z_cross = lambda v: np.stack([-v[..., 1], v[..., 0], np.zeros_like(v[..., 0])], -1)
        centripetal = -om**2 * np.concatenate([rho[..., :2], np.zeros_like(rho[..., :1])], -1)
        acc_abs = centripetal + 2 * om * z_cross(vel) + acc
        inertial_force = -b.mass[:, None] * acc_abs                          # (B, Na, P, 3)
        q_blade = np.einsum("...pcn,...pc->...n", J_m, inertial_force)

        # gimbal tilt in canonical and blade axes (gamma = (g1s, -g1c, 0))
        cpsi, spsi = np.cos(stations), np.sin(stations)
        gx, gy = gimbal[:, 1], -gimbal[:, 0]
        tilt_b = np.stack([gx[:, None] * cpsi + gy[:, None] * spsi, -gx[:, None] * spsi + gy[:, None] * cpsi], -1)
        grad = spring_gradient(b, np.broadcast_to(q, (q.shape[0], na, q.shape[2])), tilt_b,
                               np.broadcast_to(collective[:, None], (q.shape[0], na)))
        q_blade = q_blade - grad[..., 2:]
        moment = np.sum(kin.cross(rho, inertial_force), axis=-2)

        thrust = np.zeros(y.shape[0])
        torque = np.zeros(y.shape[0])
        clamped = np.zeros(y.shape[0])
        if self.aero_on:
            gamma = np.stack([gx, gy, np.zeros_like(gx)], -1)
            air = np.stack([0 * gx, 0 * gx, -(self.V + inflow)], -1)
            if np.any(gamma):
                air = kin.rotate_by_vector(-gamma, air)                      # R(gamma)^T V_air
            air_b = np.stack([air[:, None, 0] * cpsi + air[:, None, 1] * spsi,
                              -air[:, None, 0] * spsi + air[:, None, 1] * cpsi,
                              np.broadcast_to(air[:, None, 2], (y.shape[0], cpsi.size))], -1)
            W = air_b[..., None, :] - (om * z_cross(rho_p) + vel_p)
            loads = aero.section_loads(W, chord, normal, self.aero_scale, b.chord_in, r.section,
                                       r.speed_of_sound_in_per_s)
            F, pitching = loads.force, loads.moment
            # the pitching moment (about the span s = c x n) works through the section's rotation n . dc
            q_blade = q_blade + np.einsum("...pcn,...pc->...n", J_p, F) \
                + np.einsum("...p,...pc,...pcn->...n", pitching, normal, J_c)
            m_aero = np.sum(kin.cross(rho_p, F) + pitching[..., None] * kin.cross(chord, normal), axis=-2)
            moment = moment + m_aero
            thrust = N * np.mean(np.sum(F[..., 2], -1), -1)
            torque = -N * np.mean(m_aero[..., 2], -1)
            clamped = np.mean(np.sum(loads.coefficients.clamped, -1), -1)
        # fixed-frame gimbal equation: e_i . M with e_1c = (-sin, -cos, 0), e_1s = (cos, -sin, 0) in blade
        # axes, on the whole grid (terms computed at one station are the same at all of them), or on a
        # coarse grid when the caller asks for one (constant harmonic only: Jacobian columns)
        grid = self.psi if stations.size in (1, self.psi.size) else stations
        na = grid.size
        cpsi, spsi = np.cos(grid), np.sin(grid)
        e1c = np.stack([-spsi, -cpsi], -1)
        e1s = np.stack([cpsi, -spsi], -1)
        moment = np.broadcast_to(moment, (y.shape[0], na, 3))
        grad = np.broadcast_to(grad, (y.shape[0], na, grad.shape[-1]))
        q_g1c = np.sum(e1c * moment[..., :2], -1) - np.sum(e1c * grad[..., :2], -1)
        q_g1s = np.sum(e1s * moment[..., :2], -1) - np.sum(e1s * grad[..., :2], -1)
        q_gimbal = N * np.stack([q_g1c.mean(-1), q_g1s.mean(-1)], -1) - r.gimbal_spring * gimbal

        q_blade = np.broadcast_to(q_blade, (y.shape[0], na, self.n))
        projector = self.projector if na == self.psi.size else np.full((1, na), 1.0 / na)
        res = [np.einsum("hi,bin->bhn", projector, q_blade).reshape(y.shape[0], -1)
               / np.tile(self.blade_scale, self.nh), q_gimbal / self.moment_ref]
        if self.fixed_collective is None:
            res.append(torque[:, None] / self.moment_ref)
        if self.solve_inflow:
            area = math.pi * r.radius_in**2
            res.append((inflow * 2 * r.density * area * (self.V + inflow) - thrust)[:, None] / self.force_ref)
        return np.concatenate(res, -1), dict(thrust=thrust, torque=torque, mach_clamped=clamped)


def _decoupled(jac: np.ndarray, gimbal_cols: np.ndarray, others: np.ndarray) -> np.ndarray:
    jac = jac.copy()
    jac[np.ix_(gimbal_cols, others)] = 0.0
    jac[np.ix_(others, gimbal_cols)] = 0.0
    return jac


def _decoupling(value_and_jacobian, gimbal_cols, others):
    def wrapped(point):
        res, jac, out = value_and_jacobian(point)
        return res, _decoupled(jac, gimbal_cols, others), out
    return wrapped


def unknowns(model: SystemModel, speed_in_per_s: float, max_harmonic: int, q_mean: np.ndarray, collective: float,
             inflow_in_per_s: float) -> np.ndarray:
    """The trim unknown vector of a steady blade state (constant harmonic q_mean, no gimbal tilt)."""
    problem = TrimProblem(model, speed_in_per_s, max_harmonic, 2 * max_harmonic + 1)
    y = np.zeros(problem.n_unknowns)
    y[:problem.n] = q_mean
    k = problem.n * problem.nh + 2
    if problem.fixed_collective is None:
        y[k] = collective
        k += 1
    if problem.solve_inflow:
        y[k] = inflow_in_per_s
    return y


def spring_gradient(blade, q, tilt, collective):
    """Gradient of the blade's spring energy with respect to (tilt_x, tilt_y, q...): shape (..., 2 + n)."""
    x = np.concatenate([tilt, q], -1)
    coll = np.asarray(collective)[..., None]
    return kin.complex_jacobian(lambda z: blade.spring_energy(z[..., 2:], z[..., :2],
                                                              np.broadcast_to(coll, z.shape[:-1])), x)


def spring_hessian(blade, q, tilt, collective) -> np.ndarray:
    """Hessian of the spring energy with respect to (tilt_x, tilt_y, q...) at one state: (2 + n, 2 + n)."""
    x = np.concatenate([tilt, q])
    _, _, hess = kin.jacobian_and_hessian(
        lambda z: blade.spring_energy(z[..., 2:], z[..., :2], np.full(z.shape[:-1], collective)), x)
    return hess


def solve_trim(model: SystemModel, speed_in_per_s: float, max_harmonic: int, azimuths: int,
               tolerance: float, max_iterations: int, fixed_collective: float | None = None,
               initial: np.ndarray | None = None, jacobian: np.ndarray | None = None) -> Trim:
    problem = TrimProblem(model, speed_in_per_s, max_harmonic, azimuths, fixed_collective)
    y = problem.initial() if initial is None or initial.size != problem.n_unknowns else initial.copy()
    n = y.size
    steps = np.full(n, FD_STEP)
    if problem.solve_inflow:
        steps[-1] = 1e3 * FD_STEP
    status, it, norm = "failed: not converged", 0, math.inf

    def value(point):
        res, out = problem.evaluate(point[None])
        return res[0], out

    gimbal_cols = np.arange(problem.n * problem.nh, problem.n * problem.nh + 2)
    other_cols = np.setdiff1d(np.arange(n), gimbal_cols)
    held = {"jac": None}

    def value_and_jacobian(point):
        # one batch: the residual and finite differences (the Jacobian only steers Newton, so its
        # error costs no accuracy). With the constant harmonic only, the gimbal columns are taken
        # once: by axisymmetry the gimbal decouples from the other unknowns and its residual stays
        # at round-off, so refreshing those columns would not change a step.
        if problem.H > 0:
            res, out = problem.evaluate(np.concatenate([point[None], point + np.diag(steps)]))
            jac = ((res[1:] - res[0]) / steps[:, None]).T
            return res[0], jac, {k: v[:1] for k, v in out.items()}
        # central differences: the batch costs about what one member costs, and the O(h^2) Jacobian
        # keeps Newton quadratic down to the 1e-10 tolerance
        k = other_cols.size
        shift = np.diag(steps)[other_cols]
        batch = [point[None], point + shift, point - shift]
        jac = held["jac"].copy() if held["jac"] is not None else np.zeros((n, n))
        axisymmetric = np.all(np.abs(point[gimbal_cols]) <= 1e-12)
        if held["jac"] is None and problem.psi.size % 4 == 0 and axisymmetric:
            # first batch of this trim at an axisymmetric point: the gimbal columns too, all members on
            # four stations, which resolve the first-order response to a 1/rev tilt exactly (and an
            # axisymmetric member is the same at every station); these columns only steer Newton
            tilted = point + np.diag(steps)[gimbal_cols]
            res, out = problem._evaluate(np.concatenate(batch + [tilted]), problem.psi[::problem.psi.size // 4])
            jac[:, gimbal_cols] = ((res[2 * k + 1:] - res[0]) / steps[gimbal_cols, None]).T
            res = res[:2 * k + 1]
        else:
            res, out = problem.evaluate(np.concatenate(batch))
            if held["jac"] is None:
                tilted = point + np.diag(steps)[gimbal_cols]
                base, _ = problem._evaluate(np.concatenate([point[None], tilted]), problem.psi)
                jac[:, gimbal_cols] = ((base[1:] - base[0]) / steps[gimbal_cols, None]).T
        jac[:, other_cols] = ((res[1:k + 1] - res[k + 1:]) / (2 * steps[other_cols, None])).T
        held["jac"] = jac
        return res[0], jac, {k: v[:1] for k, v in out.items()}

    # Newton with Jacobian reuse: a step with the Jacobian in hand is tried with the residual alone and kept
    # when it contracts the residual at least CHORD_CONTRACTION-fold; otherwise the Jacobian is taken afresh
    # at the current point (one batch of finite differences) and the step is redone, backtracking if it must.
    # The Jacobian only steers Newton: the converged point is set by the residual and the tolerance alone.
    fresh = not (jacobian is not None and jacobian.shape == (n, n))
    if fresh:
        r0, jac, out = value_and_jacobian(y)
    else:
        jac = jacobian
        r0, out = value(y)
    if problem.H == 0:
        # constant harmonic in axial flow: by axisymmetry the gimbal tilt decouples from every other unknown
        # (those Jacobian blocks are zero but for finite-difference noise, which would only feed a spurious tilt)
        others = np.setdiff1d(np.arange(n), gimbal_cols)
        jac = _decoupled(jac, gimbal_cols, others)
        value_and_jacobian = _decoupling(value_and_jacobian, gimbal_cols, others)
    for it in range(max_iterations + 1):
        norm = float(np.max(np.abs(r0))) if r0.size else 0.0
        if not np.isfinite(norm):
            status = "failed: non-finite residual"
            break
        if norm < tolerance:
            status = "converged"
            break
        if it == max_iterations:
            break
        try:
            dy = np.linalg.solve(jac, -r0)
        except np.linalg.LinAlgError:
            status = "failed: singular trim Jacobian"
            break
        rt, ot = value(y + dy)
        if not fresh and not np.max(np.abs(rt)) <= norm / CHORD_CONTRACTION:
            r0, jac, out = value_and_jacobian(y)          # the held Jacobian no longer steers well: refresh
            fresh = True
            dy = np.linalg.solve(jac, -r0)
            rt, ot = value(y + dy)
        alpha = 1.0
        while not np.max(np.abs(rt)) < norm and alpha > 1.0 / 64:     # backtrack on a poor step
            alpha *= 0.5
            rt, ot = value(y + alpha * dy)
        y, r0, out = y + alpha * dy, rt, ot
        fresh = False
    harm, gimbal, collective, inflow = problem.unpack(y)
    outputs = model.rotor.blade.trim_outputs(np.array(harm[0]), float(collective)) if np.isfinite(norm) else {}
    outputs["mach_clamped_panels"] = float(out["mach_clamped"][0])
    return Trim(status=status, speed_in_per_s=speed_in_per_s, collective_rad=float(collective),
                harmonics=np.array(harm), gimbal=np.array(gimbal), inflow_in_per_s=float(inflow),
                thrust_lb=float(out["thrust"][0]), torque_in_lb=float(out["torque"][0]),
                pitch_075_rad=float(outputs.get("pitch_075_rad", math.nan)), iterations=it, residual=norm,
                unknowns=y, jacobian=jac, outputs=outputs)
