"""The springs' rest state (rotor.spring_rest, assumption A-SPRINGS) in solver_modal: with "trim" the pitch links
and bearings rest in the baseline trim, the model at rest is trimmed again (its own equilibrium) and linearized
there. Where no spring is loaded at the trim the two readings are one model; where the springs are loaded, the first
trim is out of balance by exactly their loads and the second is balanced; resting the link leaves out the closed
form of its preload's geometric stiffness at the first trim."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from modal_testing import subcase, variant

import solver_modal
from solver_modal.geometry import build_model
from solver_modal.trim import TrimProblem, solve_trim, spring_gradient, spring_hessian

FIG3 = "fig03_single_load_path[delta3_deg=-15]"
FIG4 = "fig04_dual_load_path[delta3_deg=-15]"
FIG7 = "fig07_elastic_rotor"
ROUND_OFF = 1e-10
"""Relative agreement of the roots where nothing is loaded at the trim: the vacuum equilibrium is a Newton solve
(residual ~1e-12), so the rest states it gives are round-off, not zero; a preload of 1 lb would move the
feathering roots by ~1e-2 relative."""
REBUILT_BASIS = 1e-9
"""The elastic rotor's second trim builds its blade-mode basis again about the state (elastic_blade.trim_on_modes,
mode_basis = "trim"), now with the link at rest: the rest it replaces is the round-off stretch of the link at zero
collective, 2.7e-10 in (2.7e-7 lb on the 975 lb/in link; measured), which moves the truncated model's roots through
the basis by 2.1e-10 relative (measured, 76 Hz); 1e-9 is five times that, inside the 3e-9 the 1e-2-per-lb estimate
above gives for that preload."""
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
    tolerance = REBUILT_BASIS if name == FIG7 else ROUND_OFF
    pd.testing.assert_frame_equal(base[roots], trim[roots], check_exact=False, rtol=tolerance, atol=ROUND_OFF)


def first_and_second_trim(sc):
    """The baseline trim (springs unstrained at zero) and the second trim, of the model whose springs rest in the
    first, as analyze finds them; with both models."""
    model = build_model(sc)
    speed = model.speeds_in_per_s[0]
    first = solver_modal._rigid_trim(model, sc, speed, [], None)
    assert first.converged
    second, at_rest, _ = solver_modal._trim_with_springs_at_rest(model, sc, speed, first, model.rotor.blade, 0)
    return model, at_rest, first, second


def trim_residual(model, sc, trim) -> np.ndarray:
    """The scaled harmonic-balance residual of a model at a trim's unknowns."""
    num = sc.numerics.modal
    return TrimProblem(model, trim.speed_in_per_s, num.trim_max_harmonic, num.trim_azimuths).evaluate(
        trim.unknowns[None])[0][0]


def test_the_second_trim_balances_the_model_at_rest_and_the_first_trim_does_not():
    """Fig. 3 at 150 kt: resting the springs in the first trim leaves the loads they carried there unbalanced,
    exactly: the blade rows of the model at rest's residual at the first trim are the baseline's plus the
    baseline's spring gradient over the residual's scale (the springs at rest have none there, and nothing else
    changes). The second trim is that model's own zero-torque equilibrium, at another collective. Both sides are
    the same complex-step gradient, so they agree to round-off (1e-12 of residuals of order 1e-3 here)."""
    sc = variant(subcase(FIG3), speeds_kt=[150.0])
    model, at_rest, first, second = first_and_second_trim(with_rest(sc, "trim"))
    tolerance = sc.numerics.modal.trim_tolerance
    baseline = trim_residual(model, sc, first)
    assert np.abs(baseline).max() < tolerance
    blade = model.rotor.blade
    carried = spring_gradient(blade, first.q_mean, np.zeros(2), first.collective_rad)[2:]
    scale = TrimProblem(model, first.speed_in_per_s, 0, 1).blade_scale
    unbalanced = trim_residual(at_rest, sc, first)
    expected = baseline.copy()
    expected[:blade.n_dof] += carried / scale
    np.testing.assert_allclose(unbalanced, expected, rtol=0.0, atol=1e-12)
    assert np.abs(unbalanced).max() > 1e3 * tolerance          # the link's and pitch bearing's loads
    assert second.converged and second.torque_in_lb == pytest.approx(0.0, abs=1e-6)
    assert np.abs(trim_residual(at_rest, sc, second)).max() < tolerance
    assert abs(second.collective_rad - first.collective_rad) > 1e-3          # rad: the springs deflect again


def test_the_analysis_reports_the_second_trim():
    """analyze with spring_rest = "trim" tables the second trim (its collective, converged), not the baseline's."""
    sc = with_rest(variant(subcase(FIG3), speeds_kt=[150.0]), "trim")
    _, _, first, second = first_and_second_trim(sc)
    row = solver_modal.analyze(sc).trim.iloc[0]
    assert row["status"] == "converged" and row["stability_status"] == "computed"
    assert row["commanded_collective_deg"] == pytest.approx(math.degrees(second.collective_rad), abs=1e-9)
    assert abs(row["commanded_collective_deg"] - math.degrees(first.collective_rad)) > 0.1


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
    p = blade._horn(blade.pose(q, collective), collective)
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
