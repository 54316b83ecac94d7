"""Discretization-explained differences: which of solver_modal's differences from solver_fem refining the
discretizations removes (solver_modal's modal truncation and C(k); with unsteady aerodynamics both C(k)s).

solver_modal keeps the paper's CAMRAD II blade modes (3 flap, 2 lag, 1 torsion) and a 4-state C(k);
solver_fem keeps every beam DOF and 5 Wagner lags. Where that truncation causes a difference outside
tolerance, refining the modal basis moves the modal root onto the FE root; a difference of formulation or
convention stays where it is. So on an elastic sub-case a failing comparison of the pair (modal, fem) counts
as explained when, with REFINED_MODAL_BASIS (and, with unsteady aerodynamics, REFINED_MODAL_AERO), the modal
root nearest the FE root lies within TRUNCATION_SHRINK of the original distance (eigenvalues in the complex
plane), or, for a flutter speed, the refined modal flutter speed of the same mode does. With unsteady
aerodynamics a root row the first test leaves is tested again with solver_fem's C(k) refined too
(``explained_by_realization``, REFINED_FEM_AERO). A root row both tests leave is tested once more, at its
airspeed, on solver_modal's finest discretization (``finest_modal``: FINEST_MODAL_BASIS on a beam mesh
FINEST_MODAL_MESH_FACTOR times finer), by the first test's rule.

Measured on Fig. 7 with 8/6/5 modes: the heavily damped (94 %) gimbal regressive root, whose damped frequency
differs 3.5 % (1.031 vs 1.069 Hz at 30 kt; at that damping a 0.4-point damping change moves the damped
frequency 3 %), comes to 0.40 of its distance; the wing-beam damping beyond flutter (-1.574 vs -1.780 % at
200 kt) to 0.48; the ~930 Hz flap-torsion root (1.2 % apart) to 0.10. Figs. 9-12: Fig. 9's regressive lag at
190-200 kt (55-57 % critical, 0.30 points apart) to 0.43; the wing-beam flutter speed at -2 % R undersling
(196.29 vs 194.23 kt) to 0.58 (8/6/5 modes and 6 aero states: 195.42 kt); the pylon-yaw flutter speed at +4 % R
oversling (178.91 vs 176.29 kt) to 0.47.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping

import numpy as np
import pandas as pd

from cases.loader import SubCase

from .analysis import SubcaseAnalysis

MODAL, FEM = "modal", "fem"
"""The pair the rule is about: the modal-reduction solver and the full finite-element solver."""

REFINED_MODAL_BASIS = dict(flap_modes=8, lag_modes=6, torsion_modes=5)
"""A modal basis three times the paper's, enough to show the direction of convergence on every root the
comparison holds (Fig. 7, 200 kt: wing-beam damping -1.574, -1.683, -1.701 % with 6, 19 and 24 modes, FE -1.780;
24 modes cost twice as much for little more). 19 modes cost 2.8x the paper's 6 (Fig. 13, 7.6 / 2.7 s)."""

FINEST_MODAL_BASIS = dict(flap_modes=12, lag_modes=10, torsion_modes=8)
FINEST_MODAL_MESH_FACTOR = 2
"""The last test's discretization: 30 modes on twice the sub-case's beam elements (the paper's 3/1/7 -> 6/2/14).
With the blade's exact curvature solver_modal's rotating lag still differs 1.1e-4 from solver_fem's on the paper's
mesh (2e-5 on a 4x finer one), and the regressive lag (30-60 % critical) turns that into damping ratio. Measured,
as the fraction of the distance to solver_fem's root left: Fig. 13 x0.6 at 30 / 70 kt, refined basis 0.88 / 0.60,
8/6/5 modes with the mesh doubled 0.35 / 0.39, these 0.29 / 0.27; Fig. 13 x0.8 at 200 kt 0.44, 0.60 (4x mesh
0.62: the mesh is converged, the 8/6/5 basis is not), 0.33; Fig. 19 at 0.001267 slug/ft3, 280 / 300 kt 0.41 /
0.47, 0.61 / 0.65, 0.35 / 0.42. Dearer than the refined run (about 4x per airspeed: 3.4 s against 0.77 s on
Fig. 13 x0.6), so it runs only at the airspeeds of the rows the other tests leave."""
FINEST_SUFFIX = "#finest"
"""Ends the id of a finest-discretization sub-case: its eigen rows stay apart from the refined run's of the same
sub-case (in the cache, the refined table and `whirlpair report`)."""

