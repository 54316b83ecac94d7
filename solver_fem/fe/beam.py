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
from solver_fem.fe.rotations import (
    _even_factors,
    cross,
    exp_and_right_jacobian,
    exp_map,
    inverse_left_jacobian_factor,
    jacobian_derivative_factors,
    log_map,
    rotation_about_axis,
    skew,
)
from solver_fem.fe.strain_energy import StrainEnergy

_STIFFNESS_POINTS = np.array([-1.0, 1.0]) / np.sqrt(3.0)
_STIFFNESS_WEIGHTS = np.array([1.0, 1.0])
STIFFNESS_POINT_COUNT = _STIFFNESS_POINTS.size
_STIFFNESS_FIELDS = ("axial_stiffness", "torsion_stiffness", "flap_bending_stiffness", "chord_bending_stiffness",
                     "chord_shear_stiffness", "flap_shear_stiffness")
_MASS_POINTS = np.array([-np.sqrt(0.6), 0.0, np.sqrt(0.6)])
_MASS_WEIGHTS = np.array([5.0, 8.0, 5.0]) / 9.0


def _jacobian_factors(psi):
    """sin(t)/t, c1 = (1 - cos t)/t^2, c2 = (t - sin t)/t^3 at rotation vectors psi."""
    return _even_factors(np.sum(psi * psi, axis=-1))


def stiffness_point_fractions():
    """Where each element's stiffness points lie, as fractions (0..1) of its length from its first node
    (for a straight element with its middle node at mid-length): sample a varying section there."""
    return 0.5 * (1.0 + _STIFFNESS_POINTS)


