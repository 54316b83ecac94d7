"""solver_modal's foreshortening: the exact inextensional one, U' = sqrt(1 - v'^2 - w'^2) - 1, and the derivatives
the blade modes take of it."""

from __future__ import annotations

import numpy as np
import pytest
from modal_testing import subcase

from solver_modal.beam import CUFF_BLADE, build_beam_blade
from solver_modal.kinematics import COMPLEX_STEP

REFERENCE_POINTS = 40
"""Gauss-Legendre points per element piece of the reference integral: exact for degree 79 in the span."""


def _blade_and_state(slope_rad: float, seed: int):
    blade = build_beam_blade(subcase("fig07_elastic_rotor"))
    rng = np.random.default_rng(seed)
    kind = np.tile(np.arange(5), blade.mesh.n_dofs // 5)
    scale = np.where((kind == 1) | (kind == 3), slope_rad, np.where(kind == 4, 0.5, slope_rad * 1.0))
    return blade, rng.uniform(-1.0, 1.0, blade.mesh.n_dofs) * scale


def _reference_integral(mesh, a: float, b: float, d: np.ndarray, of_s2) -> float:
    """int_a^b of_s2(v'^2 + w'^2) dx on the cuff/blade, element piece by piece."""
    nodes = mesh.beams[CUFF_BLADE].nodes
    cuts = np.unique(np.concatenate([[a, b], nodes[(nodes > a) & (nodes < b)]]))
    g, w = np.polynomial.legendre.leggauss(REFERENCE_POINTS)
    x = (0.5 * np.diff(cuts)[:, None] * g + 0.5 * (cuts[1:] + cuts[:-1])[:, None]).ravel()
    weight = (0.5 * np.diff(cuts)[:, None] * w).ravel()
    rr = mesh.rows(CUFF_BLADE, x)
    return float(weight @ of_s2((rr["dv"] @ d)**2 + (rr["dw"] @ d)**2))


@pytest.mark.parametrize("slope_rad,quadrature", [(0.05, 1e-4), (0.3, 3e-3)])
def test_foreshortening_is_the_exact_inextensional_one(slope_rad, quadrature):
    """Between two stations of the cuff/blade (the support's shift cancels), on slopes of 0.05 rad (the series)
    and 0.3 rad (the closed forms): the part beyond second order, to `quadrature` of itself. The 5 points per
    piece are exact for its first term, -s^4/8; the next, -s^6/16 (degree 12), is integrated only approximately,
    and its share grows as s^2: measured 3.4e-5 and 1.4e-3 of the part, the bounds about twice that."""
    blade, d = _blade_and_state(slope_rad, seed=5)
    tip, mid = blade.measure["tip"], blade.measure["mid"]
    st = blade.stations
    U = st.local(d)[:, 5]
    exact = _reference_integral(blade.mesh, st.x[mid], st.x[tip], d, lambda s2: np.sqrt(1.0 - s2) - 1.0)
    second_order = -0.5 * d @ (st.G[tip] - st.G[mid]) @ d
    # the second-order part alone is exact (3 points for the quartic s^2 of cubic elements)
    assert second_order == pytest.approx(_reference_integral(blade.mesh, st.x[mid], st.x[tip], d, lambda s2: -0.5 * s2),
                                         rel=1e-13)
    higher = exact - second_order
    assert abs(U[tip] - U[mid] - exact) < quadrature * abs(higher), (U[tip] - U[mid], exact, higher)


def test_foreshortening_derivatives_are_those_of_the_foreshortening():
    """fore_gradient against the complex step of U (measured 3e-16 of it), fore_hessian against central
    differences of that (step 1e-6 on coordinates of 0.05: round-off 1e-16 / 1e-6 of the gradient, measured
    1.4e-11 of the Hessian; bounds 100x and above)."""
    blade, d = _blade_and_state(0.05, seed=9)
    st = blade.stations
    directions = np.eye(d.size)

    def gradient(y):
        return np.stack([st.local(y + 1j * COMPLEX_STEP * e)[:, 5].imag / COMPLEX_STEP for e in directions], -1)

    np.testing.assert_allclose(st.fore_gradient(d), gradient(d), rtol=0, atol=1e-13 * np.max(np.abs(gradient(d))))
    coefficient = np.random.default_rng(2).normal(size=st.x.size)
    h = 1e-6
    central = np.stack([coefficient @ (gradient(d + h * e) - gradient(d - h * e)) / (2 * h) for e in directions])
    hessian = st.fore_hessian(d, coefficient)
    np.testing.assert_allclose(hessian, central, rtol=0, atol=1e-8 * np.max(np.abs(hessian)))
