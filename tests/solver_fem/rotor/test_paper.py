"""The paper's rigid-rotor results (Figs. 3-6) from solver_fem: flutter speeds, trends, the unstable mode.

Bands are the paper's wording read generously enough to be fair to a figure
read by eye and narrow enough to catch a wrong trend: "about 120 kt" -> 110 to
130 kt, "about 50 kt" -> 40 to 60 kt (the paper's sweeps have 10-kt steps).
Nothing is tuned toward these numbers; the measured values are listed in
solver_fem/README.md.

The Fig. 3 sweep (four delta3 values) and the Fig. 6 pair cost about 110 s each
on two loaded cores, so they run with -m slow; the default run still holds
solver_fem to these figures through the parity suite (tests/parity: Fig. 3 at
delta3 = -15 deg and Fig. 6 against solver_modal, whose own tests hold it to the
paper's values).
"""

from __future__ import annotations

import pytest

FIG3 = "fig03_single_load_path[delta3_deg={}]"
FIG4 = "fig04_dual_load_path[delta3_deg={}]"
FIG5 = "fig05_pylon_stiffness[pitch_spring_in_lb_per_rad={}]"
FIG6 = "fig06_rigid_rotor_wing[rotor_mass_accounting={}]"


def _flutter(tools, subcase_id, coordinate):
    result = tools.analyzed(subcase_id)
    assert (result.trim["status"] == "converged").all(), result.trim["status"].tolist()
    return tools.flutter_speed(tools.follow(result, coordinate))


@pytest.mark.slow
def test_fig3_more_negative_delta3_lowers_the_flutter_speed(tools):
    speeds = [_flutter(tools, FIG3.format(d), "pylon_pitch") for d in (0, -15, -30, -45)]
    assert all(s is not None for s in speeds)
    assert speeds[0] > speeds[1] > speeds[2] > speeds[3]
    # paper: "reduced from about 120 kt with delta3 = -15 deg to about 50 kt with delta3 = -45 deg"
    assert 110.0 < speeds[1] < 130.0
    assert 40.0 < speeds[3] < 60.0


@pytest.mark.slow
def test_fig3_pylon_mode_trends(tools):
    track = tools.follow(tools.analyzed(FIG3.format(-15)), "pylon_pitch")
    frequencies = [f for _, f, _, _ in track]
    # the pylon mode softens with airspeed (Fig. 3a) from near its in-vacuo 6.37 Hz
    assert all(a > b for a, b in zip(frequencies, frequencies[1:]))
    assert 5.5 < frequencies[0] < 6.37


@pytest.mark.slow
def test_fig4_dual_load_path_changes_the_boundary_little(tools):
    # paper: "Because the rotor blade is rigid, the whirl flutter boundary did not change much compared to
    # the first case"; "not much" read as within 10 kt (one sweep step) for every delta3.
    for d in (0, -15, -30, -45):
        single = _flutter(tools, FIG3.format(d), "pylon_pitch")
        dual = _flutter(tools, FIG4.format(d), "pylon_pitch")
        assert abs(dual - single) < 10.0


