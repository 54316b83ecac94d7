"""Follow each root of one solver's sub-case across airspeed: MAC plus frequency continuity, one-to-one
between neighbouring speeds.

Two events change what a mode looks like in an eigen table, and the tracks follow the mode through both:

- crossing critical damping: a complex pair becomes two real roots (0 Hz), and may come back. Two real roots
  at one speed whose shapes correlate are one overdamped mode (one track cell, the least damped root first,
  the other its partner); across the transition the continuity frequency is the natural frequency, which is
  smooth there (sqrt(r1 r2) for the real pair, |lambda| for the complex one), not the damped frequency, which
  drops to 0.
- a fixed-frame frequency passing through zero (a soft-inplane lag going below 1/rev: the regressive lag
  turns from nu - 1/rev into 1/rev - nu): the table keeps the root with a non-negative imaginary part, so the
  tabled frequency reflects at 0 and the tabled shape turns into the conjugate of the branch followed. A
  track whose extrapolated frequency reaches zero within the step is therefore predicted reflected and
  compared with the candidates' conjugate shapes as well.
"""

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
    """Weights of the assignment cost (1 - MAC) + frequency_weight * relative frequency jump, and its limits."""

    frequency_weight: float = 1.0
    """A 10 % jump from the predicted frequency costs as much as a MAC drop of 0.1."""
    frequency_floor_hz: float = 0.1
    """Relative jumps are taken over at least this, so real roots (0 Hz) do not divide by zero."""
    max_cost: float = 1.2
    """A pairing dearer than this (e.g. MAC 0.2 and 40 % off in frequency) starts a new track instead."""
    min_mac: float = 0.4
    """A root whose shape correlates less than this with the track's last one is another mode, however close in
    frequency: it starts a track of its own. Measured over Figs. 3, 6, 7, 9, 13 (0.4, 0.6), 16 (-15, -45 deg) and 17
    (890.4 RPM), both solvers, some 7300 10-kt steps: true continuations have MAC 0.92 or more (the elastic rotor's
    regressive lag veering through the wing beam near 40 kt); the roots that took a lost mode's place
    (solver_modal's 1/rev aerodynamic-state roots where its flap collective is missing, Figs. 13, 16, 17)
    0.01-0.21. 0.4 also stays below the 0.5 that any real shape has against a circular whirl, so a whirling pair
    that turns real may go on."""
    pair_mac: float = 0.8
    """Two real roots at one speed are one overdamped mode when their shapes correlate at least this well (the
    two real roots of a heavily damped mode share its shape; 0.8 leaves room for the coupling that makes them
    differ as they separate)."""
    natural_frequencies: bool = False
    """Measure frequency distances on natural frequencies |lambda| everywhere, not only where a cell is an
    overdamped pair. Tracking follows damped frequencies (what it was measured on); pairing one solver's modes with
    another's sets it (compare.matching)."""


@dataclass(frozen=True, kw_only=True)
class ModeTracks:
    """One solver's roots of one sub-case arranged as (airspeed x tracked mode); NaN / -1 where a mode has no root."""

    speeds_kt: np.ndarray
    frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    """Of the cell's root, of its least damped real root where the mode is an overdamped pair (+-1: its sign
    decides stability)."""
    shapes: np.ndarray
    """(speed, mode, coordinate), complex, each coordinate weighted by compare.coordinates."""
    row: np.ndarray
    """Index into the eigen table the tracks were built from, -1 where absent."""
    coordinates: tuple[str, ...]
    given_labels: tuple[str, ...] = ()
    """Per track, the mode name the results gave (label-only results, no shapes); empty when tracked by shape."""
    partner_row: np.ndarray
    """The second real root of an overdamped pair (index into the eigen table), -1 where the cell is one root."""
    natural_frequency_hz: np.ndarray
    """sqrt of the product of the mode's two roots over 2 pi: |lambda| / 2 pi for a complex pair, sqrt(r1 r2) / 2 pi
    for an overdamped pair (|r| / 2 pi for a lone real root): continuous through critical damping."""
    equivalent_damping: np.ndarray
    """-(sum of the two roots) / (2 x their natural frequency): the damping ratio for a complex pair, above 1 for an
    overdamped pair (below -1 if both roots are unstable, NaN if one is: a divergence)."""

    @property
    def mode_count(self) -> int:
        return self.frequency_hz.shape[1]

    def present(self) -> np.ndarray:
        return self.row >= 0

    def overdamped(self) -> np.ndarray:
        """(speed, mode): the cell is a pair of real roots."""
        return self.partner_row >= 0


