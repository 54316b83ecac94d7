"""The springs' rest state (rotor.spring_rest, assumption A-SPRINGS) in solver_modal: with "trim" the stability
equations take the spring Hessian of the link and bearings at rest in the trimmed state. Where no spring is loaded
at the trim the two readings are one model; where the link is loaded, the difference is the closed form of its
preload's geometric stiffness."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from modal_testing import subcase, variant

import solver_modal
from solver_modal.geometry import build_model
from solver_modal.trim import solve_trim, spring_gradient, spring_hessian

FIG3 = "fig03_single_load_path[delta3_deg=-15]"
FIG4 = "fig04_dual_load_path[delta3_deg=-15]"
FIG7 = "fig07_elastic_rotor"
ROUND_OFF = 1e-10
"""Relative agreement of the roots where nothing is loaded at the trim: the vacuum equilibrium is a Newton solve
(residual ~1e-12), so the rest states it gives are round-off, not zero; a preload of 1 lb would move the
feathering roots by ~1e-2 relative."""
CLOSED_FORM = 1e-6
"""The spring Hessians are central differences of complex-step gradients (~1e-9 relative of the link stiffness
k c^2 = 6.6e3 in-lb/rad, i.e. ~1e-5 in-lb/rad against the 17.3 and 60.0 in-lb/rad left out at 20 and 40 deg;
measured 6e-9 in-lb/rad); a term of the closed form missed shows at 1e-2 or more."""


def with_rest(sc, rest: str):
    return variant(sc, rotor=dict(spring_rest=rest))


def unloaded(name: str):
    """A vacuum set-up with nothing loaded at its equilibrium: zero collective, untwisted (no propeller moment on
    the sections), no precone (the centrifugal force along the pitch axis), shaft fixed."""
    return variant(subcase(name), speeds_kt=[0.0], aero=dict(loads="none"), airframe=dict(model="fixed"),
                   rotor=dict(twist_at_75_percent_deg=0.0, twist_rate_deg_per_radius=0.0))


@pytest.mark.parametrize("name", [FIG3, FIG4, FIG7])
def test_with_no_preload_at_the_trim_the_two_rest_states_are_one_model(name):
    sc = unloaded(name)
    base = solver_modal.analyze(with_rest(sc, "undeformed")).eigen
    trim = solver_modal.analyze(with_rest(sc, "trim")).eigen
    roots = ["frequency_hz", "real_per_s", "imag_rad_per_s"]
    pd.testing.assert_frame_equal(base[roots], trim[roots], check_exact=False, rtol=ROUND_OFF, atol=ROUND_OFF)


def test_the_trim_is_the_undeformed_readings():
    sc = variant(subcase(FIG3), speeds_kt=[150.0])
    base = solver_modal.analyze(with_rest(sc, "undeformed")).trim
    trim = solver_modal.analyze(with_rest(sc, "trim")).trim
    pd.testing.assert_frame_equal(base.select_dtypes("number"), trim.select_dtypes("number"), check_exact=True)


def vacuum_trim(collective_deg: float):
    """Fig. 3's rigid rotor in vacuum at a collective: the twisted sections' propeller moment loads the link."""
    sc = variant(subcase(FIG3), speeds_kt=[0.0], aero=dict(loads="none"), airframe=dict(model="fixed"),
                 operating=dict(collective_deg=collective_deg))
    model = build_model(sc)
    num = sc.numerics.modal
    trim = solve_trim(model, 0.0, num.trim_max_harmonic, num.trim_azimuths, num.trim_tolerance,
                      num.trim_max_iterations, fixed_collective=math.radians(collective_deg))
    assert trim.converged
    return model.rotor.blade, trim.q_mean, trim.collective_rad


def link_closed_form(blade, q, collective) -> tuple[float, np.ndarray]:
    """(P, P l'') over (tilt_x, tilt_y, feathering): the link length l = |p - s| of the horn point
    p = R(gamma) Rx(theta) h turned by the gimbal tilt gamma and the feathering theta, both about axes through the
    hub centre (no precone, no undersling), against the swashplate end s. Its second derivatives are the
    transverse projector, (J^T (I - n n^T) J) / l, plus the horn's curvature n . p'' (p' = e x p for each axis
    e, p'' = e_i x (e_j x p) with the tilt outside the feathering)."""
    link = blade.link
    p = blade._horn(q, collective)
    s = link.swash_pos + np.array([0.0, 0.0, float(link.swash_shift(collective))])
    d = p - s
    length = float(np.linalg.norm(d))
    n = d / length
    force = link.stiffness_lb_per_in * (length - link.length_in)
    axes = np.eye(3)[[0, 1, 0]]                      # tilt about x, tilt about y, feathering about the span x
    J = np.stack([np.cross(e, p) for e in axes], 1)
    curvature = np.array([[n @ np.cross(axes[i], np.cross(axes[j], p)) for j in range(3)] for i in range(3)])
    curvature[:2, :2] = 0.5 * (curvature[:2, :2] + curvature[:2, :2].T)   # the tilt's own exponential map
    curvature[2, :2] = curvature[:2, 2]                                    # the tilt turns the feathered horn
    transverse = J.T @ (np.eye(3) - np.outer(n, n)) @ J / length
    return force, force * (transverse + curvature)


@pytest.mark.parametrize("collective_deg", [20.0, 40.0])
def test_the_link_preload_stiffness_left_out_is_its_closed_form(collective_deg):
    blade, q, collective = vacuum_trim(collective_deg)
    force, expected = link_closed_form(blade, q, collective)
    assert abs(force) > 5.0                          # the propeller moment loads the link (lb)
    zero = np.zeros(2)
    relaxed = blade.springs_at_rest(q, collective)
    removed = spring_hessian(blade, q, zero, collective) - spring_hessian(relaxed, q, zero, collective)
    np.testing.assert_allclose(removed, expected, atol=CLOSED_FORM * np.abs(expected).max())
    # at rest in the trimmed state the springs carry nothing there
    np.testing.assert_allclose(spring_gradient(relaxed, q, zero, collective), 0.0, atol=1e-9)


def test_the_elastic_blades_springs_rest_in_the_trimmed_state():
    """Fig. 7 at 180 kt: at rest at the trim the bearings and the link store nothing there (a sum of squares: no
    load either), while the undeformed rest stores the preloads' energy; the beams' strain energy is no spring."""
    sc = variant(subcase(FIG7), speeds_kt=[180.0])
    model = build_model(sc)
    found = solver_modal._elastic_trim(model, sc, model.speeds_in_per_s[0], [], model.rotor.blade, None)
    assert found.trim.converged
    blade, q, collective = found.blade, found.trim.q_mean, found.trim.collective_rad
    relaxed = blade.springs_at_rest(q, collective).beam
    local = relaxed._joint_view.local(blade.coordinates(q, collective))
    tilt = np.zeros(2)
    assert abs(relaxed.joint_energy(local, tilt, collective)) < 1e-20
    assert blade.beam.joint_energy(local, tilt, collective) > 1e-2        # in-lb
