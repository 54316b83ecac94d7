"""Geometrically exact (Simo-Reissner) three-node beam elements, vectorized over elements.

Formulation choice: geometrically exact, shear-deformable (Timoshenko) beam,
with quadratic interpolation on three nodes (end, middle, end). Large
rotations are exact: nodal triads are rotation matrices updated
multiplicatively, and the rotation field inside an element is interpolated
objectively (Crisfield and Jelenic 1999): with the middle node's triad R_r as
reference, local rotation vectors psi_a = log(R_r^T R_a) are interpolated,
Lambda(s) = R_r exp(psi(s)). Section strains (material):

    Gamma = Lambda^T r' - Gamma_0          (extension, two shears)
    K     = J_r(psi) psi' - K_0            (torsion, flap and chord curvature)

with Gamma_0, K_0 those of the reference configuration, which carries
built-in twist and curvature through the nodal triads and is stress free.
Stiffness is integrated with 2 Gauss points (reduced, which removes shear
locking), inertia with 3 (exact for the quadratic translational mass).

Shear stiffness defaults to the axial stiffness (a solid isotropic section
has GA of about 0.4 EA): for a slender beam that is effectively shear-rigid,
the Euler-Bernoulli limit, since shear adds a relative tip deflection of
3 EI / (GA L^2) = 3 (r / L)^2 with r the radius of gyration. A shear
stiffness far above EA would add nothing physical but would slow Newton
(stiff, strongly nonlinear shear response to large rotation increments) and
cost precision (bending obtained from near-cancelling shear terms).

Section axes: x along the reference line, y chordwise, z flapwise (normal to
the chord). Section stiffness is given about the elastic axis, offset
(elastic_axis_offset_chord, elastic_axis_offset_flap) from the reference
line; mass about the section centre of mass at its own offset. Flap inertia
is the section mass moment about the chord line (integral of rho z^2), chord
inertia about the thickness axis (integral of rho y^2); their sum is the
polar inertia.

Inertia: each mass quadrature point is a rigid section (inertia.py) whose
translation and rotation are interpolated from the nodes, and whose
angular velocity and acceleration are interpolated from the nodal ones
(Simo and Vu-Quoc 1988); its d'Alembert loads are distributed back with the
shape functions. The nodes' inertial kinematics include any frame rotation,
so centrifugal stiffening and softening, Coriolis coupling and the
propeller moment come from the formulation itself.

Consistent units of the user's choice throughout.
"""

from dataclasses import dataclass, fields

import numpy as np

from solver_fem.fe.differentiation import ForceTerm
from solver_fem.fe.inertia import rigid_mass_kinetic_energy, rigid_mass_wrench
from solver_fem.fe.kinematics import FrameBlock
from solver_fem.fe.rotations import exp_and_right_jacobian, exp_map, log_map, rotation_about_axis, skew
from solver_fem.fe.strain_energy import StrainEnergy

_STIFFNESS_POINTS = np.array([-1.0, 1.0]) / np.sqrt(3.0)
_STIFFNESS_WEIGHTS = np.array([1.0, 1.0])
STIFFNESS_POINT_COUNT = _STIFFNESS_POINTS.size
_STIFFNESS_FIELDS = ("axial_stiffness", "torsion_stiffness", "flap_bending_stiffness", "chord_bending_stiffness",
                     "chord_shear_stiffness", "flap_shear_stiffness")
_MASS_POINTS = np.array([-np.sqrt(0.6), 0.0, np.sqrt(0.6)])
_MASS_WEIGHTS = np.array([5.0, 8.0, 5.0]) / 9.0


def stiffness_point_fractions():
    """Where each element's stiffness points lie, as fractions (0..1) of its length from its first node
    (for a straight element with its middle node at mid-length): sample a varying section there."""
    return 0.5 * (1.0 + _STIFFNESS_POINTS)


def _shape_functions(xi):
    """Quadratic Lagrange shape functions and their xi-derivatives, nodes at xi = -1, 0, 1."""
    n = np.stack([0.5 * xi * (xi - 1.0), 1.0 - xi * xi, 0.5 * xi * (xi + 1.0)], axis=-1)
    dn = np.stack([xi - 0.5, -2.0 * xi, xi + 0.5], axis=-1)
    return n, dn


