"""The elastic blade reduced to its rotating modes (CAMRAD II style): d = d_0 + collective e_f + Phi q, with e_f
the rigid feathering of the cuff/blade, Phi the lowest flap, lag and torsion modes of the beam model and d_0 the
deflection the basis is taken about (zero for the reference basis; the last trim's when the basis follows it).

The coordinates q are modal amplitudes (each mode scaled to a largest nodal displacement of 1 in or rotation
of 1 rad); the kinematics stay those of the nonlinear beam model (beam.py) evaluated at d, so the trim
carries the nonlinear structural loads projected on the modes and the linearization the second-order terms.

How the basis follows the collective (`numerics.modal.mode_basis`):
- "trim": the modes are those about the trimmed, deflected state (hub and swashplate held, centrifugal in,
  Coriolis out), found by iterating: modes about a state, trim on them (starting exactly at that state),
  modes about the new trim, until the trim moves the state by less than MODE_BASIS_TOLERANCE;
- "reference": one basis per sub-case, the modes of the undeflected blade at zero collective; the collective
  enters as the rigid feathering reference, the rest as nonlinear loads projected on that basis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from cases import SubCase

from .beam import CUFF_BLADE, BeamBlade, deformed_tangent
from .kinematics import complex_jacobian, rotation_angle_vector
from .modes import BladeModes, blade_modes

if TYPE_CHECKING:
    from .trim import Trim

MODE_BASIS_TOLERANCE = 1e-3
"""Largest change of a nodal displacement (in) or rotation (rad) that a trim on a new basis may make for the
basis to count as the modes about the trimmed state. The trim state is carried exactly by the offset d_0, so
the basis only sets the subspace of the perturbations: on Fig. 7 at 150 kt, stopping at 1e-5 (two bases per
speed) instead of 1e-9 changes the roots below 40 Hz by 1.2e-8 relative (measured)."""
MODE_BASIS_ITERATIONS = 8


@dataclass(frozen=True)
class ModalBlade:
    """The modal blade (blade.Blade interface): beam is the beam model in coordinates y = (1, collective, q)."""

    beam: BeamBlade
    modes: BladeModes
    chord_in: float
    twist_075_rad: float

    @property
    def dof_names(self) -> tuple[str, ...]:
        count: dict[str, int] = {}
        names = []
        for family in self.modes.family:
            count[family] = count.get(family, 0) + 1
            names.append(f"{family}_{count[family]}")
        return tuple(names)

    @property
    def dof_is_translation(self) -> tuple[bool, ...]:
        return tuple(f != "torsion" for f in self.modes.family)

    @property
    def n_dof(self) -> int:
        return len(self.modes.family)

    @property
    def mass(self) -> np.ndarray:
        return self.beam.mass

    @property
    def aero_width(self) -> np.ndarray:
        return self.beam.aero_width

    def coordinates(self, q, collective) -> np.ndarray:
        """y = (1, collective, q) of the beam model."""
        shape = np.shape(q)[:-1]
        dtype = np.result_type(q, float)
        fixed = np.stack([np.ones(shape), np.broadcast_to(np.asarray(collective, float), shape)], -1).astype(dtype)
        return np.concatenate([fixed, q], -1)

    def nodal(self, q: np.ndarray, collective: float) -> np.ndarray:
        """Nodal coordinates d of the beam model at (q, collective)."""
        return self.beam.basis @ self.coordinates(q, collective)

    def rest(self, collective: float) -> np.ndarray:
        return np.zeros(self.n_dof)

    def points(self, q, collective):
        return self.beam.points(self.coordinates(q, collective))

    def spring_energy(self, q, tilt, collective):
        return self.beam.spring_energy(self.coordinates(q, collective), tilt, collective)

    def springs_at_rest(self, q, collective) -> ModalBlade:
        return replace(self, beam=self.beam.springs_at_rest(self.coordinates(q, collective), collective))

    def _rotation_rows(self, q, collective, station) -> np.ndarray:
        """Angular increment of a station's section about its own (deformed) span axis per unit q: the axial
        vector of dT T^T (blade-frame axes) along the triad's first column, (n,)."""
        T = self.beam.triad_at(self.coordinates(q, collective), station)
        dT = complex_jacobian(lambda x: self.beam.triad_at(self.coordinates(x, collective), station), q)
        w = np.einsum("ijn,kj->nik", dT, T)
        return np.stack([w[:, 2, 1], w[:, 0, 2], w[:, 1, 0]], -1) @ T[:, 0]

    def named_rows(self, q, collective) -> dict[str, np.ndarray]:
        at = self.beam.measure
        tip = complex_jacobian(lambda x: self.beam.axis_at(self.coordinates(x, collective), at["tip"]), q)
        mid = complex_jacobian(lambda x: self.beam.axis_at(self.coordinates(x, collective), at["mid"]), q)
        pitch = self._rotation_rows(q, collective, at["horn"])
        return dict(flap=tip[2], lag=-tip[1], pitch=pitch, flap_mid=mid[2], lag_mid=-mid[1],
                    twist=self._rotation_rows(q, collective, at["tip"]) - pitch)

    def trim_outputs(self, q, collective) -> dict[str, float]:
        at = self.beam.measure
        y = self.coordinates(q, collective)
        # pitch about the (coned) pitch axis: the chord in the blade's own frame
        chord = self.beam.stations.mount.rotation.T @ self.beam.triad_at(y, at["pitch075"])[:, 1]
        stations = self.beam.stations
        undeformed = stations.mount.positions(np.array([stations.x[at["tip"]], 0.0, 0.0]))
        tip = self.beam.axis_at(y, at["tip"]) - undeformed
        tangent = deformed_tangent(self.beam, y, at["tip"])
        relative = np.swapaxes(self.beam.triad_at(y, at["horn"]), -1, -2) @ self.beam.triad_at(y, at["tip"])
        twist = rotation_angle_vector(relative)[0] - self.beam.stations.twist[at["tip"]]
        return dict(pitch_075_rad=float(math.atan2(chord[2], chord[1])), coning_deg=math.degrees(
            math.atan2(tangent[2], tangent[0])), tip_flap_in=float(tip[2]), tip_lag_in=float(-tip[1]),
            tip_twist_deg=math.degrees(float(twist)))


