"""solver_modal's beam model of one elastic blade (Table 4, dual load path): mesh, shape functions, sampled
stations, strain energy, bearings and pitch link, as complex-analytic functions of the nodal coordinates.

Formulation (inextensional kinematics, exact in the slopes, on cubic bending and linear torsion elements; not
solver_fem's geometrically exact beams, though with 5 deg precone in vacuum its coning and its lag frequency's
precone change agree with theirs to 1e-4 and 1e-5, tests/parity/test_lag_precone_gap.py):

* Two beams in the blade frame (x span, y toward the leading edge, z upstream): the yoke from the hub
  centre to the outer bearing, clamped at the hub centre, and the cuff/blade from the inner bearing to the
  tip (cuff and blade joined rigidly at the outer bearing). Nodal coordinates per node: v, v', w, w'
  (lag and flap displacement and slope, Hermite cubic elements) and alpha (rotation about the span, linear
  elements): on the yoke its elastic twist phi, on the cuff/blade the whole feathering angle theta, large
  (it carries the collective).
* Inextensional bending: a point of the axis at station x sits at (x + u_e(x) + U(x), v, w) with the
  foreshortening U(x) = int (sqrt(1 - v'^2 - w'^2) - 1) along the beam from its axial support (the yoke from
  the hub centre; the cuff/blade from the outer bearing, which is axially rigid along the yoke's section
  axis there, on top of the yoke's foreshortening; the inner bearing is axially free). Its second-order part,
  with the second-order shift of the support along the yoke's tilted axis (the one part left at second order:
  it acts on the bearing's small relative displacement), is an exact quadratic form of the nodal
  coordinates, -1/2 d^T G_x d; the rest is a quadrature of the slopes (Stations). u_e is the quasi-static
  elastic stretch under the centrifugal tension of the undeformed blade, int T / EA (EA from the case,
  assumption A-EA); axial vibration is left out (its frequencies are far above the rotor's). Centrifugal
  stiffening, the cuff's compression and in-plane softening all come out of the centripetal acceleration
  acting on these positions (linearization.py).
* Sections: the triad is T = R(b) Rx(alpha + alpha_0), b = (0, -w', v') arcsin(s)/s the bending rotation vector
  (exponential map; s^2 = v'^2 + w'^2: it turns the section's x axis onto the inextensional tangent
  (sqrt(1 - s^2), v', w')) and alpha_0 the built-in twist (blade only; so it jumps by 38.75 deg at the outer
  bearing). Section mass points sit at offsets turned by T; aerodynamic chord and normal are T's y and z axes.
* Strain energy: 1/2 int [GJ k_x^2 + EI_f k_eta^2 + EI_c k_zeta^2] of the exact body curvature of the section
  triads, K = axial(T^T T') less the reference state's built-in twist rate: K = Rx(a)^T Tan(b)^T b' + e_x alpha'
  (`curvature`), in the principal axes turned by the section angle a (yoke: phi, untwisted, fixed to the hub;
  cuff/blade: theta + twist, which changes nothing for their isotropic sections). To first order (k_y, k_z) =
  (-w'', v'') and k_x = alpha'; the slopes add the kinematic torsion 1/2 (w' v'' - v' w'') and bending terms of
  relative size slope^2 (those of arcsin among them).
* Bearings (Table 2): the relative displacement of the cuff/blade station from the yoke station, in the
  yoke's section axes, on ky, kz (and kx at the inner bearing; the outer one is axially rigid, which the
  shared axial support enforces), and the relative rotation vector log(T_yoke^T T_cuff) on the three
  rotational springs. Pitch horn: rigid and massless from the cuff station at the horn station; the link
  spring acts between the horn point and the swashplate end (blade.PitchLink).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from cases import SubCase, UnsupportedFeature
from cases.constants import GRAVITY_IN_PER_S2

from .blade import Mount, PitchLink, mount, pitch_link
from .kinematics import rotate_by_vector, rotation_angle_vector, rotation_from_vector, rotation_x
from .panels import panel_edges
from .rigid_blade import _legendre, gauss, section_offsets

NODE_DOFS = ("v", "dv", "w", "dw", "alpha")
"""Coordinates of a node: lag v, its slope, flap w, its slope, rotation alpha about the span."""
MASS_GAUSS_POINTS = 4
"""Mass stations per element: exact for the mass matrix of cubic elements (degree 6); the twist turns the
section inertias by under 5 deg across an element, which 4 points integrate to far below 1e-10."""
STRAIN_GAUSS_POINTS = 3
"""Bending-energy points per element: exact for the linear curvatures (linear in an element) times a linear
stiffness; the slope^2 terms of the exact curvature are integrated to the order of the elements. Torsion takes
one point, the element's midpoint: exact for the linear theory (alpha' constant, GJ linear), and it samples the
kinematic torsion once per element, which alpha' (one value per element) can take up. On three points alpha'
cannot and the cuff/blade's torsion locks: the kinematic torsion raised the Fig. 13 x0.6 coned vacuum lag 2.5e-4
on the paper's mesh (1 cuff, 7 blade elements), 0.1e-4 on a 4x finer one; on the midpoint the two meshes give
the same lag to 1e-7."""
PATH_GAUSS_POINTS = 3
"""Foreshortening quadrature per element piece: exact for the quartic slope products of cubic elements."""
REST_GAUSS_POINTS = 5
"""Quadrature per element piece of the foreshortening's higher terms: exact for their first, -1/8 s^4 (degree 8)."""
STRETCH_GAUSS_POINTS = 8
"""Elastic-stretch quadrature per piece: T / EA is a quadratic over a linear law; 8 points are exact to 1e-12."""


def mesh_stations(start: float, split: float | None, end: float, n_elements: int) -> np.ndarray:
    """Nodes of a beam from start to end with a node at split: elements shared in proportion to length."""
    if split is None or not start < split < end:
        return np.linspace(start, end, n_elements + 1)
    if n_elements < 2:
        raise UnsupportedFeature("solver_modal", "?", f"one element cannot have a node at {split} in "
                                 f"({start}, {end}); use at least two")
    first = min(n_elements - 1, max(1, round(n_elements * (split - start) / (end - start))))
    return np.concatenate([np.linspace(start, split, first + 1), np.linspace(split, end, n_elements - first + 1)[1:]])


