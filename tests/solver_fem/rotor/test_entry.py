"""solver_fem.analyze: refusal of unsupported features, result schema, failed trims as rows (not crashes)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import solver_fem
from cases import UnsupportedFeature, resolve
from cases.results import TRIM_COLUMNS, coordinate_names


def test_floquet_with_unsteady_aerodynamics_is_refused():
    """The monodromy matrix holds no aerodynamic states: that combination is refused, not run without them."""
    (subcase,) = resolve("fig09_unsteady_aero")
    numerics = dataclasses.replace(subcase.numerics, fem=dataclasses.replace(subcase.numerics.fem, floquet=True))
    with pytest.raises(UnsupportedFeature, match="floquet"):
        solver_fem.analyze(dataclasses.replace(subcase, numerics=numerics))


def test_elastic_blades_on_the_single_load_path_are_refused():
    (subcase,) = resolve("fig07_elastic_rotor")
    rotor = dataclasses.replace(subcase.model.rotor, load_path="single")
    with pytest.raises(UnsupportedFeature, match="elastic blades on the single load path"):
        solver_fem.analyze(dataclasses.replace(subcase, model=dataclasses.replace(subcase.model, rotor=rotor)))


def test_result_follows_the_shared_schema():
    (subcase,) = resolve("fig03_single_load_path[delta3_deg=-15]")
    subcase = dataclasses.replace(subcase, model=dataclasses.replace(
        subcase.model, operating=dataclasses.replace(subcase.model.operating, speeds_kt=(60.0, 100.0))))
    result = solver_fem.analyze(subcase)
    assert result.solver == "fem" and result.subcase_id == subcase.id
    assert set(TRIM_COLUMNS) <= set(result.trim.columns)
    assert {"periodicity_residual", "revolutions"} <= set(result.trim.columns)
    assert (result.trim["status"] == "converged").all()
    names = coordinate_names(subcase)
    assert list(result.coordinates) == names
    for name in names:
        assert f"shape_{name}_re" in result.eigen.columns
    # 6 DOFs -> 12 roots -> 6 with non-negative imaginary part at each speed (all oscillatory here)
    assert result.eigen.groupby("speed_kt").size().tolist() == [6, 6]
    assert np.all(result.trim["torque_residual_in_lb"].abs() < subcase.numerics.fem.torque_tolerance_in_lb)


def test_a_trim_that_does_not_converge_is_a_failed_row_without_eigen_rows():
    (subcase,) = resolve("fig03_single_load_path[delta3_deg=-15]")
    # a periodicity tolerance no march can meet, and two revolutions to try
    numerics = dataclasses.replace(subcase.numerics, fem=dataclasses.replace(
        subcase.numerics.fem, periodicity_tolerance=1e-300, max_trim_revolutions=2))
    model = dataclasses.replace(subcase.model, operating=dataclasses.replace(subcase.model.operating,
                                                                             speeds_kt=(80.0,)))
    result = solver_fem.analyze(dataclasses.replace(subcase, model=model, numerics=numerics))
    assert result.trim["status"].iloc[0].startswith("failed")
    assert result.trim["revolutions"].iloc[0] == 2
    assert len(result.eigen) == 0


def test_solver_fem_does_not_import_the_other_solver_or_compare():
    import pathlib

    root = pathlib.Path(solver_fem.__file__).parent
    for path in root.glob("*.py"):
        text = path.read_text()
        assert "solver_modal" not in text.replace("never imports solver_modal", ""), path
        assert "import compare" not in text and "from compare" not in text, path
