"""Analyze one sub-case's results: track each solver's roots, pair the solvers' modes, label them, find
flutter speeds, diff."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from cases.loader import SubCase
from cases.results import coordinate_names

from .coordinates import coordinate_scales
from .flutter import FlutterResult, flutter_speed, lowest_boundary
from .labels import ModeCharacter, characterize, unique_labels
from .matching import MatchSettings, match_modes
from .tolerances import Tolerances, damping_within, flutter_speeds_agree, frequency_within, verdict
from .tracking import ModeTracks, TrackingSettings, track_modes

SOLVERS = ("modal", "fem")


@dataclass(frozen=True, kw_only=True)
class Mode:
    """One physical mode of a sub-case: its label and its track index in each solver that has it."""

    label: str
    track: dict[str, int]
    character: ModeCharacter


@dataclass(frozen=True, kw_only=True)
class SubcaseAnalysis:
    """Everything the comparison derives from one sub-case's eigen tables."""

    subcase: SubCase
    tracks: dict[str, ModeTracks]
    modes: list[Mode]
    flutter: dict[tuple[str, str], FlutterResult] = field(default_factory=dict)
    """(mode label, solver) -> that solver's stability boundary of that mode."""

    @property
    def solvers(self) -> tuple[str, ...]:
        return tuple(s for s in SOLVERS if s in self.tracks)

    def mode(self, label: str) -> Mode | None:
        found = [m for m in self.modes if m.label == label]
        return found[0] if found else None

    def series(self, mode: Mode, solver: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(speed_kt, frequency_hz, damping_ratio) of one mode in one solver, at the speeds it has a root."""
        tracks, t = self.tracks[solver], mode.track[solver]
        present = tracks.present()[:, t]
        return tracks.speeds_kt[present], tracks.frequency_hz[present, t], tracks.damping_ratio[present, t]

    def lowest(self, solver: str) -> tuple[str | None, FlutterResult | None]:
        """The mode that goes unstable first in one solver, and its boundary."""
        labels = [m.label for m in self.modes if solver in m.track]
        index, result = lowest_boundary([self.flutter[(label, solver)] for label in labels])
        return (None, None) if index is None else (labels[index], result)


def analyze_subcase(subcase: SubCase, eigen: dict[str, pd.DataFrame],
                    tracking: TrackingSettings = TrackingSettings(),
                    matching: MatchSettings = MatchSettings()) -> SubcaseAnalysis:
    """Track, pair, label and find flutter speeds for the solvers present in ``eigen`` (one table each)."""
    coordinates = coordinate_names(subcase)
    scales = coordinate_scales(subcase)
    tracks = {s: track_modes(eigen[s], coordinates, scales, tracking) for s in SOLVERS
              if s in eigen and not eigen[s].empty}
    pairs: list[dict[str, int]] = []
    if len(tracks) == 2:
        matched = match_modes(tracks["modal"], tracks["fem"], matching)
        pairs = [{"modal": i, "fem": j} for i, j in matched]
    for solver, solver_tracks in tracks.items():
        taken = {p[solver] for p in pairs if solver in p}
        pairs += [{solver: t} for t in range(solver_tracks.mode_count) if t not in taken]

    rotor_speed_hz = subcase.model.operating.rotor_speed_rpm / 60.0
    characters = []
    for pair in pairs:
        shapes = np.concatenate([tracks[s].shapes[:, t, :] for s, t in pair.items()])
        frequency = np.concatenate([tracks[s].frequency_hz[:, t] for s, t in pair.items()])
        characters.append(characterize(shapes, frequency, tuple(coordinates), rotor_speed_hz))
    labels = unique_labels(characters)
    modes = sorted((Mode(label=l, track=p, character=c) for l, p, c in zip(labels, pairs, characters)),
                   key=lambda m: _mean_frequency(tracks, m))
    analysis = SubcaseAnalysis(subcase=subcase, tracks=tracks, modes=modes)
    for mode in modes:
        for solver in mode.track:
            speeds, _, damping = analysis.series(mode, solver)
            analysis.flutter[(mode.label, solver)] = flutter_speed(speeds, damping)
    return analysis


def _mean_frequency(tracks: dict[str, ModeTracks], mode: Mode) -> float:
    return float(np.nanmean([np.nanmean(tracks[s].frequency_hz[:, t]) for s, t in mode.track.items()]))


def labelled_eigen(analysis: SubcaseAnalysis, eigen: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """The solvers' eigen rows with the mode each root belongs to (mode_label) and whether both solvers have it."""
    parts = []
    for solver in analysis.solvers:
        table = eigen[solver].reset_index(drop=True).copy()
        label = np.full(len(table), "", dtype=object)
        matched = np.zeros(len(table), dtype=bool)
        rows = analysis.tracks[solver].row
        for mode in analysis.modes:
            if solver in mode.track:
                r = rows[:, mode.track[solver]]
                label[r[r >= 0]] = mode.label
                matched[r[r >= 0]] = len(mode.track) == 2
        table.insert(table.columns.get_loc("root") + 1, "mode_label", label)
        table.insert(table.columns.get_loc("mode_label") + 1, "matched", matched)
        parts.append(table)
    return pd.concat(parts, ignore_index=True) if parts else pd.DataFrame()


def subcase_ids(subcase: SubCase) -> dict:
    """The id columns every output table starts with."""
    return {"subcase_id": subcase.id, "case_id": subcase.case_id, "sweep_parameter": subcase.sweep_parameter,
            "sweep_value": subcase.sweep_value}


def difference_rows(analysis: SubcaseAnalysis, tolerances: Tolerances) -> list[dict]:
    """Per matched mode and common speed: frequency and damping differences (fem - modal); per mode: flutter speed."""
    if len(analysis.solvers) < 2:
        return []
    rows: list[dict] = []
    ids = subcase_ids(analysis.subcase)
    for mode in analysis.modes:
        if len(mode.track) < 2:
            continue
        (vm, fm, dm), (vf, ff, df) = analysis.series(mode, "modal"), analysis.series(mode, "fem")
        speeds, im, jf = np.intersect1d(vm, vf, return_indices=True)
        f_pass = frequency_within(fm[im], ff[jf], tolerances)
        d_pass = damping_within(dm[im], df[jf], tolerances)
        mean_hz = 0.5 * (fm[im] + ff[jf])
        with np.errstate(invalid="ignore", divide="ignore"):
            percent = np.where(mean_hz > 0, 100.0 * (ff[jf] - fm[im]) / mean_hz, np.nan)
        f_tol = np.maximum(tolerances.frequency_fraction * mean_hz, tolerances.frequency_hz)
        for k, v in enumerate(speeds):
            base = {**ids, "mode_label": mode.label, "speed_kt": float(v)}
            rows.append({**base, "quantity": "frequency", "unit": "Hz", "modal": fm[im][k], "fem": ff[jf][k],
                         "difference": ff[jf][k] - fm[im][k], "difference_percent": percent[k],
                         "tolerance": f_tol[k], "verdict": verdict(bool(f_pass[k]))})
            rows.append({**base, "quantity": "damping", "unit": "% critical", "modal": 100 * dm[im][k],
                         "fem": 100 * df[jf][k], "difference": 100 * (df[jf][k] - dm[im][k]),
                         "difference_percent": np.nan, "tolerance": 100 * tolerances.damping_ratio,
                         "verdict": verdict(bool(d_pass[k]))})
        modal, fem = analysis.flutter[(mode.label, "modal")], analysis.flutter[(mode.label, "fem")]
        difference, agree = flutter_speeds_agree(modal, fem, tolerances)
        rows.append({**ids, "mode_label": mode.label, "speed_kt": np.nan, "quantity": "flutter_speed", "unit": "kt",
                     "modal": modal.flutter_speed_kt, "fem": fem.flutter_speed_kt, "difference": difference,
                     "difference_percent": np.nan, "tolerance": tolerances.flutter_speed_kt,
                     "verdict": verdict(agree), "modal_status": modal.status, "fem_status": fem.status})
    return rows