@dataclass(frozen=True)
class Section:
    """Section laws of one beam, each a function of the span station x (vectorized): stiffnesses, mass per
    length, section inertias (flap about the chord line, chord about the thickness axis) and built-in twist."""

    flap_ei: Callable[[np.ndarray], np.ndarray]
    chord_ei: Callable[[np.ndarray], np.ndarray]
    gj: Callable[[np.ndarray], np.ndarray]
    ea: Callable[[np.ndarray], np.ndarray]
    mass: Callable[[np.ndarray], np.ndarray]
    flap_inertia: Callable[[np.ndarray], np.ndarray]
    chord_inertia: Callable[[np.ndarray], np.ndarray]
    twist: Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class BeamSpec:
    """One beam: its nodes (with a node wherever a section law jumps), section laws, and where it is held
    axially: clamped at its root (support None, its root clamped), or at its own station `support_x`
    tied to station `support[1]` of beam `support[0]` (no other axial restraint)."""

    nodes: np.ndarray
    section: Section
    clamped_root: bool
    support_x: float
    support: tuple[int, float] | None = None


@dataclass(frozen=True)
class Mesh:
    """The beams and the index of every free nodal coordinate (a clamped root has none)."""

    beams: tuple[BeamSpec, ...]

    @property
    def first_node(self) -> tuple[int, ...]:
        """Index of each beam's first free node in the global node numbering."""
        out, count = [], 0
        for b in self.beams:
            out.append(count - int(b.clamped_root))
            count += b.nodes.size - int(b.clamped_root)
        return tuple(out)

    @property
    def n_dofs(self) -> int:
        return len(NODE_DOFS) * sum(b.nodes.size - int(b.clamped_root) for b in self.beams)

    def node_base(self, beam: int, node: np.ndarray) -> np.ndarray:
        """Index of coordinate v of each node of a beam (-1 for a clamped root)."""
        node = np.asarray(node)
        base = len(NODE_DOFS) * (self.first_node[beam] + node)
        return np.where((node == 0) & self.beams[beam].clamped_root, -1, base)

    def rows(self, beam: int, x: np.ndarray) -> dict[str, np.ndarray]:
        """Shape-function rows (len(x), n_dofs) of v, v', v'', w, w', w'', alpha, alpha' at stations x of one beam."""
        x = np.atleast_1d(np.asarray(x, float))
        nodes = self.beams[beam].nodes
        if np.any(x < nodes[0] - 1e-12) or np.any(x > nodes[-1] + 1e-12):
            raise ValueError(f"stations {x} outside the beam {nodes[0]}..{nodes[-1]}")
        e = np.clip(np.searchsorted(nodes, x, side="right") - 1, 0, nodes.size - 2)
        h = nodes[e + 1] - nodes[e]
        s = (x - nodes[e]) / h
        one = np.ones_like(s)
        hermite = np.stack([1 - 3 * s**2 + 2 * s**3, h * (s - 2 * s**2 + s**3), 3 * s**2 - 2 * s**3,
                            h * (s**3 - s**2)], 1)
        d1 = np.stack([(6 * s**2 - 6 * s) / h, 1 - 4 * s + 3 * s**2, (6 * s - 6 * s**2) / h, 3 * s**2 - 2 * s], 1)
        d2 = np.stack([(12 * s - 6) / h**2, (6 * s - 4) / h, (6 - 12 * s) / h**2, (6 * s - 2) / h], 1)
        linear, linear_d = np.stack([1 - s, s], 1), np.stack([-one / h, one / h], 1)
        out = {k: np.zeros((x.size, self.n_dofs)) for k in ("v", "dv", "ddv", "w", "dw", "ddw", "alpha", "dalpha")}
        for end in (0, 1):
            base = self.node_base(beam, e + end)
            free = base >= 0
            i, b = np.flatnonzero(free), base[free]
            for name, offset in (("v", 0), ("w", 2)):
                for kind, table in (("", hermite), ("d", d1), ("dd", d2)):
                    out[kind + name][i, b + offset] = table[free, 2 * end]
                    out[kind + name][i, b + offset + 1] = table[free, 2 * end + 1]
            out["alpha"][i, b + 4] = linear[free, end]
            out["dalpha"][i, b + 4] = linear_d[free, end]
        return out

    def alpha_dofs(self, beam: int) -> np.ndarray:
        """Indices of the alpha coordinate of every free node of a beam."""
        base = self.node_base(beam, np.arange(self.beams[beam].nodes.size))
        return base[base >= 0] + 4


def _pieces(nodes: np.ndarray, a: float, b: float, points: int):
    """Gauss points and signed weights integrating from a to b (either order), split at the given nodes."""
    sign = 1.0 if b >= a else -1.0
    lo, hi = min(a, b), max(a, b)
    cuts = np.unique(np.concatenate([[lo, hi], nodes[(nodes > lo) & (nodes < hi)]]))
    xs, ws = [], []
    for p, q in zip(cuts[:-1], cuts[1:]):
        x, w = gauss(p, q, points)
        xs.append(x), ws.append(sign * w)
    return (np.concatenate(xs), np.concatenate(ws)) if xs else (np.zeros(0), np.zeros(0))


