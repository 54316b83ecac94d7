"""Every solver setting does something: each field of numerics.modal and numerics.fem, set to another valid
value, changes its solver's result on some cheap probe case, or the solver refuses it with an error that names
the key. The fields are taken from the schema's dataclasses, so a field added later is checked too: it is tried
on every probe with a generic other value (a test failure then asks for it to be read, refused, or given its
probe below)."""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np
import pandas as pd
import pytest

import solver_fem
import solver_modal
from cases import CaseError, UnsupportedFeature, resolve
from cases.schema import FemNumerics, ModalNumerics
from cases.validate import convert, field_types

SOLVERS = {"modal": (solver_modal, ModalNumerics), "fem": (solver_fem, FemNumerics)}

RIGID = "fig03_single_load_path[delta3_deg=-15]"
PROBES = {
    # name: (sub-case, model sections replaced: {section: {field: value}}, airspeeds)
    "rigid": (RIGID, {}, (150.0,)),
    "two_blades": (RIGID, {"rotor": {"blade_count": 2}}, (150.0,)),      # periodic MBC even in axial flow
    "unsteady": (RIGID, {"aero": {"unsteady_model": "thin_airfoil"}}, (150.0,)),
    "elastic": ("fan_elastic_blade[rotor_speed_rpm=742.0]", {}, None),  # vacuum, shaft fixed, elastic blades
}
"""Cheap probe cases, cheapest first: an unlisted field is tried on each in turn."""

WHERE = {
    # (solver, field): (probe, other value, settings held in both runs)
    ("modal", "trim_azimuths"): ("rigid", 3, {"trim_max_harmonic": 1}),
    ("modal", "stability_azimuths"): ("two_blades", 4, {}),
    ("modal", "flap_modes"): ("elastic", 2, {}),
    ("modal", "lag_modes"): ("elastic", 1, {}),
    ("modal", "torsion_modes"): ("elastic", 0, {}),
    ("modal", "mode_basis"): ("elastic", "reference", {}),
    ("modal", "beam_elements_yoke"): ("elastic", 4, {}),
    ("modal", "beam_elements_cuff"): ("elastic", 2, {}),
    ("modal", "beam_elements_blade"): ("elastic", 8, {}),
    ("modal", "aero_states"): ("unsteady", 3, {}),
    ("modal", "trim_tolerance"): ("rigid", 1e-3, {}),
    ("modal", "trim_max_iterations"): ("rigid", 1, {}),
    # Jones' two lags against the default five: C(k) errors 0.0145 and 0.0006 (5 against 6 differs by less
    # than the probe's run-to-run noise on a rigid rotor)
    ("fem", "aero_lag_states"): ("unsteady", 2, {}),
    ("fem", "elements_yoke"): ("elastic", 3, {}),
    ("fem", "elements_cuff"): ("elastic", 2, {}),
    ("fem", "elements_blade"): ("elastic", 4, {}),
    # in axial flow the predictor is the periodic state and the constant-coefficient average is exact, so the
    # march's and the averaging's settings move the result by rounding only: they are seen in the march from a
    # kicked start (two revolutions) and in the stations the stability analysis averages
    ("fem", "trim_steps_per_rev"): ("rigid", 48, {"max_trim_revolutions": 2}, "kicked_march"),
    ("fem", "rho_infinity"): ("rigid", 0.4, {"max_trim_revolutions": 2}, "kicked_march"),
    ("fem", "stability_azimuths"): ("rigid", 6, {}, "stations"),
    ("fem", "floquet"): ("rigid", True, {"trim_steps_per_rev": 24}),
    # the axial-flow predictor is periodic to 1e-13 at once: tolerances tighter than that march on (2 revs at most)
    ("fem", "periodicity_tolerance"): ("rigid", 1e-15, {"max_trim_revolutions": 2}),
    ("fem", "torque_tolerance_in_lb"): ("rigid", 1e-15, {"max_trim_revolutions": 2}),
    ("fem", "max_trim_revolutions"): ("rigid", 1, {"max_trim_revolutions": 2, "periodicity_tolerance": 1e-15}),
}
"""Where a field matters (a mode count on an elastic blade, C(k)'s states with unsteady aerodynamics), the value
that shows it and, optionally, the solver's intermediate result that shows it (OBSERVABLES; else the result's
tables); other fields take generic_other_value on every probe."""

STAMPS = ["model_hash", "solver_hash", "whirlpair_version"]   # the settings' own fingerprint, not a result


