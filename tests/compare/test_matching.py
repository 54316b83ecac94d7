"""Solver-to-solver mode matching and the per-sub-case analysis on synthetic results with known answers."""

import numpy as np
import pytest

from compare.analysis import analyze_subcase, difference_rows
from compare.tolerances import Tolerances

SPEEDS = np.arange(30.0, 160.0, 10.0)
ROTOR_HZ = 742 / 60.0


def _modes(mode_factory, scale_frequency=1.0, phase=1.0, shift_damping=0.0):
    """Pylon pitch that flutters at 120 kt, a regressive gimbal root, and a collective lag root."""
    pylon = mode_factory(lambda v: scale_frequency * (6.4 - 0.005 * v),
                         lambda v: 0.04 * (120 - v) / 90 + shift_damping,
                         lambda v: {"pylon_pitch": phase * 1.0, "gimbal_1c": phase * 0.2, "gimbal_1s": phase * 0.2j})
    gimbal = mode_factory(lambda v: scale_frequency * 0.1 * ROTOR_HZ, lambda v: 0.3,
                          lambda v: {"gimbal_1c": phase * 1.0, "gimbal_1s": phase * 1j, "pylon_pitch": 0.05 * phase})
    lag = mode_factory(lambda v: scale_frequency * (8.0 + 0.01 * v), lambda v: 0.02, lambda v: {"lag_0": 20.0 * phase})
    return [pylon, gimbal, lag]


def test_solvers_matched_by_shape_and_frequency(pylon_subcase, make_eigen, mode_factory):
    modal = make_eigen(pylon_subcase, _modes(mode_factory), SPEEDS, "modal")
    # the FE solver: 0.5 % higher frequencies, eigenvectors in another scale and phase, one extra root
    extra = mode_factory(lambda v: 30.0, lambda v: 0.01, lambda v: {"flap_0": 5.0})
    fem = make_eigen(pylon_subcase, _modes(mode_factory, 1.005, 2.0 - 1.5j) + [extra], SPEEDS, "fem")
    analysis = analyze_subcase(pylon_subcase, {"modal": modal, "fem": fem})
    labels = {m.label: m for m in analysis.modes}
    assert set(labels) == {"pylon_pitch", "gimbal_regressive", "lag_collective", "flap_collective"}
    assert all(len(labels[l].track) == 2 for l in ("pylon_pitch", "gimbal_regressive", "lag_collective"))
    assert set(labels["flap_collective"].track) == {"fem"}
    for label in ("pylon_pitch", "lag_collective"):
        _, f_modal, _ = analysis.series(labels[label], "modal")
        _, f_fem, _ = analysis.series(labels[label], "fem")
        # the pair is right when the FE track is the modal one scaled by 1.005 (1e-12: round-off only)
        np.testing.assert_allclose(f_fem, 1.005 * f_modal, rtol=1e-12)


def test_flutter_and_differences(pylon_subcase, make_eigen, mode_factory):
    modal = make_eigen(pylon_subcase, _modes(mode_factory), SPEEDS, "modal")
    # FE damping 0.1 % critical lower everywhere: flutter 2.25 kt earlier (slope 0.04/90 per kt)
    fem = make_eigen(pylon_subcase, _modes(mode_factory, shift_damping=-0.001), SPEEDS, "fem")
    analysis = analyze_subcase(pylon_subcase, {"modal": modal, "fem": fem})
    assert analysis.flutter[("pylon_pitch", "modal")].flutter_speed_kt == pytest.approx(120.0, abs=1e-9)
    assert analysis.flutter[("pylon_pitch", "fem")].flutter_speed_kt == pytest.approx(120 - 2.25, abs=1e-9)
    assert analysis.lowest("modal")[0] == "pylon_pitch"
    rows = {(r["mode_label"], r["quantity"], r["speed_kt"] if r["quantity"] != "flutter_speed" else None): r
            for r in difference_rows(analysis, Tolerances())}
    damping = rows[("pylon_pitch", "damping", 100.0)]
    assert damping["difference"] == pytest.approx(-0.1, abs=1e-9) and damping["verdict"] == "pass"
    assert rows[("pylon_pitch", "flutter_speed", None)]["verdict"] == "fail"  # 2.25 kt > 2 kt
    loose = {r["quantity"]: r for r in difference_rows(analysis, Tolerances(flutter_speed_kt=2.5))
             if r["mode_label"] == "pylon_pitch"}
    assert loose["flutter_speed"]["verdict"] == "pass"


def test_one_solver_only(pylon_subcase, make_eigen, mode_factory):
    modal = make_eigen(pylon_subcase, _modes(mode_factory), SPEEDS, "modal")
    analysis = analyze_subcase(pylon_subcase, {"modal": modal})
    assert analysis.solvers == ("modal",)
    assert difference_rows(analysis, Tolerances()) == []
    assert analysis.mode("pylon_pitch").track.keys() == {"modal"}


def test_modes_without_shape_correlation_are_not_paired_on_frequency(pylon_subcase, make_eigen, mode_factory):
    # the FE solver's extra root sits 2 % from the modal lag root but moves a different coordinate
    lag = mode_factory(lambda v: 8.0, lambda v: 0.02, lambda v: {"lag_0": 20.0})
    pylon = mode_factory(lambda v: 6.0, lambda v: 0.03, lambda v: {"pylon_pitch": 1.0})
    other = mode_factory(lambda v: 8.16, lambda v: 0.02, lambda v: {"flap_0": 20.0})
    modal = make_eigen(pylon_subcase, [pylon, lag], SPEEDS, "modal")
    fem = make_eigen(pylon_subcase, [pylon, other], SPEEDS, "fem")
    analysis = analyze_subcase(pylon_subcase, {"modal": modal, "fem": fem})
    assert {m.label: set(m.track) for m in analysis.modes} == {
        "pylon_pitch": {"modal", "fem"}, "lag_collective": {"modal"}, "flap_collective": {"fem"}}