REFINED_MODAL_AERO = dict(aero_states=6)
"""With thin-airfoil aerodynamics the refined modal run also takes solver_modal's most accurate C(k) fit (6
states, error 0.00025, against the default 4 states' 0.0017 and solver_fem's default 5 lags' 0.0006): the two
realizations' error is a discretization of the same function, like the modal truncation. Measured on Fig. 9's
regressive lag at 200 kt (56 % critical): modal 56.713, FE 56.406 %; refined basis 56.631, refined basis and 6
states 56.540 (the distance to FE 0.31 -> 0.22 -> 0.13 points)."""

REFINED_FEM_AERO = dict(aero_lag_states=6)
"""The most accurate C(k) realization of solver_fem (6 Wagner lags, error 0.0003), for the second test. A heavily
damped root evaluates the realized C(s) far from the imaginary axis, where both solvers' fits (each made on
harmonic motion) scatter: on Fig. 3's rigid rotor with unsteady aerodynamics at delta3 -45 deg, 100 kt, the
gimbal regressive root (-31.4 + 31.5i, 70 % critical) moves 1.4-3.3 % of its magnitude from one state count to the
next in both solvers (modal 2-6 states: imag 29.49, 32.69, 31.29, 32.01, 31.61; FE 2, 4, 5, 6 lags: 29.65, 31.27,
31.93, 31.65); with 6 in both the two lie 0.06 apart (modal 4 / FE 5: 0.64)."""

TRUNCATION_SHRINK = 0.6
"""Largest ratio (refined distance / original distance to the FE root) that counts as truncation-explained.
Refinement to 19 modes brought the Fig. 7 differences to 0.10-0.48 of their size (24 modes: 0.10-0.38); a
difference that refinement does not cut by 40 % is not convergence toward the FE model and stays a failure."""


def applies(subcase: SubCase, row: dict) -> bool:
    """Whether a difference row is one the rule can explain: the (modal, fem) pair on elastic blades."""
    return subcase.model.rotor.blade_model == "elastic" and {row["solver"], row["baseline"]} == {MODAL, FEM}


def realization_applies(subcase: SubCase) -> bool:
    """Whether the second test can apply: unsteady aerodynamics, whose C(k) both solvers realize."""
    return subcase.model.aero.unsteady_model == "thin_airfoil"


def refined_fem(subcase: SubCase, speeds_kt) -> SubCase:
    """The sub-case at the given airspeeds with solver_fem's most accurate C(k) realization (REFINED_FEM_AERO)."""
    fem = dataclasses.replace(subcase.numerics.fem, **REFINED_FEM_AERO)
    operating = dataclasses.replace(subcase.model.operating, speeds_kt=tuple(speeds_kt))
    return dataclasses.replace(subcase, numerics=dataclasses.replace(subcase.numerics, fem=fem),
                               model=dataclasses.replace(subcase.model, operating=operating))


def refined_modal(subcase: SubCase) -> SubCase:
    """The sub-case with solver_modal's refined discretization (REFINED_MODAL_BASIS, and REFINED_MODAL_AERO with
    unsteady aerodynamics); the model and solver_fem's numerics are unchanged."""
    refined = dict(REFINED_MODAL_BASIS)
    if subcase.model.aero.unsteady_model == "thin_airfoil":
        refined.update(REFINED_MODAL_AERO)
    modal = dataclasses.replace(subcase.numerics.modal, **refined)
    return dataclasses.replace(subcase, numerics=dataclasses.replace(subcase.numerics, modal=modal))


def finest_modal(subcase: SubCase, speeds_kt) -> SubCase:
    """The sub-case at the given airspeeds on solver_modal's finest discretization (FINEST_MODAL_BASIS, the beam
    mesh FINEST_MODAL_MESH_FACTOR times finer, REFINED_MODAL_AERO with unsteady aerodynamics), its id ending in
    FINEST_SUFFIX; the model is otherwise unchanged."""
    refined = refined_modal(subcase)
    numerics = subcase.numerics.modal
    finer = {f"beam_elements_{part}": FINEST_MODAL_MESH_FACTOR * getattr(numerics, f"beam_elements_{part}")
             for part in ("yoke", "cuff", "blade")}
    modal = dataclasses.replace(refined.numerics.modal, **FINEST_MODAL_BASIS, **finer)
    operating = dataclasses.replace(subcase.model.operating, speeds_kt=tuple(speeds_kt))
    return dataclasses.replace(refined, id=subcase.id + FINEST_SUFFIX,
                               numerics=dataclasses.replace(refined.numerics, modal=modal),
                               model=dataclasses.replace(subcase.model, operating=operating))