def generic_other_value(field: dataclasses.Field):
    """A valid value other than the default: the next choice, the other boolean, one more, twice as much."""
    default, meta = field.default, field.metadata
    if meta.get("choices"):
        return next(c for c in meta["choices"] if c != default)
    if isinstance(default, bool):
        return not default
    up, down = (default + 1, default - 1) if isinstance(default, int) else (2.0 * default, 0.5 * default)
    too_big = (meta.get("le") is not None and up > meta["le"]) or (meta.get("lt") is not None and up >= meta["lt"])
    return down if too_big else up


@functools.cache
def probe(name: str):
    subcase_id, sections, speeds = PROBES[name]
    (subcase,) = resolve(subcase_id)
    model = subcase.model
    for section, changes in sections.items():
        model = dataclasses.replace(model, **{section: dataclasses.replace(getattr(model, section), **changes)})
    if speeds is not None:
        model = dataclasses.replace(model, operating=dataclasses.replace(model.operating, speeds_kt=speeds))
    return dataclasses.replace(subcase, model=model)


def with_numerics(subcase, solver: str, **settings):
    cls = SOLVERS[solver][1]
    fields = {f.name: f for f in dataclasses.fields(cls)}
    for name, value in settings.items():      # the loader's own conversion and bounds: a value a case may hold
        convert(field_types(cls)[name], value, f"numerics.{solver}.{name}", lambda _key: None, fields[name].metadata)
    numerics = getattr(subcase.numerics, solver)
    return dataclasses.replace(subcase, numerics=dataclasses.replace(
        subcase.numerics, **{solver: dataclasses.replace(numerics, **settings)}))


def kicked_march(subcase) -> tuple:
    """solver_fem's trim march started 0.01 rad of collective off the trim: (status, revolutions, steps recorded,
    collective, periodicity residual) after at most numerics.fem.max_trim_revolutions."""
    from solver_fem.fe_rotor import build_fe_rotor
    from solver_fem.trim import zero_torque_trim

    rotor = build_fe_rotor(subcase, airframe="held")
    speed = subcase.model.operating.speeds_kt[0]
    trim = zero_torque_trim(rotor, subcase, speed)
    kicked = zero_torque_trim(rotor, subcase, speed, start=(trim.states[0], trim.collective_rad + 0.01))
    return kicked.status, kicked.revolutions, len(kicked.states), kicked.collective_rad, kicked.periodicity_residual


def stations(subcase) -> tuple:
    """The azimuth stations solver_fem's stability analysis averages: with identical blades in axial flight those
    of one 2 pi / N sector of the case's stability_azimuths (solver_fem.stability), so 4 of 12 and 2 of 6."""
    from cases.results import coordinate_names
    from solver_fem.fe_rotor import build_fe_rotor
    from solver_fem.stability import analyze_stability
    from solver_fem.trim import zero_torque_trim

    held, free = build_fe_rotor(subcase, airframe="held"), build_fe_rotor(subcase)
    speed = subcase.model.operating.speeds_kt[0]
    trim = zero_torque_trim(held, subcase, speed)
    stability = analyze_stability(held, free, subcase, trim, coordinate_names(subcase), speed)
    return tuple(np.round(stability.station_azimuths, 12))


OBSERVABLES = {"kicked_march": kicked_march, "stations": stations}


def run(solver: str, probe_name: str, settings: tuple = (), observable: str | None = None):
    """(eigen, trim) of one solver on one probe, without the stamp columns; or the observable's values."""
    subcase = with_numerics(probe(probe_name), solver, **dict(settings))
    if observable is not None:
        return OBSERVABLES[observable](subcase)
    result = SOLVERS[solver][0].analyze(subcase)
    return tuple(t.drop(columns=STAMPS, errors="ignore") for t in (result.eigen, result.trim))


tables = functools.cache(run)


ROOTS = ["speed_kt", "frequency_hz", "damping_ratio"]
"""The eigen table is compared by its roots, sorted: the shapes of a repeated root (a blade's collective modes
in vacuum) are any basis of their plane and need not repeat to the bit from run to run."""


