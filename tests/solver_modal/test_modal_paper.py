"""Verification ladder, level 4 for solver_modal: the paper's rigid-rotor results (Figs. 3-6).

Bands: where the paper says "about", its number is read from a plot to roughly one 10-kt
speed step, so a flutter speed within that step of the paper (and inside the band the task
states) is a reproduction; trends (signs, orderings) are asserted exactly. No case value was
adjusted toward these numbers.
"""

from __future__ import annotations

import numpy as np
import pytest
from modal_testing import analyzed, flutter_speed, follow

FIG3 = "fig03_single_load_path[delta3_deg={}]"
FIG4 = "fig04_dual_load_path[delta3_deg={}]"
FIG5 = "fig05_pylon_stiffness[pitch_spring_in_lb_per_rad={}]"
FIG6 = "fig06_rigid_rotor_wing[rotor_mass_accounting={}]"


def test_fig3_more_negative_delta3_lowers_the_flutter_speed():
    speeds = [flutter_speed(FIG3.format(d), "pylon_pitch") for d in (0, -15, -30, -45)]
    assert all(v is not None for v in speeds)
    assert speeds == sorted(speeds, reverse=True)


def test_fig3_flutter_speeds_at_minus_15_and_minus_45_deg():
    assert 110 < flutter_speed(FIG3.format(-15), "pylon_pitch") < 130    # paper: about 120 kt
    assert 40 < flutter_speed(FIG3.format(-45), "pylon_pitch") < 60      # paper: about 50 kt


def test_fig3_every_trim_converges_to_zero_torque():
    for d in (0, -15, -30, -45):
        trim = analyzed(FIG3.format(d)).trim
        assert set(trim["status"]) == {"converged"}
        assert np.max(np.abs(trim["torque_residual_in_lb"])) < 1e-5   # trim tolerance 1e-10 x ~1e5 in-lb
        assert np.all(trim["thrust_lb"] < 0)                           # a windmill's thrust is negative


def test_fig4_dual_load_path_boundary_close_to_single():
    # paper: "because the rotor blade is rigid, the whirl flutter boundary did not change much";
    # one 10-kt speed step is the resolution of its plots
    for d in (0, -15, -30, -45):
        single = flutter_speed(FIG3.format(d), "pylon_pitch")
        dual = flutter_speed(FIG4.format(d), "pylon_pitch")
        assert abs(dual - single) < 10.0


def test_fig5_pylon_stiffness_moves_the_flutter_speed():
    base = flutter_speed(FIG5.format(84000), "pylon_pitch")
    stiff = flutter_speed(FIG5.format(100800), "pylon_pitch")
    soft = flutter_speed(FIG5.format(67200), "pylon_pitch")
    assert stiff > base > soft
    assert stiff - base == pytest.approx(20, abs=10)      # paper: about +20 kt
    assert soft - base == pytest.approx(-30, abs=10)      # paper: about -30 kt


def test_fig5_peak_damping_rises_with_stiffness():
    peaks = []
    for k in (67200, 84000, 100800):
        res = analyzed(FIG5.format(k))
        peaks.append(follow(res.eigen, res.coordinates, "pylon_pitch")["damping_ratio"].max())
    assert peaks == sorted(peaks)
    # paper: 6.4 % for +20 % stiffness against about 4 % for the baseline, read from its plot (+/-1 %)
    assert peaks[2] == pytest.approx(0.064, abs=0.01)
    assert peaks[1] == pytest.approx(0.04, abs=0.01)


def test_fig5_pylon_frequency_change():
    # paper: +/-20 % stiffness changed the pylon frequency by 11 % at 30 kt and 17 % at 150 kt
    tracks = {}
    for k in (67200, 84000, 100800):
        res = analyzed(FIG5.format(k))
        tracks[k] = follow(res.eigen, res.coordinates, "pylon_pitch").set_index("speed_kt")["frequency_hz"]
    for speed, change in ((30, 0.11), (150, 0.17)):
        up = tracks[100800][speed] / tracks[84000][speed] - 1
        down = 1 - tracks[67200][speed] / tracks[84000][speed]
        assert 0.5 * (up + down) == pytest.approx(change, abs=0.02)   # the paper's rounding and plot reading


@pytest.mark.parametrize("accounting,band", [("remove_lumped_mass", (140, 180)), ("add_on_top", (120, 160))])
def test_fig6_wing_beam_is_the_mode_that_goes_unstable(accounting, band):
    """Paper: the wing beam mode is the primary participant, flutter at 155 kt. The band is wide:
    the paper does not say which rotor-mass accounting it used, and the two differ by ~30 kt here."""
    res = analyzed(FIG6.format(accounting))
    e = res.eigen
    beam = follow(e, res.coordinates, "wing_beam").set_index("speed_kt")
    # the first speed at which some mode other than a blade mode is unstable, above 60 kt
    above = e[(e["speed_kt"] > 60) & (e["frequency_hz"] < 20) & (e["damping_ratio"] < 0)]
    first = above.sort_values("speed_kt").iloc[0]
    assert first["frequency_hz"] == pytest.approx(beam.loc[first["speed_kt"], "frequency_hz"])
    # crossing of the wing beam from stable to unstable above 60 kt
    track = beam[beam.index > 60].reset_index()
    from modal_testing import zero_crossing
    speed = zero_crossing(track)
    assert band[0] < speed < band[1]


def test_inflow_model_hardly_matters():
    """Paper: CAMRAD II used uniform inflow, RCAS none, and 'the results are essentially identical'.
    2 kt is docs/design.md's flutter-speed tolerance between codes."""
    from modal_testing import subcase, variant, zero_crossing

    import solver_modal

    sc = subcase(FIG3.format(-15))
    res = solver_modal.analyze(variant(sc, aero=dict(inflow="none")))
    none = zero_crossing(follow(res.eigen, res.coordinates, "pylon_pitch"))
    assert abs(none - flutter_speed(FIG3.format(-15), "pylon_pitch")) < 2.0


@pytest.mark.parametrize("blades", [4, 5])
def test_other_blade_counts_trim_and_give_a_pylon_mode(blades):
    """Any N >= 3 works: same blade, N blades; the trim converges and the pylon mode is tracked."""
    from modal_testing import subcase, variant

    import solver_modal

    sc = variant(subcase(FIG4.format(-15)), speeds_kt=[60.0, 120.0], rotor=dict(blade_count=blades))
    res = solver_modal.analyze(sc)
    assert set(res.trim["status"]) == {"converged"}
    assert len(res.coordinates) == 1 + 2 + 3 * blades
    track = follow(res.eigen, res.coordinates, "pylon_pitch")
    # the tracked root is the pylon mode: at 60 kt within 30 % below its in-vacuo frequency with this
    # rotor's mass at the hub (the N = 3 rotor's airloads lower it by 11 %)
    from cases.constants import GRAVITY_IN_PER_S2

    p = sc.model.airframe.rigid_pylon
    inertia = (0.06 * 48 * blades * 48**2 + 0.01 * 48 * 48**2 / 3) / GRAVITY_IN_PER_S2
    vacuum_hz = (p.pitch_spring_in_lb_per_rad / inertia) ** 0.5 / (2 * np.pi)
    assert 0.7 * vacuum_hz < track["frequency_hz"].iloc[0] < vacuum_hz
