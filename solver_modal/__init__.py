"""solver_modal: the CAMRAD II style analysis (rigid or modal elastic gimballed rotor, harmonic-balance trim,
MBC, constant-coefficient and Floquet stability).

Reads top-down: geometry (model assembly), rigid_blade or beam + modes + elastic_blade (the blade models),
airfoil + aero + unsteady (section loads), trim (harmonic balance), linearization, damping, mbc, eigen,
floquet, couplings.
"""

from __future__ import annotations

import dataclasses
import math
import time
from typing import NamedTuple

import numpy as np

from cases import SubCase
from cases.results import (
    AirspeedProgress,
    Result,
    coordinate_names,
    make_result,
    reporting_airspeeds,
    root_order,
    root_rows,
)

from .couplings import pitch_lag_coupling
from .damping import rotor_damping_rotating
from .eigen import eigen, named_projection, structural_roots
from .elastic_blade import trim_on_modes
from .floquet import floquet_exponents, match_floquet
from .geometry import SOLVER, SystemModel, build_model
from .linearization import blade_linearization, blade_moments, mixed_matrices
from .mbc import fixed_frame, fixed_frame_states
from .trim import Trim, solve_trim
from .unsteady import mixed_state_terms, unsteady_blade

__all__ = ["analyze", "analyze_point", "build_model", "check_supported", "solve_trim"]

IN_PER_S_PER_FT_PER_S = 12.0
CONTINUATION_KT = 20.0
"""A trim starts from the previous speed's (its state, collective offset, inflow, mode basis and Jacobian) only this
close; farther, it starts cold. Across a large step the stale start can walk the collective to another zero-torque
trim (with airfoil tables, a stalled branch: measured on Fig. 10 jumping from 30 to 180 kt, -31.6 deg and -1081 lb
against 41.2 deg and -5.6 lb from a cold start). The paper's sweeps step 10 kt."""
ELASTIC_COLUMNS = ("coning_deg", "tip_flap_in", "tip_lag_in", "tip_twist_deg")
"""Trim outputs of elastic blades (pitch_lag_coupling, the other elastic column, comes from the stability point)."""


class PointResult(NamedTuple):
    rows: list[dict]                # eigen rows
    aero_roots: np.ndarray          # the aerodynamic states' own roots (counted, not tabled)
    pitch_lag_coupling: float       # couplings.pitch_lag_coupling (nan without lag motion)


def analyze_point(model: SystemModel, trim: Trim, names, stability_azimuths: int = 12, floquet: bool = False,
                  aero_states: int = 0) -> PointResult:
    """Eigen rows of one trimmed operating point (constant-coefficient, optionally with Floquet exponents); with
    aero_states > 0 the unsteady aerodynamics' finite states join the equations."""
    lin = blade_linearization(model, trim)
    moments = blade_moments(model, lin)
    c_rot = rotor_damping_rotating(model, lin, moments)
    psi0 = 2 * math.pi * np.arange(stability_azimuths) / stability_azimuths
    M, C, K = mixed_matrices(model, lin, c_rot, psi0, moments)
    states = unsteady = None
    if aero_states and model.rotor.density > 0:
        unsteady = unsteady_blade(model, lin, trim.speed_in_per_s, trim.inflow_in_per_s, aero_states)
        terms = mixed_state_terms(model, unsteady, psi0)
        M, C, K = M + terms.dM, C + terms.dC, K + terms.dK
        states = tuple(x.mean(0) for x in fixed_frame_states(model, terms, psi0))
    Mf, Cf, Kf = fixed_frame(model, M, C, K, psi0)
    Mf, Cf, Kf = Mf.mean(0), Cf.mean(0), Kf.mean(0)
    lam, vec = eigen(Mf, Cf, Kf, states)
    aero_roots = np.zeros(0, dtype=complex)
    if states is not None:                 # the states' own roots (heavily damped) are counted, not tabled
        structural = structural_roots(lam, states[3])
        aero_roots, lam, vec = lam[~structural], lam[structural], vec[:, structural]
    shapes = named_projection(model, lin, names) @ vec
    biggest = shapes[np.argmax(np.abs(shapes), axis=0), np.arange(shapes.shape[1])]
    shapes = shapes / np.where(np.abs(biggest) > 0, biggest, 1.0)
    rows = root_rows(lam, shapes, names)
    if floquet:
        fastest = float(np.max(np.abs(lam.imag))) + model.rotor.omega
        exponents = floquet_exponents(model, lin, c_rot, fastest, moments=moments, unsteady=unsteady)
        lam_fl = match_floquet(lam, exponents, model.rotor.omega)
        order, _ = root_order(lam)
        for row, j in zip(rows, order):
            row["floquet_real_per_s"] = lam_fl[j].real
            row["floquet_imag_rad_per_s"] = abs(lam_fl[j].imag)
    return PointResult(rows, aero_roots, pitch_lag_coupling(model, lin))