def shape_functions(xi):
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
    geometry (including twist). section_triads (n_elements, 3, 3, 3), if
    given, are the section triads at each element's nodes in the reference
    configuration where they differ from the nodes' triads: a node shared by
    elements whose sections meet at an angle (a rigid joint with a jump in
    built-in twist, a flexure clamped to a hub) carries each element's own
    section orientation, fixed to the node (Lambda_a = R_a R_a0^T triad_a).
    """

    def __init__(self, model, node_ids, section, section_triads=None):
        self.node_ids = np.atleast_2d(np.asarray(node_ids, dtype=int))
        if self.node_ids.shape[1] != 3:
            raise ValueError(f"beam elements need three nodes each (end, middle, end), got {self.node_ids.shape}")
        n_elements = self.node_ids.shape[0]
        self.scalar_ids = np.zeros((n_elements, 0), dtype=int)
        self.section = section.broadcast(n_elements)
        positions = model.reference_positions[self.node_ids]
        rotations = model.reference_rotations[self.node_ids]
        self._section_offsets = None
        if section_triads is not None:
            section_triads = np.asarray(section_triads, float).reshape(n_elements, 3, 3, 3)
            self._section_offsets = np.swapaxes(rotations, -1, -2) @ section_triads

        self._n_k, self._dn_k = shape_functions(_STIFFNESS_POINTS)
        self._n_m, dn_m = shape_functions(_MASS_POINTS)
        # Arc-length metric |dr0/dxi| at each quadrature point, (n_elements, n_points).
        self._metric_k = np.linalg.norm(np.einsum("ga,eai->egi", self._dn_k, positions), axis=-1)
        self._metric_m = np.linalg.norm(np.einsum("ga,eai->egi", dn_m, positions), axis=-1)
        self.length = 2.0 * self._metric_k.mean(axis=1)

        # The reference configuration is stress free: measure its strains
        # (built-in twist and curvature) with a zero offset, then subtract them.
        self._reference_strain = np.zeros((n_elements, 6 * len(_STIFFNESS_POINTS)))
        self._reference_strain = self._strain(positions, rotations, np.arange(n_elements))
        self._elastic = StrainEnergy(self._strain, self._quadrature_stiffness(), linear_in_positions=True,
                                     jacobian=self._strain_jacobian, strain_and_jacobian=self._strain_and_jacobian,
                                     strain_and_transposed_jacobian=self._strain_and_transposed_jacobian)
        self.terms = [self._elastic.as_term(),
                      ForceTerm(self._inertial_forces, True, True, frame_tangents=self._inertia_tangents)]

    def set_stiffness(self, section):
        """Replace the section's stiffnesses (same elements, inertias kept; the reference stays stress free):
        for a continuation on stiffness, e.g. a softer shear to start a static iteration."""
        self.section = section.broadcast(self.section.mass_per_length.shape[0])
        self._elastic.stiffness = self._quadrature_stiffness()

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

    def _section_triads(self, rotations, element_index):
        """The element nodes' section triads (batch, 3, 3, 3) from the nodes' triads."""
        if self._section_offsets is None:
            return rotations
        return rotations @ self._section_offsets[np.asarray(element_index)]

    def _rotation_field(self, rotations, shape):
        """Reference triad, nodal local rotation vectors, and psi at quadrature points.

        The nodal part depends on the section triads alone: the last real one is remembered, so the
        stiffness, the inertia and a lifting line's sections at one configuration share it."""
        real = not np.iscomplexobj(rotations)
        remembered = self.__dict__.setdefault("_last_rotation_fields", {})      # by batch shape
        last = remembered.get(rotations.shape) if real else None
        if last is not None and np.array_equal(last[0], rotations):
            reference, local = last[1], last[2]
        else:
            if real:
                rotations = rotations.copy()
            reference = rotations[:, 1]
            # The middle node is the reference: its local rotation is zero.
            ends = log_map(np.swapaxes(reference, -1, -2)[:, None] @ rotations[:, ::2])
            local = np.stack([ends[:, 0], np.zeros_like(ends[:, 0]), ends[:, 1]], axis=1)
            if real:
                if len(remembered) > 4:
                    remembered.clear()
                remembered[rotations.shape] = (rotations, reference, local)
        return reference, local, np.einsum("ga,bai->bgi", shape, local)

    def _strain_fields(self, positions, rotations, element_index):
        """What the strain and its Jacobian share at the stiffness points: (metric, reference triad, nodal
        local rotations, psi, psi', r', exp(psi), J_r(psi))."""
        rotations = self._section_triads(rotations, element_index)
        metric = self._metric_k[element_index][..., None]
        reference, local, psi = self._rotation_field(rotations, self._n_k)
        psi_prime = np.einsum("ga,bai->bgi", self._dn_k, local) / metric
        r_prime = np.einsum("ga,bai->bgi", self._dn_k, positions) / metric
        turn, jacobian = exp_and_right_jacobian(psi)
        return metric, reference, local, psi, psi_prime, r_prime, turn, jacobian

    def _strain(self, positions, rotations, element_index, time_s=0.0):
        """Section strains (Gamma, K) at the stiffness points, flattened (batch, 6 * n_points)."""
        _, reference, _, _, psi_prime, r_prime, turn, jacobian = self._strain_fields(positions, rotations,
                                                                                   element_index)
        section_triad = reference[:, None] @ turn
        gamma = np.einsum("bgji,bgj->bgi", section_triad, r_prime)
        curvature = np.einsum("bgij,bgj->bgi", jacobian, psi_prime)
        strain = np.concatenate([gamma, curvature], axis=-1).reshape(gamma.shape[0], -1)
        return strain - self._reference_strain[element_index]

    def _strain_jacobian(self, positions, rotations, element_index, time_s=0.0):
        """B = d(strain)/dq (see _strain_and_jacobian)."""
        return self._strain_and_jacobian(positions, rotations, element_index, time_s)[1]

    def _strain_and_jacobian(self, positions, rotations, element_index, time_s=0.0):
        """(strain as _strain gives it, B = d(strain)/dq (batch, 6 * n_points, 18)) sharing one rotation field;
        B in closed form: q the element's node translations and spatial rotation increments (the fe
        convention), complex-analytic (so its own complex step gives the geometric stiffness exactly).

        With psi_a = log(R_r^T R_a) and w_a = R_r^T (dtheta_a - dtheta_r), dpsi_a = J_l(psi_a)^-1 w_a; the
        section's material rotation increment is Lambda^T dtheta_r + J_r(psi) dpsi, so
        dGamma = Lambda^T dr' + skew(Lambda^T r') (Lambda^T dtheta_r + J_r(psi) dpsi) and
        dK = J_r(psi) dpsi' + D J_r(psi)[dpsi] psi'.
        """
        metric, triad_t, gamma, jacobian, p_end, n_end, dn_end, h, strain = self._jacobian_parts(
            positions, rotations, element_index)
        # A_ga = sum_b N_gb d(dpsi_b)/d(dtheta_a): N_ga P_a at the ends, minus their sum at the middle
        a_end = np.einsum("ge,beij->bgeij", n_end, p_end)
        a_prime_end = np.einsum("bge,beij->bgeij", dn_end, p_end)
        a_all = np.stack([a_end[:, :, 0], -a_end.sum(axis=2), a_end[:, :, 1]], axis=2)         # (b, g, 3, 3, 3)
        a_prime = np.stack([a_prime_end[:, :, 0], -a_prime_end.sum(axis=2), a_prime_end[:, :, 1]], axis=2)
        material_turn = jacobian[:, :, None] @ a_all                                    # J_r A_ga
        material_turn[:, :, 1] += triad_t                                               # + Lambda^T at the middle node
        d_gamma_theta = skew(gamma)[:, :, None] @ material_turn
        d_gamma_x = triad_t[:, :, None] * (self._dn_k[None, :, :, None, None] / metric[..., None, None])
        d_kappa_theta = jacobian[:, :, None] @ a_prime + h[:, :, None] @ a_all
        batch, n_points = gamma.shape[:2]
        b = np.zeros((batch, n_points, 2, 3, 3, 2, 3), dtype=np.result_type(d_gamma_theta, d_gamma_x))
        b[:, :, 0, :, :, 0] = np.moveaxis(d_gamma_x, 2, 3)
        b[:, :, 0, :, :, 1] = np.moveaxis(d_gamma_theta, 2, 3)
        b[:, :, 1, :, :, 1] = np.moveaxis(d_kappa_theta, 2, 3)
        return strain, b.reshape(batch, 6 * n_points, 18)

    def _strain_and_transposed_jacobian(self, positions, rotations, element_index, time_s=0.0):
        """(strain, sigma -> B^T sigma): the force's product with _strain_and_jacobian's B taken term by term
        as matrix-vector products, B itself never formed. With sigma = (n, m) at each point,
        B^T sigma = sum_g [translations: N'_ga Lambda n; rotations: A_ga^T (J_r^T (n x Gamma) + H^T m)
        + A'_ga^T J_r^T m, plus Lambda (n x Gamma) at the middle node]."""
        metric, triad_t, gamma, jacobian, p_end, n_end, dn_end, h, strain = self._jacobian_parts(
            positions, rotations, element_index)
        dn = self._dn_k[None] / metric                                                   # (b, g, a)

        def transposed(stress):
            n, m = (stress.reshape(gamma.shape[:2] + (2, 3))[:, :, k] for k in (0, 1))
            w = cross(n, gamma)                                                          # skew(Gamma)^T n
            forces = np.einsum("bga,bgi->bai", dn, np.einsum("bgji,bgj->bgi", triad_t, n))   # N'_ga Lambda n
            j_m = np.einsum("bgji,bgj->bgi", jacobian, m)
            along = np.einsum("bgji,bgj->bgi", jacobian, w) + np.einsum("bgji,bgj->bgi", h, m)
            u = np.einsum("ge,bgi->bei", n_end, along) + np.einsum("bge,bgi->bei", dn_end, j_m)
            ends = np.einsum("beji,bej->bei", p_end, u)                                  # P_e^T u_e
            middle = np.einsum("bgji,bgj->bi", triad_t, w) - ends.sum(axis=1)
            moments = np.stack([ends[:, 0], middle, ends[:, 1]], axis=1)
            return np.stack([forces, moments], axis=2).reshape(gamma.shape[0], 18)

        return strain, transposed

    def _jacobian_parts(self, positions, rotations, element_index):
        """What B and B^T sigma share: (metric, Lambda^T, Gamma, J_r(psi), P of the end nodes, N and N' at the
        ends, H = D J_r(psi)[.] psi', strain)."""
        metric, reference, local, psi, psi_prime, r_prime, turn, jacobian = self._strain_fields(
            positions, rotations, element_index)
        triad_t = np.swapaxes(reference[:, None] @ turn, -1, -2)                       # Lambda^T (b, g, 3, 3)
        gamma = np.einsum("bgij,bgj->bgi", triad_t, r_prime)
        # dpsi_a = P_a (dtheta_a - dtheta_r), P_a = J_l(psi_a)^-1 R_r^T for the end nodes
        end = local[:, ::2]
        end_hat = skew(end)
        c3 = inverse_left_jacobian_factor(np.sum(end * end, axis=-1))
        eye = np.eye(3)
        inverse_left = eye - 0.5 * end_hat + c3[..., None, None] * (end_hat @ end_hat)
        p_end = inverse_left @ np.swapaxes(reference, -1, -2)[:, None]                 # (b, 2, 3, 3)
        n_end, dn_end = self._n_k[:, ::2], self._dn_k[:, ::2] / metric                 # (g, 2), (b, g, 2)
        # D J_r(psi)[u] psi' = H u
        psi_hat = skew(psi)
        dc1, dc2, _ = jacobian_derivative_factors(np.sum(psi * psi, axis=-1))
        _, c1, c2 = _jacobian_factors(psi)
        v_hat = skew(psi_prime)
        psi_v = np.einsum("bgij,bgj->bgi", psi_hat, psi_prime)
        psi2_v = np.einsum("bgij,bgj->bgi", psi_hat, psi_v)
        h = (-2.0 * dc1[..., None, None] * psi_v[..., :, None] * psi[..., None, :] + c1[..., None, None] * v_hat
             + 2.0 * dc2[..., None, None] * psi2_v[..., :, None] * psi[..., None, :]
             - c2[..., None, None] * (skew(psi_v) + psi_hat @ v_hat))
        curvature = np.einsum("bgij,bgj->bgi", jacobian, psi_prime)
        strain = (np.concatenate([gamma, curvature], axis=-1).reshape(gamma.shape[0], -1)
                  - self._reference_strain[element_index])
        return metric, triad_t, gamma, jacobian, p_end, n_end, dn_end, h, strain

    # ----- inertia ------------------------------------------------------
    def _mass_properties(self, element_index):
        s = self.section
        mass = s.mass_per_length[element_index]
        offset = np.stack([np.zeros_like(mass), s.center_of_mass_offset_chord[element_index],
                           s.center_of_mass_offset_flap[element_index]], axis=-1)
        flap, chord = s.flap_inertia_per_length[element_index], s.chord_inertia_per_length[element_index]
        inertia = np.stack([flap + chord, flap, chord], axis=-1)[..., None] * np.eye(3)
        return mass[:, None], offset[:, None], inertia[:, None]

    def _mass_point_kinematics(self, kinematics, element_index):
        n = self._n_m
        reference, _, psi = self._rotation_field(self._section_triads(kinematics.rotations, element_index), n)

        def interpolate(nodal):
            return np.einsum("ga,bai->bgi", n, nodal)

        return (reference[:, None] @ exp_map(psi), interpolate(kinematics.angular_velocities),
                interpolate(kinematics.angular_accelerations), interpolate(kinematics.accelerations),
                interpolate(kinematics.velocities))

    def _inertial_forces(self, kinematics, element_index):
        triad, omega, alpha, acceleration, _ = self._mass_point_kinematics(kinematics, element_index)
        mass, offset, inertia = self._mass_properties(element_index)
        force, moment = rigid_mass_wrench(triad, omega, alpha, acceleration, mass, offset, inertia)
        weight = (_MASS_WEIGHTS[None, :] * self._metric_m[element_index])[..., None]
        nodal_force = np.einsum("ga,bgi->bai", self._n_m, weight * force)
        nodal_moment = np.einsum("ga,bgi->bai", self._n_m, weight * moment)
        return np.concatenate([nodal_force, nodal_moment], axis=-1).reshape(force.shape[0], -1)

    def _inertia_tangents(self, kinematics, element_index):
        """Exact derivatives of the inertial forces (frame components) with respect to the nodes' frame-relative
        configuration increments, rates and rate derivatives: {"stiffness", "damping", "mass"}.

        At each mass point the d'Alembert wrench (F, M) of inertia.py depends on the interpolated inertial
        acceleration A, angular velocity W and acceleration alpha, and on the section triad (its offset rho
        and inertia J turn with it); A, W, alpha come from the nodes' frame-relative rates through the frame
        kinematics (A = Lam xddot + 2 Omega x Lam xdot + Omega x (Omega x Lam x), W = Omega + Lam omega,
        alpha = Lam omegadot + Omega x Lam omega), the triad's spatial increment from the nodal rotation
        increments as in _strain_jacobian."""
        triad, omega, alpha, acceleration, _ = self._mass_point_kinematics(kinematics, element_index)
        mass, offset, inertia_cm = self._mass_properties(element_index)
        force, _ = rigid_mass_wrench(triad, omega, alpha, acceleration, mass, offset, inertia_cm)
        m = mass[..., None, None]
        rho = np.einsum("bgij,bgj->bgi", triad, np.broadcast_to(offset, triad.shape[:-1]))
        inertia = triad @ inertia_cm @ np.swapaxes(triad, -1, -2)
        rho_hat, w_hat, alpha_hat, f_hat = skew(rho), skew(omega), skew(alpha), skew(force)
        eye = np.eye(3)
        df_da = m * eye
        df_dalpha = -m * rho_hat
        df_dw = m * (-skew(np.einsum("bgij,bgj->bgi", w_hat, rho)) - w_hat @ rho_hat)
        df_dtheta = -m * (alpha_hat + w_hat @ w_hat) @ rho_hat
        j_w = np.einsum("bgij,bgj->bgi", inertia, omega)
        j_alpha = np.einsum("bgij,bgj->bgi", inertia, alpha)
        dm_da = m * rho_hat
        dm_dalpha = inertia - m * rho_hat @ rho_hat
        dm_dw = rho_hat @ df_dw + w_hat @ inertia - skew(j_w)
        dm_dtheta = (f_hat @ rho_hat + rho_hat @ df_dtheta - skew(j_alpha) + inertia @ alpha_hat
                     - w_hat @ skew(j_w) + w_hat @ inertia @ w_hat)

        def wrench(df, dm):
            df, dm = np.broadcast_arrays(df, dm, triad)[:2]
            return np.concatenate([df, dm], axis=-2)                                        # (b, g, 6, 3)

        lam = kinematics.frame_orientations                                                 # (b, a, 3, 3)
        big_omega = skew(kinematics.frame_angular_velocities)                               # (b, a, 3, 3)
        # spatial increment of the mass-point triad per nodal (inertial) rotation increment
        sections = self._section_triads(kinematics.rotations, element_index)
        reference = sections[:, 1]
        _, local, psi = self._rotation_field(sections, self._n_m)
        _, right = exp_and_right_jacobian(psi)
        end = local[:, ::2]
        end_hat = skew(end)
        c3 = inverse_left_jacobian_factor(np.sum(end * end, axis=-1))
        p_end = ((eye - 0.5 * end_hat + c3[..., None, None] * (end_hat @ end_hat))
                 @ np.swapaxes(reference, -1, -2)[:, None])
        a_end = np.einsum("ge,beij->bgeij", self._n_m[:, ::2], p_end)
        a_all = np.stack([a_end[:, :, 0], -a_end.sum(axis=2), a_end[:, :, 1]], axis=2)      # (b, g, a, 3, 3)
        turn = (triad @ right)[:, :, None] @ a_all
        turn[:, :, 1] += eye
        n = self._n_m                                                                        # (g, a)
        per_node = {
            "stiffness": (wrench(df_da, dm_da)[:, :, None] @ (big_omega @ big_omega @ lam)[:, None],
                          wrench(df_dtheta, dm_dtheta)[:, :, None] @ turn @ lam[:, None]),
            "damping": (wrench(df_da, dm_da)[:, :, None] @ (2.0 * big_omega @ lam)[:, None],
                        (wrench(df_dw, dm_dw)[:, :, None] + wrench(df_dalpha, dm_dalpha)[:, :, None]
                         @ big_omega[:, None]) @ lam[:, None]),
            "mass": (wrench(df_da, dm_da)[:, :, None] @ lam[:, None],
                     wrench(df_dalpha, dm_dalpha)[:, :, None] @ lam[:, None]),
        }
        weight = _MASS_WEIGHTS[None, :] * self._metric_m[element_index]                     # (b, g)
        out = {}
        for kind, (translation, rotation) in per_node.items():
            # translation, rotation: (b, g, node b, 6, 3); the rotation blocks already include the
            # interpolation weights N_gb through `turn`, the others get them here
            if kind == "stiffness":
                blocks = np.concatenate([translation * n[None, :, :, None, None], rotation], axis=-1)
            else:
                blocks = np.concatenate([translation, rotation], axis=-1) * n[None, :, :, None, None]
            # node a rows: sum_g w_g N_ga Lam_a^T blocks
            nodal = np.einsum("bg,ga,bgcij->bacij", weight, n, blocks)                       # (b, a, c, 6, 6)
            lam_t = np.swapaxes(lam, -1, -2)
            nodal = np.concatenate([lam_t[:, :, None] @ nodal[..., :3, :], lam_t[:, :, None] @ nodal[..., 3:, :]],
                                   axis=-2)
            out[kind] = np.moveaxis(nodal, 2, 3).reshape(nodal.shape[0], 18, 18)
        return out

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
    def section_at(self, kinematics, xi, element_index=None):
        """Inertial (position, triad, velocity, angular velocity) at xi in [-1, 1] of each batch row.

        kinematics are the inertial kinematics of this group's elements (one
        row per element, as an element function receives them) and
        element_index the element of each row (needed with section triads
        that differ from the node triads); xi is a scalar or one value per
        row. Interpolated as the inertia is: position and velocity with the
        shape functions, the triad objectively, the angular velocity with the
        shape functions.
        """
        xi = np.broadcast_to(np.asarray(xi, float), kinematics.positions.shape[:1])
        n, _ = shape_functions(xi)
        rotations = kinematics.rotations
        if self._section_offsets is not None:
            if element_index is None:
                raise ValueError("section_at needs the element of each row when section triads are given")
            rotations = self._section_triads(rotations, np.broadcast_to(element_index, xi.shape))
        reference, local, _ = self._rotation_field(rotations, np.zeros((1, 3)))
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
        n, _ = shape_functions(np.broadcast_to(np.asarray(xi, float), force.shape[:1]))
        nodal = np.concatenate([n[:, :, None] * force[:, None, :], n[:, :, None] * moment[:, None, :]], axis=-1)
        return nodal.reshape(force.shape[0], -1)

    # ----- energies -------------------------------------------------------
    def strain_energy(self, kinematics, element_index):
        return self._elastic.energy(kinematics, element_index)

    def kinetic_energy(self, kinematics, element_index):
        triad, omega, _, _, velocity = self._mass_point_kinematics(kinematics, element_index)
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
            _, axes, _, _ = self.beam.section_at(kinematics, xi, self.element_index[element_index])
        else:
            axes = kinematics.frame_orientations[:, 0]
        force = np.einsum("bij,bj->bi", axes, self.forces[element_index])
        moment = np.einsum("bij,bj->bi", axes, self.moments[element_index])
        return -self.load_factor * self.beam.distribute(xi, force, moment)