def difference(before, after) -> float:
    """The largest difference of two runs' numbers, each relative to its column's largest magnitude: the roots
    and every number of the trim table (or of an observable); inf if the tables' layout, row counts or any text
    differ."""
    if not isinstance(before[0], pd.DataFrame):                   # an observable: a tuple of values
        if [type(v) for v in before] != [type(v) for v in after] or any(
                a != b for a, b in zip(before, after) if not isinstance(a, float)):
            return math.inf
        return max((abs(a - b) / max(abs(a), 1e-300) for a, b in zip(before, after) if isinstance(a, float)),
                   default=0.0)
    (eigen_a, trim_a), (eigen_b, trim_b) = before, after
    if (len(eigen_a) != len(eigen_b) or list(eigen_a.columns) != list(eigen_b.columns)
            or list(trim_a.columns) != list(trim_b.columns) or len(trim_a) != len(trim_b)):
        return math.inf
    numbers = [c for c in trim_a.columns if pd.api.types.is_numeric_dtype(trim_a[c])]
    if not trim_a.drop(columns=numbers).equals(trim_b.drop(columns=numbers)):
        return math.inf
    pairs = [(eigen_a.sort_values(ROOTS)[ROOTS].to_numpy(float), eigen_b.sort_values(ROOTS)[ROOTS].to_numpy(float)),
             (trim_a[numbers].to_numpy(float), trim_b[numbers].to_numpy(float))]
    largest = 0.0
    for x, y in pairs:
        if (np.isnan(x) != np.isnan(y)).any():
            return math.inf
        scale = np.maximum(np.nanmax(np.abs(x), axis=0, initial=0.0), 1e-300)
        largest = max(largest, float(np.nanmax(np.abs(x - y) / scale, initial=0.0)))
    return largest


@functools.cache
def noise(solver: str, probe_name: str, settings: tuple = (), observable: str | None = None) -> float:
    """How far two runs with the same settings differ (0 when the solver repeats itself to the bit: a change
    above it is the setting's, not the solver's rounding noise)."""
    return difference(tables(solver, probe_name, settings, observable), run(solver, probe_name, settings, observable))


def changed(before, after, floor: float = 0.0) -> bool:
    return difference(before, after) > 100.0 * floor


CASES = [(solver, f.name) for solver, (_, cls) in SOLVERS.items() for f in dataclasses.fields(cls)]


@pytest.mark.parametrize("solver,name", CASES, ids=[f"{s}.{n}" for s, n in CASES])
def test_each_numerics_field_is_read_or_refused(solver, name):
    field = {f.name: f for f in dataclasses.fields(SOLVERS[solver][1])}[name]
    if (solver, name) in WHERE:
        probe_name, other, held, *observable = WHERE[solver, name]
        tries = [(probe_name, other, held, observable[0] if observable else None)]
    else:
        other = generic_other_value(field)
        tries = [(p, other, {}, None) for p in PROBES if not (solver == "fem" and p == "two_blades")]
    assert other != field.default
    key = f"numerics.{solver}.{name}"
    for probe_name, value, held, observable in tries:
        base = tuple(sorted(held.items()))
        before = tables(solver, probe_name, base, observable)
        try:
            after = tables(solver, probe_name, tuple(sorted({**held, name: value}.items())), observable)
        except (UnsupportedFeature, CaseError) as exc:
            assert key in str(exc), f"{key} = {value!r} refused without naming the key: {exc}"
            return
        floor = noise(solver, probe_name, base, observable) if difference(before, after) < math.inf else 0.0
        if changed(before, after, floor):
            return
    pytest.fail(f"{key} = {value!r} changed nothing on the probe(s) {[t[0] for t in tries]}: read it in the "
                f"solver, refuse a non-default value naming the key, or give this test a probe where it matters")


def test_changes_are_told_from_noise():
    eigen = pd.DataFrame({"speed_kt": [0.0, 0.0], "frequency_hz": [1.0, 2.0], "damping_ratio": [0.0, 0.0],
                          "shape_a_re": [1.0, 0.0]})
    trim = pd.DataFrame({"speed_kt": [0.0], "thrust_lb": [1.0], "status": ["converged"]})
    runs = (eigen, trim)
    assert not changed(runs, (eigen.copy(), trim.copy()))
    assert not changed(runs, (eigen.assign(shape_a_re=[0.0, 1.0]), trim))          # a repeated root's shapes
    assert not changed(runs, (eigen.iloc[::-1], trim))                             # the same roots in another order
    assert changed(runs, (eigen.assign(frequency_hz=[1.0, 2.0 + 1e-15]), trim))
    assert not changed(runs, (eigen.assign(frequency_hz=[1.0, 2.0 + 1e-15]), trim), floor=1e-15)
    assert changed(runs, (eigen, trim.assign(status=["failed: march"])), floor=1.0)
    assert changed(runs, (eigen.iloc[:1], trim), floor=1.0)