def _trim_row(speed_kt: float, trim: Trim | None, elastic: bool, tables: bool, unsteady: bool,
              error: str | None = None, bases: int = 0) -> dict:
    nan = math.nan
    extra = {c: nan for c in ELASTIC_COLUMNS} | {"pitch_lag_coupling": nan, "mode_bases": bases} if elastic else {}
    if unsteady:
        extra.update(aero_state_roots=0, aero_state_least_damping=nan)
    if tables:
        extra["mach_clamped_panels"] = (trim.outputs or {}).get("mach_clamped_panels", nan) if trim else nan
    if trim is None:
        return dict(speed_kt=speed_kt, status=f"failed: {error}", commanded_collective_deg=nan, pitch_075_deg=nan,
                    thrust_lb=nan, torque_residual_in_lb=nan, inflow_ft_per_s=nan, hb_residual=nan,
                    hb_iterations=0, stability_status="not computed", **extra)
    outputs = trim.outputs or {}
    extra.update({c: outputs.get(c, nan) for c in ELASTIC_COLUMNS if elastic})
    return dict(speed_kt=speed_kt, status=trim.status, commanded_collective_deg=math.degrees(trim.collective_rad),
                pitch_075_deg=math.degrees(trim.pitch_075_rad), thrust_lb=trim.thrust_lb,
                torque_residual_in_lb=trim.torque_in_lb, inflow_ft_per_s=trim.inflow_in_per_s / IN_PER_S_PER_FT_PER_S,
                hb_residual=trim.residual, hb_iterations=trim.iterations, stability_status="not computed", **extra)


def aero_state_summary(roots: np.ndarray) -> dict:
    """The trim-table columns of the aerodynamic states' own roots (left out of the eigen table)."""
    damping = -roots.real / np.maximum(np.abs(roots), 1e-300)
    return dict(aero_state_roots=int(roots.size), aero_state_least_damping=float(damping.min()) if roots.size
                else float("nan"))


def _predict(history, speed):
    """Continuation in airspeed: extrapolate the last two converged trims linearly (or reuse the last)."""
    if not history:
        return None
    if len(history) == 1 or np.shape(history[-1][1]) != np.shape(history[-2][1]):
        return history[-1][1]
    (v1, y1), (v2, y2) = history[-2:]
    return y2 + (y2 - y1) * (speed - v2) / (v2 - v1) if v2 != v1 else y2


def _rigid_trim(model: SystemModel, case: SubCase, speed: float, history, jacobian):
    num = case.numerics.modal
    return solve_trim(model, speed, num.trim_max_harmonic, num.trim_azimuths, num.trim_tolerance,
                      num.trim_max_iterations, initial=_predict(history, speed), jacobian=jacobian)


def _start_collective(model: SystemModel, speed: float, blade) -> float:
    """The zero-torque guess: the 0.75 R section at zero angle of attack (its commanded collective in vacuum)."""
    r = model.rotor
    if r.density == 0:
        return r.collective_in_vacuum_rad
    return math.atan2(speed, r.omega * 0.75 * r.radius_in) - blade.twist_075_rad


def _elastic_trim(model: SystemModel, case: SubCase, speed: float, history, blade, jacobian):
    """Warm start from the extrapolated nodal state, inflow and collective of the previous trims, on the previous
    speed's basis (the reference basis at the first speed). The collective is carried as its offset from the
    zero-angle-of-attack guess, which follows the inflow angle: with airfoil tables a zero-torque trim also
    exists on a stalled branch, and a plain copy of the last collective across a large speed step can land there."""
    guess = _predict(history, speed)
    start = _start_collective(model, speed, blade)
    if guess is None:
        guess = np.concatenate([blade.nodal(np.zeros(blade.n_dof), start), [0.0, 0.0]])
    return trim_on_modes(model, case, speed, guess[:-2], start + float(guess[-2]), float(guess[-1]), blade, jacobian)


def _trim_with_springs_at_rest(model: SystemModel, case: SubCase, speed: float, first: Trim, blade,
                               bases: int) -> tuple[Trim, SystemModel, int]:
    """rotor.spring_rest = "trim" (A-SPRINGS): the trim of the model whose pitch links and bearings rest in the
    first trim's state (found with them unstrained at zero, on `blade`), warm-started from it. It is that model's
    own equilibrium: the springs take up load again by deflecting from their new rests. Returns the trim, the
    model it is linearized on and the mode bases used in all."""
    q, collective = first.q_mean, first.collective_rad
    rested = blade.springs_at_rest(q, collective)
    if model.beam is None:
        on_rest = model.with_blade(rested)
        num = case.numerics.modal
        trim = solve_trim(on_rest, speed, num.trim_max_harmonic, num.trim_azimuths, num.trim_tolerance,
                          num.trim_max_iterations, initial=first.unknowns, jacobian=first.jacobian)
        return trim, on_rest, bases
    # the bearings and horn are the beam's joints in every coordinate basis: the mode bases follow the rested beam
    beam = dataclasses.replace(model.beam, bearings=rested.beam.bearings, horn=rested.beam.horn)
    on_rest = dataclasses.replace(model, beam=beam)
    found = trim_on_modes(on_rest, case, speed, rested.nodal(q, collective), collective, first.inflow_in_per_s, rested,
                          first.jacobian)
    return found.trim, on_rest.with_blade(found.blade), bases + found.bases