@dataclass(frozen=True)
class Cells:
    """Roots as the assignment sees them: shape, damped and natural frequency, and whether each is a real pair."""

    shapes: np.ndarray
    frequency_hz: np.ndarray
    natural_hz: np.ndarray
    pair: np.ndarray


def frequency_distance(a: Cells, b: Cells, settings: TrackingSettings) -> np.ndarray:
    """Relative frequency distance of each cell a from each cell b: damped frequencies, or natural ones on both
    sides where either cell is an overdamped pair (everywhere with settings.natural_frequencies)."""
    natural = a.pair[:, None] | b.pair[None, :] | settings.natural_frequencies
    fa = np.where(natural, a.natural_hz[:, None], a.frequency_hz[:, None])
    fb = np.where(natural, b.natural_hz[None, :], b.frequency_hz[None, :])
    return np.abs(fa - fb) / np.maximum(np.maximum(fa, fb), settings.frequency_floor_hz)


def assignment_cost(a: Cells, b: Cells, settings: TrackingSettings, conjugate: np.ndarray | None = None) -> np.ndarray:
    """Cost of pairing each cell a with each cell b: shape mismatch plus relative frequency distance; inf where
    two shapes with named motion correlate less than settings.min_mac (a mode with none, internal to one solver's
    model, is followed on frequency alone). ``conjugate`` (per a): also try b's conjugate shapes (a frequency
    reflecting at zero)."""
    correlation = mac(a.shapes, b.shapes)
    if conjugate is not None and conjugate.any():
        correlation = np.where(conjugate[:, None], np.maximum(correlation, mac(a.shapes, np.conj(b.shapes))),
                               correlation)
    cost = (1.0 - correlation) + settings.frequency_weight * frequency_distance(a, b, settings)
    shapeless = ~np.any(a.shapes != 0, axis=1)[:, None] | ~np.any(b.shapes != 0, axis=1)[None, :]
    return np.where((correlation >= settings.min_mac) | shapeless, cost, np.inf)


def track_modes(eigen: pd.DataFrame, coordinates: list[str], scales: dict[str, float],
                settings: TrackingSettings = TrackingSettings()) -> ModeTracks:
    """Tracks of one solver's eigen table for one sub-case (rows of several speeds, any root order)."""
    eigen = eigen.reset_index(drop=True)
    shapes = scaled_shapes(eigen, coordinates, scales)
    roots = eigen["real_per_s"].to_numpy(float) + 1j * eigen["imag_rad_per_s"].to_numpy(float)
    speeds = np.sort(eigen["speed_kt"].unique())
    frequency = eigen["frequency_hz"].to_numpy(float)
    at_speed = eigen["speed_kt"].to_numpy()

    members: list[dict[int, tuple[int, int]]] = []  # per track: speed index -> (eigen row, partner row or -1)
    live: list[int] = []  # tracks that have a cell at the previous speed
    for k, speed in enumerate(speeds):
        cells = _cells(np.flatnonzero(at_speed == speed), roots, shapes, settings)
        pairs: list[tuple[int, int]] = []
        if k > 0 and live:
            previous = [members[t][k - 1] for t in live]
            predicted, reflecting = _extrapolate(members, live, speeds, frequency, k)
            a = _as_cells(previous, roots, shapes, predicted)
            b = _as_cells(cells, roots, shapes, frequency[[r for r, _ in cells]])
            cost = assignment_cost(a, b, settings, conjugate=reflecting)
            ti, cj = linear_sum_assignment(np.where(np.isfinite(cost), cost, 1e9))
            pairs = [(live[i], j) for i, j in zip(ti, cj) if cost[i, j] <= settings.max_cost]
        taken = {j for _, j in pairs}
        for track, j in pairs:
            members[track][k] = cells[j]
        for j, cell in enumerate(cells):
            if j not in taken:
                members.append({k: cell})
        live = [t for t, m in enumerate(members) if k in m]

    return _arrange(members, speeds, eigen, roots, shapes, coordinates)


