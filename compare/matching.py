"""Pair the modal solver's tracked modes with the FE solver's: mean MAC and frequency agreement over common
speeds, one-to-one."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from .coordinates import mac
from .tracking import ModeTracks, TrackingSettings, assignment_cost


@dataclass(frozen=True, kw_only=True)
class MatchSettings(TrackingSettings):
    """Same cost as tracking, averaged over the speeds both solvers have, and a floor on the mean MAC."""

    min_mac: float = 0.5
    """Two modes are one only if their shapes correlate: the FE solver's dense spectrum of modes that barely
    touch the named coordinates (MAC near 0) must not pair on frequency alone."""


def match_cost(a: ModeTracks, b: ModeTracks,
               settings: MatchSettings = MatchSettings()) -> tuple[np.ndarray, np.ndarray]:
    """(modes of a) x (modes of b) mean cost and mean MAC over the speeds where both have a root; inf / 0 without."""
    _, ia, ib = np.intersect1d(a.speeds_kt, b.speeds_kt, return_indices=True)
    total = np.zeros((a.mode_count, b.mode_count))
    correlation = np.zeros_like(total)
    count = np.zeros_like(total)
    for ka, kb in zip(ia, ib):
        both = a.present()[ka][:, None] & b.present()[kb][None, :]
        shapes_a, shapes_b = np.nan_to_num(a.shapes[ka]), np.nan_to_num(b.shapes[kb])
        cost = assignment_cost(shapes_a, np.nan_to_num(a.frequency_hz[ka]), shapes_b,
                               np.nan_to_num(b.frequency_hz[kb]), settings)
        total += np.where(both, cost, 0.0)
        correlation += np.where(both, mac(shapes_a, shapes_b), 0.0)
        count += both
    with np.errstate(invalid="ignore", divide="ignore"):
        return (np.where(count > 0, total / np.maximum(count, 1), np.inf),
                np.where(count > 0, correlation / np.maximum(count, 1), 0.0))


def match_modes(a: ModeTracks, b: ModeTracks, settings: MatchSettings = MatchSettings()) -> list[tuple[int, int]]:
    """One-to-one pairs (mode of a, mode of b) with cost at most settings.max_cost and mean MAC at least min_mac."""
    cost, correlation = match_cost(a, b, settings)
    if cost.size == 0:
        return []
    acceptable = np.isfinite(cost) & (cost <= settings.max_cost) & (correlation >= settings.min_mac)
    # linear_sum_assignment refuses inf; unacceptable pairs get a cost no acceptable set of pairs can reach
    rows, cols = linear_sum_assignment(np.where(acceptable, cost, 1e9))
    return [(int(i), int(j)) for i, j in zip(rows, cols) if acceptable[i, j]]