def test_a_mode_with_no_named_motion_is_unnamed(pylon_subcase, make_eigen, mode_factory):
    internal = mode_factory(lambda v: 90.0, lambda v: 0.01, lambda v: {})
    analysis = analyze_subcase(pylon_subcase, {"modal": make_eigen(pylon_subcase, [internal], SPEEDS)})
    assert [m.label for m in analysis.modes] == ["unnamed"]


def test_a_root_at_twice_the_frequency_is_not_paired_on_shape(pylon_subcase, make_eigen, mode_factory):
    # Fig. 16 at -45 deg: solver_modal lacked its heavily damped regressive gimbal and tabled a 1/rev root of
    # similar shape, near twice its natural frequency: shapes alone paired them and gave it the name. The gimbal
    # as at delta3 -45 deg (-31.4 + 31.5i: 0.405/rev damped, 70.6 % critical, 0.573/rev natural); the 1/rev root
    # 15 % critical (1.011/rev natural): natural frequencies 0.43 apart
    pylon = mode_factory(lambda v: 6.0, lambda v: 0.03, lambda v: {"pylon_pitch": 1.0})
    gimbal = mode_factory(lambda v: 0.405 * ROTOR_HZ, lambda v: 0.706, lambda v: {"gimbal_1c": 1.0, "gimbal_1s": 1j})
    double = mode_factory(lambda v: ROTOR_HZ, lambda v: 0.15, lambda v: {"gimbal_1c": 1.0, "gimbal_1s": 1j,
                                                                          "pylon_pitch": 0.1})
    modal = make_eigen(pylon_subcase, [pylon, double], SPEEDS, "modal")
    fem = make_eigen(pylon_subcase, [pylon, gimbal], SPEEDS, "fem")
    analysis = analyze_subcase(pylon_subcase, {"modal": modal, "fem": fem})
    tracks = {m.label: m.track for m in analysis.modes}
    assert tracks["pylon_pitch"].keys() == {"modal", "fem"}
    assert all(len(t) == 1 for label, t in tracks.items() if label != "pylon_pitch"), tracks
    gimbal_fem = [label for label, t in tracks.items() if "fem" in t and label != "pylon_pitch"]
    assert gimbal_fem == ["gimbal_regressive"]


def test_a_heavily_damped_mode_is_paired_on_its_natural_frequency(pylon_subcase, make_eigen, mode_factory):
    # Fig. 15 at 975 lb/in: the 98-99 %-damped regressive gimbal, natural frequency 1.3 % apart in the two solvers,
    # damped frequency 0.2-0.27 apart; paired on damped frequencies it went unpaired (and, below 2/rev, failed)
    pylon = mode_factory(lambda v: 6.0, lambda v: 0.03, lambda v: {"pylon_pitch": 1.0})
    shape = lambda v: {"gimbal_1c": 1.0, "gimbal_1s": 1j, "pylon_pitch": 0.05}  # noqa: E731

    def gimbal(natural_hz, zeta):
        return mode_factory(lambda v: natural_hz * np.sqrt(1 - zeta**2), lambda v: zeta, shape)

    modal = make_eigen(pylon_subcase, [pylon, gimbal(3.18, 0.99)], SPEEDS, "modal")
    fem = make_eigen(pylon_subcase, [pylon, gimbal(3.21, 0.98)], SPEEDS, "fem")
    damped = [e.loc[e["frequency_hz"] < 1.0, "frequency_hz"].unique() for e in (modal, fem)]
    np.testing.assert_allclose(np.concatenate(damped), [0.449, 0.639], atol=1e-3)   # the premise: 0.3 apart
    analysis = analyze_subcase(pylon_subcase, {"modal": modal, "fem": fem})
    assert {m.label: set(m.track) for m in analysis.modes} == {
        "pylon_pitch": {"modal", "fem"}, "gimbal_regressive": {"modal", "fem"}}


def test_a_low_root_only_one_solver_has_is_counted(mode_factory, make_eigen, wing_subcase):
    # compare.study.unmatched_low_roots: below 2/rev (24.7 Hz at 742 RPM) a mode one solver lacks is a lost mode
    from compare.analysis import analyze_subcase
    from compare.study import unmatched_low_roots

    speeds = [100.0, 150.0]
    beam = mode_factory(lambda v: 3.4, lambda v: 0.02, lambda v: {"wing_beam": 1.0})
    chord = mode_factory(lambda v: 6.8, lambda v: 0.03, lambda v: {"wing_chord": 1.0})
    high = mode_factory(lambda v: 40.0, lambda v: 0.03, lambda v: {"wing_torsion": 1.0})
    both = {s: make_eigen(wing_subcase, [beam, chord, high], speeds, solver=s) for s in ("modal", "fem")}
    assert unmatched_low_roots(analyze_subcase(wing_subcase, both), ["modal", "fem"]) == 0
    lost = {"modal": make_eigen(wing_subcase, [beam, high], speeds, solver="modal"), "fem": both["fem"]}
    assert unmatched_low_roots(analyze_subcase(wing_subcase, lost), ["modal", "fem"]) == 2    # chord, 2 speeds
    above = {"modal": make_eigen(wing_subcase, [beam, chord], speeds, solver="modal"), "fem": both["fem"]}
    assert unmatched_low_roots(analyze_subcase(wing_subcase, above), ["modal", "fem"]) == 0   # 40 Hz: not counted