@dataclass
class BeamSection:
    """Section properties of each element (arrays broadcast to (n_elements,)).

    Stiffnesses: axial EA, torsion GJ, flap bending EI (curvature about the
    chord axis y), chord bending EI (about z), shear GA (None: equal to EA,
    see the module docstring). A stiffness may also be given at each
    element's stiffness points, shape (n_elements, STIFFNESS_POINT_COUNT),
    for a section that varies along the element (a tapered flexure): the
    quadrature then samples it there (see stiffness_point_fractions).
    Inertia per unit length: mass, flap and chord mass moments
    about the centre of mass. Offsets from the reference line, in section
    axes (y chordwise, z flapwise).
    """

    axial_stiffness: np.ndarray
    torsion_stiffness: np.ndarray
    flap_bending_stiffness: np.ndarray
    chord_bending_stiffness: np.ndarray
    mass_per_length: np.ndarray
    flap_inertia_per_length: np.ndarray = 0.0
    chord_inertia_per_length: np.ndarray = 0.0
    chord_shear_stiffness: np.ndarray | None = None
    flap_shear_stiffness: np.ndarray | None = None
    center_of_mass_offset_chord: np.ndarray = 0.0
    center_of_mass_offset_flap: np.ndarray = 0.0
    elastic_axis_offset_chord: np.ndarray = 0.0
    elastic_axis_offset_flap: np.ndarray = 0.0

    def broadcast(self, n_elements):
        """A copy with every property an array of length n_elements (shear None kept); stiffnesses given
        per stiffness point keep their (n_elements, STIFFNESS_POINT_COUNT) shape."""
        values = {}
        for f in fields(self):
            value = getattr(self, f.name)
            if value is None:
                values[f.name] = None
                continue
            value = np.asarray(value, float)
            per_point = f.name in _STIFFNESS_FIELDS and value.ndim == 2
            if per_point and value.shape != (n_elements, STIFFNESS_POINT_COUNT):
                raise ValueError(f"beam section {f.name} per stiffness point must be ({n_elements}, "
                                 f"{STIFFNESS_POINT_COUNT}), got {value.shape}")
            values[f.name] = value.copy() if per_point else np.broadcast_to(value, (n_elements,)).copy()
        for name in _STIFFNESS_FIELDS:
            if values[name] is not None and np.any(values[name] <= 0.0):
                raise ValueError(f"beam section {name} must be positive, got {values[name]}")
        for name in ("mass_per_length", "flap_inertia_per_length", "chord_inertia_per_length"):
            if np.any(values[name] < 0.0):
                raise ValueError(f"beam section {name} must be non-negative, got {values[name]}")
        return BeamSection(**values)


def beam_nodes(model, start, end, n_elements, chord_direction=(0.0, 1.0, 0.0), twist_rad=None, frame=0):
    """Add the 2 n + 1 equally spaced nodes of a straight beam; returns their ids.

    Node triads: x along the beam, y along chord_direction (made orthogonal
    to x), then turned about x by twist_rad(fraction along the beam) (a
    callable, or None for no twist). Element k uses nodes [2k, 2k+1, 2k+2].
    """
    start, end = np.asarray(start, float), np.asarray(end, float)
    fraction = np.linspace(0.0, 1.0, 2 * n_elements + 1)
    positions = start + fraction[:, None] * (end - start)
    x_axis = (end - start) / np.linalg.norm(end - start)
    y_axis = np.asarray(chord_direction, float) - np.dot(chord_direction, x_axis) * x_axis
    y_axis /= np.linalg.norm(y_axis)
    untwisted = np.stack([x_axis, y_axis, np.cross(x_axis, y_axis)], axis=1)
    twist = np.zeros_like(fraction) if twist_rad is None else np.asarray(twist_rad(fraction), float)
    rotations = rotation_about_axis(np.broadcast_to(x_axis, positions.shape), twist) @ untwisted
    return model.add_nodes(positions, rotations, frame=frame)


