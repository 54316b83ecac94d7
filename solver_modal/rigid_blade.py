"""The rigid blade: a hub-fixed body (hub arm or yoke) and a feathering body (blade, or cuff and blade), its
mass points, aerodynamic panels and springs, in the blade frame.

Single load path: 1 coordinate, the feathering theta_f of the blade outboard of the pitch bearing.
Dual load path: 5 coordinates of the cuff + blade rigid body: feathering theta_f, the chordwise and
flapwise translation (v, w) of its outer-bearing point (the bearing is axially rigid, so the point stays
at 7.5 in) and the small bending rotation vector eta = (0, eta_y, eta_z) applied after the feathering:
rho = P_o + (0, v, w) + R(eta) Rx(theta_f) (rho0 - P_o).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass

import numpy as np

from cases import SubCase
from cases.constants import GRAVITY_IN_PER_S2

from .blade import Mount, PitchLink, mount, pitch_link
from .kinematics import complex_jacobian, rotation_from_vector, rotation_x
from .panels import panel_edges

SPAN_GAUSS_POINTS_BLADE = 10
"""Gauss points on the twisted blade: the section inertias rotate with the twist, so the
quadrature is not exact; 10 points leave a relative error far below 1e-10 for -40 deg/R."""
SPAN_GAUSS_POINTS_STRAIGHT = 2
"""Gauss points on untwisted segments: exact for the constant mass and its first and second moments."""


@functools.cache
def _legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    return np.polynomial.legendre.leggauss(n)


def gauss(a: float, b: float, n: int) -> tuple[np.ndarray, np.ndarray]:
    """n-point Gauss-Legendre stations and weights on [a, b]."""
    x, w = _legendre(n)
    return 0.5 * (b - a) * x + 0.5 * (b + a), 0.5 * (b - a) * w


def section_offsets(mass_per_length: float, flap_inertia: float, chord_inertia: float) -> np.ndarray:
    """Four section points (y, z) carrying a quarter of the mass each, zero first moment and the two second moments.

    Points at (+/-d_y, 0) and (0, +/-d_z): sum m y^2 = chord inertia, sum m z^2 = flap inertia, sum m y z = 0
    (flap inertia about the chord line, chord inertia about the thickness axis). A rigid section's kinetic
    energy depends only on these moments, so the representation is exact."""
    dy = math.sqrt(2.0 * chord_inertia / mass_per_length) if chord_inertia > 0 else 0.0
    dz = math.sqrt(2.0 * flap_inertia / mass_per_length) if flap_inertia > 0 else 0.0
    return np.array([[dy, 0.0], [-dy, 0.0], [0.0, dz], [0.0, -dz]])


def _section_points(stations, weights, mass_per_length, flap_inertia, chord_inertia, twist, body):
    """Mass points of sections at the given stations, their offsets turned by the twist."""
    offsets = section_offsets(mass_per_length, flap_inertia, chord_inertia)
    pos, mass, bodies = [], [], []
    for x, w, tw in zip(stations, weights, twist):
        c, s = math.cos(tw), math.sin(tw)
        for y, z in offsets:
            pos.append((x, y * c - z * s, y * s + z * c))
            mass.append(0.25 * mass_per_length * w)
            bodies.append(body)
    return pos, mass, bodies


@dataclass(frozen=True)
class RigidBlade:
    """One rigid blade. Body 0 is hub-fixed (hub arm or yoke), body 1 the feathering body (blade, or cuff and
    blade). Nominal positions are in the blade frame at zero collective and zero deflection."""

    load_path: str
    dof_names: tuple[str, ...]
    mass_body: np.ndarray          # (P,) 0 or 1
    mass_pos: np.ndarray           # (P, 3) nominal positions, section offsets rotated by built-in twist
    mass: np.ndarray               # (P,) lb-s^2/in
    aero_body: np.ndarray          # (A,)
    aero_pos: np.ndarray           # (A, 3) panel centres on the pitch axis
    aero_chord: np.ndarray         # (A, 3) unit vector toward the leading edge (with twist)
    aero_normal: np.ndarray        # (A, 3) unit normal (with twist)
    aero_width: np.ndarray         # (A,) in
    chord_in: float
    link: PitchLink
    feather_spring: float          # single load path pitch bearing, in-lb/rad
    outer_station: float           # dual: outer bearing station (axially rigid)
    inner_station: float
    inner_k: np.ndarray            # (3,) kx, ky, kz of the inner bearing, lb/in
    outer_k: np.ndarray            # (3,) (unused kx), ky, kz of the outer bearing
    rot_k: np.ndarray              # (3,) summed rotational stiffness of both bearings, in-lb/rad
    tip_pos: np.ndarray            # (3,)
    pitch075_chord: np.ndarray     # (3,) chord vector of the 0.75 R section, body 1
    twist_075_rad: float
    lock_feathering: bool = False
    mount: Mount = Mount()
    spring_rest_q: np.ndarray | None = None  # where the bearings rest (None: zero collective and deflection)

    @property
    def n_dof(self) -> int:
        return len(self.dof_names)

    @property
    def dof_is_translation(self) -> tuple[bool, ...]:
        return tuple(name.endswith("_in") for name in self.dof_names)

    def rest(self, collective: float) -> np.ndarray:
        """Coordinates of the undeflected blade at the commanded collective."""
        return np.eye(1, self.n_dof).ravel() * collective

    def pose(self, q: np.ndarray, collective) -> tuple[np.ndarray, np.ndarray]:
        """Rotation R and translation t of the feathering body, rho = t + R rho0; q (..., n_dof)."""
        if self.n_dof == 0:                  # feathering locked at the commanded collective
            R = rotation_x(np.asarray(collective, dtype=float) + np.zeros(q.shape[:-1]))
            return R, np.zeros(q.shape[:-1] + (3,), dtype=R.dtype)
        if self.load_path == "single":
            R = rotation_x(q[..., 0])
            return R, np.zeros(q.shape[:-1] + (3,), dtype=R.dtype)
        z = np.zeros_like(q[..., 0])
        R = rotation_from_vector(np.stack([z, q[..., 3], q[..., 4]], -1)) @ rotation_x(q[..., 0])
        po = np.array([self.outer_station, 0.0, 0.0])
        t = po + np.stack([z, q[..., 1], q[..., 2]], -1) - R @ po
        return R, t

    def points(self, q: np.ndarray, collective) -> np.ndarray:
        R, t = self.pose(q, collective)

        def moved(body, rho0, translate=True):
            out = np.einsum("...ij,pj->...pi", R, rho0) + (t[..., None, :] if translate else 0.0)
            return np.where(body[:, None] == 1, out, rho0)

        at = self.mount
        return np.concatenate([at.positions(moved(self.mass_body, self.mass_pos)),
                               at.positions(moved(self.aero_body, self.aero_pos)),
                               at.vectors(moved(self.aero_body, self.aero_chord, False)),
                               at.vectors(moved(self.aero_body, self.aero_normal, False))], -2)

    def spring_energy(self, q: np.ndarray, tilt: np.ndarray, collective) -> np.ndarray:
        """Pitch link, pitch bearing and dual-load-path bearing energy (in-lb) of one blade."""
        if self.n_dof == 0:
            return np.zeros(q.shape[:-1], dtype=q.dtype)
        pose = self.pose(q, collective)
        energy = self.link.energy(self._horn(pose, collective), tilt, collective)
        rest = np.zeros(self.n_dof) if self.spring_rest_q is None else self.spring_rest_q
        dq = q - rest
        if self.load_path == "single":
            return energy + 0.5 * self.feather_spring * dq[..., 0] ** 2
        di = self._inner_offset(pose)
        if self.spring_rest_q is not None:
            di = di - self._inner_offset(self.pose(rest, collective))
        energy = energy + 0.5 * np.sum(self.inner_k * di * di, axis=-1)
        energy = energy + 0.5 * (self.outer_k[1] * dq[..., 1] ** 2 + self.outer_k[2] * dq[..., 2] ** 2)
        # bearing rotations: feathering about the yoke axis, then bending rotations (parametrization of `pose`)
        return energy + 0.5 * (self.rot_k[0] * dq[..., 0] ** 2 + self.rot_k[1] * dq[..., 3] ** 2
                               + self.rot_k[2] * dq[..., 4] ** 2)

    def _horn(self, pose, collective):
        """The horn point in the hub frame (mounted), gimbal untilted, for a `pose` (R, t)."""
        R, t = pose
        return self.mount.positions(t + np.einsum("...ij,...j->...i", R, self.link.on_body(self.link.horn_pos,
                                                                                          collective)))

    def _inner_offset(self, pose):
        """Displacement of the cuff's inner-bearing point from the yoke's (dual load path), for a `pose` (R, t)."""
        R, t = pose
        pi0 = np.array([self.inner_station, 0.0, 0.0])
        return t + np.einsum("...ij,j->...i", R, pi0) - pi0

    def springs_at_rest(self, q: np.ndarray, collective: float) -> RigidBlade:
        if self.n_dof == 0:
            return self
        link = self.link.at_rest(self._horn(self.pose(q, collective), collective), np.zeros(2), collective)
        return dataclasses.replace(self, link=link, spring_rest_q=np.array(q, float))

    def named_rows(self, q: np.ndarray, collective: float) -> dict[str, np.ndarray]:
        """Tip flap (+z), tip lag (-y) and feathering (the body's angular increment about x), all in the hub
        frame's directions, per unit q."""
        if not self.n_dof:
            return dict(flap=np.zeros(0), lag=np.zeros(0), pitch=np.zeros(0))
        tip = complex_jacobian(lambda x: self._moved_tip(x, collective), q)           # (3, n)
        R, _ = self.pose(q, collective)
        dR = complex_jacobian(lambda x: self.pose(x, collective)[0], q)               # (3, 3, n)
        spin = np.einsum("ijn,kj->nik", dR, R)                                       # dR R^T, blade frame
        P = self.mount.rotation
        pitch = np.einsum("ia,nab,jb->nij", P, spin, P)[:, 2, 1]                      # about the hub's x axis
        return dict(flap=tip[2], lag=-tip[1], pitch=pitch)

    def _moved_tip(self, q, collective):
        R, t = self.pose(q, collective)
        return self.mount.positions(t + np.einsum("...ij,j->...i", R, self.tip_pos))

    def trim_outputs(self, q: np.ndarray, collective: float) -> dict[str, float]:
        R, _ = self.pose(q, collective)
        chord = R @ self.pitch075_chord
        return dict(pitch_075_rad=float(math.atan2(chord[2], chord[1])))


def build_rigid_blade(case: SubCase, lock_feathering: bool = False) -> RigidBlade:
    r = case.model.rotor
    R = r.radius_in
    m_line = r.weight_per_length_lb_per_in / GRAVITY_IN_PER_S2
    i_flap, i_chord = r.section_flap_inertia_lb_s2, r.section_chord_inertia_lb_s2
    twist_rate = math.radians(r.twist_rate_deg_per_radius) / R
    twist_root = math.radians(r.twist_at_75_percent_deg) - twist_rate * 0.75 * R

    def twist(x):
        return twist_root + twist_rate * np.asarray(x)

    pos, mass, bodies = [], [], []

    def add(a, b, share, body, twisted):
        n = SPAN_GAUSS_POINTS_BLADE if twisted else SPAN_GAUSS_POINTS_STRAIGHT
        x, w = gauss(a, b, n)
        tw = twist(x) if twisted else np.zeros_like(x)
        p, mm, bb = _section_points(x, w, share * m_line, share * i_flap, share * i_chord, tw, body)
        pos.extend(p), mass.extend(mm), bodies.extend(bb)

    if r.load_path == "single":
        e = r.single_load_path.pitch_bearing_station_in
        add(0.0, e, 1.0, 0, False)          # rigid hub arm, hub-fixed
        add(e, R, 1.0, 1, True)             # blade, feathers at the pitch bearing
        blade_start = e
        dofs = ("feather",)
        inner = outer = e
        inner_k = outer_k = rot_k = np.zeros(3)
        feather_spring = r.single_load_path.feathering_stiffness_in_lb_per_rad
    else:
        d = r.dual_load_path
        inner, outer = d.inner_bearing.station_in, d.outer_bearing.station_in
        add(0.0, inner, 1.0, 0, False)      # yoke alone
        add(inner, outer, 0.5, 0, False)    # yoke beside the cuff: half the mass and inertias
        add(inner, outer, 0.5, 1, False)    # cuff
        add(outer, R, 1.0, 1, True)         # blade, joined to the cuff
        blade_start = outer
        dofs = ("feather", "outer_chord_in", "outer_flap_in", "bend_flap_rad", "bend_chord_rad")
        ib, ob = d.inner_bearing, d.outer_bearing
        inner_k = np.array([ib.kx_lb_per_in, ib.ky_lb_per_in, ib.kz_lb_per_in])
        outer_k = np.array([0.0, ob.ky_lb_per_in, ob.kz_lb_per_in])
        rot_k = np.array([ib.ktheta_x_in_lb_per_rad + ob.ktheta_x_in_lb_per_rad,
                          ib.ktheta_y_in_lb_per_rad + ob.ktheta_y_in_lb_per_rad,
                          ib.ktheta_z_in_lb_per_rad + ob.ktheta_z_in_lb_per_rad])
        feather_spring = 0.0
    if lock_feathering:
        if r.load_path != "single":
            raise ValueError("lock_feathering is a verification set-up for the single load path")
        dofs = ()

    a = case.model.aero
    edges = panel_edges(a, R)
    centres = 0.5 * (edges[1:] + edges[:-1])
    tw = np.where(centres >= blade_start, twist(centres), 0.0)
    zero = 0 * tw
    tw75 = float(twist(0.75 * R))
    return RigidBlade(
        load_path=r.load_path, dof_names=dofs,
        mass_body=np.array(bodies), mass_pos=np.array(pos), mass=np.array(mass),
        aero_body=(centres > blade_start).astype(int),      # panels inboard of the blade sit on the hub arm/yoke
        aero_pos=np.stack([centres, zero, zero], axis=1),
        aero_chord=np.stack([zero, np.cos(tw), np.sin(tw)], axis=1),
        aero_normal=np.stack([zero, -np.sin(tw), np.cos(tw)], axis=1), aero_width=np.diff(edges),
        chord_in=r.chord_in, link=pitch_link(case), feather_spring=feather_spring,
        outer_station=outer, inner_station=inner, inner_k=inner_k, outer_k=outer_k, rot_k=rot_k,
        tip_pos=np.array([R, 0.0, 0.0]), pitch075_chord=np.array([0.0, math.cos(tw75), math.sin(tw75)]),
        twist_075_rad=tw75, lock_feathering=lock_feathering, mount=mount(case))
