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
from .labels import ModeCharacter, characterize, given_character, unique_labels
from .matching import MatchSettings, match_modes
from .tolerances import Tolerances, damping_within, flutter_speeds_agree, frequency_within, verdict
from .tracking import GIVEN_MODE, ModeTracks, TrackingSettings, track_modes, tracks_by_label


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
    """Per solver with results, in the order they are reported."""
    modes: list[Mode]
    baseline: str | None = None
    """The solver every other is matched against and differenced from (None: none of them has results)."""
    flutter: dict[tuple[str, str], FlutterResult] = field(default_factory=dict)
    """(mode label, solver) -> that solver's stability boundary of that mode."""

    @property
    def solvers(self) -> tuple[str, ...]:
        return tuple(self.tracks)

    @property
    def given_labels(self) -> tuple[str, ...]:
        """Solvers whose results name their modes (an imported curve table): matched by label, not by shape."""
        return tuple(s for s, t in self.tracks.items() if t.given_labels)

    def mode(self, label: str) -> Mode | None:
        found = [m for m in self.modes if m.label == label]
        return found[0] if found else None

    def series(self, mode: Mode, solver: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(speed_kt, frequency_hz, damping_ratio) of one mode in one solver, at the speeds it has a root."""
        tracks, t = self.tracks[solver], mode.track[solver]
        present = tracks.present()[:, t]
        return tracks.speeds_kt[present], tracks.frequency_hz[present, t], tracks.damping_ratio[present, t]

    def pair_series(self, mode: Mode, solver: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(natural frequency in Hz, equivalent damping, overdamped) of one mode in one solver at the speeds of
        ``series``: the root pair's characteristic polynomial, continuous through critical damping."""
        tracks, t = self.tracks[solver], mode.track[solver]
        present = tracks.present()[:, t]
        return (tracks.natural_frequency_hz[present, t], tracks.equivalent_damping[present, t],
                tracks.overdamped()[present, t])

    def lowest(self, solver: str) -> tuple[str | None, FlutterResult | None]:
        """The mode that goes unstable first in one solver, and its boundary."""
        labels = [m.label for m in self.modes if solver in m.track]
        index, result = lowest_boundary([self.flutter[(label, solver)] for label in labels])
        return (None, None) if index is None else (labels[index], result)


def analyze_subcase(subcase: SubCase, eigen: dict[str, pd.DataFrame],
                    tracking: TrackingSettings = TrackingSettings(),
                    matching: MatchSettings = MatchSettings(), baseline: str | None = None) -> SubcaseAnalysis:
    """Track, pair, label and find flutter speeds for the solvers present in ``eigen`` (one table each, in the
    order they are reported). Every solver's modes are matched to the baseline's (default: the first solver with
    shapes); a table whose rows name their modes (column given_mode) joins the mode of that label."""
    coordinates = coordinate_names(subcase)
    scales = coordinate_scales(subcase)
    tracks = {s: tracks_by_label(e, coordinates) if GIVEN_MODE in e else track_modes(e, coordinates, scales, tracking)
              for s, e in eigen.items() if not e.empty}
    shaped = [s for s, t in tracks.items() if not t.given_labels]
    anchor = baseline if baseline in shaped else (shaped[0] if shaped else None)
    groups: dict[int, dict[str, int]] = {}
    for other in shaped:
        if other != anchor:
            for i, j in match_modes(tracks[anchor], tracks[other], matching):
                groups.setdefault(i, {anchor: i})[other] = j
    pairs = [groups[i] for i in sorted(groups)]
    for solver in shaped:
        taken = {p[solver] for p in pairs if solver in p}
        pairs += [{solver: t} for t in range(tracks[solver].mode_count) if t not in taken]

    rotor_speed_hz = subcase.model.operating.rotor_speed_rpm / 60.0
    characters = []
    for pair in pairs:
        shapes = np.concatenate([tracks[s].shapes[:, t, :] for s, t in pair.items()])
        frequency = np.concatenate([tracks[s].frequency_hz[:, t] for s, t in pair.items()])
        characters.append(characterize(shapes, frequency, tuple(coordinates), rotor_speed_hz, len(pair)))
    labels = unique_labels(characters)
    _join_by_label(tracks, labels, pairs, characters)
    modes = sorted((Mode(label=l, track=p, character=c) for l, p, c in zip(labels, pairs, characters)),
                   key=lambda m: _mean_frequency(tracks, m))
    analysis = SubcaseAnalysis(subcase=subcase, tracks=tracks, modes=modes,
                               baseline=baseline if baseline in tracks else anchor)
    for mode in modes:
        for solver in mode.track:
            speeds, _, damping = analysis.series(mode, solver)
            analysis.flutter[(mode.label, solver)] = flutter_speed(speeds, damping)
    return analysis


def _join_by_label(tracks: dict[str, ModeTracks], labels: list[str], pairs: list[dict[str, int]],
                   characters: list[ModeCharacter]) -> None:
    """Add each named mode of a label-only solver to the mode of that label, or as a mode of its own."""
    for solver, solver_tracks in tracks.items():
        for t, label in enumerate(solver_tracks.given_labels):
            if label in labels:
                pairs[labels.index(label)][solver] = t
            else:
                labels.append(label)
                pairs.append({solver: t})
                characters.append(given_character(label, float(np.nanmean(solver_tracks.frequency_hz[:, t]))))


def _mean_frequency(tracks: dict[str, ModeTracks], mode: Mode) -> float:
    return float(np.nanmean([np.nanmean(tracks[s].frequency_hz[:, t]) for s, t in mode.track.items()]))


def labelled_eigen(analysis: SubcaseAnalysis, eigen: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """The solvers' eigen rows with the mode each root belongs to (mode_label) and whether another solver has it."""
    parts = []
    for solver in analysis.solvers:
        table = eigen[solver].reset_index(drop=True).copy()
        label = np.full(len(table), "", dtype=object)
        matched = np.zeros(len(table), dtype=bool)
        tracks = analysis.tracks[solver]
        for mode in analysis.modes:
            if solver in mode.track:
                t = mode.track[solver]
                for rows in (tracks.row[:, t], tracks.partner_row[:, t]):   # an overdamped pair: both real roots
                    label[rows[rows >= 0]] = mode.label
                    matched[rows[rows >= 0]] = len(mode.track) >= 2
        table.insert(table.columns.get_loc("root") + 1, "mode_label", label)
        table.insert(table.columns.get_loc("mode_label") + 1, "matched", matched)
        parts.append(table)
    return pd.concat(parts, ignore_index=True) if parts else pd.DataFrame()


def subcase_ids(subcase: SubCase) -> dict:
    """The id columns every output table starts with."""
    return {"subcase_id": subcase.id, "case_id": subcase.case_id, "sweep_parameter": subcase.sweep_parameter,
            "sweep_value": subcase.sweep_value}


def difference_rows(analysis: SubcaseAnalysis, tolerances: Tolerances) -> list[dict]:
    """Per solver against the baseline, per mode both have and common speed: frequency and damping differences
    (solver - baseline, each value in the column named after its solver); per such mode: the flutter speed."""
    base = analysis.baseline
    rows: list[dict] = []
    for solver in analysis.solvers:
        if solver != base:
            rows += _differences_to_baseline(analysis, base, solver, tolerances)
    return rows


def _differences_to_baseline(analysis: SubcaseAnalysis, base: str, solver: str, tolerances: Tolerances) -> list[dict]:
    rows: list[dict] = []
    ids = {**subcase_ids(analysis.subcase), "solver": solver, "baseline": base}
    for mode in analysis.modes:
        if base not in mode.track or solver not in mode.track:
            continue
        speeds, fb, db, fs, ds, note = _compared_values(analysis, mode, base, solver)
        f_pass = frequency_within(fb, fs, tolerances)
        d_pass = damping_within(db, ds, tolerances)
        mean_hz = 0.5 * (fb + fs)
        with np.errstate(invalid="ignore", divide="ignore"):
            percent = np.where(mean_hz > 0, 100.0 * (fs - fb) / mean_hz, np.nan)
        f_tol = np.maximum(tolerances.frequency_fraction * mean_hz, tolerances.frequency_hz)
        for k, v in enumerate(speeds):
            at = {**ids, "mode_label": mode.label, "speed_kt": float(v), "note": note[k]}
            rows.append({**at, "quantity": "frequency", "unit": "Hz", base: fb[k], solver: fs[k],
                         "difference": fs[k] - fb[k], "difference_percent": percent[k],
                         "tolerance": f_tol[k], "verdict": verdict(bool(f_pass[k]))})
            rows.append({**at, "quantity": "damping", "unit": "% critical", base: 100 * db[k],
                         solver: 100 * ds[k], "difference": 100 * (ds[k] - db[k]),
                         "difference_percent": np.nan, "tolerance": 100 * tolerances.damping_ratio,
                         "verdict": verdict(bool(d_pass[k]))})
        mine, theirs = analysis.flutter[(mode.label, base)], analysis.flutter[(mode.label, solver)]
        difference, agree = flutter_speeds_agree(mine, theirs, tolerances)
        rows.append({**ids, "mode_label": mode.label, "speed_kt": np.nan, "note": "", "quantity": "flutter_speed",
                     "unit": "kt", base: mine.flutter_speed_kt, solver: theirs.flutter_speed_kt,
                     "difference": difference, "difference_percent": np.nan, "tolerance": tolerances.flutter_speed_kt,
                     "verdict": verdict(agree), f"{base}_status": mine.status, f"{solver}_status": theirs.status})
    return rows


CROSSED_CRITICAL = "crossed_critical_damping"
"""Note of a comparison where one solver's mode is an overdamped pair (two real roots) and the other's oscillates:
compared as natural frequency and equivalent damping of the root pair (above 100 % for the real pair)."""
OVERDAMPED = "overdamped"
"""Note of a comparison where both solvers' modes are overdamped pairs (compared likewise)."""


def _compared_values(analysis: SubcaseAnalysis, mode: Mode, base: str, solver: str) -> tuple[np.ndarray, ...]:
    """(speeds, baseline frequency and damping, other's, note) at the speeds both have the mode. Damped frequency and
    damping ratio, except where either solver's mode is an overdamped pair: there the damped frequency is 0 and
    says nothing, so both sides give the natural frequency and equivalent damping of their root pair (the
    characteristic polynomial s^2 + 2 zeta omega s + omega^2, whose coefficients move smoothly through critical
    damping), and the note says so."""
    interpolate = solver in analysis.given_labels
    speeds, fb, db, fs, ds = _common_speeds(analysis.series(mode, base), analysis.series(mode, solver), interpolate)
    note = np.full(speeds.shape, "", dtype=object)
    if interpolate:   # named-mode curves are oscillating roots (the import refuses damping at or beyond critical)
        return speeds, fb, db, fs, ds, note
    vb, vs = analysis.series(mode, base)[0], analysis.series(mode, solver)[0]
    ib, js = np.searchsorted(vb, speeds), np.searchsorted(vs, speeds)
    (nb, eb, ob), (ns, es, os_) = analysis.pair_series(mode, base), analysis.pair_series(mode, solver)
    either, both = ob[ib] | os_[js], ob[ib] & os_[js]
    note[either] = CROSSED_CRITICAL
    note[both] = OVERDAMPED
    fb, db = np.where(either, nb[ib], fb), np.where(either, eb[ib], db)
    fs, ds = np.where(either, ns[js], fs), np.where(either, es[js], ds)
    return speeds, fb, db, fs, ds, note


def _common_speeds(baseline: tuple, other: tuple, interpolate: bool) -> tuple[np.ndarray, ...]:
    """(speeds, baseline frequency and damping, other's) where both have the mode: the speeds both computed, or,
    for named-mode curves (digitized or exported at speeds of their own), each of their speeds inside the
    baseline's range with the baseline interpolated linearly there (its own speed step is the resolution)."""
    (vb, fb, db), (vs, fs, ds) = baseline, other
    if not interpolate:
        speeds, ib, js = np.intersect1d(vb, vs, return_indices=True)
        return speeds, fb[ib], db[ib], fs[js], ds[js]
    inside = (vs >= vb.min()) & (vs <= vb.max()) if vb.size else np.zeros(vs.shape, dtype=bool)
    speeds = vs[inside]
    return speeds, np.interp(speeds, vb, fb), np.interp(speeds, vb, db), fs[inside], ds[inside]
