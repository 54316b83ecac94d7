"""The lifting line as fe element groups: panel loads (solver_fem.aero) on rigid or elastic blades, and the
unsteady model's aerodynamic states.

docs/design.md aerodynamics: 17 equal panels from the root cutout (the outer bearing, 7.5 in, for the elastic
blade) to the tip, loads at the panel centers on the pitch axis; the air velocity relative to the section is
(V + v) e_X minus the section's inertial velocity, its spanwise part removed; the section angle comes from the
section's own orientation, so on an elastic blade it includes the built-in twist, the elastic twist and the
local slopes of the deformed blade.

- `RigidBladeLiftingLine`: one row per blade body node; the panel points, chords and normals are fixed in the
  body and turn with it.
- `BeamLiftingLine`: one row per panel, on the three nodes of the beam element that holds the panel center;
  the section position, triad and velocity there come from the element's interpolation
  (`fe.BeamElements.section_at`) and the panel force and moment go back to the nodes with its shape functions.

Both are complex-analytic (aero.py's angle of attack is written without atan2; the C81 tables are continued
along their rule-following slopes), so fe differentiates them by complex step.

Thin-airfoil unsteady model (`LiftingLine.unsteady`): each panel's motion relative to the rotating hub frame
(the nodes' frame-relative rates and rate derivatives, turned to inertial axes; on a beam interpolated with
the shape functions, as the inertia is) feeds the pitch-rate and apparent-mass terms; the term then depends on
rate derivatives (fe assembles its mass-like tangent). The aerodynamic states, N lagged angles per panel
(solver_fem.unsteady, N = numerics.fem.aero_lag_states), are not fe DOFs:

- in the trim (predictor and generalized-alpha march) they are held at their steady value, the panel's
  current three-quarter-chord angle (`lagged = None`: alpha_eff = alpha_34). The trim is steady in the hub
  frame, where that is exact (x_j' = 0 at x_j = alpha_34); a march transient sees C(k) = C(0) = 1 instead of
  the lag, which changes the path to the periodic state, not the state;
- in the stability analysis they are first-order states: `hold_states` fixes them at their trim values, so
  fe's tangents are at constant states, and `state_coupling` gives the rest of the linear system,
  d(residual)/dx and x' = -r x + r alpha_34(q, q') with r = (U / b) b_j (U at trim: the term it multiplies,
  alpha_34 - x, is zero at trim, so that is exact).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

import solver_fem.fe as fe
from solver_fem.aero import LiftingLine, SectionMotion
from solver_fem.fe.beam import shape_functions
from solver_fem.fe.differentiation import COMPLEX_STEP, ForceTerm
from solver_fem.fe.kinematics import FrameBlock
from solver_fem.fe.rotations import cross
from solver_fem.rotor_layout import E_X


@dataclass
class FlightCondition:
    """What the lifting line needs besides the state; the inflow is frozen in stability (docs/design.md)."""

    airspeed_in_per_s: float = 0.0
    inflow_in_per_s: float = 0.0
    density_lb_s2_per_in4: float = 0.0
    enabled: bool = True

    def air_velocity(self, section_velocity):
        return (self.airspeed_in_per_s + self.inflow_in_per_s) * E_X - section_velocity


@dataclass
class StateCoupling:
    """The aerodynamic states' part of the linearized equations over all DOFs, states ordered (row, panel of
    the row, lag j) (blade-major on both groups): M p'' + C p' + K p + force x = 0 (with fe's M, C, K at
    constant states) and x' = -rate x + rate (angle p + angle_rate p')."""

    force: sp.csr_matrix           # (n_dofs, n_x) d residual / d x
    angle: sp.csr_matrix           # (n_x, n_dofs) d alpha_34 / d q of each state's panel
    angle_rate: sp.csr_matrix      # (n_x, n_dofs) d alpha_34 / d q'
    rate: np.ndarray               # (n_x,) (U / b) b_j at trim


def _apply(matrix, vector):
    return np.einsum("...ij,...j->...i", matrix, vector)


class _PanelGroup:
    """What both lifting-line groups share: loads, generalized forces, the states and their coupling."""

    line: LiftingLine
    flight: FlightCondition
    panels_per_row: int

    def _init_common(self, line: LiftingLine):
        self.line = line
        self.flight = FlightCondition()
        self.lagged = None                  # None: steady states (trim); (rows, panels per row, 2): held
        self.terms = [ForceTerm(self._forces, uses_rates=True, complex_analytic=True,
                                uses_rate_derivatives=line.unsteady)]

    # subclasses: _sections(kinematics, rows) -> (points, span, chord, normal, velocity, motion or None, panel),
    # arrays (b, panels per row, ...); _generalized(kinematics, rows, points, forces, moments) -> (b, n_e) applied

    def panel_loads(self, kinematics, rows, alpha_offset=None, steady=False):
        """(points (b, p, 3), SectionLoads per unit span (b, p)) of rows; steady: the states at their steady
        value whatever is held."""
        points, span, chord, normal, velocity, motion, panel = self._sections(kinematics, rows)
        f = self.flight
        lagged = None if (self.lagged is None or steady) else self.lagged[rows]
        loads = self.line.section_loads(f.air_velocity(velocity), chord, normal, span, f.density_lb_s2_per_in4,
                                        panel, motion, lagged, alpha_offset)
        return points, loads

    def panel_forces(self, kinematics, rows):
        """(panel points, panel forces, panel moments), each (b, p, 3), inertial."""
        points, loads = self.panel_loads(kinematics, rows)
        width = self._widths(rows)[..., None]
        return points, loads.force * width, loads.moment * width

    def _forces(self, kinematics, rows, alpha_offset=None):
        if not self.flight.enabled:
            return np.zeros((rows.shape[0], self.node_ids.shape[1] * 6))
        points, loads = self.panel_loads(kinematics, rows, alpha_offset)
        width = self._widths(rows)[..., None]
        return -self._generalized(kinematics, rows, points, loads.force * width, loads.moment * width)

    # ----- aerodynamic states --------------------------------------------------------------------------------
    @property
    def n_states(self) -> int:
        return self.node_ids.shape[0] * self.panels_per_row * self.line.wagner.states_per_panel

    def steady_loads(self, model, state):
        """SectionLoads (rows, p) at a state with the states at their steady values."""
        block = FrameBlock.gather(model, state, self)
        rows = np.arange(self.node_ids.shape[0])
        return self.panel_loads(block.to_inertial(rows), rows, steady=True)[1]

    def hold_states(self, model, state):
        """Hold the states at their steady values at a state (trim): alpha_34 on every lag of every panel."""
        alpha = np.real(self.steady_loads(model, state).alpha_34)
        self.lagged = np.repeat(alpha[..., None], self.line.wagner.states_per_panel, axis=-1)

    def release_states(self):
        self.lagged = None

    def state_coupling(self, model, state) -> StateCoupling:
        """d residual / d x, d alpha_34 / d(q, q') and the states' rates at a state (with the states held), by
        complex steps over every row's DOFs (one batch each) and over each panel's effective angle."""
        block = FrameBlock.gather(model, state, self)
        dofs = block.element_dofs(model, self)
        n_rows, n_e = dofs.shape
        p, ns = self.panels_per_row, self.line.wagner.states_per_panel
        h = COMPLEX_STEP
        rows = np.repeat(np.arange(n_rows), n_e)
        unit = np.tile(1j * h * np.eye(n_e), (n_rows, 1))
        angle_q = self.panel_loads(block.to_inertial(rows, dq=unit), rows)[1].alpha_34.imag / h
        angle_v = self.panel_loads(block.to_inertial(rows, dv=unit), rows)[1].alpha_34.imag / h
        angle_q, angle_v = (a.reshape(n_rows, n_e, p) for a in (angle_q, angle_v))
        # one panel's effective angle at a time: d residual / d alpha_eff (n_rows, p, n_e)
        rows_p = np.repeat(np.arange(n_rows), p)
        offset = np.tile(1j * h * np.eye(p), (n_rows, 1))
        residual = block.to_frame(rows_p, self._forces(block.to_inertial(rows_p), rows_p, offset))
        per_angle = (residual.imag / h).reshape(n_rows, p, n_e)
        loads = self.steady_loads(model, state)
        rate = self.line.wagner.state_rates(np.real(loads.speed) / self.line.semichord_in)          # (n_rows, p, ns)
        n_x = n_rows * p * ns
        x_index = np.arange(n_x).reshape(n_rows, p, ns)
        n = model.n_dofs
        f_rows = np.broadcast_to(dofs[:, None, None, :], (n_rows, p, ns, n_e))
        f_cols = np.broadcast_to(x_index[..., None], (n_rows, p, ns, n_e))
        f_vals = self.line.wagner.amplitudes[None, None, :, None] * per_angle[:, :, None, :]
        force = sp.csr_matrix((f_vals.ravel(), (f_rows.ravel(), f_cols.ravel())), shape=(n, n_x))

        def rows_matrix(angle):               # (n_rows, n_e, p) -> (n_x, n_dofs), the same on every lag
            values = np.broadcast_to(np.swapaxes(angle, 1, 2)[:, :, None, :], (n_rows, p, ns, n_e))
            return sp.csr_matrix((values.ravel(), (f_cols.ravel(), f_rows.ravel())), shape=(n_x, n))

        return StateCoupling(force=force, angle=rows_matrix(angle_q), angle_rate=rows_matrix(angle_v),
                             rate=rate.ravel())

    def mach_clamped_per_row(self, model, state) -> np.ndarray:
        """(rows,) panels of each row whose Mach number lies outside their C81 tables' Mach range (0 without
        tables)."""
        loads = self.steady_loads(model, state)
        if self.line.tables is None:
            return np.zeros(self.node_ids.shape[0], dtype=int)
        panel = self._panel_index(np.arange(self.node_ids.shape[0]))
        return self.line.tables.mach_clamped(np.real(loads.mach), panel).sum(axis=1)


class RigidBladeLiftingLine(_PanelGroup):
    """Panel loads on rigid blade bodies: panel points, chords and normals in each node's reference triad."""

    def __init__(self, node_ids, node_positions, line: LiftingLine, points, chords, normals, spans):
        self.node_ids = np.asarray(node_ids, dtype=int).reshape(-1, 1)
        self.scalar_ids = np.zeros((self.node_ids.shape[0], 0), dtype=int)
        self.arms = points - np.asarray(node_positions)[:, None, :]      # (N, P, 3) panel point minus node
        self.chords, self.normals, self.spans = chords, normals, spans
        self.panels_per_row = points.shape[1]
        self._init_common(line)

    def _widths(self, rows):
        return np.broadcast_to(self.line.widths_in, (rows.shape[0], self.panels_per_row))

    def _panel_index(self, rows):
        return np.broadcast_to(np.arange(self.panels_per_row), (rows.shape[0], self.panels_per_row))

    def _sections(self, kinematics, rows):
        rot = kinematics.rotations[:, 0]
        arm = np.einsum("bij,bpj->bpi", rot, self.arms[rows])
        points = kinematics.positions[:, 0, None] + arm
        velocity = kinematics.velocities[:, 0, None] + cross(kinematics.angular_velocities[:, 0, None], arm)
        chord = np.einsum("bij,bpj->bpi", rot, self.chords[rows])
        normal = np.einsum("bij,bpj->bpi", rot, self.normals[rows])
        span = np.einsum("bij,bj->bi", rot, self.spans[rows])[:, None]
        motion = None
        if self.line.unsteady:
            lam = kinematics.frame_orientations[:, 0]
            rates, accelerations = kinematics.frame_rates[:, 0], kinematics.frame_rate_derivatives[:, 0]
            omega = _apply(lam, rates[:, 3:])[:, None]
            alpha = _apply(lam, accelerations[:, 3:])[:, None]
            acceleration = (_apply(lam, accelerations[:, :3])[:, None] + cross(alpha, arm)
                            + cross(omega, cross(omega, arm)))
            motion = SectionMotion(np.broadcast_to(omega, arm.shape), acceleration, np.broadcast_to(alpha, arm.shape))
        return points, span, chord, normal, velocity, motion, self._panel_index(rows)

    def _generalized(self, kinematics, rows, points, forces, moments):
        arm = points - kinematics.positions[:, 0, None]
        return np.concatenate([forces.sum(axis=1), (cross(arm, forces) + moments).sum(axis=1)], axis=1)


