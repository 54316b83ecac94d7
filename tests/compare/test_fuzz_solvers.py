"""Fuzzing as a test: a solver given a valid case returns a result with a status row for every airspeed
(or refuses the case with UnsupportedFeature, a skip), never an uncaught exception.

Hypothesis draws valid values for the physical fields of the cheapest set-up (Fig. 3: rigid blades, single load
path, rigid pylon), one to three at a time, and one airspeed; a draw the loader refuses (a cross-field bound)
is discarded. Derandomized with fixed example counts: solver_modal 20 examples (0.05 to 1 s each, Newton held
to 25 iterations), solver_fem 3 (about 1 s each, its time-domain trim march shortened to 24 steps per
revolution and 20 revolutions): about 15 s on a busy 2-core machine.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import pytest

hypothesis = pytest.importorskip("hypothesis", reason="the test extra is not installed (pip install -e '.[test]')")
from hypothesis import HealthCheck, assume, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from cases import CaseError, UnsupportedFeature, load_case  # noqa: E402
from cases.results import Result  # noqa: E402

FIELDS = {  # dotted key -> strategy of valid values (inside the schema's bounds)
    "operating.density_slug_per_ft3": st.floats(1e-5, 0.01),
    "operating.rotor_speed_rpm": st.floats(50.0, 2000.0),
    "operating.speed_of_sound_ft_per_s": st.floats(700.0, 1200.0),
    "rotor.pitch_link.stiffness_lb_per_in": st.floats(10.0, 1e6),
    "rotor.pitch_link.delta3_deg": st.floats(-60.0, 60.0),
    "rotor.gimbal_spring_in_lb_per_rad": st.floats(0.0, 1e5),
    "rotor.weight_per_length_lb_per_in": st.floats(0.005, 0.5),
    "rotor.twist_rate_deg_per_radius": st.floats(-90.0, 90.0),
    "rotor.twist_at_75_percent_deg": st.floats(-30.0, 45.0),
    "rotor.chord_in": st.floats(1.0, 12.0),
    "rotor.structural_damping_ratio": st.floats(0.0, 0.2),
    "aero.root_cutout_r_over_R": st.floats(0.0, 0.5),
    "aero.lift_slope_per_rad": st.floats(1.0, 7.0),
    "aero.drag_coefficient": st.floats(0.0, 0.05),
    "airframe.rigid_pylon.pitch_spring_in_lb_per_rad": st.floats(1e3, 1e7),
    "airframe.rigid_pylon.pitch_damper_in_lb_s_per_rad": st.floats(0.0, 1e3),
    "airframe.rigid_pylon.mast_length_in": st.floats(5.0, 100.0),
}


@st.composite
def valid_cases(draw) -> str:
    chosen = draw(st.lists(st.sampled_from(sorted(FIELDS)), min_size=1, max_size=3, unique=True))
    speed = draw(st.floats(5.0, 400.0))
    sections: dict[str, list[str]] = {"operating": [f"speeds_kt = [{speed!r}]"]}
    for key in chosen:
        section, name = key.rsplit(".", 1)
        sections.setdefault(section, []).append(f"{name} = {draw(FIELDS[key])!r}")
    text = 'extends = "paper:fig03_single_load_path"\n[case]\ntitle = "fuzz"\n'
    text += ("[numerics.fem]\ntrim_steps_per_rev = 24\nmax_trim_revolutions = 20\n"
             "[numerics.modal]\ntrim_max_iterations = 25\n")
    return text + "".join(f"[{section}]\n" + "\n".join(lines) + "\n" for section, lines in sections.items())


def _load(text: str):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "fuzz.toml"
        path.write_text(text)
        try:
            [sub] = load_case(path).subcases
        except CaseError:
            assume(False)   # a cross-field bound refused the draw: not a valid case
    return sub


def _check(analyze, text: str) -> None:
    sub = _load(text)
    try:
        result = analyze(sub)
    except UnsupportedFeature:
        return  # a refusal: the runner records it as skipped, with the reason
    assert isinstance(result, Result)
    speeds = [float(v) for v in sub.model.operating.speeds_kt]
    assert sorted(result.trim["speed_kt"].astype(float)) == speeds          # a status row for every airspeed
    assert result.trim["status"].map(lambda s: isinstance(s, str) and bool(s)).all()


SLOW = [HealthCheck.too_slow, HealthCheck.filter_too_much]


@settings(max_examples=20, derandomize=True, database=None, deadline=None, suppress_health_check=SLOW)
@given(valid_cases())
def test_solver_modal_never_raises_on_a_valid_case(text):
    import solver_modal

    _check(solver_modal.analyze, text)


@settings(max_examples=3, derandomize=True, database=None, deadline=None, suppress_health_check=SLOW)
@given(valid_cases())
def test_solver_fem_never_raises_on_a_valid_case(text):
    import solver_fem

    _check(solver_fem.analyze, text)
