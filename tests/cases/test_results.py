"""Result schema: root rows, named coordinates, and the CSV/Parquet writers with their stamps."""

import math

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest
from tolerance import assert_near_equal

from cases import load_case
from cases.results import VERSION, coordinate_names, make_result, multiblade_names, root_rows, write_table

from .conftest import MINIMAL


def test_multiblade_names_for_odd_and_even_blade_counts():
    assert multiblade_names("flap", 3) == ["flap_0", "flap_1c", "flap_1s"]
    assert multiblade_names("lag", 4) == ["lag_0", "lag_1c", "lag_1s", "lag_d"]
    assert multiblade_names("pitch", 5) == ["pitch_0", "pitch_1c", "pitch_1s", "pitch_2c", "pitch_2s"]


def test_root_rows_keep_non_negative_imaginary_parts_and_real_roots():
    lam = np.array([-1 + 10j, -1 - 10j, -2.0 + 0j, 0.5 + 3j, 0.5 - 3j])
    shapes = np.eye(2, 5, dtype=complex)
    rows = root_rows(lam, shapes, ["a", "b"])
    assert [r["frequency_hz"] for r in rows] == [0.0, 3 / (2 * math.pi), 10 / (2 * math.pi)]
    # damping ratio = -real / |lambda|: exact for these values
    assert rows[0]["damping_ratio"] == 1.0
    assert_near_equal(rows[1]["damping_ratio"], -0.5 / math.hypot(0.5, 3), 1e-15, "the same formula, to rounding")
    assert rows[2]["shape_a_re"] == 1.0 and rows[2]["shape_b_re"] == 0.0


def test_result_and_writers_stamp_hash_and_version(write, tmp_path):
    sub = load_case(write("c.toml", MINIMAL)).subcases[0]
    names = coordinate_names(sub)
    assert names[:3] == ["pylon_pitch", "gimbal_1c", "gimbal_1s"] and "pitch_1s" in names
    eigen = [{"speed_kt": 30.0, **r} for r in root_rows([-1 + 5j], np.ones((len(names), 1)), names)]
    trim = [{"speed_kt": 30.0, "status": "converged", "commanded_collective_deg": 20.0, "pitch_075_deg": 35.0,
             "thrust_lb": -1.0, "torque_residual_in_lb": 0.0, "inflow_ft_per_s": 0.0}]
    result = make_result(sub, "modal", eigen, trim, names, run_time_s=0.1)
    assert set(result.eigen["model_hash"]) == {result.model_hash}
    write_table(result.eigen, tmp_path / "out", "eigen", {"case": sub.id})
    back = pd.read_csv(tmp_path / "out" / "eigen.csv")
    assert back["whirlpair_version"].iloc[0] == VERSION and back["subcase_id"].iloc[0] == "c"
    meta = pq.read_schema(tmp_path / "out" / "eigen.parquet").metadata[b"whirlpair"]
    assert b'"case": "c"' in meta


def test_trim_rows_missing_a_required_column_are_refused(write):
    sub = load_case(write("c.toml", MINIMAL)).subcases[0]
    with pytest.raises(ValueError, match="thrust_lb"):
        make_result(sub, "fem", [], [{"speed_kt": 30.0, "status": "converged", "commanded_collective_deg": 0.0,
                                      "pitch_075_deg": 0.0, "torque_residual_in_lb": 0.0,
                                      "inflow_ft_per_s": 0.0}], [], 0.0)


def test_coordinate_records_parse_every_name_once():
    from cases.results import parse_coordinate

    flap_mid = parse_coordinate("flap_mid_1s")
    assert (flap_mid.kind, flap_mid.quantity, flap_mid.part, flap_mid.harmonic, flap_mid.family) == \
        ("blade", "flap_mid", "1s", 1, "flap")
    twist = parse_coordinate("twist_0")
    assert (twist.quantity, twist.harmonic, twist.family, twist.unit) == ("twist", 0, "pitch", "rad")
    assert parse_coordinate("lag_d").harmonic is None and parse_coordinate("lag_2c").harmonic == 2
    gimbal = parse_coordinate("gimbal_1s")
    assert (gimbal.kind, gimbal.part, gimbal.harmonic) == ("gimbal", "1s", 1)
    # a Table 3 mode name, even one that looks like a blade quantity prefix, is an airframe coordinate
    assert parse_coordinate("wing_beam").kind == "airframe" and parse_coordinate("flap_mid").kind == "airframe"


def test_elastic_blades_add_mid_span_and_twist_coordinates_and_trim_columns():
    from cases.catalog import resolve
    from cases.results import ELASTIC_TRIM_COLUMNS, coordinates, trim_columns

    (rigid,) = resolve("fig06_rigid_rotor_wing[rotor_mass_accounting=remove_lumped_mass]")
    (elastic,) = resolve("fig07_elastic_rotor")
    rigid_names = coordinate_names(rigid)
    elastic_names = coordinate_names(elastic)
    assert not any(n.startswith(("flap_mid", "lag_mid", "twist")) for n in rigid_names)
    assert elastic_names[:len(rigid_names)] == rigid_names
    assert elastic_names[len(rigid_names):] == multiblade_names("flap_mid", 3) + multiblade_names("lag_mid", 3) \
        + multiblade_names("twist", 3)
    assert [c.name for c in coordinates(elastic)] == elastic_names
    assert set(ELASTIC_TRIM_COLUMNS) <= set(trim_columns(elastic)) and not set(ELASTIC_TRIM_COLUMNS) & set(
        trim_columns(rigid))


def test_root_order_is_the_row_order_of_root_rows():
    from cases.results import root_order

    lam = np.array([-1 + 10j, 0.3 + 0j, -1 - 10j, -2.0 + 1e-12j, 0.5 + 3j, 0.5 - 3j])
    order, real = root_order(lam)
    rows = root_rows(lam, np.ones((1, lam.size)), ["a"])
    assert list(order) == [1, 3, 4, 0] and list(real) == [True, True, False, False]
    assert [r["real_per_s"] for r in rows] == [lam[j].real for j in order]


def test_fixed_airframe_has_no_airframe_coordinates():
    from cases.catalog import resolve

    sub = resolve("fan_elastic_blade[rotor_speed_rpm=742.0]")[0]
    assert coordinate_names(sub)[:2] == ["gimbal_1c", "gimbal_1s"]
