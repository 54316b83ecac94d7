"""Pair the modal solver's tracked modes with the FE solver's: mean MAC and frequency agreement over common
speeds, one-to-one."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from .coordinates import mac
from .tracking import Cells, ModeTracks, TrackingSettings, assignment_cost, frequency_distance


@dataclass(frozen=True, kw_only=True)
class MatchSettings(TrackingSettings):
    """Same cost as tracking, averaged over the speeds both solvers have, and a floor on the mean MAC."""

    min_mac: float = 0.5
    """Two modes are one only if their shapes correlate: the FE solver's dense spectrum of modes that barely
    touch the named coordinates (MAC near 0) must not pair on frequency alone."""
    max_frequency_distance: float = 0.2
    """Two modes are one only if their natural frequencies agree this well on average (relative): shapes alone must
    not pair a mode with another solver's root at twice its frequency. Measured over the 54 paper sub-cases (1181
    pairs): true pairs 0.059 at most (Fig. 16 -45 deg's regressive gimbal; on damped frequencies they reach 0.27);
    the 1/rev aerodynamic-state root solver_modal once tabled in place of its regressive gimbal at Fig. 16, -45 deg,
    against solver_fem's gimbal 0.51 on damped frequencies (the test puts them 0.43 apart on natural ones)."""
    natural_frequencies: bool = True
    """Pair on natural frequencies |lambda|: near critical damping the damped frequency omega_n sqrt(1 - zeta^2)
    says little about which mode a root is (d omega_d / omega_d = -zeta^2 / (1 - zeta^2) d zeta / zeta: 24x at 98 %
    critical). Fig. 15, 975 lb/in: the 98 %-damped regressive gimbal, damped 0.46 vs 0.57 Hz in the two solvers
    (0.2-0.27 apart, so it went unpaired), natural 3.18 vs 3.21 Hz (1.3 %)."""


def _cells(tracks: ModeTracks, k: int) -> Cells:
    """The tracks' cells at speed index k (absent ones zero, masked by the caller)."""
    return Cells(shapes=np.nan_to_num(tracks.shapes[k]), frequency_hz=np.nan_to_num(tracks.frequency_hz[k]),
                 natural_hz=np.nan_to_num(tracks.natural_frequency_hz[k]), pair=tracks.overdamped()[k])


def match_cost(a: ModeTracks, b: ModeTracks,
               settings: MatchSettings = MatchSettings()) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(modes of a) x (modes of b) mean cost, mean MAC and mean relative frequency distance over the speeds where
    both have a root; inf / 0 / inf without."""
    _, ia, ib = np.intersect1d(a.speeds_kt, b.speeds_kt, return_indices=True)
    total = np.zeros((a.mode_count, b.mode_count))
    correlation = np.zeros_like(total)
    distance = np.zeros_like(total)
    count = np.zeros_like(total)
    unbounded = dataclasses.replace(settings, min_mac=0.0)  # the floor applies to the mean MAC, not per speed
    for ka, kb in zip(ia, ib):
        both = a.present()[ka][:, None] & b.present()[kb][None, :]
        cells_a, cells_b = _cells(a, ka), _cells(b, kb)
        total += np.where(both, assignment_cost(cells_a, cells_b, unbounded), 0.0)
        correlation += np.where(both, mac(cells_a.shapes, cells_b.shapes), 0.0)
        distance += np.where(both, frequency_distance(cells_a, cells_b, settings), 0.0)
        count += both
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = lambda x, empty: np.where(count > 0, x / np.maximum(count, 1), empty)  # noqa: E731
        return mean(total, np.inf), mean(correlation, 0.0), mean(distance, np.inf)


def match_modes(a: ModeTracks, b: ModeTracks, settings: MatchSettings = MatchSettings()) -> list[tuple[int, int]]:
    """One-to-one pairs (mode of a, mode of b) with cost at most settings.max_cost, mean MAC at least min_mac and mean
    frequency distance at most max_frequency_distance."""
    cost, correlation, distance = match_cost(a, b, settings)
    if cost.size == 0:
        return []
    acceptable = np.isfinite(cost) & (cost <= settings.max_cost) & (correlation >= settings.min_mac) \
        & (distance <= settings.max_frequency_distance)
    # linear_sum_assignment refuses inf; unacceptable pairs get a cost no acceptable set of pairs can reach
    rows, cols = linear_sum_assignment(np.where(acceptable, cost, 1e9))
    return [(int(i), int(j)) for i, j in zip(rows, cols) if acceptable[i, j]]
