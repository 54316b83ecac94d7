"""Coordinate weights: the inertia estimates behind MAC and participation."""

import math

import numpy as np
import pandas as pd
import pytest

from compare.coordinates import coordinate_inertias, coordinate_scales, scaled_shapes


def test_rigid_pylon_inertia_is_the_design_value(pylon_subcase):
    # docs/design.md verification ladder: rotor mass at the hub plus mast, about 52.5 lb-in-s^2
    assert coordinate_inertias(pylon_subcase)["pylon_pitch"] == pytest.approx(52.5, abs=0.05)


def test_gimbal_outweighs_feathering_and_airframe_modes_have_unit_mass(pylon_subcase, wing_subcase):
    inertias = coordinate_inertias(pylon_subcase)
    # I_G = (N/2) m' R^3 / 3 = 1.5 * (0.06 / 386.0886) * 48^3 / 3 (Table 1)
    assert inertias["gimbal_1c"] == pytest.approx(1.5 * 0.06 / 386.0886 * 48 ** 3 / 3, rel=1e-12)
    assert inertias["gimbal_1c"] > 100 * inertias["pitch_1c"]
    wing = coordinate_inertias(wing_subcase)
    assert {wing[m] for m in ("wing_beam", "wing_chord", "wing_torsion", "pylon_yaw")} == {1.0}


def test_scaled_shapes_multiply_each_coordinate_and_treat_missing_as_zero(pylon_subcase):
    scales = coordinate_scales(pylon_subcase)
    table = pd.DataFrame({"shape_pylon_pitch_re": [1.0], "shape_pylon_pitch_im": [2.0]})
    shapes = scaled_shapes(table, ["pylon_pitch", "gimbal_1c"], scales)
    np.testing.assert_allclose(shapes, [[(1 + 2j) * math.sqrt(coordinate_inertias(pylon_subcase)["pylon_pitch"]), 0]],
                               rtol=1e-15)