def check_supported(case: SubCase) -> None:
    """Raise cases.UnsupportedFeature, naming the features, if this solver refuses the case (what analyze
    checks before it computes anything; cheap: no model is built)."""
    from .beam import _check_supported as check_beam
    from .geometry import check_supported as check_model

    check_model(case)
    if case.model.rotor.blade_model == "elastic":
        check_beam(case)


def analyze(case: SubCase, progress: AirspeedProgress | None = None, **options) -> Result:
    """Trim and stability of one sub-case at all of its airspeeds; ``progress`` is called with each airspeed when
    it is done (cases.results.AirspeedProgress).

    ``options`` are verification set-ups only (lock_feathering, lock_pylon, aero, rotor_damping);
    the case alone defines the physics.
    """
    start = time.perf_counter()
    model = build_model(case, **options)
    num = case.numerics.modal
    names = coordinate_names(case)
    elastic = model.beam is not None
    tables = case.model.aero.section_model == "c81"
    unsteady = case.model.aero.unsteady_model == "thin_airfoil"
    eigen_rows, trim_rows = [], []
    history: list[tuple[float, np.ndarray]] = []
    jacobian = None
    blade = model.rotor.blade
    last_speed = math.nan
    for speed_kt, speed in reporting_airspeeds(zip(model.speeds_kt, model.speeds_in_per_s), progress,
                                               speed_kt=lambda pair: pair[0]):
        bases = 0
        if not abs(speed_kt - last_speed) <= CONTINUATION_KT:      # cold start: reference basis, no history
            jacobian, history, blade = None, [], model.rotor.blade
        try:
            if elastic:
                found = _elastic_trim(model, case, speed, history, blade, jacobian)
                trim, point_model, bases = found.trim, model.with_blade(found.blade), found.bases
                blade = found.blade
                memory = np.concatenate([found.state, [trim.collective_rad - _start_collective(model, speed, blade),
                                                       trim.inflow_in_per_s]])
            else:
                trim = _rigid_trim(model, case, speed, history, jacobian)
                point_model, memory = model, trim.unknowns
        except (ArithmeticError, ValueError, np.linalg.LinAlgError) as exc:
            trim_rows.append(_trim_row(speed_kt, None, elastic, tables, unsteady, f"{type(exc).__name__}: {exc}"))
            continue
        if trim.converged:          # the next airspeed continues from the baseline model's trim
            history.append((speed, memory))
            jacobian = trim.jacobian
            last_speed = speed_kt
            if model.rotor.springs_rest_at_trim:
                try:
                    trim, point_model, bases = _trim_with_springs_at_rest(model, case, speed, trim,
                                                                          point_model.rotor.blade, bases)
                except (ArithmeticError, ValueError, np.linalg.LinAlgError) as exc:
                    trim_rows.append(_trim_row(speed_kt, None, elastic, tables, unsteady,
                                               f"trim with the springs at rest in the baseline trim: "
                                               f"{type(exc).__name__}: {exc}"))
                    continue
                if not trim.converged:
                    trim = dataclasses.replace(trim, status=f"{trim.status} (trim with the springs at rest in the "
                                                            "baseline trim)")
        trim_rows.append(_trim_row(speed_kt, trim, elastic, tables, unsteady, bases=bases))
        if not trim.converged:
            continue
        try:
            point = analyze_point(point_model, trim, names, num.stability_azimuths, num.floquet,
                                  num.aero_states if unsteady else 0)
        except (ArithmeticError, ValueError, np.linalg.LinAlgError) as exc:
            trim_rows[-1]["stability_status"] = f"failed: {type(exc).__name__}: {exc}"
            continue
        trim_rows[-1]["stability_status"] = "computed"
        if unsteady:
            trim_rows[-1].update(aero_state_summary(point.aero_roots))
        if elastic:
            trim_rows[-1]["pitch_lag_coupling"] = point.pitch_lag_coupling
        eigen_rows.extend(dict(speed_kt=speed_kt, **row) for row in point.rows)
    return make_result(case, SOLVER, eigen_rows, trim_rows, names, time.perf_counter() - start)