@pytest.mark.slow   # three 13-point sweeps (~35 s on 2 cores with the fe-assembled rotor)
def test_fig5_pylon_stiffness_effect(tools):
    base = _flutter(tools, FIG5.format(84000), "pylon_pitch")
    stiff = _flutter(tools, FIG5.format(100800), "pylon_pitch")
    soft = _flutter(tools, FIG5.format(67200), "pylon_pitch")
    # paper: +20 % stiffness raised the flutter speed by about 20 kt, -20 % lowered it by about 30 kt.
    # Sign exactly; size within a factor of two of the paper's "about".
    assert 10.0 < stiff - base < 40.0
    assert -60.0 < soft - base < -15.0
    # paper: peak damping rose to 6.4 % from about 4 % with +20 % stiffness; sign, and within 1 %
    # critical of the paper's numbers (read off a figure)
    peak = {k: max(z for _, _, z, _ in tools.follow(tools.analyzed(FIG5.format(k)), "pylon_pitch"))
            for k in (84000, 100800)}
    assert peak[100800] > peak[84000]
    assert peak[84000] == pytest.approx(0.04, abs=0.01)
    assert peak[100800] == pytest.approx(0.064, abs=0.01)
    # paper: frequency changed by 11 % at 30 kt and 17 % at 150 kt for +/-20 % stiffness; +/-3 points
    stiff_track = tools.follow(tools.analyzed(FIG5.format(100800)), "pylon_pitch")
    base_track = tools.follow(tools.analyzed(FIG5.format(84000)), "pylon_pitch")
    assert stiff_track[0][1] / base_track[0][1] - 1.0 == pytest.approx(0.11, abs=0.03)
    assert stiff_track[-1][1] / base_track[-1][1] - 1.0 == pytest.approx(0.17, abs=0.03)


@pytest.mark.slow
@pytest.mark.parametrize("accounting", ["remove_lumped_mass", "add_on_top"])
def test_fig6_wing_beam_mode_goes_unstable(tools, accounting):
    subcase_id = FIG6.format(accounting)
    result = tools.analyzed(subcase_id)
    assert (result.trim["status"] == "converged").all()
    track = tools.follow(result, "wing_beam")
    speed = tools.flutter_speed(track)
    # paper: "the wing-beam mode (lowest frequency mode) is the primary participant of whirl flutter, with a
    # whirl flutter speed of 155 kt". The accounting of the lumped rotor mass is not stated in the paper
    # (assumption A-MASS); the band is +/-30 kt, wide enough for that unknown (the two accountings move
    # the beam frequency by 0.25 Hz) and narrow enough to catch a wrong mode or a wrong coupling.
    assert speed is not None and 125.0 < speed < 185.0
    # the mode that crosses is the lowest airframe mode and is dominated by the wing beam coordinate
    unstable = [(v, f) for v, f, z, _ in track if v > speed]
    v, f = unstable[0]
    assert tools.dominant_coordinate(result, v, f) == "wing_beam"
    # the other airframe modes sit above it and stay stable up to the flutter speed ("highly damped")
    for name in ("wing_chord", "wing_torsion", "pylon_yaw"):
        other = tools.follow(result, name)
        assert all(z > 0.0 for vv, _, z, _ in other if vv <= speed), name
        assert all(fo > fb for (_, fo, _, _), (_, fb, _, _) in zip(other, track)), name


@pytest.mark.slow   # two trims and stabilities per inflow model (~35 s on two loaded cores)
def test_inflow_model_hardly_matters_in_high_speed_axial_flight(tools):
    # paper: RCAS ran with and without induced velocity (CAMRAD II with uniform inflow) and "the results
    # are essentially identical". Read as: pylon-mode damping within 0.1 % critical and frequency within
    # 0.5 % around the Fig. 3 flutter speed.
    import dataclasses

    import solver_fem
    from cases import resolve

    (base,) = resolve(FIG3.format(-15))
    results = {}
    for inflow in ("uniform", "none"):
        model = dataclasses.replace(base.model, aero=dataclasses.replace(base.model.aero, inflow=inflow),
                                    operating=dataclasses.replace(base.model.operating, speeds_kt=(110.0, 120.0)))
        result = solver_fem.analyze(dataclasses.replace(base, model=model))
        results[inflow] = tools.follow(result, "pylon_pitch")
        if inflow == "none":
            assert (result.trim["inflow_ft_per_s"] == 0.0).all()
    for (_, f_u, z_u, _), (_, f_n, z_n, _) in zip(results["uniform"], results["none"]):
        assert z_n == pytest.approx(z_u, abs=1e-3)
        assert f_n == pytest.approx(f_u, rel=5e-3)
