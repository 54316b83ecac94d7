"""CampbellViewer-style export: frequency, damping and participation per mode and operating point, with labels.

DLR's CampbellViewer keeps frequency and damping over (operating point x mode), participation over
(operating point x coordinate x mode) and a label per mode; this is that data model as one tidy table, one row
per (sub-case, solver, mode, airspeed). Participation is each named coordinate's share of the mode's
energy-weighted shape at that airspeed (compare.coordinates), so a row's shares sum to 1; results without
shapes (imported curves) have none.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .analysis import SubcaseAnalysis, subcase_ids


def campbell_rows(analysis: SubcaseAnalysis) -> list[dict]:
    ids = {**subcase_ids(analysis.subcase), "rotor_speed_rpm": analysis.subcase.model.operating.rotor_speed_rpm}
    rows = []
    for mode in analysis.modes:
        label = {"mode_label": mode.label, "family": mode.character.family, "whirl": mode.character.whirl or ""}
        for solver, t in mode.track.items():
            tracks = analysis.tracks[solver]
            present = tracks.present()[:, t]
            power = np.abs(tracks.shapes[present, t, :]) ** 2
            total = power.sum(axis=1, keepdims=True)
            with np.errstate(invalid="ignore", divide="ignore"):
                share = np.where(total > 0, power / total, np.nan)
            for k, speed in enumerate(tracks.speeds_kt[present]):
                rows.append({**ids, "solver": solver, **label, "speed_kt": float(speed),
                             "frequency_hz": tracks.frequency_hz[present, t][k],
                             "damping_ratio": tracks.damping_ratio[present, t][k],
                             **{f"participation_{c}": share[k, j] for j, c in enumerate(tracks.coordinates)}})
    return rows


def campbell_table(analyses: list[SubcaseAnalysis]) -> pd.DataFrame:
    return pd.DataFrame([row for analysis in analyses for row in campbell_rows(analysis)])
