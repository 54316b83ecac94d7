"""solver_modal's beam strain: the curvature it integrates is the body curvature of its own section triads."""

from __future__ import annotations

import numpy as np
import pytest
from modal_testing import subcase

from solver_modal.beam import (
    CUFF_BLADE,
    TANGENT_SERIES_BELOW,
    YOKE,
    Stations,
    build_beam_blade,
    curvature,
    section_triads,
)
from solver_modal.kinematics import COMPLEX_STEP

STEP_IN = 1e-5
"""Central-difference step along the span (in): measured truncation error 1e-9 of the largest curvature at the
0.4-rad state (it falls as STEP_IN^2 from 1e-2 in: 1e-3, 1e-5, 1e-7, 1e-9), round-off 1e-16 / STEP_IN ~ 1e-11."""
AGREEMENT = 1e-7
"""Relative agreement of formula and finite differences: 100x the measured truncation error."""


def _state(blade, slope_rad: float, seed: int) -> np.ndarray:
    """Random nodal coordinates: bending slopes up to slope_rad, displacements up to slope_rad x 1 in (the
    elements are 2.5-5.8 in long, so the slopes between nodes stay of order slope_rad), elastic twist and
    feathering up to 0.5 rad."""
    rng = np.random.default_rng(seed)
    kind = np.tile(np.arange(5), blade.mesh.n_dofs // 5)
    scale = np.where((kind == 1) | (kind == 3), slope_rad, np.where(kind == 4, 0.5, slope_rad * 1.0))
    return rng.uniform(-1.0, 1.0, blade.mesh.n_dofs) * scale


def _strain_point(mesh, beam: int, x: np.ndarray, d: np.ndarray) -> np.ndarray:
    """(-w'', v'', alpha, alpha', -w', v') at stations x of one beam, as the strain points take them."""
    rr = mesh.rows(beam, x)
    return np.stack([-rr["ddw"], rr["ddv"], rr["alpha"], rr["dalpha"], -rr["dw"], rr["dv"]], 1) @ d


def _triad_curvature(mesh, beam: int, x: np.ndarray, d: np.ndarray) -> np.ndarray:
    """axial(T^T dT/dx) - e_x alpha_0' by central differences of solver_modal's own section triads."""
    twist = mesh.beams[beam].section.twist
    xs = np.concatenate([x - STEP_IN, x, x + STEP_IN])
    rr = mesh.rows(beam, xs)
    rows = np.stack([rr["v"], rr["w"], rr["dv"], rr["dw"], rr["alpha"]], 1)
    stations = Stations(x=xs, twist=twist(xs), stretch=np.zeros(xs.size), rows=rows,
                        G=np.zeros((xs.size, d.size, d.size)))
    T = section_triads(stations, stations.local(d)).reshape(3, x.size, 3, 3)
    W = np.swapaxes(T[1], -1, -2) @ (T[2] - T[0]) / (2 * STEP_IN)
    axial = 0.5 * np.stack([W[:, 2, 1] - W[:, 1, 2], W[:, 0, 2] - W[:, 2, 0], W[:, 1, 0] - W[:, 0, 1]], -1)
    axial[:, 0] -= (twist(x + STEP_IN) - twist(x - STEP_IN)) / (2 * STEP_IN)
    return axial


def _inside_elements(nodes: np.ndarray, per_element: int = 3) -> np.ndarray:
    """Stations strictly inside every element (the shape functions' second derivatives jump at the nodes)."""
    s = (np.arange(per_element) + 0.5) / per_element
    return (nodes[:-1, None] + s * np.diff(nodes)[:, None]).ravel()


@pytest.mark.parametrize("slope_rad", [0.05, 0.4])
def test_strain_curvature_is_the_curvature_of_the_section_triads(slope_rad):
    """On a state with slopes of 0.05 rad (the tangent coefficients' series) and 0.4 rad (their closed forms),
    every curvature component at stations inside every element of yoke and cuff/blade."""
    blade = build_beam_blade(subcase("fig07_elastic_rotor"))
    mesh = blade.mesh
    d = _state(blade, slope_rad, seed=7)
    for beam in (YOKE, CUFF_BLADE):
        x = _inside_elements(mesh.beams[beam].nodes)
        z = _strain_point(mesh, beam, x, d)
        slopes2 = z[:, 4]**2 + z[:, 5]**2
        assert np.any(slopes2 > TANGENT_SERIES_BELOW) == (slope_rad > 0.1)
        formula = curvature(z, mesh.beams[beam].section.twist(x))
        reference = _triad_curvature(mesh, beam, x, d)
        scale = np.max(np.abs(reference))
        np.testing.assert_allclose(formula, reference, rtol=0, atol=AGREEMENT * scale)
        # the slope^2 terms are what is checked: the linear curvature alone misses them by far more
        linear = curvature(z * np.array([1, 1, 1, 1, 0, 0]), mesh.beams[beam].section.twist(x))
        assert np.max(np.abs(linear - reference)) > 100 * AGREEMENT * scale


def test_curvature_is_complex_analytic_across_the_series_switch():
    """The complex step of the curvature matches a real central difference on either side of the switch from
    the tangent coefficients' series to their closed forms (the energies are differentiated by complex step)."""
    rng = np.random.default_rng(3)
    direction = rng.normal(size=6)
    for t2 in (0.9 * TANGENT_SERIES_BELOW, 1.1 * TANGENT_SERIES_BELOW):
        z = rng.normal(size=6) * np.array([0.01, 0.01, 0.3, 0.01, 1.0, 1.0])
        z[4:] *= np.sqrt(t2 / np.sum(z[4:]**2))
        twist = np.array(0.2)
        step = curvature(z + 1j * COMPLEX_STEP * direction, twist).imag / COMPLEX_STEP
        h = 1e-6
        central = (curvature(z + h * direction, twist) - curvature(z - h * direction, twist)) / (2 * h)
        np.testing.assert_allclose(step, central, rtol=1e-7, atol=1e-12)


@pytest.mark.parametrize("slope_rad", [0.05, 0.4])
def test_section_x_axis_is_the_inextensional_axis_tangent(slope_rad):
    """The triads' x axis is the unit tangent (sqrt(1 - s^2), v', w') of an inextensional axis whose lateral slopes
    are v', w' (s^2 = v'^2 + w'^2): the bending angle is arcsin(s), not s (which leaves it by s^3 / 6)."""
    blade = build_beam_blade(subcase("fig07_elastic_rotor"))
    mesh = blade.mesh
    d = _state(blade, slope_rad, seed=11)
    for beam in (YOKE, CUFF_BLADE):
        x = _inside_elements(mesh.beams[beam].nodes)
        rr = mesh.rows(beam, x)
        rows = np.stack([rr["v"], rr["w"], rr["dv"], rr["dw"], rr["alpha"]], 1)
        stations = Stations(x=x, twist=mesh.beams[beam].section.twist(x), stretch=np.zeros(x.size), rows=rows,
                            G=np.zeros((x.size, d.size, d.size)))
        local = stations.local(d)
        dv, dw = local[:, 2], local[:, 3]
        tangent = np.stack([np.sqrt(1 - dv**2 - dw**2), dv, dw], -1)
        # rounding of the Rodrigues formula and the arcsin: 1e-15 on unit vectors
        np.testing.assert_allclose(section_triads(stations, local)[:, :, 0], tangent, rtol=0, atol=1e-14)