@dataclass(frozen=True)
class Stations:
    """Sampled stations of the beams in one coordinate basis y (nodal coordinates d = A y).

    rows: (S, 5, m) maps y to (v, w, v', w', alpha). The foreshortening is U = -1/2 y^T G y (G: (S, m, m), with the
    support's shift) plus int f(s^2) along each station's path, f(s^2) = sqrt(1 - s^2) - 1 + s^2/2 the rest of the
    exact inextensional one, by quadrature: path_slopes (N, 2, m) maps y to (v', w') at N path points,
    path_weights (S, N) are each station's signed weights on them (None: U second order)."""

    x: np.ndarray
    twist: np.ndarray          # built-in section angle alpha_0
    stretch: np.ndarray        # quasi-static elastic stretch u_e (in)
    rows: np.ndarray
    G: np.ndarray
    mount: Mount = Mount()     # where the blade frame sits in the hub frame (precone, undersling)
    path_slopes: np.ndarray | None = None
    path_weights: np.ndarray | None = None

    def project(self, A: np.ndarray) -> Stations:
        slopes = None if self.path_slopes is None else self.path_slopes @ A
        return dataclasses.replace(self, rows=self.rows @ A, G=A.T @ self.G @ A, path_slopes=slopes)

    def subset(self, index: np.ndarray) -> Stations:
        slopes = weights = None
        if self.path_slopes is not None:
            weights = self.path_weights[index]
            used = np.any(weights != 0, axis=0)
            slopes, weights = self.path_slopes[used], weights[:, used]
        return Stations(x=self.x[index], twist=self.twist[index], stretch=self.stretch[index], rows=self.rows[index],
                        G=self.G[index], mount=self.mount, path_slopes=slopes, path_weights=weights)

    def local(self, y: np.ndarray) -> np.ndarray:
        """(v, w, v', w', alpha, U) at every station for coordinates y (..., m) -> (..., S, 6)."""
        lin = np.tensordot(y, self.rows, axes=([-1], [2]))                   # (..., S, 5)
        fore = -0.5 * np.sum(np.tensordot(y, self.G, axes=([-1], [1])) * y[..., None, :], -1)
        if self.path_slopes is not None:
            slopes = np.tensordot(y, self.path_slopes, axes=([-1], [2]))     # (..., N, 2)
            fore = fore + _inextensional_rest(np.sum(slopes * slopes, -1))[0] @ self.path_weights.T
        return np.concatenate([lin, fore[..., None]], -1)

    def fore_gradient(self, y: np.ndarray) -> np.ndarray:
        """dU/dy (S, m) at every station, y (m,)."""
        grad = -self.G @ y
        if self.path_slopes is None:
            return grad
        slopes = self.path_slopes @ y                                         # (N, 2)
        rate = _inextensional_rest(np.sum(slopes * slopes, -1))[1]
        return grad + self.path_weights @ (2 * rate[:, None] * np.einsum("nk,nkm->nm", slopes, self.path_slopes))

    def fore_hessian(self, y: np.ndarray, coefficient: np.ndarray) -> np.ndarray:
        """sum_s coefficient_s d2U_s/dy2 (m, m), y (m,), coefficient (S,)."""
        hess = -np.tensordot(coefficient, self.G, axes=1)
        if self.path_slopes is None:
            return hess
        slopes = self.path_slopes @ y
        _, rate, curve = _inextensional_rest(np.sum(slopes * slopes, -1))
        c = coefficient @ self.path_weights                                   # (N,)
        u = np.einsum("nk,nkm->nm", slopes, self.path_slopes)                 # d(s^2)/dy / 2
        P = self.path_slopes.reshape(-1, self.path_slopes.shape[-1])
        return (hess + 2 * P.T @ (np.repeat(c * rate, 2)[:, None] * P)
                + 4 * u.T @ ((c * curve)[:, None] * u))


def axis_points(stations: Stations, local: np.ndarray) -> np.ndarray:
    """Deformed pitch-axis points (..., S, 3) of local station variables (..., S, 6), in the hub frame."""
    return stations.mount.positions(np.stack([stations.x + stations.stretch + local[..., 5], local[..., 0],
                                              local[..., 1]], -1))


def bending_vector(slope_y: np.ndarray, slope_z: np.ndarray) -> np.ndarray:
    """The rotation vector (0, -w', v') arcsin(s)/s (..., 3) of (slope_y, slope_z) = (-w', v'), s^2 = v'^2 + w'^2:
    it turns e_x onto the inextensional axis tangent (sqrt(1 - s^2), v', w')."""
    g = _arcsin_ratio(slope_y * slope_y + slope_z * slope_z)[0]
    return np.stack([0 * slope_y, g * slope_y, g * slope_z], -1)


def section_triads(stations: Stations, local: np.ndarray) -> np.ndarray:
    """Section triads T = P R(b) Rx(alpha + alpha_0), (..., S, 3, 3), P the mount's rotation, b the bending
    vector of the slopes (`bending_vector`)."""
    bend = rotation_from_vector(bending_vector(-local[..., 3], local[..., 2]))
    return stations.mount.frames(bend @ rotation_x(local[..., 4] + stations.twist))


