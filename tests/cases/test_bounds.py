"""Case values: nonsense values are refused at load with the file, key, value, bound and its reason."""

import dataclasses
import math

import pytest

from cases import CaseError, load_case, schema
from cases.catalog import VERIFICATION_DIR

from .conftest import MINIMAL

INT64_MAX = 9223372036854775807   # 9.2e18, an overflowed integer once accepted


def _error(write, text, name="bad.toml") -> CaseError:
    with pytest.raises(CaseError) as info:
        load_case(write(name, text))
    return info.value


def _one_line(err: CaseError, key: str, *fragments: str) -> None:
    text = str(err)
    assert "\n" not in text and err.key == key and err.path is not None and err.path.name.endswith(".toml")
    for fragment in fragments:
        assert fragment in text, (fragment, text)


def test_infinite_density_is_refused(write):
    err = _error(write, MINIMAL.replace("speeds_kt = [30, 40]", "speeds_kt = [30, 40]\ndensity_slug_per_ft3 = inf"))
    _one_line(err, "operating.density_slug_per_ft3", "expected a finite number", "inf")


def test_rotor_speed_past_hover_tip_mach_1_is_refused(write):
    err = _error(write, MINIMAL.replace("speeds_kt = [30, 40]", "speeds_kt = [30, 40]\nrotor_speed_rpm = 1e12"))
    _one_line(err, "operating.rotor_speed_rpm", "1000000000000.0", "hover tip Mach 1")
    # a / R at sea level and R = 48 in: 1116.5 ft/s / 4 ft = 279.125 rad/s = 2665.4 rpm
    assert "= 2665.4" in str(err)
    load_case(write("ok.toml", MINIMAL.replace("speeds_kt = [30, 40]", "speeds_kt = [30, 40]\nrotor_speed_rpm = 2600")))


@pytest.mark.parametrize("section, key", [
    ("airframe.rigid_pylon", "pitch_damper_in_lb_s_per_rad"),
    ("airframe.rigid_pylon", "pitch_spring_in_lb_per_rad"),
    ("rotor", "weight_per_length_lb_per_in"),
    ("rotor.pitch_link", "horn_chordwise_in"),
    ("rotor.pitch_link", "horn_spanwise_in"),
])
def test_infinite_damper_weight_spring_and_horn_offsets_are_refused(write, section, key):
    err = _error(write, MINIMAL + f"\n[{section}]\n{key} = inf\n")
    _one_line(err, f"{section}.{key}", "expected a finite number")


def _bearing(station: float, kx: str = "0.0") -> str:
    return (f"station_in = {station}\nkx_lb_per_in = {kx}\nky_lb_per_in = 9e4\nkz_lb_per_in = 9e4\n"
            "ktheta_x_in_lb_per_rad = 57.296\nktheta_y_in_lb_per_rad = 57.296\nktheta_z_in_lb_per_rad = 57.296\n")


def test_bearings_and_horn_outside_the_blade_are_refused(write):
    dual = MINIMAL + '\n[rotor]\nload_path = "dual"\n'
    err = _error(write, dual + "\n[rotor.dual_load_path.outer_bearing]\n" + _bearing(100.0, "inf"))
    _one_line(err, "rotor.dual_load_path.outer_bearing.station_in", "100.0", "rotor.radius_in = 48",
              "between the hub center and the tip")
    err = _error(write, dual + "\n[rotor.dual_load_path.inner_bearing]\n" + _bearing(10.0))
    _one_line(err, "rotor.dual_load_path.inner_bearing.station_in", "outer_bearing.station_in = 7.5")
    err = _error(write, MINIMAL + "\n[rotor.single_load_path]\npitch_bearing_station_in = 100\n")
    _one_line(err, "rotor.single_load_path.pitch_bearing_station_in", "rotor.radius_in = 48")
    err = _error(write, MINIMAL + "\n[rotor.pitch_link]\nhorn_station_in = 48\n")
    _one_line(err, "rotor.pitch_link.horn_station_in", "48.0")


def test_a_locked_bearing_component_may_be_inf(write):
    text = MINIMAL + '\n[rotor]\nload_path = "dual"\n\n[rotor.dual_load_path.inner_bearing]\n' + _bearing(2.5, "inf")
    bearing = load_case(write("locked.toml", text)).subcases[0].model.rotor.dual_load_path.inner_bearing
    assert math.isinf(bearing.kx_lb_per_in)


def test_root_cutout_of_one_leaves_no_blade(write):
    err = _error(write, MINIMAL + "\n[aero]\nroot_cutout_r_over_R = 1.0\n")
    _one_line(err, "aero.root_cutout_r_over_R", "expected < 1.0", "aerodynamic span")


def test_empty_speed_list_is_refused(write):
    err = _error(write, MINIMAL.replace("speeds_kt = [30, 40]", "speeds_kt = []"))
    _one_line(err, "operating.speeds_kt", "found 0 values; expected at least 1")


