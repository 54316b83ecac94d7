"""solver_modal's panel layout (A-PANELS): equal widths as before, cosine spacing by its closed form."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from panel_layouts import assert_layouts_converge_together

from cases import resolve
from solver_modal.geometry import panel_centres
from solver_modal.panels import panel_edges


def _subcase(spacing: str):
    sub = resolve("fig03_single_load_path[delta3_deg=-15]")[0]
    aero = dataclasses.replace(sub.model.aero, panel_spacing=spacing)
    return dataclasses.replace(sub, model=dataclasses.replace(sub.model, aero=aero))


def test_equal_spacing_is_the_equal_width_layout():
    sub = _subcase("equal")
    a, R = sub.model.aero, sub.model.rotor.radius_in
    assert np.array_equal(panel_edges(a, R), np.linspace(a.root_cutout_r_over_R * R, R, a.panel_count + 1))


def test_cosine_spacing_closed_form():
    sub = _subcase("cosine")
    a, R = sub.model.aero, sub.model.rotor.radius_in
    edges = panel_edges(a, R)
    start, span, n = a.root_cutout_r_over_R * R, R - a.root_cutout_r_over_R * R, a.panel_count
    widths = np.diff(edges)
    # ends exact; the first panel (1 - cos(pi / N)) / 2 of the span; widths mirror about mid-span
    assert edges[0] == start and math.isclose(edges[-1], R, rel_tol=1e-15)
    assert math.isclose(widths[0], span * (1 - math.cos(math.pi / n)) / 2, rel_tol=1e-12)
    assert np.allclose(widths, widths[::-1], rtol=1e-12)
    # any layout with loads at panel centres integrates a linear load exactly (midpoint rule)
    centres = panel_centres(sub)
    assert math.isclose(np.sum(widths), span, rel_tol=1e-14)
    assert math.isclose(np.sum(widths * centres), (R**2 - start**2) / 2, rel_tol=1e-14)
    assert widths[0] < span / n < widths[n // 2]  # narrow at the ends, wide at mid-span


def _trim(spacing: str, panels: int) -> np.ndarray:
    from solver_modal import analyze

    sub = _subcase(spacing)
    aero = dataclasses.replace(sub.model.aero, panel_count=panels)
    operating = dataclasses.replace(sub.model.operating, speeds_kt=(120.0,))
    sub = dataclasses.replace(sub, model=dataclasses.replace(sub.model, aero=aero, operating=operating))
    return analyze(sub).trim[["commanded_collective_deg", "thrust_lb"]].iloc[0].to_numpy(dtype=float)


def test_cosine_and_equal_panels_converge_to_one_trim_as_the_panels_multiply():
    # tests/helpers/panel_layouts.py: the trims' difference quarters when the panel count doubles.
    assert_layouts_converge_together(_trim)
