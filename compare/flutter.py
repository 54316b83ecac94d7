"""Zero-damping crossings: the lowest airspeed where a mode's damping goes from non-negative to negative,
linearly interpolated."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

CROSSING = "crossing"
STABLE_THROUGHOUT = "stable_throughout"
UNSTABLE_THROUGHOUT = "unstable_throughout"
UNSTABLE_AT_START = "unstable_at_start"
NO_DATA = "no_data"


@dataclass(frozen=True, kw_only=True)
class FlutterResult:
    """One mode's stability boundary over the speeds analyzed.

    status: crossing (stable at the lowest speed, flutter at flutter_speed_kt),
    stable_throughout, unstable_throughout, unstable_at_start (unstable at the
    lowest speed, stable somewhere above; flutter_speed_kt is the first crossing
    after it restabilizes, NaN if none), or no_data.
    """

    status: str
    flutter_speed_kt: float
    lowest_speed_kt: float
    highest_speed_kt: float

    @property
    def unstable_in_range(self) -> bool:
        return self.status in (CROSSING, UNSTABLE_THROUGHOUT, UNSTABLE_AT_START)


def flutter_speed(speeds_kt: np.ndarray, damping_ratio: np.ndarray) -> FlutterResult:
    """Stability boundary of one mode; NaN damping (no root at that speed) is skipped.

    Zero damping counts as stable, so a root that touches zero and then goes
    negative crosses at the speed where it was zero.
    """
    speeds = np.asarray(speeds_kt, float)
    damping = np.asarray(damping_ratio, float)
    keep = np.isfinite(speeds) & np.isfinite(damping)
    order = np.argsort(speeds[keep], kind="stable")
    v, d = speeds[keep][order], damping[keep][order]
    if v.size == 0:
        return FlutterResult(status=NO_DATA, flutter_speed_kt=np.nan, lowest_speed_kt=np.nan, highest_speed_kt=np.nan)
    span = dict(lowest_speed_kt=float(v[0]), highest_speed_kt=float(v[-1]))
    stable = d >= 0
    if stable.all():
        return FlutterResult(status=STABLE_THROUGHOUT, flutter_speed_kt=np.nan, **span)
    if not stable.any():
        return FlutterResult(status=UNSTABLE_THROUGHOUT, flutter_speed_kt=np.nan, **span)
    crossings = np.flatnonzero(stable[:-1] & ~stable[1:])
    speed = np.nan
    if crossings.size:
        i = crossings[0]
        speed = float(v[i] + d[i] / (d[i] - d[i + 1]) * (v[i + 1] - v[i]))
    status = CROSSING if stable[0] else UNSTABLE_AT_START
    return FlutterResult(status=status, flutter_speed_kt=speed, **span)


def lowest_boundary(results: list[FlutterResult]) -> tuple[int | None, FlutterResult | None]:
    """The mode that goes unstable first: one unstable at the lowest speed, else the lowest crossing; None if all
    stable."""
    unstable_at_start = [i for i, r in enumerate(results) if r.status in (UNSTABLE_THROUGHOUT, UNSTABLE_AT_START)]
    if unstable_at_start:
        i = unstable_at_start[0]
        return i, results[i]
    crossing = [i for i, r in enumerate(results) if r.status == CROSSING]
    if not crossing:
        return None, None
    i = min(crossing, key=lambda i: results[i].flutter_speed_kt)
    return i, results[i]