def section_axes(stations: Stations, local: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The chord (toward the leading edge) and normal axes of the section triads, (..., S, 3) each, without
    forming the triads: P R(b) applied to (0, cos a, sin a) and (0, -sin a, cos a)."""
    zero = 0 * local[..., 2]
    bend = bending_vector(-local[..., 3], local[..., 2])
    a = local[..., 4] + stations.twist
    c, s = np.cos(a), np.sin(a)
    at = stations.mount
    return (at.vectors(rotate_by_vector(bend, np.stack([zero, c, s], -1))),
            at.vectors(rotate_by_vector(bend, np.stack([zero, -s, c], -1))))


@dataclass(frozen=True)
class Strain:
    """Strain-energy quadrature points in one basis: rows (G, 6, m) of (-w'', v'', alpha, alpha', -w', v') (the
    slopes' rates and the slopes the bending vector is made of, `curvature`); each point carries bending (EI) or
    torsion (GJ) stiffness, the other zero (STRAIN_GAUSS_POINTS)."""

    rows: np.ndarray
    weight: np.ndarray
    flap_ei: np.ndarray
    chord_ei: np.ndarray
    gj: np.ndarray
    twist: np.ndarray

    def project(self, A: np.ndarray) -> Strain:
        return dataclasses.replace(self, rows=self.rows @ A)

    def energy(self, y: np.ndarray) -> np.ndarray:
        z = np.tensordot(y, self.rows, axes=([-1], [2]))
        return np.sum(self.weight * density(z, self), axis=-1)


def _inextensional_rest(s2):
    """f = sqrt(1 - s^2) - 1 + s^2/2 and its first two derivatives in s^2, analytic in s^2 (complex-step safe):
    series (to s^18; the next term is below 1e-11 of f) for small slopes, the closed forms above."""
    c = [math.comb(2 * k, k) / (4**k * (2 * k - 1)) for k in range(10)]      # sqrt(1 - t) = -sum_k c_k t^k
    f = rate = curve = 0.0
    for k in range(9, 1, -1):
        f, rate, curve = f * s2 - c[k], rate * s2 - k * c[k], curve * s2 - k * (k - 1) * c[k]
    f, rate = f * s2 * s2, rate * s2
    small = np.real(s2) < TANGENT_SERIES_BELOW
    if np.all(small):
        return f, rate, curve
    with np.errstate(invalid="ignore"):
        safe = np.where(small, 0.5, s2)
        root = np.sqrt(1.0 - safe)
        return (np.where(small, f, root - 1.0 + 0.5 * safe), np.where(small, rate, 0.5 - 0.5 / root),
                np.where(small, curve, -0.25 / (root * (1.0 - safe))))


TANGENT_SERIES_BELOW = 0.05
"""t^2 (and s^2) below which the tangent coefficients (and arcsin(s)/s) come from their series (to t^8): the next
terms are below 1e-13 of them."""


def _arcsin_ratio(s2):
    """arcsin(s)/s and its derivative in s^2, analytic in s^2 (complex-step safe): series for small slopes, the
    closed forms above (d/ds^2 = (1/sqrt(1 - s^2) - arcsin(s)/s) / (2 s^2))."""
    c = [math.comb(2 * k, k) / (4**k * (2 * k + 1)) for k in range(9)]
    ratio = rate = 0.0
    for k in range(8, -1, -1):
        ratio = ratio * s2 + c[k]
    for k in range(8, 0, -1):
        rate = rate * s2 + k * c[k]
    small = np.real(s2) < TANGENT_SERIES_BELOW
    if np.all(small):
        return ratio, rate
    with np.errstate(invalid="ignore", divide="ignore"):
        safe = np.where(small, 0.5, s2)
        closed = np.arcsin(np.sqrt(safe)) / np.sqrt(safe)
        closed_rate = (1.0 / np.sqrt(1.0 - safe) - closed) / (2 * safe)
        return np.where(small, ratio, closed), np.where(small, rate, closed_rate)


def _tangent_coefficients(t2):
    """(1 - cos t)/t^2 and (t - sin t)/t^3 of t^2 = b.b, analytic in t^2 (complex-step safe): series for small
    slopes (every elastic state so far), the closed forms above."""
    half = sixth = 0.0
    for k in range(4, -1, -1):
        half = half * (-t2) + 1.0 / math.factorial(2 * k + 2)
        sixth = sixth * (-t2) + 1.0 / math.factorial(2 * k + 3)
    small = np.real(t2) < TANGENT_SERIES_BELOW
    if np.all(small):
        return half, sixth
    with np.errstate(invalid="ignore", divide="ignore"):
        safe = np.where(small, 1.0, t2)
        t = np.sqrt(safe)
        return (np.where(small, half, (1.0 - np.cos(t)) / safe), np.where(small, sixth, (t - np.sin(t)) / (t * safe)))


def curvature(z: np.ndarray, twist: np.ndarray) -> np.ndarray:
    """Body curvature (k_x, k_eta, k_zeta) (..., 3) of the strain point's (-w'', v'', alpha, alpha', -w', v') at
    section angles alpha + twist: that of the section triad T = R(b) Rx(a), a = alpha + alpha_0, b the bending vector
    of the slopes (`bending_vector`, b' its span derivative), less the reference state's (the built-in twist rate
    alpha_0' about x),

        K = axial(T^T T') - e_x alpha_0' = Rx(a)^T Tan(b)^T b' + e_x alpha',
        Tan(b)^T = I - (1 - cos t)/t^2 [b]x + (t - sin t)/t^3 [b]x^2,  t^2 = b.b,

    in the section's principal axes (eta chord, zeta normal). b and b' lie in the y-z plane, so b x b' = e_x q with
    q = b_y b'_z - b_z b'_y = (arcsin(s)/s)^2 (v' w'' - w' v''): torsion takes the kinematic term
    -(1 - cos t)/t^2 q and the bending curvatures the slope^2 terms (t - sin t)/t^3 (b_z q, -b_y q)."""
    g, dg = _arcsin_ratio(z[..., 4]**2 + z[..., 5]**2)
    radial = 2 * dg * (z[..., 4] * z[..., 0] + z[..., 5] * z[..., 1])
    b_y, b_z = g * z[..., 4], g * z[..., 5]
    d_y, d_z = g * z[..., 0] + radial * z[..., 4], g * z[..., 1] + radial * z[..., 5]
    q = b_y * d_z - b_z * d_y
    half, sixth = _tangent_coefficients(b_y * b_y + b_z * b_z)
    k_y, k_z = d_y + sixth * b_z * q, d_z - sixth * b_y * q
    a = z[..., 2] + twist
    c, s = np.cos(a), np.sin(a)
    return np.stack([z[..., 3] - half * q, c * k_y + s * k_z, -s * k_y + c * k_z], -1)


def density(z: np.ndarray, strain: Strain) -> np.ndarray:
    """Strain-energy density 1/2 [GJ k_x^2 + EI_f k_eta^2 + EI_c k_zeta^2] of the triads' curvature (`curvature`)."""
    k = curvature(z, strain.twist)
    return 0.5 * (strain.gj * k[..., 0]**2 + strain.flap_ei * k[..., 1]**2 + strain.chord_ei * k[..., 2]**2)


@dataclass(frozen=True)
class Bearing:
    """A bearing joining a station of one beam (side a, whose section axes measure it) to one of another."""

    a: int
    b: int
    k_translation: np.ndarray   # (3,) in side a's section axes (0 where the axial support ties the two)
    k_rotation: np.ndarray      # (3,) on the relative rotation vector log(T_a^T T_b)
    # the relative displacement and rotation vector at which the springs rest (zero: undeformed; A-SPRINGS)
    rest_translation: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(3))
    rest_rotation: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(3))


@dataclass(frozen=True)
class Horn:
    """A rigid, massless pitch horn at a station and the pitch link from its end to the swashplate."""

    station: int
    arm: np.ndarray             # (3,) horn point relative to the station's axis point, in its section axes
    link: PitchLink


@dataclass(frozen=True)
class BeamBlade:
    """The discretized blade in one coordinate basis y (nodal coordinates d = basis @ y): stations, strain
    points, joints, and where the mass points, aerodynamic centres and named measures sit."""

    mesh: Mesh
    stations: Stations
    strain: Strain
    mass_station: np.ndarray    # (P,) station of each mass point
    mass_offset: np.ndarray     # (P, 3) section offset (0, eta, zeta)
    mass: np.ndarray            # (P,)
    aero_station: np.ndarray    # (A,)
    aero_width: np.ndarray
    bearings: tuple[Bearing, ...]
    horn: Horn | None
    measure: dict[str, int]     # station index of each named measuring station
    basis: np.ndarray

    @property
    def n_coordinates(self) -> int:
        return self.basis.shape[1]

    def project(self, A: np.ndarray) -> BeamBlade:
        """The same blade in coordinates y' with y = A y'."""
        return dataclasses.replace(self, stations=self.stations.project(A), strain=self.strain.project(A),
                                   basis=self.basis @ A)

    def points(self, y: np.ndarray) -> np.ndarray:
        """Stacked mass points, aerodynamic centres, chord and normal vectors (blade.Blade layout)."""
        local = self.stations.local(y)
        axis = axis_points(self.stations, local)
        chord, normal = section_axes(self.stations, local)
        p = self.mass_station
        mass = (axis[..., p, :] + chord[..., p, :] * self.mass_offset[:, 1, None]
                + normal[..., p, :] * self.mass_offset[:, 2, None])
        a = self.aero_station
        return np.concatenate([mass, axis[..., a, :], chord[..., a, :], normal[..., a, :]], -2)

    def spring_energy(self, y: np.ndarray, tilt: np.ndarray, collective) -> np.ndarray:
        """Strain energy of the beams, the bearings and the pitch link (in-lb)."""
        return self.strain.energy(y) + self.joint_energy(self._joint_view.local(y), tilt, collective)

    @property
    def joint_stations(self) -> np.ndarray:
        """The stations the bearings and the pitch horn read, in the order joint_energy takes them."""
        used = [s for b in self.bearings for s in (b.a, b.b)] + ([self.horn.station] if self.horn else [])
        return np.unique(np.array(used, dtype=int))

    @functools.cached_property
    def _joint_view(self) -> Stations:
        return self.stations.subset(self.joint_stations)

    def joint_energy(self, local: np.ndarray, tilt: np.ndarray, collective) -> np.ndarray:
        """Bearing and pitch-link energy (in-lb) from the local variables (..., J, 6) of the joint stations."""
        view = self._joint_view
        axis, triad = axis_points(view, local), section_triads(view, local)
        at = {s: i for i, s in enumerate(self.joint_stations)}
        energy = np.zeros(local.shape[:-2], dtype=local.dtype)
        for b in self.bearings:
            i, j = at[b.a], at[b.b]
            energy = energy + _bearing_energy(b, axis[..., i, :], triad[..., i, :, :], axis[..., j, :],
                                              triad[..., j, :, :])
        if self.horn is not None:
            h = at[self.horn.station]
            energy = energy + _link_energy(self.horn, axis[..., h, :], triad[..., h, :, :], tilt, collective)
        return energy

    def springs_at_rest(self, y: np.ndarray, collective: float) -> BeamBlade:
        """The same blade with the bearings' rest displacements and rotations and the link's rest length those
        of the state y (gimbal untilted): no spring is loaded there (rotor.spring_rest = "trim", A-SPRINGS)."""
        view = self._joint_view
        local = view.local(np.asarray(y, float))
        axis, triad = axis_points(view, local), section_triads(view, local)
        at = {s: i for i, s in enumerate(self.joint_stations)}
        bearings = []
        for b in self.bearings:
            i, j = at[b.a], at[b.b]
            delta, psi = _bearing_motion(axis[i], triad[i], axis[j], triad[j])
            bearings.append(dataclasses.replace(b, rest_translation=delta, rest_rotation=psi))
        horn = self.horn
        if horn is not None:
            h = at[horn.station]
            point = axis[h] + triad[h] @ horn.link.on_body(horn.arm, collective)
            horn = dataclasses.replace(horn, link=horn.link.at_rest(point, np.zeros(2), collective))
        return dataclasses.replace(self, bearings=tuple(bearings), horn=horn)

    def bearing_energy(self, bearing: Bearing, local_a: np.ndarray, local_b: np.ndarray) -> np.ndarray:
        """One bearing's energy from its two stations' local variables (..., 6) each."""
        view = self.stations.subset([bearing.a, bearing.b])
        local = np.stack([local_a, local_b], -2)
        axis, triad = axis_points(view, local), section_triads(view, local)
        return _bearing_energy(bearing, axis[..., 0, :], triad[..., 0, :, :], axis[..., 1, :], triad[..., 1, :, :])

    def link_energy(self, local: np.ndarray, tilt: np.ndarray, collective) -> np.ndarray:
        """Pitch-link energy from the horn station's local variables (..., 6)."""
        view = self.stations.subset([self.horn.station])
        axis, triad = axis_points(view, local[..., None, :]), section_triads(view, local[..., None, :])
        return _link_energy(self.horn, axis[..., 0, :], triad[..., 0, :, :], tilt, collective)

    def axis_at(self, y: np.ndarray, station: int) -> np.ndarray:
        return axis_points(self.stations.subset([station]), self.stations.subset([station]).local(y))[..., 0, :]

    def triad_at(self, y: np.ndarray, station: int) -> np.ndarray:
        sub = self.stations.subset([station])
        return section_triads(sub, sub.local(y))[..., 0, :, :]


def _bearing_motion(pa, ta, pb, tb) -> tuple[np.ndarray, np.ndarray]:
    """The relative displacement in side a's section axes and the relative rotation vector log(T_a^T T_b)."""
    return np.einsum("...ji,...j->...i", ta, pb - pa), rotation_angle_vector(np.swapaxes(ta, -1, -2) @ tb)


def _bearing_energy(bearing: Bearing, pa, ta, pb, tb) -> np.ndarray:
    """Translational springs on the relative displacement from its rest value, rotational springs on the
    relative rotation vector from its rest value."""
    delta, psi = _bearing_motion(pa, ta, pb, tb)
    delta, psi = delta - bearing.rest_translation, psi - bearing.rest_rotation
    return 0.5 * (np.sum(bearing.k_translation * delta**2, -1) + np.sum(bearing.k_rotation * psi**2, -1))


def _link_energy(horn: Horn, point, triad, tilt, collective) -> np.ndarray:
    arm = horn.link.on_body(horn.arm, collective)
    return horn.link.energy(point + np.einsum("...ij,...j->...i", triad, arm), tilt, collective)


# --- assembly ------------------------------------------------------------------------------------

class StationBook:
    """Stations requested by (beam, x, section angle), each created once."""

    def __init__(self, mesh: Mesh):
        self.mesh = mesh
        self.keys: list[tuple[int, float, float]] = []

    def at(self, beam: int, x: float, twist: float | None = None) -> int:
        twist = float(self.mesh.beams[beam].section.twist(np.array([x]))[0]) if twist is None else float(twist)
        key = (beam, float(x), twist)
        if key not in self.keys:
            self.keys.append(key)
        return self.keys.index(key)


def _cumulative(nodes: np.ndarray, x: np.ndarray, integrand, points: int) -> np.ndarray:
    """int from nodes[0] to each station x of integrand(xs) -> (len(xs), ...), by Gauss on every element
    (whole elements once, then the partial element of each station)."""
    x = np.asarray(x, float)
    g, w = _legendre(points)

    def between(a, b):
        pts = (0.5 * (b - a)[:, None] * g + 0.5 * (b + a)[:, None]).ravel()
        vals = integrand(pts).reshape((a.size, points) + integrand_shape)
        return np.einsum("eg,eg...->e...", 0.5 * (b - a)[:, None] * w, vals)

    integrand_shape = np.shape(integrand(nodes[:1]))[1:]
    whole = between(nodes[:-1], nodes[1:])
    at_nodes = np.concatenate([np.zeros((1,) + integrand_shape), np.cumsum(whole, 0)])
    e = np.clip(np.searchsorted(nodes, x, side="right") - 1, 0, nodes.size - 2)
    return at_nodes[e] + between(nodes[e], x)


class _Paths:
    """Integrals along the load path from the blade's axial support to stations of any beam:
    int_path f = (the parent's path to the support station) + int_{support_x}^{x} f on the beam."""

    def __init__(self, mesh: Mesh, integrand, points: int):
        self.mesh, self.integrand, self.points = mesh, integrand, points

    def __call__(self, beam: int, x: np.ndarray) -> np.ndarray:
        spec = self.mesh.beams[beam]
        x = np.atleast_1d(np.asarray(x, float))
        f = lambda xs: self.integrand(beam, xs)
        own = _cumulative(spec.nodes, x, f, self.points) - _cumulative(spec.nodes, np.array([spec.support_x]), f,
                                                                        self.points)
        if spec.support is None:
            return own
        parent, parent_x = spec.support
        return own + self(parent, np.array([parent_x]))


def _path_quadrature(mesh: Mesh, beam_of: np.ndarray, x_of: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Points along the load paths from the axial support to every station (beam_of, x_of), each point once:
    their slope rows (N, 2, n_dofs) of (v', w') and every station's signed weights on them (S, N)."""
    index: dict[tuple[int, float], int] = {}
    entries = []
    for station, (beam, x) in enumerate(zip(beam_of, x_of)):
        while True:
            spec = mesh.beams[beam]
            xs, ws = _pieces(spec.nodes, spec.support_x, x, REST_GAUSS_POINTS)
            entries += [(station, index.setdefault((int(beam), float(p)), len(index)), w) for p, w in zip(xs, ws)]
            if spec.support is None:
                break
            beam, x = spec.support
    weights = np.zeros((x_of.size, len(index)))
    for station, point, w in entries:
        weights[station, point] += w
    keys = np.array(list(index), dtype=float).reshape(-1, 2)
    slopes = np.zeros((len(index), 2, mesh.n_dofs))
    for beam in range(len(mesh.beams)):
        on = np.flatnonzero(keys[:, 0] == beam)
        if on.size:
            rr = mesh.rows(beam, keys[on, 1])
            slopes[on] = np.stack([rr["dv"], rr["dw"]], 1)
    return slopes, weights


def _tie_gram(mesh: Mesh, beam: int) -> np.ndarray:
    """Second-order axial shift of a supported beam: its support point is held along the parent's section axis
    at the support (the bearing is housed in the parent), so the relative displacement (dx, dv, dw) there obeys
    dx + v'_p dv + w'_p dw = 0 to second order. As G with U = -1/2 d^T G d, summed along the support chain."""
    spec = mesh.beams[beam]
    if spec.support is None:
        return np.zeros((mesh.n_dofs, mesh.n_dofs))
    parent, parent_x = spec.support
    rp, rc = mesh.rows(parent, np.array([parent_x])), mesh.rows(beam, np.array([spec.support_x]))
    G = _tie_gram(mesh, parent)
    for slope, name in (("dv", "v"), ("dw", "w")):
        a, b = rp[slope][0], rc[name][0] - rp[name][0]
        G = G + np.outer(a, b) + np.outer(b, a)
    return G


def _slope_gram(mesh: Mesh):
    def integrand(beam, xs):
        rr = mesh.rows(beam, xs)
        return rr["dv"][:, :, None] * rr["dv"][:, None, :] + rr["dw"][:, :, None] * rr["dw"][:, None, :]
    return integrand


def _cumulative_force(spec: BeamSpec, x: np.ndarray, omega: float) -> np.ndarray:
    """int m(xi) Omega^2 xi dxi (lb) from the beam's first node to each station x."""
    return _cumulative(spec.nodes, x, lambda xs: spec.section.mass(xs) * omega**2 * xs, STRETCH_GAUSS_POINTS)


def _beam_force(mesh: Mesh, beam: int, omega: float) -> float:
    """Centrifugal force of a whole beam and of every beam it supports."""
    spec = mesh.beams[beam]
    return float(_cumulative_force(spec, spec.nodes[-1:], omega)[0]) + sum(
        _beam_force(mesh, child, omega) for child, c in enumerate(mesh.beams) if c.support and c.support[0] == beam)


def _tension(mesh: Mesh, beam: int, x: np.ndarray, omega: float) -> np.ndarray:
    """Centrifugal tension (lb) at stations x of the undeformed blade: the pull of what lies outboard when x
    is outboard of the beam's axial support, the (compressive) push of what lies inboard when it is inboard;
    a supported beam pulls at its support station."""
    spec = mesh.beams[beam]
    x = np.asarray(x, float)
    cumulative = _cumulative_force(spec, x, omega)
    total = float(_cumulative_force(spec, spec.nodes[-1:], omega)[0])
    children = [(c.support[1], _beam_force(mesh, child, omega)) for child, c in enumerate(mesh.beams)
                if c.support and c.support[0] == beam]
    outboard = total - cumulative + sum(f * (at > x) for at, f in children)
    inboard = cumulative + sum(f * (at <= x) for at, f in children)
    return np.where(x >= spec.support_x, outboard, -inboard)


def assemble(mesh: Mesh, omega: float, book: StationBook, aero_x: np.ndarray, aero_width: np.ndarray,
             aero_beam: int, bearings: list[tuple[int, int, np.ndarray, np.ndarray]], horn: tuple | None,
             measure: dict[str, int], where: Mount = Mount()) -> BeamBlade:
    """The beam blade from its mesh and section laws: mass points on every element, strain points, the
    stations already requested in `book` plus the aerodynamic centres (bearings: (station a, station b,
    k_translation, k_rotation); horn: (station, arm, link) or None), mounted in the hub frame by `where`."""
    mass_station, mass_offset, mass = [], [], []
    s_rows, s_w, s_f, s_c, s_gj, s_tw = [], [], [], [], [], []
    for beam, spec in enumerate(mesh.beams):
        for a, b in zip(spec.nodes[:-1], spec.nodes[1:]):
            xs, ws = gauss(a, b, MASS_GAUSS_POINTS)
            sec = spec.section
            for x, w, m, fi, ci in zip(xs, ws, sec.mass(xs), sec.flap_inertia(xs), sec.chord_inertia(xs)):
                st = book.at(beam, x)
                for y_off, z_off in section_offsets(m, fi, ci):
                    mass_station.append(st), mass_offset.append((0.0, y_off, z_off)), mass.append(0.25 * m * w)
            # bending on the Gauss points, torsion on the midpoint (no GJ on the one, no EI on the other)
            xs, ws = gauss(a, b, STRAIN_GAUSS_POINTS)
            xs, ws = np.append(xs, 0.5 * (a + b)), np.append(ws, b - a)
            bending = np.arange(xs.size) < STRAIN_GAUSS_POINTS
            rr = mesh.rows(beam, xs)
            s_rows.append(np.stack([-rr["ddw"], rr["ddv"], rr["alpha"], rr["dalpha"], -rr["dw"], rr["dv"]], 1))
            s_w.append(ws), s_tw.append(sec.twist(xs))
            s_f.append(bending * sec.flap_ei(xs)), s_c.append(bending * sec.chord_ei(xs))
            s_gj.append(~bending * sec.gj(xs))
    aero_station = [book.at(aero_beam, x) for x in aero_x]
    keys = book.keys
    beam_of, x_of = np.array([k[0] for k in keys]), np.array([k[1] for k in keys])
    rows = np.zeros((len(keys), 5, mesh.n_dofs))
    G = np.zeros((len(keys), mesh.n_dofs, mesh.n_dofs))
    stretch = np.zeros(len(keys))
    grams = _Paths(mesh, _slope_gram(mesh), PATH_GAUSS_POINTS)
    # the centripetal acceleration of a coned station, Omega^2 x cos(precone) from the shaft, pulls along the
    # coned axis with a further cos(precone)
    axial_omega = omega * math.cos(where.precone_rad)
    stretches = _Paths(mesh, lambda b, xs: _tension(mesh, b, xs, axial_omega) / mesh.beams[b].section.ea(xs),
                       STRETCH_GAUSS_POINTS)
    for beam in range(len(mesh.beams)):
        on = np.flatnonzero(beam_of == beam)
        if on.size:
            rr = mesh.rows(beam, x_of[on])
            rows[on] = np.stack([rr["v"], rr["w"], rr["dv"], rr["dw"], rr["alpha"]], 1)
            G[on] = grams(beam, x_of[on]) + _tie_gram(mesh, beam)
            stretch[on] = stretches(beam, x_of[on])
    path_slopes, path_weights = _path_quadrature(mesh, beam_of, x_of)
    stations = Stations(x=x_of, twist=np.array([k[2] for k in keys]), stretch=stretch, rows=rows, G=G, mount=where,
                        path_slopes=path_slopes, path_weights=path_weights)
    strain = Strain(rows=np.concatenate(s_rows), weight=np.concatenate(s_w), flap_ei=np.concatenate(s_f),
                    chord_ei=np.concatenate(s_c), gj=np.concatenate(s_gj), twist=np.concatenate(s_tw))
    return BeamBlade(mesh=mesh, stations=stations, strain=strain, mass_station=np.array(mass_station, dtype=int),
                     mass_offset=np.array(mass_offset).reshape(-1, 3), mass=np.array(mass),
                     aero_station=np.array(aero_station, dtype=int), aero_width=np.asarray(aero_width, float),
                     bearings=tuple(Bearing(a, b, np.asarray(kt, float), np.asarray(kr, float))
                                    for a, b, kt, kr in bearings),
                     horn=Horn(*horn) if horn else None, measure=measure, basis=np.eye(mesh.n_dofs))


# --- the Table 4 blade ------------------------------------------------------------------------------

def _law(dist) -> Callable[[np.ndarray], np.ndarray]:
    """A case Distribution as a function of the span station (linear between its stations)."""
    return lambda x: np.interp(x, dist.station_in, dist.value)


def _check_supported(case: SubCase) -> None:
    r = case.model.rotor
    d = r.dual_load_path
    refuse = []
    xi, xo, R = d.inner_bearing.station_in, d.outer_bearing.station_in, r.radius_in
    if not 0.0 < xi < xo < R:
        refuse.append(f"bearing stations {xi}, {xo} not inside (0, {R}) in order")
    if not xi <= r.pitch_link.horn_station_in < R:
        refuse.append(f"a pitch-horn station {r.pitch_link.horn_station_in} in off the cuff/blade ({xi}..{R} in)")
    if case.model.aero.root_cutout_r_over_R * R < xi:
        refuse.append("aerodynamic panels inboard of the inner bearing (no cuff or blade there)")
    if refuse:
        raise UnsupportedFeature("solver_modal", case.id, "; ".join(refuse))


YOKE, CUFF_BLADE = 0, 1


def build_beam_blade(case: SubCase) -> BeamBlade:
    """The elastic Table 4 blade of a sub-case in nodal coordinates (docs/design.md "Conventions of the elastic
    stage"): the yoke from the hub centre to the outer bearing, clamped, with a node at the inner bearing;
    the cuff/blade from the inner bearing to the tip, held axially by the outer bearing; mass halved on
    yoke and cuff where they run side by side; twist on the blade only."""
    _check_supported(case)
    m, r = case.model, case.model.rotor
    num, el = case.numerics.modal, r.elastic
    R = r.radius_in
    xi, xo = r.dual_load_path.inner_bearing.station_in, r.dual_load_path.outer_bearing.station_in
    m_line = r.weight_per_length_lb_per_in / GRAVITY_IN_PER_S2
    i_flap, i_chord = r.section_flap_inertia_lb_s2, r.section_chord_inertia_lb_s2
    twist_rate = math.radians(r.twist_rate_deg_per_radius) / R
    twist_root = math.radians(r.twist_at_75_percent_deg) - twist_rate * 0.75 * R

    def share_yoke(x):
        return np.where((x > xi) & (x < xo), 0.5, 1.0)

    def share_cuff(x):
        return np.where(x < xo, 0.5, 1.0)

    def by_part(x, cuff, blade):
        return np.where(x < xo, cuff(x), blade(x))

    yoke = Section(flap_ei=_law(el.yoke.flap_stiffness_lb_in2), chord_ei=_law(el.yoke.chord_stiffness_lb_in2),
                   gj=_law(el.yoke.torsion_stiffness_lb_in2), ea=_law(el.yoke.axial_stiffness_lb),
                   mass=lambda x: share_yoke(x) * m_line, flap_inertia=lambda x: share_yoke(x) * i_flap,
                   chord_inertia=lambda x: share_yoke(x) * i_chord, twist=lambda x: 0.0 * x)
    cuff_blade = Section(
        flap_ei=lambda x: by_part(x, _law(el.cuff.flap_stiffness_lb_in2), _law(el.blade.flap_stiffness_lb_in2)),
        chord_ei=lambda x: by_part(x, _law(el.cuff.chord_stiffness_lb_in2), _law(el.blade.chord_stiffness_lb_in2)),
        gj=lambda x: by_part(x, _law(el.cuff.torsion_stiffness_lb_in2), _law(el.blade.torsion_stiffness_lb_in2)),
        ea=lambda x: by_part(x, _law(el.cuff.axial_stiffness_lb), _law(el.blade.axial_stiffness_lb)),
        mass=lambda x: share_cuff(x) * m_line, flap_inertia=lambda x: share_cuff(x) * i_flap,
        chord_inertia=lambda x: share_cuff(x) * i_chord,
        twist=lambda x: np.where(x > xo, twist_root + twist_rate * x, 0.0))
    mesh = Mesh(beams=(
        BeamSpec(nodes=mesh_stations(0.0, xi, xo, num.beam_elements_yoke), section=yoke, clamped_root=True,
                 support_x=0.0),
        BeamSpec(nodes=np.concatenate([np.linspace(xi, xo, num.beam_elements_cuff + 1),
                                       np.linspace(xo, R, num.beam_elements_blade + 1)[1:]]),
                 section=cuff_blade, clamped_root=False, support_x=xo, support=(YOKE, xo))))
    book = StationBook(mesh)
    horn_x = r.pitch_link.horn_station_in
    measure = dict(tip=book.at(CUFF_BLADE, R), mid=book.at(CUFF_BLADE, 0.5 * R),
                   horn=book.at(CUFF_BLADE, horn_x, 0.0), pitch075=book.at(CUFF_BLADE, 0.75 * R))
    bearings = []
    for bearing, x in ((r.dual_load_path.inner_bearing, xi), (r.dual_load_path.outer_bearing, xo)):
        kx = 0.0 if x == xo else bearing.kx_lb_per_in      # the outer bearing is the cuff/blade's axial support
        bearings.append((book.at(YOKE, x), book.at(CUFF_BLADE, x, 0.0),    # cuff side: untwisted
                         (kx, bearing.ky_lb_per_in, bearing.kz_lb_per_in),
                         (bearing.ktheta_x_in_lb_per_rad, bearing.ktheta_y_in_lb_per_rad,
                          bearing.ktheta_z_in_lb_per_rad)))
    link = pitch_link(case)
    a = m.aero
    edges = panel_edges(a, R)
    omega = m.operating.rotor_speed_rpm * 2 * math.pi / 60.0
    return assemble(mesh, omega, book, 0.5 * (edges[1:] + edges[:-1]), np.diff(edges), CUFF_BLADE, bearings,
                    (measure["horn"], link.horn_pos - np.array([horn_x, 0.0, 0.0]), link), measure, mount(case))


def deformed_tangent(blade: BeamBlade, y: np.ndarray, station: int) -> np.ndarray:
    """Unit tangent of the deformed axis at a station in the hub frame (inextensional: the blade frame's
    (sqrt(1 - v'^2 - w'^2), v', w'), mounted)."""
    local = blade.stations.subset([station]).local(y)[..., 0, :]
    t = np.stack([np.sqrt(1.0 - local[..., 2]**2 - local[..., 3]**2), local[..., 2], local[..., 3]], -1)
    return blade.stations.mount.vectors(t)