def test_airspeed_past_helical_tip_mach_1_is_refused(write):
    err = _error(write, MINIMAL.replace("speeds_kt = [30, 40]", "speeds_kt = [60, 2000]"))
    # sqrt(1116.5^2 - 310.8^2) ft/s = 1072.4 ft/s = 635.4 kt at 742 rpm, R = 48 in, sea level
    _one_line(err, "operating.speeds_kt", "2000", "helical tip Mach 1", "635.")


def test_airspeeds_must_increase_and_be_positive_with_air_loads(write):
    err = _error(write, MINIMAL.replace("speeds_kt = [30, 40]", "speeds_kt = [40, 30]"))
    _one_line(err, "operating.speeds_kt", "strictly increasing")
    err = _error(write, MINIMAL.replace("speeds_kt = [30, 40]", "speeds_kt = [0, 30]"))
    _one_line(err, "operating.speeds_kt", "expected > 0 kt with air loads")
    # a vacuum set-up keeps its irrelevant 0 kt (the fan diagrams)
    assert load_case(VERIFICATION_DIR / "fan_elastic_blade.toml").subcases[0].model.operating.speeds_kt == (0.0,)


@pytest.mark.parametrize("key", ["precone_deg", "undersling_in", "twist_rate_deg_per_radius",
                                 "gimbal_spring_in_lb_per_rad"])
@pytest.mark.parametrize("value", ["inf", "1e308", str(INT64_MAX)])
def test_huge_and_infinite_rotor_values_are_refused(write, key, value):
    err = _error(write, MINIMAL + f"\n[rotor]\n{key} = {value}\n")
    assert err.key == f"rotor.{key}"
    assert any(f in str(err) for f in ("expected a finite number", "expected |value| <=", "out of range"))


def test_physical_bounds_on_rotor_angles_and_offsets(write):
    _one_line(_error(write, MINIMAL + "\n[rotor]\nprecone_deg = 90\n"), "rotor.precone_deg", "expected <= 89.0")
    _one_line(_error(write, MINIMAL + "\n[rotor]\nundersling_in = -48\n"), "rotor.undersling_in", "hub dimension")
    _one_line(_error(write, MINIMAL + "\n[rotor]\ntwist_rate_deg_per_radius = -200\n"),
              "rotor.twist_rate_deg_per_radius", "half a turn")


def test_every_bound_in_the_schema_states_its_reason():
    bounded = 0
    classes = [c for c in vars(schema).values() if dataclasses.is_dataclass(c) and isinstance(c, type)]
    for cls in classes:
        for f in dataclasses.fields(cls):
            meta = f.metadata
            if any(meta.get(b) is not None for b in ("gt", "ge", "lt", "le", "min_items")) or meta.get("allow_inf"):
                bounded += 1
                assert meta.get("why"), f"{cls.__name__}.{f.name} has a bound without a reason"
    assert bounded > 50   # the schema bounds most of its numbers; a walk that found none would prove nothing
    for bound in schema.CROSS_FIELD_BOUNDS:
        assert bound.why and bound.expected and bound.key
    with pytest.raises(TypeError, match="needs its reason"):
        schema.spec(1.0, meaning="an unexplained bound", gt=0.0)


def test_only_bearing_components_allow_inf():
    allowed = {(cls.__name__, f.name) for cls in vars(schema).values()
               if dataclasses.is_dataclass(cls) and isinstance(cls, type)
               for f in dataclasses.fields(cls) if f.metadata.get("allow_inf")}
    assert allowed and all(cls == "Bearing" for cls, _ in allowed)


def test_non_utf8_and_binary_case_files_are_case_errors(tmp_path):
    latin = tmp_path / "latin1.toml"
    latin.write_bytes('[case]\ntitle = "caf\xe9"\n'.encode("latin-1"))
    with pytest.raises(CaseError, match="not UTF-8 text .*byte 0xe9"):
        load_case(latin)
    binary = tmp_path / "binary.toml"
    binary.write_bytes(bytes(range(256)))
    with pytest.raises(CaseError):
        load_case(binary)
    folder = tmp_path / "folder.toml"
    folder.mkdir()
    with pytest.raises(CaseError, match="is a directory"):
        load_case(folder)


def test_a_user_case_anywhere_extends_a_paper_case_by_id(write):
    path = write("mine/stiffer_pylon.toml", 'extends = "paper:fig05_pylon_stiffness"\n[case]\ntitle = "mine"\n'
                 "[airframe.rigid_pylon]\npitch_spring_in_lb_per_rad = 100000.0\n")
    case = load_case(path)
    assert case.chain[0].parent.name == "paper" and case.chain[-1] == path.resolve()
    assert {s.model.airframe.rigid_pylon.pitch_spring_in_lb_per_rad for s in case.subcases} == {100000.0}
    err = _error(write, 'extends = "paper:fig99_nothing"\n[case]\ntitle = "x"\n')
    _one_line(err, "extends", "no paper case 'fig99_nothing'", "fig05_pylon_stiffness")
