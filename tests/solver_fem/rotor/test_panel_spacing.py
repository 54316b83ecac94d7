"""solver_fem's panel layout (A-PANELS): equal widths as before, cosine spacing by its closed form."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from panel_layouts import assert_layouts_converge_together

from cases import resolve
from solver_fem.aero import LiftingLine


def _line(spacing: str) -> tuple[LiftingLine, float, float, int]:
    sub = resolve("fig03_single_load_path[delta3_deg=-15]")[0]
    aero = dataclasses.replace(sub.model.aero, panel_spacing=spacing)
    R = sub.model.rotor.radius_in
    return LiftingLine.from_case(sub.model.rotor, aero, sub.model.operating), aero.root_cutout_r_over_R * R, R, \
        aero.panel_count


def test_equal_spacing_is_the_equal_width_layout():
    line, start, R, n = _line("equal")
    assert np.allclose(line.widths_in, (R - start) / n, rtol=1e-14)


def test_cosine_spacing_closed_form():
    line, start, R, n = _line("cosine")
    span, widths, centres = R - start, line.widths_in, line.centers_in
    assert math.isclose(widths[0], span * (1 - math.cos(math.pi / n)) / 2, rel_tol=1e-12)
    assert np.allclose(widths, widths[::-1], rtol=1e-12)  # mirror about mid-span
    # loads at panel centres integrate a linear load exactly (midpoint rule), whatever the spacing
    assert math.isclose(np.sum(widths), span, rel_tol=1e-14)
    assert math.isclose(np.sum(widths * centres), (R**2 - start**2) / 2, rel_tol=1e-14)
    assert math.isclose(centres[0], start + widths[0] / 2, rel_tol=1e-14)


def _trim(spacing: str, panels: int) -> np.ndarray:
    from solver_fem import analyze

    sub = resolve("fig03_single_load_path[delta3_deg=-15]")[0]
    aero = dataclasses.replace(sub.model.aero, panel_spacing=spacing, panel_count=panels)
    operating = dataclasses.replace(sub.model.operating, speeds_kt=(120.0,))
    sub = dataclasses.replace(sub, model=dataclasses.replace(sub.model, aero=aero, operating=operating))
    return analyze(sub).trim[["commanded_collective_deg", "thrust_lb"]].iloc[0].to_numpy(dtype=float)


def test_cosine_and_equal_panels_converge_to_one_trim_as_the_panels_multiply():
    # tests/helpers/panel_layouts.py: the trims' difference quarters when the panel count doubles. About 3 s.
    assert_layouts_converge_together(_trim)