class BeamLiftingLine(_PanelGroup):
    """Panel loads on beam elements: one row per panel (element index and xi of its center, width)."""

    def __init__(self, beams: fe.BeamElements, element_index, xi, widths_in, line: LiftingLine, rotation: int,
                 panel_index=None):
        self.beams = beams
        self.element_index = np.asarray(element_index, dtype=int)
        self.node_ids = beams.node_ids[self.element_index]
        self.scalar_ids = np.zeros((self.node_ids.shape[0], 0), dtype=int)
        self.xi = np.asarray(xi, dtype=float)
        self.widths_in = np.asarray(widths_in, dtype=float)
        self.panel_index = (np.zeros(self.xi.size, dtype=int) if panel_index is None
                            else np.asarray(panel_index, dtype=int))
        self.rotation = rotation
        self.panels_per_row = 1
        self._init_common(line)

    def _widths(self, rows):
        return self.widths_in[rows, None]

    def _panel_index(self, rows):
        return self.panel_index[rows, None]

    def _sections(self, kinematics, rows):
        point, triad, velocity, _ = self.beams.section_at(kinematics, self.xi[rows], self.element_index[rows])
        # section triad: span, chord toward the leading edge, span x chord; the lift side at a positive angle
        # of attack is upstream at zero pitch, -s (span x chord)
        span, chord, normal = triad[..., 0], triad[..., 1], -self.rotation * triad[..., 2]
        motion = None
        if self.line.unsteady:
            n, _ = shape_functions(self.xi[rows])
            lam = kinematics.frame_orientations
            rates, accelerations = kinematics.frame_rates, kinematics.frame_rate_derivatives

            def interpolated(nodal):                       # frame-relative nodal vectors, turned and interpolated
                return np.einsum("ba,bai->bi", n, _apply(lam, nodal))[:, None]

            motion = SectionMotion(interpolated(rates[..., 3:]), interpolated(accelerations[..., :3]),
                                   interpolated(accelerations[..., 3:]))
        return (point[:, None], span[:, None], chord[:, None], normal[:, None], velocity[:, None], motion,
                self._panel_index(rows))

    def _generalized(self, kinematics, rows, points, forces, moments):
        return self.beams.distribute(self.xi[rows], forces[:, 0], moments[:, 0])