def element_connectivity(node_ids):
    """(n_elements, 3) connectivity of a chain of 2 n + 1 beam nodes from beam_nodes."""
    node_ids = np.asarray(node_ids)
    first = node_ids[0:-1:2]
    return np.stack([first, node_ids[1::2], node_ids[2::2]], axis=1)


class BeamElements:
    """A group of three-node geometrically exact beam elements.

    node_ids (n_elements, 3): end, middle, end; section: BeamSection. The
    model's reference node positions and triads define the stress-free
    geometry (including twist).
    """

    def __init__(self, model, node_ids, section):
        self.node_ids = np.atleast_2d(np.asarray(node_ids, dtype=int))
        if self.node_ids.shape[1] != 3:
            raise ValueError(f"beam elements need three nodes each (end, middle, end), got {self.node_ids.shape}")
        n_elements = self.node_ids.shape[0]
        self.scalar_ids = np.zeros((n_elements, 0), dtype=int)
        self.section = section.broadcast(n_elements)
        positions = model.reference_positions[self.node_ids]
        rotations = model.reference_rotations[self.node_ids]

        self._n_k, self._dn_k = _shape_functions(_STIFFNESS_POINTS)
        self._n_m, dn_m = _shape_functions(_MASS_POINTS)
        # Arc-length metric |dr0/dxi| at each quadrature point, (n_elements, n_points).
        self._metric_k = np.linalg.norm(np.einsum("ga,eai->egi", self._dn_k, positions), axis=-1)
        self._metric_m = np.linalg.norm(np.einsum("ga,eai->egi", dn_m, positions), axis=-1)
        self.length = 2.0 * self._metric_k.mean(axis=1)

        # The reference configuration is stress free: measure its strains
        # (built-in twist and curvature) with a zero offset, then subtract them.
        self._reference_strain = np.zeros((n_elements, 6 * len(_STIFFNESS_POINTS)))
        self._reference_strain = self._strain(positions, rotations, np.arange(n_elements))
        self._elastic = StrainEnergy(self._strain, self._quadrature_stiffness(), linear_in_positions=True)
        self.terms = [self._elastic.as_term(), ForceTerm(self._inertial_forces, True, True)]

    # ----- stiffness ----------------------------------------------------
    def _section_stiffness(self):
        """6x6 section stiffness about the reference line at each stiffness point, (n_elements, n_points, 6, 6)."""
        s = self.section
        n_elements = s.mass_per_length.shape[0]

        def at_points(value):
            return np.broadcast_to(value.reshape(n_elements, -1), (n_elements, STIFFNESS_POINT_COUNT))

        chord_shear = s.axial_stiffness if s.chord_shear_stiffness is None else s.chord_shear_stiffness
        flap_shear = s.axial_stiffness if s.flap_shear_stiffness is None else s.flap_shear_stiffness
        diagonal = np.stack([at_points(v) for v in (s.axial_stiffness, chord_shear, flap_shear, s.torsion_stiffness,
                                                     s.flap_bending_stiffness, s.chord_bending_stiffness)], axis=-1)
        at_elastic_axis = diagonal[..., None] * np.eye(6)
        # Strains at the elastic axis e from reference-line strains:
        # Gamma_e = Gamma + K x e = Gamma - skew(e) K, K_e = K.
        offset = np.stack([np.zeros_like(s.elastic_axis_offset_chord), s.elastic_axis_offset_chord,
                           s.elastic_axis_offset_flap], axis=-1)
        transfer = np.broadcast_to(np.eye(6), (n_elements, 6, 6)).copy()
        transfer[:, :3, 3:] = -skew(offset)
        transfer = transfer[:, None]
        return np.swapaxes(transfer, -1, -2) @ at_elastic_axis @ transfer

    def _quadrature_stiffness(self):
        """Block-diagonal stiffness over all quadrature-point strains, weights included."""
        section = self._section_stiffness()
        n_points = len(_STIFFNESS_POINTS)
        weight = _STIFFNESS_WEIGHTS[None, :] * self._metric_k
        blocks = np.einsum("eg,gh,egij->egihj", weight, np.eye(n_points), section)
        return blocks.reshape(section.shape[0], 6 * n_points, 6 * n_points)

    def _rotation_field(self, rotations, shape):
        """Reference triad, nodal local rotation vectors, and psi at quadrature points."""
        reference = rotations[:, 1]
        # The middle node is the reference: its local rotation is zero.
        ends = log_map(np.swapaxes(reference, -1, -2)[:, None] @ rotations[:, ::2])
        local = np.stack([ends[:, 0], np.zeros_like(ends[:, 0]), ends[:, 1]], axis=1)
        return reference, local, np.einsum("ga,bai->bgi", shape, local)

    def _strain(self, positions, rotations, element_index, time_s=0.0):
        """Section strains (Gamma, K) at the stiffness points, flattened (batch, 6 * n_points)."""
        metric = self._metric_k[element_index][..., None]
        reference, local, psi = self._rotation_field(rotations, self._n_k)
        psi_prime = np.einsum("ga,bai->bgi", self._dn_k, local) / metric
        r_prime = np.einsum("ga,bai->bgi", self._dn_k, positions) / metric
        turn, jacobian = exp_and_right_jacobian(psi)
        section_triad = reference[:, None] @ turn
        gamma = np.einsum("bgji,bgj->bgi", section_triad, r_prime)
        curvature = np.einsum("bgij,bgj->bgi", jacobian, psi_prime)
        strain = np.concatenate([gamma, curvature], axis=-1).reshape(gamma.shape[0], -1)
        return strain - self._reference_strain[element_index]

    # ----- inertia ------------------------------------------------------
    def _mass_properties(self, element_index):
        s = self.section
        mass = s.mass_per_length[element_index]
        offset = np.stack([np.zeros_like(mass), s.center_of_mass_offset_chord[element_index],
                           s.center_of_mass_offset_flap[element_index]], axis=-1)
        flap, chord = s.flap_inertia_per_length[element_index], s.chord_inertia_per_length[element_index]
        inertia = np.stack([flap + chord, flap, chord], axis=-1)[..., None] * np.eye(3)
        return mass[:, None], offset[:, None], inertia[:, None]

    def _mass_point_kinematics(self, kinematics):
        n = self._n_m
        reference, _, psi = self._rotation_field(kinematics.rotations, n)

        def interpolate(nodal):
            return np.einsum("ga,bai->bgi", n, nodal)

        return (reference[:, None] @ exp_map(psi), interpolate(kinematics.angular_velocities),
                interpolate(kinematics.angular_accelerations), interpolate(kinematics.accelerations),
                interpolate(kinematics.velocities))

    def _inertial_forces(self, kinematics, element_index):
        triad, omega, alpha, acceleration, _ = self._mass_point_kinematics(kinematics)
        mass, offset, inertia = self._mass_properties(element_index)
        force, moment = rigid_mass_wrench(triad, omega, alpha, acceleration, mass, offset, inertia)
        weight = (_MASS_WEIGHTS[None, :] * self._metric_m[element_index])[..., None]
        nodal_force = np.einsum("ga,bgi->bai", self._n_m, weight * force)
        nodal_moment = np.einsum("ga,bgi->bai", self._n_m, weight * moment)
        return np.concatenate([nodal_force, nodal_moment], axis=-1).reshape(force.shape[0], -1)

    # ----- results --------------------------------------------------------
    def section_resultants(self, model, state):
        """Stress resultants at the stiffness points, (n_elements, 2, 6), in section axes.

        (axial force, chord shear, flap shear, torque, flap moment, chord
        moment) about the reference line, from C (strain): the internal
        forces of the section at xi = -1/sqrt(3), +1/sqrt(3) of each element.
        """
        elements = np.arange(self.node_ids.shape[0])
        kinematics = FrameBlock.gather(model, state, self).to_inertial(elements, with_rates=False)
        strain = self._strain(kinematics.positions, kinematics.rotations, elements).reshape(len(elements), -1, 6)
        return np.einsum("egij,egj->egi", self._section_stiffness(), strain)

    def stiffness_point_positions(self):
        """Reference arc length of each stiffness point from the element's first node, (n_elements, 2)."""
        return 0.5 * self.length[:, None] * (1.0 + _STIFFNESS_POINTS[None, :])

    # ----- points along an element (for loads such as aerodynamics) ------
    def section_at(self, kinematics, xi):
        """Inertial (position, triad, velocity, angular velocity) at xi in [-1, 1] of each batch row.

        kinematics are the inertial kinematics of this group's elements (one
        row per element, as an element function receives them); xi is a
        scalar or one value per row. Interpolated as the inertia is:
        position and velocity with the shape functions, the triad
        objectively, the angular velocity with the shape functions.
        """
        xi = np.broadcast_to(np.asarray(xi, float), kinematics.positions.shape[:1])
        n, _ = _shape_functions(xi)
        reference, local, _ = self._rotation_field(kinematics.rotations, np.zeros((1, 3)))
        psi = np.einsum("ba,bai->bi", n, local)
        triad = reference @ exp_map(psi)

        def interpolate(nodal):
            return np.einsum("ba,bai->bi", n, nodal)

        velocity = None if kinematics.velocities is None else interpolate(kinematics.velocities)
        omega = None if kinematics.angular_velocities is None else interpolate(kinematics.angular_velocities)
        return interpolate(kinematics.positions), triad, velocity, omega

    @staticmethod
    def distribute(xi, force, moment):
        """Nodal generalized forces (batch, 18) of a force and moment applied at xi on the reference line.

        Work-consistent with the section interpolation (dX = sum N_a dX_a,
        dtheta = sum N_a dtheta_a): node a receives N_a(xi) times each.
        """
        n, _ = _shape_functions(np.broadcast_to(np.asarray(xi, float), force.shape[:1]))
        nodal = np.concatenate([n[:, :, None] * force[:, None, :], n[:, :, None] * moment[:, None, :]], axis=-1)
        return nodal.reshape(force.shape[0], -1)

    # ----- energies -------------------------------------------------------
    def strain_energy(self, kinematics, element_index):
        return self._elastic.energy(kinematics, element_index)

    def kinetic_energy(self, kinematics, element_index):
        triad, omega, _, _, velocity = self._mass_point_kinematics(kinematics)
        mass, offset, inertia = self._mass_properties(element_index)
        density = rigid_mass_kinetic_energy(triad, omega, velocity, mass, offset, inertia)
        return np.sum(_MASS_WEIGHTS[None, :] * self._metric_m[element_index] * density, axis=1)