def feathering(beam: BeamBlade) -> np.ndarray:
    """Nodal coordinates of a unit rigid feathering of the cuff/blade (alpha = 1 on all its nodes)."""
    e = np.zeros(beam.mesh.n_dofs)
    e[beam.mesh.alpha_dofs(CUFF_BLADE)] = 1.0
    return e


def mode_counts(case: SubCase) -> dict[str, int]:
    num = case.numerics.modal
    return dict(flap=num.flap_modes, lag=num.lag_modes, torsion=num.torsion_modes)


def modal_blade(case: SubCase, beam: BeamBlade, state: np.ndarray, collective: float) -> ModalBlade:
    """The modal blade on the modes about the nodal state d (swashplate at `collective`), with q = 0 at d."""
    r = case.model.rotor
    omega = case.model.operating.rotor_speed_rpm * 2 * math.pi / 60.0
    modes = blade_modes(beam, state, collective, omega, mode_counts(case))
    e_f = feathering(beam)
    basis = np.column_stack([state - collective * e_f, e_f, modes.shapes])
    return ModalBlade(beam=beam.project(basis), modes=modes, chord_in=r.chord_in,
                      twist_075_rad=math.radians(r.twist_at_75_percent_deg))


def reference_blade(case: SubCase, beam: BeamBlade) -> ModalBlade:
    """The modal blade on the modes of the undeflected blade at zero collective."""
    return modal_blade(case, beam, np.zeros(beam.mesh.n_dofs), 0.0)


def project_state(blade: ModalBlade, state: np.ndarray, collective: float) -> np.ndarray:
    """Modal coordinates closest (in the kinetic-energy norm) to a nodal state at a collective."""
    M = blade.modes.mass_matrix
    phi = blade.modes.shapes
    rest = blade.nodal(np.zeros(blade.n_dof), collective)
    return np.linalg.solve(phi.T @ M @ phi, phi.T @ M @ (state - rest))


@dataclass(frozen=True)
class ElasticTrim:
    """A trim on the modal blade and the blade it was found on (its modes about that trim for "trim")."""

    trim: Trim
    blade: ModalBlade
    state: np.ndarray          # nodal coordinates of the trimmed blade
    bases: int                 # mode bases computed for this trim (0 for the reference basis)


def trim_on_modes(model, case: SubCase, speed: float, start_state: np.ndarray, start_collective: float,
                  start_inflow: float, blade: ModalBlade, jacobian: np.ndarray | None = None) -> ElasticTrim:
    """Zero-torque trim (or the vacuum equilibrium) of the modal blade starting on `blade`'s basis (the last
    speed's); with numerics.modal.mode_basis = "trim" the basis then follows the trim (modes about the trimmed
    state, iterated), with "reference" it stays the reference basis."""
    from .trim import solve_trim, unknowns

    num = case.numerics.modal
    follow = num.mode_basis == "trim"
    state, collective = start_state, start_collective
    bases = 0
    for _ in range(MODE_BASIS_ITERATIONS):
        on_blade = model.with_blade(blade)
        start = unknowns(on_blade, speed, num.trim_max_harmonic, project_state(blade, state, collective),
                         collective, start_inflow)
        trim = solve_trim(on_blade, speed, num.trim_max_harmonic, num.trim_azimuths, num.trim_tolerance,
                          num.trim_max_iterations, initial=start, jacobian=jacobian)
        jacobian = trim.jacobian          # nearby bases have nearly the same coordinates: it steers the next trim
        new_state = blade.nodal(trim.q_mean, trim.collective_rad)
        if not trim.converged or not follow:
            return ElasticTrim(trim=trim, blade=blade, state=new_state, bases=bases)
        change = float(np.max(np.abs(new_state - state)))
        state, collective, start_inflow = new_state, trim.collective_rad, trim.inflow_in_per_s
        if bases and change < MODE_BASIS_TOLERANCE:
            return ElasticTrim(trim=trim, blade=blade, state=new_state, bases=bases)
        blade = modal_blade(case, model.beam, state, collective)
        bases += 1
    failed = replace(trim, status=f"failed: mode basis not converged in {MODE_BASIS_ITERATIONS} bases "
                                  f"(last change {change:.1e})")
    return ElasticTrim(trim=failed, blade=blade, state=state, bases=bases)
