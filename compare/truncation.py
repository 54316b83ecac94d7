"""Truncation-explained differences: which of solver_modal's differences from solver_fem refining its
discretization removes.

solver_modal keeps the paper's CAMRAD II blade modes (3 flap, 2 lag, 1 torsion) and a 4-state C(k);
solver_fem keeps every beam DOF and 5 Wagner lags. Where that truncation causes a difference outside
tolerance, refining the modal basis moves the modal root onto the FE root; a difference of formulation or
convention stays where it is. So on an elastic sub-case a failing comparison of the pair (modal, fem) counts
as explained when, with REFINED_MODAL_BASIS (and, with unsteady aerodynamics, REFINED_MODAL_AERO), the modal
root nearest the FE root lies within TRUNCATION_SHRINK of the original distance (eigenvalues in the complex
plane), or, for a flutter speed, the refined modal flutter speed of the same mode does.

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

import numpy as np
import pandas as pd

from cases.loader import SubCase

MODAL, FEM = "modal", "fem"
"""The pair the rule is about: the modal-reduction solver and the full finite-element solver."""

REFINED_MODAL_BASIS = dict(flap_modes=8, lag_modes=6, torsion_modes=5)
"""A modal basis three times the paper's, enough to show the direction of convergence on every root the
comparison holds (Fig. 7, 200 kt: wing-beam damping -1.574, -1.683, -1.701 % with 6, 19 and 24 modes, FE -1.780;
24 modes cost twice as much for little more). 19 modes cost 2.8x the paper's 6 (Fig. 13, 7.6 / 2.7 s)."""

REFINED_MODAL_AERO = dict(aero_states=6)
"""With thin-airfoil aerodynamics the refined modal run also takes solver_modal's most accurate C(k) fit (6
states, error 0.00025, against the default 4 states' 0.0017 and solver_fem's default 5 lags' 0.0006): the two
realizations' error is a discretization of the same function, like the modal truncation. Measured on Fig. 9's
regressive lag at 200 kt (56 % critical): modal 56.713, FE 56.406 %; refined basis 56.631, refined basis and 6
states 56.540 (the distance to FE 0.31 -> 0.22 -> 0.13 points)."""

TRUNCATION_SHRINK = 0.6
"""Largest ratio (refined distance / original distance to the FE root) that counts as truncation-explained.
Refinement to 19 modes brought the Fig. 7 differences to 0.10-0.48 of their size (24 modes: 0.10-0.38); a
difference that refinement does not cut by 40 % is not convergence toward the FE model and stays a failure."""


def applies(subcase: SubCase, row: dict) -> bool:
    """Whether a difference row is one the rule can explain: the (modal, fem) pair on elastic blades."""
    return subcase.model.rotor.blade_model == "elastic" and {row["solver"], row["baseline"]} == {MODAL, FEM}


def refined_modal(subcase: SubCase) -> SubCase:
    """The sub-case with solver_modal's refined discretization (REFINED_MODAL_BASIS, and REFINED_MODAL_AERO with
    unsteady aerodynamics); the model and solver_fem's numerics are unchanged."""
    refined = dict(REFINED_MODAL_BASIS)
    if subcase.model.aero.unsteady_model == "thin_airfoil":
        refined.update(REFINED_MODAL_AERO)
    modal = dataclasses.replace(subcase.numerics.modal, **refined)
    return dataclasses.replace(subcase, numerics=dataclasses.replace(subcase.numerics, modal=modal))


def root(frequency_hz: float, damping_percent: float) -> complex:
    """The eigenvalue (1/s) of a root given as damped frequency and damping ratio (-real / |root|); an
    overdamped or undamped-infinite one has no finite root (-inf)."""
    zeta = damping_percent / 100.0
    imag = 2.0 * math.pi * frequency_hz
    return complex(-zeta * imag / math.sqrt(1.0 - zeta * zeta) if abs(zeta) < 1.0 else -math.inf, imag)


def explained(failing: list[dict], rows: list[dict], refined_eigen: pd.DataFrame,
              refined_rows: list[dict]) -> list[bool]:
    """For each failing row (of ``rows``, one sub-case's difference rows, all of the rule's pair): whether the
    refined modal run explains it. ``refined_eigen``: that run's eigen rows; ``refined_rows``: the difference rows
    of the refined modal run against the same solver_fem run."""
    refined_flutter = {r["mode_label"]: r["difference"] for r in refined_rows if r["quantity"] == "flutter_speed"}
    pairs = {(r["mode_label"], r["speed_kt"], r["quantity"]): r for r in rows if r["quantity"] != "flutter_speed"}
    answers = []
    for row in failing:
        if row["quantity"] == "flutter_speed":
            closer = refined_flutter.get(row["mode_label"], math.nan)
            answers.append(bool(abs(closer) <= TRUNCATION_SHRINK * abs(row["difference"])))
            continue
        value = {q: pairs[(row["mode_label"], row["speed_kt"], q)] for q in ("frequency", "damping")}
        fem_root = root(value["frequency"][FEM], value["damping"][FEM])
        original = abs(root(value["frequency"][MODAL], value["damping"][MODAL]) - fem_root)
        at_speed = refined_eigen[refined_eigen["speed_kt"] == row["speed_kt"]]
        roots = at_speed["real_per_s"].to_numpy() + 1j * at_speed["imag_rad_per_s"].to_numpy()
        closest = float(np.min(np.abs(roots - fem_root))) if len(roots) else math.inf
        answers.append(bool(np.isfinite(fem_root) and closest <= TRUNCATION_SHRINK * original))
    return answers