class BeamPointLoads:
    """Forces and moments applied at points along beam elements (element index, xi in [-1, 1]).

    forces, moments (n, 3): in the element's frame coordinates (dead), or in
    the section triad at the point (follower=True, e.g. section airloads in
    the section's own axes); applied at the reference line. load_factor
    scales them (the static solver ramps it).
    """

    def __init__(self, beam, element_index, xi, forces=None, moments=None, follower=False):
        element_index = np.atleast_1d(np.asarray(element_index, dtype=int))
        n = element_index.shape[0]
        self.beam = beam
        self.element_index = element_index
        self.node_ids = beam.node_ids[element_index]
        self.scalar_ids = np.zeros((n, 0), dtype=int)
        self.xi = np.broadcast_to(np.asarray(xi, float), (n,)).copy()
        if np.any(np.abs(self.xi) > 1.0):
            raise ValueError("xi must lie in [-1, 1] (element ends)")
        self.forces = np.zeros((n, 3)) if forces is None else np.asarray(forces, float).reshape(n, 3)
        self.moments = np.zeros((n, 3)) if moments is None else np.asarray(moments, float).reshape(n, 3)
        self.follower = follower
        self.load_factor = 1.0
        self.terms = [ForceTerm(self._applied, uses_rates=False, complex_analytic=True)]

    def _applied(self, kinematics, element_index):
        xi = self.xi[element_index]
        if self.follower:
            _, axes, _, _ = self.beam.section_at(kinematics, xi)
        else:
            axes = kinematics.frame_orientations[:, 0]
        force = np.einsum("bij,bj->bi", axes, self.forces[element_index])
        moment = np.einsum("bij,bj->bi", axes, self.moments[element_index])
        return -self.load_factor * self.beam.distribute(xi, force, moment)