def _cells(rows: np.ndarray, roots: np.ndarray, shapes: np.ndarray,
           settings: TrackingSettings) -> list[tuple[int, int]]:
    """The cells at one speed: each oscillating root alone; real roots paired, most alike first, while their shapes
    correlate at least settings.pair_mac (least damped root first); a real root left over stands alone."""
    cells = [(int(r), -1) for r in rows if roots[r].imag != 0.0]
    real = [r for r in rows if roots[r].imag == 0.0]
    correlation = np.triu(mac(shapes[real], shapes[real]), k=1) if len(real) >= 2 else np.zeros((0, 0))
    while correlation.size and correlation.max() >= settings.pair_mac:
        i, j = np.unravel_index(np.argmax(correlation), correlation.shape)
        first, second = sorted((real[i], real[j]), key=lambda r: -roots[r].real)
        cells.append((int(first), int(second)))
        correlation[[i, j], :] = correlation[:, [i, j]] = -1.0
    paired = {r for cell in cells for r in cell}
    return cells + [(int(r), -1) for r in real if r not in paired]


def _natural(cells: list[tuple[int, int]], roots: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(natural frequency in Hz, equivalent damping) of each cell: from the two roots of its mode."""
    first = roots[[r for r, _ in cells]]
    second = np.array([roots[p] if p >= 0 else np.conj(roots[r]) for r, p in cells], dtype=complex)
    product, total = (first * second).real, (first + second).real
    natural = np.sqrt(np.abs(product))
    with np.errstate(invalid="ignore", divide="ignore"):
        damping = np.where(product > 0, -total / (2 * natural), np.nan)
    return natural / (2 * np.pi), damping


def _as_cells(cells: list[tuple[int, int]], roots: np.ndarray, shapes: np.ndarray, frequency_hz: np.ndarray) -> Cells:
    natural, _ = _natural(cells, roots)
    return Cells(shapes=shapes[[r for r, _ in cells]], frequency_hz=np.asarray(frequency_hz, float),
                 natural_hz=natural, pair=np.array([p >= 0 for _, p in cells], dtype=bool))


def _extrapolate(members: list[dict[int, tuple[int, int]]], live: list[int], speeds: np.ndarray, frequency: np.ndarray,
                 k: int) -> tuple[np.ndarray, np.ndarray]:
    """Frequency each live track is expected to have at speed k (linear through its last two speeds, reflected at
    zero: the table holds |imaginary part|), and whether that line reaches zero within the step."""
    predicted = np.empty(len(live))
    reflecting = np.zeros(len(live), dtype=bool)
    for i, t in enumerate(live):
        f1 = frequency[members[t][k - 1][0]]
        predicted[i] = f1
        if k - 2 in members[t]:
            f0 = frequency[members[t][k - 2][0]]
            line = f1 + (f1 - f0) / (speeds[k - 1] - speeds[k - 2]) * (speeds[k] - speeds[k - 1])
            predicted[i], reflecting[i] = abs(line), f1 < f0 and line < f0 - f1
    return predicted, reflecting


def _arrange(members: list[dict[int, tuple[int, int]]], speeds: np.ndarray, eigen: pd.DataFrame, roots: np.ndarray,
             shapes: np.ndarray, coordinates: list[str]) -> ModeTracks:
    """Pack the tracks into (speed x mode) arrays, modes ordered by mean frequency."""
    row = np.full((len(speeds), len(members)), -1, dtype=int)
    partner = np.full_like(row, -1)
    for t, m in enumerate(members):
        for k, (r, p) in m.items():
            row[k, t], partner[k, t] = r, p
    present = row >= 0
    frequency = np.where(present, eigen["frequency_hz"].to_numpy(float)[row], np.nan)
    order = np.argsort(np.nanmean(frequency, axis=0), kind="stable")
    row, partner, present, frequency = row[:, order], partner[:, order], present[:, order], frequency[:, order]
    damping = np.where(present, eigen["damping_ratio"].to_numpy(float)[row], np.nan)
    track_shapes = np.where(present[..., None], shapes[row], np.nan)
    natural = np.full(row.shape, np.nan)
    equivalent = np.full(row.shape, np.nan)
    k, t = np.nonzero(present)
    natural[k, t], equivalent[k, t] = _natural(list(zip(row[k, t], partner[k, t])), roots)
    return ModeTracks(speeds_kt=speeds, frequency_hz=frequency, damping_ratio=damping, shapes=track_shapes,
                      row=row, coordinates=tuple(coordinates), partner_row=partner, natural_frequency_hz=natural,
                      equivalent_damping=equivalent)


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
    with np.errstate(invalid="ignore"):
        natural = frequency / np.sqrt(1.0 - damping ** 2)   # named-mode curves are oscillating roots (import checks)
    return ModeTracks(speeds_kt=speeds, frequency_hz=frequency, damping_ratio=damping, shapes=shapes, row=row,
                      coordinates=tuple(coordinates), given_labels=tuple(names), partner_row=np.full_like(row, -1),
                      natural_frequency_hz=natural, equivalent_damping=damping)
