"""solver_fem: the RCAS style analysis (explicit multibody rotor, time-domain trim, numerical linearization).

Entry point: analyze(case) -> cases.results.Result. Reads top-down:
fe_rotor (the rotor and airframe assembled from solver_fem.fe elements by the builders rotor_layout,
rotor_bodies, elastic_blades, rotor_joints, pitch_control, lifting_line and airframe; the explicit coordinates
in rotor_coordinates, the named quantities in blade_measures), aero (section loads), pitch_link (geometry),
damping (rotor structural damping), trim (predictor + fe generalized-alpha march + collective controller, or
the vacuum equilibrium), stability (tangents at azimuth stations, explicit coordinates, MBC, averaging, eigen,
Floquet), mbc (multiblade transform).
"""

from __future__ import annotations

import math
import time

import numpy as np

from cases import SubCase, UnsupportedFeature
from cases.results import (
    ELASTIC_TRIM_COLUMNS,
    AirspeedProgress,
    Result,
    coordinate_names,
    make_result,
    reporting_airspeeds,
    root_rows,
)

SOLVER = "fem"


def _trim_row(held, case: SubCase, speed_kt: float, trim) -> dict:
    row = {
        "speed_kt": speed_kt,
        "status": trim.status,
        "commanded_collective_deg": math.degrees(trim.collective_rad),
        "pitch_075_deg": math.degrees(trim.pitch_075_rad),
        "thrust_lb": trim.thrust_lb,
        "torque_residual_in_lb": trim.torque_residual_in_lb,
        "inflow_ft_per_s": trim.inflow_in_per_s / 12.0,
        "periodicity_residual": trim.periodicity_residual,
        "revolutions": trim.revolutions,
        "predictor_collective_deg": math.degrees(trim.predictor_collective_rad),
        "linearization_step_check": float("nan"),
    }
    if case.model.aero.section_model == "c81":
        row["mach_clamped_panels"] = (_mach_clamped_panels(held, trim.states[0]) if trim.converged
                                      else float("nan"))
    if case.model.aero.unsteady_model == "thin_airfoil":
        row.update(aero_state_roots=0, aero_state_least_damping=float("nan"))
    if case.model.rotor.blade_model == "elastic":
        from solver_fem.blade_measures import steady_elastic_measures
        from solver_fem.couplings import pitch_lag_coupling

        if trim.converged:
            row.update(steady_elastic_measures(held, trim.states[0]),
                       pitch_lag_coupling=pitch_lag_coupling(held, case, speed_kt, trim))
        else:
            row.update({name: float("nan") for name in ELASTIC_TRIM_COLUMNS})
    return row


def _mach_clamped_panels(held, state) -> int:
    """Panels per blade (the most on any blade) whose Mach number at trim lies outside their C81 tables' range."""
    counts = held.aero.mach_clamped_per_row(held.model, state)
    return int(counts.reshape(held.blade_count, -1).sum(axis=1).max())


def aero_state_summary(roots) -> dict:
    """Trim columns of the aerodynamic states' own roots: how many (both signs of a frequency counted) and the
    least damping ratio among them."""
    roots = np.asarray(roots, dtype=complex)
    damping = -roots.real / np.maximum(np.abs(roots), 1e-300)
    return dict(aero_state_roots=int(roots.size),
                aero_state_least_damping=float(damping.min()) if roots.size else float("nan"))


def check_supported(case: SubCase) -> None:
    """Raise cases.UnsupportedFeature, naming the features, if this solver refuses the case (what analyze
    checks before it computes anything; cheap: no model is built)."""
    from solver_fem.fe_rotor import check_supported as check_rotor

    check_rotor(case)


def analyze(case: SubCase, progress: AirspeedProgress | None = None) -> Result:
    """Trim and stability of one sub-case at all of its airspeeds; ``progress`` is called with each airspeed when
    it is done (cases.results.AirspeedProgress)."""
    from solver_fem.fe_rotor import build_fe_rotor
    from solver_fem.stability import analyze_stability, match_floquet
    from solver_fem.trim import trim_with_springs_at_rest, vacuum_equilibrium, zero_torque_trim

    started = time.perf_counter()
    held = build_fe_rotor(case, airframe="held")   # raises UnsupportedFeature outside solver_fem's scope
    free = build_fe_rotor(case)
    # rotor.spring_rest = "trim" (A-SPRINGS): a second pair whose links and bearings rest in each baseline trim
    at_rest = (build_fe_rotor(case, airframe="held"), build_fe_rotor(case)) if case.model.rotor.spring_rest == "trim" \
        else None
    names = coordinate_names(case)
    vacuum = case.model.aero.loads == "none"
    eigen_rows, trim_rows = [], []
    period = 2.0 * math.pi / free.omega_rad_per_s
    previous = None
    for speed in reporting_airspeeds(map(float, case.model.operating.speeds_kt), progress):
        trim = (vacuum_equilibrium(held, case, speed) if vacuum
                else zero_torque_trim(held, case, speed, warm=previous))
        trim_rotor, free_rotor = held, free
        if trim.converged:
            previous = trim                 # the next airspeed continues from the baseline model's trim
            if at_rest is not None:
                trim_rotor, free_rotor = at_rest
                trim = trim_with_springs_at_rest(trim_rotor, free_rotor, case, trim)
        row = _trim_row(trim_rotor, case, speed, trim)
        if trim.converged:
            try:
                result = analyze_stability(trim_rotor, free_rotor, case, trim, names, speed, aero=not vacuum)
            except (ArithmeticError, np.linalg.LinAlgError) as exc:
                row["status"] = f"failed: stability ({exc})"
            else:
                row["linearization_step_check"] = result.step_check
                if result.aero_roots is not None:
                    row.update(aero_state_summary(result.aero_roots))
                rows = root_rows(result.eigenvalues, result.shapes, names)
                for r in rows:
                    r["speed_kt"] = speed
                    if result.floquet_exponents is not None:
                        f = match_floquet(complex(r["real_per_s"], r["imag_rad_per_s"]), result.floquet_exponents,
                                          period)
                        r["floquet_real_per_s"] = f.real
                        r["floquet_frequency_hz"] = f.imag / (2.0 * math.pi)
                eigen_rows.extend(rows)
        trim_rows.append(row)
    return make_result(case, SOLVER, eigen_rows, trim_rows, names, time.perf_counter() - started)


__all__ = ["analyze", "check_supported", "UnsupportedFeature"]
