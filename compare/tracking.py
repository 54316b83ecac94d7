"""Follow each root of one solver's sub-case across airspeed: MAC plus frequency continuity, one-to-one
between neighbouring speeds."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy.optimize import linear_sum_assignment

from .coordinates import mac, scaled_shapes

GIVEN_MODE = "given_mode"
"""Eigen column of results that name their own modes (an imported frequency/damping table): tracks by label."""


@dataclass(frozen=True, kw_only=True)
class TrackingSettings:
    """Weights of the assignment cost (1 - MAC) + frequency_weight * relative frequency jump."""

    frequency_weight: float = 1.0
    """A 10 % jump from the predicted frequency costs as much as a MAC drop of 0.1."""
    frequency_floor_hz: float = 0.1
    """Relative jumps are taken over at least this, so real roots (0 Hz) do not divide by zero."""
    max_cost: float = 1.2
    """A pairing dearer than this (e.g. MAC 0.2 and 40 % off in frequency) starts a new track instead."""


@dataclass(frozen=True, kw_only=True)
class ModeTracks:
    """One solver's roots of one sub-case arranged as (airspeed x tracked mode); NaN / -1 where a mode has no root."""

    speeds_kt: np.ndarray
    frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    shapes: np.ndarray
    """(speed, mode, coordinate), complex, each coordinate weighted by compare.coordinates."""
    row: np.ndarray
    """Index into the eigen table the tracks were built from, -1 where absent."""
    coordinates: tuple[str, ...]
    given_labels: tuple[str, ...] = ()
    """Per track, the mode name the results gave (label-only results, no shapes); empty when tracked by shape."""

    @property
    def mode_count(self) -> int:
        return self.frequency_hz.shape[1]

    def present(self) -> np.ndarray:
        return self.row >= 0


def assignment_cost(shapes_a: np.ndarray, frequency_a_hz: np.ndarray, shapes_b: np.ndarray,
                    frequency_b_hz: np.ndarray, settings: TrackingSettings) -> np.ndarray:
    """Cost of pairing each root a with each root b: shape mismatch plus relative frequency distance."""
    fa, fb = frequency_a_hz[:, None], frequency_b_hz[None, :]
    relative_jump = np.abs(fa - fb) / np.maximum(np.maximum(fa, fb), settings.frequency_floor_hz)
    return (1.0 - mac(shapes_a, shapes_b)) + settings.frequency_weight * relative_jump


def track_modes(eigen: pd.DataFrame, coordinates: list[str], scales: dict[str, float],
                settings: TrackingSettings = TrackingSettings()) -> ModeTracks:
    """Tracks of one solver's eigen table for one sub-case (rows of several speeds, any root order)."""
    eigen = eigen.reset_index(drop=True)
    shapes = scaled_shapes(eigen, coordinates, scales)
    speeds = np.sort(eigen["speed_kt"].unique())
    frequency = eigen["frequency_hz"].to_numpy(float)
    rows_at = [np.flatnonzero(eigen["speed_kt"].to_numpy() == v) for v in speeds]

    members: list[dict[int, int]] = []  # per track: speed index -> eigen row
    live: list[int] = []  # tracks that have a root at the previous speed
    for k, rows in enumerate(rows_at):
        if k == 0 or not live:
            pairs: list[tuple[int, int]] = []
        else:
            previous_rows = np.array([members[t][k - 1] for t in live])
            predicted = _extrapolate(members, live, speeds, frequency, k)
            cost = assignment_cost(shapes[previous_rows], predicted, shapes[rows], frequency[rows], settings)
            ti, rj = linear_sum_assignment(cost)
            pairs = [(live[i], rows[j]) for i, j in zip(ti, rj) if cost[i, j] <= settings.max_cost]
        taken = {r for _, r in pairs}
        for track, row in pairs:
            members[track][k] = row
        for row in rows:
            if row not in taken:
                members.append({k: row})
        live = [t for t, m in enumerate(members) if k in m]

    return _arrange(members, speeds, eigen, shapes, coordinates)


def _extrapolate(members: list[dict[int, int]], live: list[int], speeds: np.ndarray, frequency: np.ndarray,
                 k: int) -> np.ndarray:
    """Frequency each live track is expected to have at speed k: linear through its last two speeds."""
    predicted = np.empty(len(live))
    for i, t in enumerate(live):
        f1 = frequency[members[t][k - 1]]
        predicted[i] = f1
        if k - 2 in members[t]:
            f0 = frequency[members[t][k - 2]]
            slope = (f1 - f0) / (speeds[k - 1] - speeds[k - 2])
            predicted[i] = max(f1 + slope * (speeds[k] - speeds[k - 1]), 0.0)
    return predicted


def _arrange(members: list[dict[int, int]], speeds: np.ndarray, eigen: pd.DataFrame, shapes: np.ndarray,
             coordinates: list[str]) -> ModeTracks:
    """Pack the tracks into (speed x mode) arrays, modes ordered by mean frequency."""
    row = np.full((len(speeds), len(members)), -1, dtype=int)
    for t, m in enumerate(members):
        for k, r in m.items():
            row[k, t] = r
    present = row >= 0
    frequency = np.where(present, eigen["frequency_hz"].to_numpy(float)[row], np.nan)
    order = np.argsort(np.nanmean(frequency, axis=0), kind="stable")
    row, present, frequency = row[:, order], present[:, order], frequency[:, order]
    damping = np.where(present, eigen["damping_ratio"].to_numpy(float)[row], np.nan)
    track_shapes = np.where(present[..., None], shapes[row], np.nan)
    return ModeTracks(speeds_kt=speeds, frequency_hz=frequency, damping_ratio=damping, shapes=track_shapes,
                      row=row, coordinates=tuple(coordinates))


def tracks_by_label(eigen: pd.DataFrame, coordinates: list[str]) -> ModeTracks:
    """Tracks of results that name their modes (column given_mode): one track per name, no shapes (NaN)."""
    eigen = eigen.reset_index(drop=True)
    speeds = np.sort(eigen["speed_kt"].unique())
    names = list(dict.fromkeys(eigen[GIVEN_MODE]))
    row = np.full((len(speeds), len(names)), -1, dtype=int)
    for r, (speed, name) in enumerate(zip(eigen["speed_kt"], eigen[GIVEN_MODE], strict=True)):
        row[np.searchsorted(speeds, speed), names.index(name)] = r
    present = row >= 0
    frequency = np.where(present, eigen["frequency_hz"].to_numpy(float)[row], np.nan)
    damping = np.where(present, eigen["damping_ratio"].to_numpy(float)[row], np.nan)
    shapes = np.full((len(speeds), len(names), len(coordinates)), np.nan, dtype=complex)
    return ModeTracks(speeds_kt=speeds, frequency_hz=frequency, damping_ratio=damping, shapes=shapes, row=row,
                      coordinates=tuple(coordinates), given_labels=tuple(names))
