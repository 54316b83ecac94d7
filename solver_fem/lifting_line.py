"""The lifting line as fe element groups: quasi-steady panel loads (solver_fem.aero) on rigid or elastic blades.

DESIGN.md aerodynamics: 17 equal panels from the root cutout (the outer bearing, 7.5 in, for the elastic
blade) to the tip, loads at the panel centers on the pitch axis; the air velocity relative to the section is
(V + v) e_X minus the section's inertial velocity, its spanwise part removed; the section angle comes from the
section's own orientation, so on an elastic blade it includes the built-in twist, the elastic twist and the
local slopes of the deformed blade.

- `RigidBladeLiftingLine`: one row per blade body node; the panel points, chords and normals are fixed in the
  body and turn with it.
- `BeamLiftingLine`: one row per panel, on the three nodes of the beam element that holds the panel center;
  the section position, triad and velocity there come from the element's interpolation
  (`fe.BeamElements.section_at`) and the panel force goes back to the nodes with its shape functions.

Both are complex-analytic (aero.py's angle of attack is written without atan2), so fe differentiates them by
complex step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import solver_fem.fe as fe
from solver_fem.aero import LiftingLine
from solver_fem.fe.differentiation import ForceTerm
from solver_fem.fe.rotations import cross
from solver_fem.rotor_layout import E_X


@dataclass
class FlightCondition:
    """What the lifting line needs besides the state; the inflow is frozen in stability (DESIGN.md)."""

    airspeed_in_per_s: float = 0.0
    inflow_in_per_s: float = 0.0
    density_lb_s2_per_in4: float = 0.0
    enabled: bool = True

    def air_velocity(self, section_velocity):
        return (self.airspeed_in_per_s + self.inflow_in_per_s) * E_X - section_velocity


class RigidBladeLiftingLine:
    """Panel loads on rigid blade bodies: panel points, chords and normals in each node's reference triad."""

    def __init__(self, node_ids, node_positions, line: LiftingLine, points, chords, normals, spans):
        self.node_ids = np.asarray(node_ids, dtype=int).reshape(-1, 1)
        self.scalar_ids = np.zeros((self.node_ids.shape[0], 0), dtype=int)
        self.line = line
        self.arms = points - np.asarray(node_positions)[:, None, :]      # (N, P, 3) panel point minus node
        self.chords, self.normals, self.spans = chords, normals, spans
        self.flight = FlightCondition()
        self.terms = [ForceTerm(self._forces, uses_rates=True, complex_analytic=True, uses_rate_derivatives=False)]

    def panel_forces(self, kinematics, rows):
        """(panel points (b, P, 3), panel forces (b, P, 3)), inertial."""
        rot = kinematics.rotations[:, 0]
        arm = np.einsum("bij,bpj->bpi", rot, self.arms[rows])
        points = kinematics.positions[:, 0, None] + arm
        velocity = kinematics.velocities[:, 0, None] + cross(kinematics.angular_velocities[:, 0, None], arm)
        chord = np.einsum("bij,bpj->bpi", rot, self.chords[rows])
        normal = np.einsum("bij,bpj->bpi", rot, self.normals[rows])
        span = np.einsum("bij,bj->bi", rot, self.spans[rows])[:, None]
        f = self.flight
        per_length = self.line.section_forces(f.air_velocity(velocity), chord, normal, span, f.density_lb_s2_per_in4)
        return points, per_length * self.line.widths_in[None, :, None]

    def _forces(self, kinematics, rows):
        if not self.flight.enabled:
            return np.zeros((rows.shape[0], 6))
        points, forces = self.panel_forces(kinematics, rows)
        arm = points - kinematics.positions[:, 0, None]
        return -np.concatenate([forces.sum(axis=1), cross(arm, forces).sum(axis=1)], axis=1)


class BeamLiftingLine:
    """Panel loads on beam elements: one row per panel (element index and xi of its center, width)."""

    def __init__(self, beams: fe.BeamElements, element_index, xi, widths_in, line: LiftingLine, rotation: int):
        self.beams = beams
        self.element_index = np.asarray(element_index, dtype=int)
        self.node_ids = beams.node_ids[self.element_index]
        self.scalar_ids = np.zeros((self.node_ids.shape[0], 0), dtype=int)
        self.xi = np.asarray(xi, dtype=float)
        self.widths_in = np.asarray(widths_in, dtype=float)
        self.line = line
        self.rotation = rotation
        self.flight = FlightCondition()
        self.terms = [ForceTerm(self._forces, uses_rates=True, complex_analytic=True, uses_rate_derivatives=False)]

    def panel_forces(self, kinematics, rows):
        """(panel points (b, 1, 3), panel forces (b, 1, 3)), inertial."""
        point, triad, velocity, _ = self.beams.section_at(kinematics, self.xi[rows], self.element_index[rows])
        # section triad: span, chord toward the leading edge, span x chord; the lift side at a positive angle
        # of attack is upstream at zero pitch, -s (span x chord)
        span, chord, normal = triad[..., 0], triad[..., 1], -self.rotation * triad[..., 2]
        f = self.flight
        per_length = self.line.section_forces(f.air_velocity(velocity), chord, normal, span, f.density_lb_s2_per_in4)
        return point[:, None], (per_length * self.widths_in[rows, None])[:, None]

    def _forces(self, kinematics, rows):
        if not self.flight.enabled:
            return np.zeros((rows.shape[0], 18))
        _, forces = self.panel_forces(kinematics, rows)
        return -self.beams.distribute(self.xi[rows], forces[:, 0], np.zeros_like(forces[:, 0]))
