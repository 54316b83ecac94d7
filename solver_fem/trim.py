"""Zero-torque trim by direct time integration of the fe-assembled rotor: quasi-static predictor,
fe generalized-alpha march, collective controller.

The airframe is held at zero deflection (rotor-only trim, docs/design.md): the held model (FeRotor built with
airframe="held") has its shaft node fixed. The predictor solves the steady equations in the hub frame
(rates zero) together with zero torque and, with uniform inflow, the momentum equation, by Newton on
(DOF increments, constraint multipliers, collective, inflow) with fe's assembled tangents plus difference
columns for collective and inflow; it only starts the march. The march is fe.integrate (generalized-alpha,
`trim_steps_per_rev` steps per revolution, modified Newton with tangent reuse). After every revolution the
collective controller moves the commanded collective (the swashplate) by -Q / (dQ/dtheta), Q the
revolution's mean torque referred to the collective the revolution ended at and dQ/dtheta the
quasi-static sensitivity with the rotor's response, blended in over the next revolution with a cosine ramp
(so it does not kick the feathering mode); with uniform inflow the momentum inflow follows the mean
thrust the same way. Converged when one revolution at constant controls is periodic (relative state
change below `periodicity_tolerance`), the mean torque is below `torque_tolerance_in_lb` and the inflow
settled; otherwise a failed status.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

import solver_fem.fe as fe
from cases.loader import SubCase
from solver_fem.aero import airspeed_in_per_s, density_lb_s2_per_in4, momentum_inflow_in_per_s
from solver_fem.damping import install_march_damping, rotor_damping
from solver_fem.fe.rotations import log_map
from solver_fem.fe_rotor import FeRotor

INFLOW_TOLERANCE_IN_PER_S = 1e-6
"""Change of the momentum inflow over a revolution that counts as settled: dQ/dv ~ (dQ/dtheta)/(Omega r)
~ 4 in-lb per in/s, so 1e-6 in/s moves the torque by ~4e-6 in-lb, far inside the torque tolerance."""

@dataclass
class TrimResult:
    status: str
    speed_kt: float
    collective_rad: float
    inflow_in_per_s: float
    revolutions: int
    periodicity_residual: float
    torque_residual_in_lb: float
    thrust_lb: float
    pitch_075_rad: float
    predictor_collective_rad: float
    states: list = field(default_factory=list)          # fe.State at each step of the last revolution

    @property
    def converged(self) -> bool:
        return self.status == "converged"


def set_flight(rotor: FeRotor, subcase: SubCase, speed_kt: float, inflow_in_per_s: float, aero: bool = True):
    f = rotor.aero.flight
    f.airspeed_in_per_s = airspeed_in_per_s(speed_kt)
    f.inflow_in_per_s = inflow_in_per_s
    f.density_lb_s2_per_in4 = density_lb_s2_per_in4(subcase.model.operating)
    f.enabled = aero


def _group_residual(rotor: FeRotor, state: fe.State, group) -> np.ndarray:
    return fe.evaluate(rotor.model, state, tangents=False, groups=[group]).residual[rotor.model.free_dofs]


def centrifugal_prestress(rotor: FeRotor, state: fe.State) -> fe.State:
    """The state with the elastic blades stretched along their spans as the residual there asks (one linear
    step in the subspace of spanwise node translations, other DOFs held; least squares, for constraints that
    repeat one another on the subspace).

    From the stress-free reference, Newton's first tangent has no centrifugal tension: the soft yoke flexure
    then looks several times softer in flap and lag than it is, and the first steps overshoot by tenths of an
    inch. The tension from this step gives the tangent its stiffening (10 -> 6 iterations cold at 150 kt);
    it changes where the iteration starts, not where it ends."""
    m = rotor.model
    ev = fe.evaluate(m, state, kinds=("stiffness",))
    nodes = [(k, node) for k, blade in enumerate(rotor.nodes.blades) for node in blade.all]
    rows = np.concatenate([m.node_dofs(node)[:3] for _, node in nodes])
    values = np.concatenate([rotor.spans[k] for k, _ in nodes])
    basis = sp.csr_matrix((values, (rows, np.repeat(np.arange(len(nodes)), 3))), shape=(m.n_dofs, len(nodes)))
    stiffness = (basis.T @ ev.stiffness @ basis).toarray()
    # constraint rows scaled to the stiffness, so the saddle-point system is balanced (the rigid-limit cases
    # reach EA = 1e12 lb)
    scale = np.abs(stiffness).max()
    constraints = scale * (ev.constraint_jacobian @ basis).toarray()
    acting = np.abs(constraints).max(axis=1) > 0.0
    n, nc = len(nodes), int(acting.sum())
    system = np.block([[stiffness, constraints[acting].T], [constraints[acting], np.zeros((nc, nc))]])
    rhs = -np.concatenate([basis.T @ ev.residual, scale * ev.constraint_values[acting]])
    stretch = np.linalg.lstsq(system, rhs, rcond=None)[0][:n]
    return state.displaced(basis @ stretch)


CHORD_BELOW = 1e-4
"""Largest predictor increment (in, rad) after which the next iterations keep the last tangent (chord
Newton: a residual and a solve each, a tenth of a full iteration's cost), as long as each increment is below
CHORD_CONTRACTION of the one before; measured on Fig. 7, 5-6 full iterations become 3-4 full ones and 2-3
chords, the converged state the same."""

CHORD_CONTRACTION = 0.1


@dataclass
class _BorderedNewton:
    """One predictor linearization: the structural saddle-point matrix A (LU), the control columns B, the
    torque and momentum rows C, D, and the Schur complement of the controls."""

    lu: object
    columns: np.ndarray           # A^-1 B
    rows: np.ndarray              # C
    schur: np.ndarray             # D - C A^-1 B
    sensitivity: float            # dQ/dtheta with the rotor's response

    def step(self, f1, f2):
        """(structural increment, control increments) solving [A B; C D] [x; u] = -[f1; f2]."""
        solved = self.lu.solve(f1)
        controls = np.linalg.solve(self.schur, -f2 + self.rows @ solved)
        return -solved - self.columns @ controls, controls


def _bordered_newton(rotor, state, theta, inflow, links, solve_collective, uniform_inflow, momentum_residual,
                     v_air, rho, radius):
    """(_BorderedNewton, f1, f2) at a state: fe's stiffness and G, difference columns for collective (the
    pitch links alone change with it) and inflow (the lifting line alone), complex-step load gradients."""
    m = rotor.model
    free = m.free_dofs
    nf, nc = free.size, m.n_constraints
    flight = rotor.aero.flight
    ev = fe.evaluate(m, state, kinds=("stiffness",))
    k = ev.stiffness[free][:, free]
    g = ev.constraint_jacobian[:, free]
    thrust, torque = rotor.rotor_loads(state)
    eps_t, eps_v = 1e-6, 1e-3
    r_theta = np.zeros(nf)
    if links is not None:
        rotor.set_collective(theta + eps_t)
        r_tp = _group_residual(rotor, state, links)
        rotor.set_collective(theta - eps_t)
        r_tm = _group_residual(rotor, state, links)
        rotor.set_collective(theta)
        r_theta = (r_tp - r_tm) / (2 * eps_t)
    flight.inflow_in_per_s = inflow + eps_v
    r_vp, (t_vp, q_vp) = _group_residual(rotor, state, rotor.aero), rotor.rotor_loads(state)
    flight.inflow_in_per_s = inflow - eps_v
    r_vm, (t_vm, q_vm) = _group_residual(rotor, state, rotor.aero), rotor.rotor_loads(state)
    flight.inflow_in_per_s = inflow
    r_v = (r_vp - r_vm) / (2 * eps_v)
    q_v, t_v = (q_vp - q_vm) / (2 * eps_v), (t_vp - t_vm) / (2 * eps_v)
    t_grad, q_grad = rotor.rotor_load_gradients(state)
    q_u, t_u = q_grad[free], t_grad[free]
    lu = spla.splu(sp.bmat([[k, g.T], [g, None]], format="csc"))
    f1 = np.concatenate([ev.residual[free], ev.constraint_values])
    b = np.zeros((nf + nc, 2))
    b[:nf, 0], b[:nf, 1] = r_theta, r_v
    c = np.zeros((2, nf + nc))
    d = np.zeros((2, 2))
    f2 = np.array([torque, momentum_residual(thrust)])
    c[0, :nf], d[0, 1] = q_u, q_v
    if uniform_inflow:
        h = 1e-6 * max(1.0, abs(thrust))
        dv_dt = (momentum_inflow_in_per_s(thrust + h, v_air, rho, radius)
                 - momentum_inflow_in_per_s(thrust - h, v_air, rho, radius)) / (2 * h)
        c[1, :nf] = -dv_dt * t_u
        d[1, 1] = 1.0 - dv_dt * t_v
    else:
        d[1, 1] = 1.0
    if not solve_collective:
        c[0], d[0], f2[0] = 0.0, [1.0, 0.0], 0.0
    columns = lu.solve(b)
    # dQ/dtheta including the rotor's elastic response (constraints active): -q_u . A^-1 r_theta
    sensitivity = float(-q_u @ columns[:nf, 0])
    return _BorderedNewton(lu, columns, c, d - c @ columns, sensitivity), f1, f2


def quasi_static_predictor(rotor: FeRotor, subcase: SubCase, speed_kt: float, collective_rad: float,
                           solve_collective: bool = True, uniform_inflow: bool = False, max_iterations: int = 40,
                           initial: fe.State | None = None, _softened: bool = False):
    """Steady state in the hub frame with zero torque: (state, collective, inflow, dQ/dtheta, iterations).

    Newton on the free DOF increments, the constraint multipliers, the collective and the inflow: the
    assembled tangent and constraint Jacobian (sparse LU), bordered by difference columns for collective
    (the pitch links alone change with it) and inflow (the lifting line alone) and the torque and momentum
    rows (complex steps of the lifting line's loads), solved through the Schur complement of the two
    controls. initial (default: the reference configuration with the blades at the collective) starts it;
    a cold start on elastic blades converges first with their shear softened, then with their own."""
    if initial is None and rotor.elastic is not None and not _softened:
        # a cold start on elastic blades: first with the shear softened, then on from there with the model's
        # own (elastic_blades.START_SHEAR_TO_AXIAL_STIFFNESS says why)
        with rotor.elastic.softened_shear():
            initial, collective_rad, _, _, first = quasi_static_predictor(rotor, subcase, speed_kt, collective_rad,
                                                                          solve_collective, uniform_inflow,
                                                                          max_iterations, _softened=True)
        state, theta, inflow, sensitivity, iterations = quasi_static_predictor(
            rotor, subcase, speed_kt, collective_rad, solve_collective, uniform_inflow, max_iterations, initial)
        return state, theta, inflow, sensitivity, first + iterations
    m = rotor.model
    free = m.free_dofs
    nf = free.size
    radius = subcase.model.rotor.radius_in
    v_air = airspeed_in_per_s(speed_kt)
    rho = density_lb_s2_per_in4(subcase.model.operating)
    theta = collective_rad
    inflow = rotor.aero.flight.inflow_in_per_s
    rotor.set_collective(theta)
    if initial is None:
        state = rotor.pitched_state(theta)
        if rotor.elastic is not None:
            state = centrifugal_prestress(rotor, state)
    else:
        state = initial.copy()
        state.time_s = 0.0
        state.velocities[:] = 0.0
        state.accelerations[:] = 0.0
    flight = rotor.aero.flight
    links = rotor.control.links if rotor.control is not None else None
    sensitivity = float("nan")

    def momentum_residual(thrust):
        return inflow - momentum_inflow_in_per_s(thrust, v_air, rho, radius) if uniform_inflow else 0.0

    newton = None
    previous_size = np.inf
    for iteration in range(max_iterations):
        if newton is None:
            newton, f1, f2 = _bordered_newton(rotor, state, theta, inflow, links, solve_collective, uniform_inflow,
                                              momentum_residual, v_air, rho, radius)
            sensitivity = newton.sensitivity
        else:   # a chord iteration: the last tangent and columns, the residuals anew
            ev = fe.evaluate(m, state, tangents=False)
            thrust, torque = rotor.rotor_loads(state)
            f1 = np.concatenate([ev.residual[free], ev.constraint_values])
            f2 = np.array([torque if solve_collective else 0.0, momentum_residual(thrust)])
        delta, controls = newton.step(f1, f2)
        du = np.zeros(m.n_dofs)
        du[free] = delta[:nf]
        state = state.displaced(du)
        state.multipliers = state.multipliers + delta[nf:]
        theta += controls[0]
        inflow += controls[1]
        rotor.set_collective(theta)
        flight.inflow_in_per_s = inflow
        # converged on the configuration (in, rad), the collective and the inflow; the multipliers follow
        # (their increments sit at the rounding level of loads of ~1e3 lb)
        size = np.max(np.abs(delta[:nf]))
        if size < 1e-11 and abs(controls[0]) < 1e-12 and abs(controls[1]) < 1e-9:
            return state, theta, inflow, sensitivity, iteration + 1
        # keep the tangent while the iteration is close and contracting fast; a new one otherwise
        if size > CHORD_BELOW or size > CHORD_CONTRACTION * previous_size:
            newton = None
        previous_size = size if newton is not None else np.inf
    raise RuntimeError("quasi-static predictor did not converge")


def _config_vector(rotor: FeRotor, state: fe.State):
    """The rotor nodes' displacements and rotations from their reference configuration, and rates / Omega."""
    nodes = rotor.rotor_nodes
    m = rotor.model
    turn = state.rotations[nodes] @ np.swapaxes(m.reference_rotations[nodes], 1, 2)
    rates = state.velocities[m.node_dofs(nodes)].ravel() / rotor.omega_rad_per_s
    return np.concatenate([(state.positions[nodes] - m.reference_positions[nodes]).ravel(), log_map(turn).ravel(),
                           rates])


@dataclass
class _RevolutionObserver:
    """fe.integrate's observer for one revolution of the trim march: records the rotor loads, the collective
    applied and the state at every step, then sets the next step's controls (ramped from the old to the new
    collective and inflow over the revolution when ramping)."""

    rotor: FeRotor
    steps: int
    ramping: bool
    theta: tuple[float, float]          # (old, new) collective, rad
    inflow: tuple[float, float]         # (old, new) inflow, in/s
    record: list = field(default_factory=list)
    torques: list = field(default_factory=list)
    thrusts: list = field(default_factory=list)
    applied: list = field(default_factory=list)
    calls: int = 0

    def controls_at(self, i):
        (theta_old, theta_new), (inflow_old, inflow_new) = self.theta, self.inflow
        if not self.ramping:
            return theta_new, inflow_new
        blend = 0.5 * (1.0 - math.cos(math.pi * min(i, self.steps) / self.steps))
        return theta_old + blend * (theta_new - theta_old), inflow_old + blend * (inflow_new - inflow_old)

    def __call__(self, current):
        self.calls += 1
        if self.ramping:     # the controls change every step: the loads at this one's (else one call afterwards)
            thr, tq = self.rotor.rotor_loads(current)
            self.torques.append(tq)
            self.thrusts.append(thr)
        self.applied.append(self.rotor.collective_rad)
        self.record.append(current)
        th, v = self.controls_at(self.calls + 1)
        self.rotor.set_collective(th)
        self.rotor.aero.flight.inflow_in_per_s = v


def zero_torque_trim(rotor: FeRotor, subcase: SubCase, speed_kt: float, start=None, warm=None) -> TrimResult:
    """Trim one airspeed with the held model; start=(state, collective) overrides the predictor's result
    as the march's start (checks); warm, a converged TrimResult of a neighbouring airspeed, starts the
    predictor's Newton iteration (it changes the iteration count, not the result)."""
    numerics = subcase.numerics.fem
    rotor_case = subcase.model.rotor
    omega = rotor.omega_rad_per_s
    twist_075 = math.radians(rotor_case.twist_at_75_percent_deg)
    v_air = airspeed_in_per_s(speed_kt)
    uniform = subcase.model.aero.inflow == "uniform"
    rho = density_lb_s2_per_in4(subcase.model.operating)
    guess = math.atan2(v_air, omega * 0.75 * rotor_case.radius_in) - twist_075
    set_flight(rotor, subcase, speed_kt, 0.0)
    if rotor.damping_group is not None:
        rotor.damping_group.damping[:] = 0.0
    initial = None
    cold_guess = guess
    if warm is not None and warm.converged:
        # the warm collective is carried as its offset from the zero-angle-of-attack guess, which follows the
        # inflow angle: the section angles then start where they were (with airfoil tables a plain copy of the
        # last collective starts the Newton iteration several degrees off, and near stall it can diverge)
        warm_guess = math.atan2(airspeed_in_per_s(warm.speed_kt), omega * 0.75 * rotor_case.radius_in) - twist_075
        guess, initial = guess + (warm.collective_rad - warm_guess), warm.states[0]
        rotor.aero.flight.inflow_in_per_s = warm.inflow_in_per_s if uniform else 0.0
    try:
        try:
            state, theta, inflow, sensitivity, _ = quasi_static_predictor(rotor, subcase, speed_kt, guess,
                                                                          uniform_inflow=uniform, initial=initial)
        except (RuntimeError, np.linalg.LinAlgError, ValueError):
            if initial is None:
                raise
            # a warm start that fails costs a cold one, never the trim
            rotor.aero.flight.inflow_in_per_s = 0.0
            state, theta, inflow, sensitivity, _ = quasi_static_predictor(rotor, subcase, speed_kt, cold_guess,
                                                                          uniform_inflow=uniform)
    except (RuntimeError, np.linalg.LinAlgError, ValueError) as exc:
        return TrimResult(f"failed: predictor ({exc})", speed_kt, float("nan"), 0.0, 0, float("nan"), float("nan"),
                          float("nan"), float("nan"), float("nan"))
    predictor_theta = theta
    damping_z, _ = rotor_damping(rotor, state, rotor_case.structural_damping_ratio)
    install_march_damping(rotor, state, damping_z)
    if start is not None:
        state, theta = start[0].copy(), float(start[1])
    rotor.set_collective(theta)
    rotor.aero.flight.inflow_in_per_s = inflow
    steps = numerics.trim_steps_per_rev
    period = 2.0 * math.pi / omega
    h = period / steps
    scheme = fe.GeneralizedAlpha(numerics.rho_infinity)
    settings = fe.NewtonSettings(tangent_update="when_slow")
    state.time_s = 0.0
    # The march starts with zero rate derivatives, not "consistent" ones (M a = -r). The predictor's steady
    # state is an equilibrium at rest to the rounding of its stiffest elements (GJ = 1e9: residuals ~1e-6
    # in-lb), whose consistent accelerations through the nodes' tiny rotary inertias are noise (a second
    # Newton iteration on half the first revolution's steps; on the x1e3 rigid-limit rotor a kick Newton
    # cannot recover from); a perturbed start (checks) loads light nodes (the cuff root's rotation: 1e6
    # rad/s^2), and the scheme's constant-acceleration predictor would throw them half a radian. The trim
    # looks for the periodic state, not the first steps' transient, so an inconsistent start costs nothing.
    state.accelerations[:] = 0.0
    theta_old = theta_new = theta
    inflow_old = inflow_new = inflow
    ramping = False
    periodicity = torque = thrust = float("nan")
    for revolution in range(1, numerics.max_trim_revolutions + 1):
        start_state = state
        observe = _RevolutionObserver(rotor, steps, ramping, (theta_old, theta_new), (inflow_old, inflow_new),
                                      record=[state])
        record, torques, thrusts, applied = observe.record, observe.torques, observe.thrusts, observe.applied
        th, v = observe.controls_at(1)
        rotor.set_collective(th)
        rotor.aero.flight.inflow_in_per_s = v
        try:
            state, _ = fe.integrate(rotor.model, state, h, steps, scheme, settings, observe)
        except (fe.ConvergenceError, np.linalg.LinAlgError, ValueError) as exc:
            return TrimResult(f"failed: march ({exc})", speed_kt, theta_new, inflow_new, revolution, periodicity,
                              torque, thrust, float("nan"), predictor_theta)
        if not ramping:     # constant controls: every step's loads in one evaluation
            thrusts, torques = rotor.rotor_loads_at(record[1:])
        record.pop()
        if not np.all(np.isfinite(state.positions)):
            return TrimResult("failed: march diverged", speed_kt, theta_new, inflow_new, revolution, periodicity,
                              torque, thrust, float("nan"), predictor_theta)
        torque, thrust = float(np.mean(torques)), float(np.mean(thrusts))
        a, b = _config_vector(rotor, start_state), _config_vector(rotor, state)
        change = b - a
        rot = rotor.rotor_nodes
        turn = state.rotations[rot] @ np.swapaxes(start_state.rotations[rot], 1, 2)
        change[3 * rot.size : 6 * rot.size] = log_map(turn).ravel()     # rotation over the revolution
        periodicity = float(np.linalg.norm(change) / max(np.linalg.norm(a), 1e-3))
        was_ramping, ramping = ramping, False
        theta_old, inflow_old = theta_new, inflow_new
        new_inflow = momentum_inflow_in_per_s(thrust, v_air, rho, rotor_case.radius_in) if uniform else inflow_new
        settled = abs(new_inflow - inflow_new) < INFLOW_TOLERANCE_IN_PER_S
        if (not was_ramping and periodicity < numerics.periodicity_tolerance
                and abs(torque) < numerics.torque_tolerance_in_lb and settled):
            return TrimResult("converged", speed_kt, theta_new, inflow_new, revolution, periodicity, torque, thrust,
                              rotor.pitch_075_rad(start_state), predictor_theta, record)
        if abs(torque) >= numerics.torque_tolerance_in_lb or not settled:
            torque_at_end = torque + sensitivity * (theta_old - float(np.mean(applied)))
            theta_new = theta_old - torque_at_end / sensitivity
            inflow_new = new_inflow
            ramping = True
    return TrimResult(f"failed: not periodic after {numerics.max_trim_revolutions} revolutions", speed_kt, theta_new,
                  inflow_new, numerics.max_trim_revolutions, periodicity, torque, thrust, float("nan"),
                  predictor_theta)




def steady_trim(rotor: FeRotor, subcase: SubCase, speed_kt: float, state: fe.State, collective_rad: float,
                inflow_in_per_s: float = 0.0, status: str = "converged") -> TrimResult:
    """A TrimResult for a state steady in the hub frame (airframe and gimbal at zero): the same state at
    every step of one revolution, times advancing. For verification set-ups (vacuum) where there is no
    torque to trim; the analyses use zero_torque_trim."""
    steps = subcase.numerics.fem.trim_steps_per_rev
    period = 2.0 * math.pi / rotor.omega_rad_per_s
    states = []
    for i in range(steps):
        s = state.copy()
        s.time_s = i * period / steps
        states.append(s)
    return TrimResult(status, speed_kt, collective_rad, inflow_in_per_s, 0, 0.0, float("nan"), float("nan"),
                      float("nan"), collective_rad, states)


def vacuum_equilibrium(rotor: FeRotor, subcase: SubCase, speed_kt: float) -> TrimResult:
    """No air loads, so nothing to trim (aero.loads = none): the steady equilibrium under centrifugal loads
    with the swashplate at the commanded collective `operating.collective_deg`; thrust, torque and inflow 0."""
    collective = math.radians(subcase.model.operating.collective_deg)
    set_flight(rotor, subcase, speed_kt, 0.0, aero=False)
    if rotor.damping_group is not None:
        rotor.damping_group.damping[:] = 0.0
    try:
        state, *_ = quasi_static_predictor(rotor, subcase, speed_kt, collective, solve_collective=False)
    except (RuntimeError, np.linalg.LinAlgError, ValueError) as exc:
        return TrimResult(f"failed: vacuum equilibrium ({exc})", speed_kt, collective, 0.0, 0, float("nan"),
                          float("nan"), float("nan"), float("nan"), collective)
    trim = steady_trim(rotor, subcase, speed_kt, state, collective)
    trim.torque_residual_in_lb, trim.thrust_lb = 0.0, 0.0
    trim.pitch_075_rad = rotor.pitch_075_rad(state)
    return trim


def trim_with_springs_at_rest(held: FeRotor, free: FeRotor, subcase: SubCase, first: TrimResult) -> TrimResult:
    """rotor.spring_rest = "trim" (A-SPRINGS): rest the pitch links and blade bearings of this held model and of its
    free model in the first trim's state (found with them unstrained at zero; in axial flow at rest in the hub
    frame, every step the first's), then trim the held model again, warm-started from the first: its own
    equilibrium, where the springs take up load again by deflecting from their new rests."""
    for rotor in (held, free):
        rotor.springs_at_rest(first.states[0], first.collective_rad)
    if subcase.model.aero.loads == "none":
        trim = vacuum_equilibrium(held, subcase, first.speed_kt)
    else:
        trim = zero_torque_trim(held, subcase, first.speed_kt, warm=first)
    if not trim.converged:
        trim.status = f"{trim.status} (trim with the springs at rest in the baseline trim)"
    return trim
