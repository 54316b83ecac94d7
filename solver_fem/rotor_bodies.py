"""Rigid bodies of the rotor: the hub (gimbal body with the hub arms or yokes), rigid cuff/blades, the mast.

Mass properties from a 32-point Gauss integration along each straight segment: 0.06 lb/in from the hub center
to the tip, 0.03 lb/in on each of yoke and cuff where they run side by side (dual load path), with the Table 4
section inertias (flap about the chord line, chord about the thickness axis; halved where yoke and cuff run
side by side; turning with the built-in twist on the blade). docs/design.md "Shared modeling conventions", Mass.
Segments run along each blade's (coned) span from the hub center, which undersling moves along the shaft
(rotor_layout); the hub body's node is the hub center.
"""

from __future__ import annotations

import numpy as np

import solver_fem.fe as fe
from cases.constants import GRAVITY_IN_PER_S2
from cases.schema import RigidPylon, Rotor
from solver_fem.rotor_layout import blade_axial, hub_center

_GAUSS_POINTS = 32


def segment_moments(e_r, e_t, start_in, end_in, mass_per_in, flap_inertia, chord_inertia, twist_rad=None,
                    e_x=(1.0, 0.0, 0.0), origin=(0.0, 0.0, 0.0)):
    """(mass, first moment, second moment about the hub-frame origin) of a straight segment with section
    inertias, its points at origin + r e_r.

    Section axes turn nose up by twist_rad(r): chord cos(t) e_t - sin(t) e_x, thickness -sin(t) e_t - cos(t) e_x
    (e_x the blade's own axial direction, coned with e_r by the precone).
    """
    if end_in <= start_in:
        return 0.0, np.zeros(3), np.zeros((3, 3))
    x, w = np.polynomial.legendre.leggauss(_GAUSS_POINTS)
    r = 0.5 * (end_in - start_in) * x + 0.5 * (end_in + start_in)
    w = 0.5 * (end_in - start_in) * w
    t = np.zeros_like(r) if twist_rad is None else twist_rad(r)
    e_x = np.asarray(e_x, dtype=float)
    chord = np.cos(t)[:, None] * e_t - np.sin(t)[:, None] * e_x
    thick = -np.sin(t)[:, None] * e_t - np.cos(t)[:, None] * e_x
    p = np.asarray(origin, dtype=float) + r[:, None] * e_r
    second = (mass_per_in * np.einsum("i,ij,ik->jk", w, p, p)
              + chord_inertia * np.einsum("i,ij,ik->jk", w, chord, chord)
              + flap_inertia * np.einsum("i,ij,ik->jk", w, thick, thick))
    return mass_per_in * w.sum(), mass_per_in * (w @ p), second


def rigid_body_about(parts, node_position):
    """(mass, inertia tensor about the center of mass, center-of-mass offset from the node) of summed segments."""
    mass = sum(p[0] for p in parts)
    first = sum(p[1] for p in parts)
    second = sum(p[2] for p in parts)
    cm = first / mass
    about_cm = second - mass * np.outer(cm, cm)
    return mass, np.trace(about_cm) * np.eye(3) - about_cm, cm - node_position


def add_rigid_rotor_bodies(model: fe.Model, rotor: Rotor, hub: int, bodies, spans, leads, twist_rad,
                           section_inertia: bool = True) -> fe.RigidBodies:
    """The hub body (hub arms 0-2.5 in, or the yokes) and one cuff/blade body per blade node in `bodies`."""
    mass_per_in = rotor.weight_per_length_lb_per_in / GRAVITY_IN_PER_S2
    i_f = rotor.section_flap_inertia_lb_s2 if section_inertia else 0.0
    i_c = rotor.section_chord_inertia_lb_s2 if section_inertia else 0.0
    radius = rotor.radius_in
    center = hub_center(rotor)
    hub_parts, blade_bodies = [], []
    for k, node in enumerate(bodies):
        node_at = model.reference_positions[node]

        def segment(start, end, mass, flap, chord, twist=None, *, k=k):
            return segment_moments(spans[k], leads[k], start, end, mass, flap, chord, twist,
                                   e_x=blade_axial(spans[k], leads[k], rotor.rotation), origin=center)

        if rotor.load_path == "single":
            station = rotor.single_load_path.pitch_bearing_station_in
            hub_parts.append(segment(0.0, station, mass_per_in, i_f, i_c))
            parts = [segment(station, radius, mass_per_in, i_f, i_c, twist_rad)]
        else:
            r_in = rotor.dual_load_path.inner_bearing.station_in
            r_out = rotor.dual_load_path.outer_bearing.station_in
            hub_parts += [segment(0.0, r_in, mass_per_in, i_f, i_c),
                          segment(r_in, r_out, mass_per_in / 2, i_f / 2, i_c / 2)]
            parts = [segment(r_in, r_out, mass_per_in / 2, i_f / 2, i_c / 2),
                     segment(r_out, radius, mass_per_in, i_f, i_c, twist_rad)]
        blade_bodies.append(rigid_body_about(parts, node_at))
    hub_body = rigid_body_about(hub_parts, model.reference_positions[hub])
    everything = [hub_body] + blade_bodies
    return model.add(fe.RigidBodies(np.concatenate([[hub], bodies]), [b[0] for b in everything],
                                    [b[1] for b in everything], [b[2] for b in everything]))


def add_mast(model: fe.Model, shaft: int, pylon: RigidPylon) -> fe.RigidBodies:
    """The rigid pylon's mast (0.01 lb/in over 48 in, Table 1) as a slender rod on the shaft node, aft of it."""
    length = pylon.mast_length_in
    mass = pylon.mast_weight_per_length_lb_per_in / GRAVITY_IN_PER_S2 * length
    lateral = mass * length**2 / 12.0
    return model.add(fe.RigidBodies([shaft], mass, np.diag([0.0, lateral, lateral]), [0.5 * length, 0.0, 0.0]))
