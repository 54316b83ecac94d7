"""Shared helpers for the solver_fem rotor tests: cached analyses and a small mode follower.

The follower is deliberately simple and local (the comparison engine's tracker is
not what these tests check): at each airspeed it takes, among roots below 30 Hz,
the one whose eigenvector has the largest share of the followed coordinate in
the angular named coordinates (radians only, so units do not bias the share).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from cases import resolve

sys.path.insert(0, str(Path(__file__).resolve().parent))   # rotor_testing, the helpers shared by the test files
from rotor_testing import sibling  # noqa: E402

ANGULAR = ("pylon_pitch", "wing_beam", "wing_chord", "wing_torsion", "pylon_yaw", "gimbal_1c", "gimbal_1s",
           "pitch_0", "pitch_1c", "pitch_1s")


_RESULTS = {}
PREFETCH_PROCESSES = 2
"""The rotor suite's budget is set for two cores: the sweeps of one paper case are analyzed in parallel."""


def _analyze(subcase_id: str):
    import solver_fem

    (subcase,) = resolve(subcase_id)
    return subcase_id, solver_fem.analyze(subcase)


def analyzed(subcase_id: str):
    """solver_fem.analyze of a sub-case, cached; the first request for a member of a swept case analyzes
    all members of that case, PREFETCH_PROCESSES at a time."""
    if subcase_id not in _RESULTS:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        case_id = subcase_id.split("[")[0]
        members = [s.id for s in resolve(case_id)] if "[" in subcase_id else [subcase_id]
        if subcase_id not in members:
            members = [subcase_id]
        todo = [m for m in members if m not in _RESULTS]
        if len(todo) == 1:
            _RESULTS.update([_analyze(todo[0])])
        else:
            with ProcessPoolExecutor(PREFETCH_PROCESSES, mp_context=multiprocessing.get_context("fork")) as pool:
                _RESULTS.update(pool.map(_analyze, todo))
    return _RESULTS[subcase_id]


def follow(result, coordinate: str, max_frequency_hz: float = 30.0):
    """[(speed_kt, frequency_hz, damping_ratio, share)] of the root dominated by `coordinate`."""
    eigen = result.eigen
    track = []
    for speed, group in eigen.groupby("speed_kt"):
        mags = {n: np.hypot(group[f"shape_{n}_re"], group[f"shape_{n}_im"]) for n in ANGULAR
                if f"shape_{n}_re" in group}
        total = np.sqrt(sum(m**2 for m in mags.values()))
        share = (mags[coordinate] / total).where(group["frequency_hz"] < max_frequency_hz, 0.0)
        i = share.idxmax()
        track.append((float(speed), float(group.loc[i, "frequency_hz"]), float(group.loc[i, "damping_ratio"]),
                      float(share[i])))
    return track


def flutter_speed(track):
    """First zero-damping crossing from stable to unstable, linearly interpolated (None if none)."""
    for (v0, _, z0, _), (v1, _, z1, _) in zip(track, track[1:]):
        if z0 > 0.0 >= z1:
            return v0 + (v1 - v0) * z0 / (z0 - z1)
    return None


def dominant_coordinate(result, speed_kt: float, frequency_hz: float):
    """Name of the angular coordinate with the largest share in the root nearest frequency_hz at speed_kt."""
    group = result.eigen[result.eigen["speed_kt"] == speed_kt]
    i = (group["frequency_hz"] - frequency_hz).abs().idxmin()
    mags = {n: float(np.hypot(group.loc[i, f"shape_{n}_re"], group.loc[i, f"shape_{n}_im"])) for n in ANGULAR
            if f"shape_{n}_re" in group}
    return max(mags, key=mags.get)


@pytest.fixture
def oracle():
    """The minimal-coordinate rotor model (the former production model), the independent oracle."""
    return sibling("minimal_coordinate_rotor")


@pytest.fixture
def tools():
    """The helpers above, for tests (conftest modules are not importable under --import-mode=importlib)."""
    import types

    return types.SimpleNamespace(analyzed=analyzed, follow=follow, flutter_speed=flutter_speed,
                                 dominant_coordinate=dominant_coordinate)
