"""Mode labels from dominant coordinates, whirl branches from the cyclic phase, and unique numbering."""

import dataclasses

import numpy as np

from compare.labels import characterize, coordinate_family, unique_labels

ROTOR_HZ = 742 / 60.0
COORDS = ("wing_beam", "wing_chord", "gimbal_1c", "gimbal_1s", "lag_0", "lag_1c", "lag_1s", "pitch_0", "flap_d")


def _character(shape: dict, frequency_hz: float, speeds: int = 3):
    vector = np.array([shape.get(c, 0.0) for c in COORDS], dtype=complex)
    return characterize(np.tile(vector, (speeds, 1)), np.full(speeds, frequency_hz), COORDS, ROTOR_HZ)


def test_families():
    assert coordinate_family("wing_beam") == ("wing_beam", None)
    assert coordinate_family("lag_1s") == ("lag", 1)
    assert coordinate_family("flap_2c") == ("flap_2", 2)
    assert coordinate_family("pitch_0") == ("pitch_collective", None)
    assert coordinate_family("flap_d") == ("flap_reactionless", None)


def test_airframe_mode_named_after_its_coordinate():
    character = _character({"wing_beam": 1.0, "gimbal_1c": 0.3, "gimbal_1s": 0.3j}, 3.4)
    assert character.label == "wing_beam"
    # share 1 / (1 + 0.09 + 0.09), exact up to round-off
    assert abs(character.participation - 1 / 1.18) < 1e-12


def test_gimbal_whirl_direction_from_phase():
    # a_c = 1, a_s = -i: the tilt's high point advances with the rotor; above 1/rev that is progressive
    assert _character({"gimbal_1c": 1.0, "gimbal_1s": -1j}, 2.1 * ROTOR_HZ).label == "gimbal_progressive"
    # a_s = +i: the pattern whirls against the rotor: regressive
    assert _character({"gimbal_1c": 1.0, "gimbal_1s": 1j}, 0.2 * ROTOR_HZ).label == "gimbal_regressive"


def test_soft_inplane_lag_whirling_with_the_rotor_below_one_per_rev_is_regressive():
    # the paper's soft-inplane case: the regressive branch sits at 1/rev - nu and whirls with the rotor
    assert _character({"lag_1c": 1.0, "lag_1s": -1j}, 0.3 * ROTOR_HZ).label == "lag_regressive"
    assert _character({"lag_1c": 1.0, "lag_1s": -1j}, 1.7 * ROTOR_HZ).label == "lag_progressive"


def test_collective_reactionless_and_real_roots():
    assert _character({"lag_0": 1.0}, 5.0).label == "lag_collective"
    assert _character({"flap_d": 1.0}, 5.0).label == "flap_reactionless"
    assert _character({"lag_1c": 1.0}, 0.0).label == "lag_cyclic"  # a real root has no whirl


def test_duplicate_labels_numbered_by_participation():
    strong = _character({"wing_beam": 1.0}, 3.4)
    weak = _character({"wing_beam": 1.0, "gimbal_1c": 0.5}, 3.0)
    assert unique_labels([weak, strong]) == ["wing_beam_2", "wing_beam"]


def test_elastic_blade_coordinates_join_their_motion_families():
    assert coordinate_family("flap_mid_1c") == ("flap", 1)
    assert coordinate_family("lag_mid_0") == ("lag_collective", None)
    assert coordinate_family("twist_1s") == ("pitch", 1)


def test_a_mode_veering_through_the_wing_beam_is_named_for_what_it_is_at_most_speeds():
    """The elastic rotor's regressive lag: wing-beam-like below the 50-kt veering (3 speeds), lag above (7)."""
    coords = ("wing_beam", "lag_1c", "lag_1s")
    lag = np.sqrt(0.55 / 2)             # above the veering: lag share 0.55, wing share 0.45
    shapes = np.array([[1.0, 0.05, 0.05j]] * 3 + [[np.sqrt(0.45), lag, lag * 1j]] * 7)
    character = characterize(shapes, np.full(10, 3.0), coords, ROTOR_HZ)
    # averaged over speeds the wing beam carries more (0.61 against 0.39), but lag dominates 7 speeds of 10
    assert character.participation_by_coordinate["wing_beam"] > 0.6
    assert character.label == "lag_regressive"


def test_blade_modes_numbered_from_the_lowest_frequency():
    first = _character({"lag_1c": 1.0, "lag_1s": 1j, "wing_beam": 0.8}, 3.0)     # coupled: lower participation
    second = _character({"lag_1c": 1.0, "lag_1s": 1j}, 0.8 * 26 * ROTOR_HZ)
    assert unique_labels([second, first]) == ["lag_regressive_2", "lag_regressive"]


def test_a_mode_both_solvers_have_takes_the_name_before_a_root_only_one_has():
    # Fig. 16 at -45 deg: solver_modal's 1/rev aerodynamic-state roots look like a gimbal progressive whirl
    # below the real one; numbering by frequency alone gave the matched mode 'gimbal_progressive_4'
    lone = _character({"gimbal_1c": 1.0, "gimbal_1s": -1j, "wing_beam": 0.3}, 1.1 * ROTOR_HZ)
    shared = dataclasses.replace(_character({"gimbal_1c": 1.0, "gimbal_1s": -1j}, 1.5 * ROTOR_HZ), solver_count=2)
    assert lone.label == shared.label == "gimbal_progressive"
    assert unique_labels([lone, shared]) == ["gimbal_progressive_2", "gimbal_progressive"]