CellRoots = Mapping[tuple[str, str, float], complex]
"""(solver, mode label, airspeed) -> that solver's root of the mode there, from its eigen table (the least damped
root of an overdamped pair): the roots a failing row compares, where its frequency and damping (damped or natural,
a real root's frequency 0) do not always give them back."""


def cell_roots(analysis: SubcaseAnalysis, eigen: Mapping[str, pd.DataFrame]) -> dict[tuple[str, str, float], complex]:
    """CellRoots of one sub-case's analysis and the solvers' eigen tables it was built from."""
    roots = {}
    for solver, table in eigen.items():
        if solver not in analysis.tracks:
            continue
        table = table.reset_index(drop=True)
        values = table["real_per_s"].to_numpy(float) + 1j * table["imag_rad_per_s"].to_numpy(float)
        tracks = analysis.tracks[solver]
        for mode in analysis.modes:
            if solver not in mode.track:
                continue
            rows = tracks.row[:, mode.track[solver]]
            for speed, row in zip(tracks.speeds_kt[rows >= 0], rows[rows >= 0]):
                roots[(solver, mode.label, float(speed))] = complex(values[row])
    return roots


def _roots_at(eigen: pd.DataFrame, speed_kt: float) -> np.ndarray:
    at_speed = eigen[eigen["speed_kt"] == speed_kt] if not eigen.empty else eigen
    return at_speed["real_per_s"].to_numpy() + 1j * at_speed["imag_rad_per_s"].to_numpy() if len(at_speed) \
        else np.zeros(0, dtype=complex)


def _original(row: dict, roots: CellRoots) -> tuple[complex, float]:
    """(the FE root, its distance from the modal root) of a failing frequency or damping row (nan without both)."""
    key = (row["mode_label"], float(row["speed_kt"]))
    fem_root, modal_root = roots.get((FEM, *key), complex(math.nan)), roots.get((MODAL, *key), complex(math.nan))
    return fem_root, abs(modal_root - fem_root)


def explained(failing: list[dict], roots: CellRoots, refined_eigen: pd.DataFrame,
                refined_rows: list[dict]) -> list[bool]:
    """For each failing row (one sub-case's difference rows of the rule's pair; ``roots`` its CellRoots): whether
    the refined modal run explains it. ``refined_eigen``: that run's eigen rows; ``refined_rows``: the difference
    rows of the refined modal run against the same solver_fem run."""
    refined_flutter = {r["mode_label"]: r["difference"] for r in refined_rows if r["quantity"] == "flutter_speed"}
    answers = []
    for row in failing:
        if row["quantity"] == "flutter_speed":
            closer = refined_flutter.get(row["mode_label"], math.nan)
            answers.append(bool(abs(closer) <= TRUNCATION_SHRINK * abs(row["difference"])))
            continue
        fem_root, original = _original(row, roots)
        refined = _roots_at(refined_eigen, row["speed_kt"])
        closest = float(np.min(np.abs(refined - fem_root))) if refined.size else math.inf
        answers.append(bool(closest <= TRUNCATION_SHRINK * original))
    return answers


def explained_by_realization(failing: list[dict], roots: CellRoots, refined_modal_eigen: pd.DataFrame,
                             refined_fem_eigen: pd.DataFrame) -> list[bool]:
    """The second test, for the root rows the first leaves (flutter speeds need whole sweeps and stay as they
    are): with both solvers' C(k) refined (REFINED_MODAL_AERO with the refined basis, REFINED_FEM_AERO), the refined
    FE root nearest the FE root and the refined modal root nearest that lie within TRUNCATION_SHRINK of the
    original modal-FE distance. Both realizations are discretizations of one function; a difference that refining
    both removes is theirs, not the formulations'."""
    answers = []
    for row in failing:
        if row["quantity"] == "flutter_speed":
            answers.append(False)
            continue
        fem_root, original = _original(row, roots)
        fem_roots, modal_roots = (_roots_at(e, row["speed_kt"]) for e in (refined_fem_eigen, refined_modal_eigen))
        if not (np.isfinite(original) and fem_roots.size and modal_roots.size):
            answers.append(False)
            continue
        fem_refined = fem_roots[np.argmin(np.abs(fem_roots - fem_root))]
        answers.append(bool(np.min(np.abs(modal_roots - fem_refined)) <= TRUNCATION_SHRINK * original))
    return answers
