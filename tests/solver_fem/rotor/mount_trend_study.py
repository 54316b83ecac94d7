"""Study: the undersling and precone trends of Figs. 11 and 12 measured on the Fig. 7 model (linear
quasi-steady aerodynamics, Table 3 airframe), in both solvers, until solver_fem runs the C81 tables and unsteady
aerodynamics Figs. 11 and 12 use.

    PYTHONPATH=. python tests/solver_fem/rotor/mount_trend_study.py [fem|modal|both] [out.csv]

For each member (undersling -1.92 / -0.96 / 0 / +0.96 / +1.92 in at zero precone; precone 0 / 2.5 / 5 deg at
zero undersling) it prints the wing-beam flutter speed (first stable-to-unstable crossing of the root with the
largest wing-beam share among the angular named coordinates, linear between speeds), the lowest crossing over
all roots below 30 Hz and, at 180 kt, K_pz (trim column pitch_lag_coupling) and the coning. Not a test: the
values are reported in solver_fem/README.md, not asserted.
"""

from __future__ import annotations

import dataclasses
import math
import sys
import time

import numpy as np
import pandas as pd

from cases import resolve

SPEEDS = (150.0, 160.0, 170.0, 180.0, 190.0, 200.0, 210.0, 220.0)
"""Brackets Fig. 7's crossing (185.8 kt in solver_fem) and the shifts the paper reports (-14 to +22 kt)."""

MEMBERS = [("undersling_in", u) for u in (-1.92, -0.96, 0.0, 0.96, 1.92)] + [("precone_deg", p) for p in (2.5, 5.0)]
ANGULAR = ("pylon_pitch", "wing_beam", "wing_chord", "wing_torsion", "pylon_yaw", "gimbal_1c", "gimbal_1s",
           "pitch_0", "pitch_1c", "pitch_1s")


def member(key: str, value: float, speeds=SPEEDS):
    (s,) = resolve("fig07_elastic_rotor")
    rotor = dataclasses.replace(s.model.rotor, **{key: value})
    operating = dataclasses.replace(s.model.operating, speeds_kt=tuple(speeds))
    return dataclasses.replace(s, model=dataclasses.replace(s.model, rotor=rotor, operating=operating))


def crossing(speeds, damping):
    for v0, v1, z0, z1 in zip(speeds, speeds[1:], damping, damping[1:]):
        if z0 > 0.0 >= z1:
            return v0 + (v1 - v0) * z0 / (z0 - z1)
    return float("nan")


def beam_track(eigen):
    speeds, damping = [], []
    for speed, g in eigen.groupby("speed_kt", sort=True):
        mags = {n: np.hypot(g[f"shape_{n}_re"], g[f"shape_{n}_im"]) for n in ANGULAR if f"shape_{n}_re" in g}
        total = np.sqrt(sum(m**2 for m in mags.values()))
        share = (mags["wing_beam"] / total).where(g["frequency_hz"] < 30.0, 0.0)
        speeds.append(float(speed))
        damping.append(float(g.loc[share.idxmax(), "damping_ratio"]))
    return speeds, damping


def lowest_crossing(eigen):
    """Lowest speed at which any root below 30 Hz has crossed to negative damping (interpolated on the least
    damped root at each speed)."""
    least = eigen[eigen["frequency_hz"].between(0.1, 30.0)].groupby("speed_kt", sort=True)["damping_ratio"].min()
    return crossing(list(least.index), list(least.values))


def study(solver_name: str):
    if solver_name == "fem":
        import solver_fem as solver
    else:
        import solver_modal as solver
    rows = []
    for key, value in MEMBERS:
        started = time.perf_counter()
        result = solver.analyze(member(key, value))
        speeds, damping = beam_track(result.eigen)
        at180 = result.trim[result.trim["speed_kt"] == 180.0].iloc[0]
        rows.append(dict(solver=solver_name, parameter=key, value=value, beam_flutter_kt=crossing(speeds, damping),
                         lowest_crossing_kt=lowest_crossing(result.eigen),
                         pitch_lag_coupling_180=float(at180.get("pitch_lag_coupling", math.nan)),
                         coning_deg_180=float(at180.get("coning_deg", math.nan)),
                         converged=bool((result.trim["status"] == "converged").all()),
                         seconds=time.perf_counter() - started))
        print(rows[-1], flush=True)
    return rows


if __name__ == "__main__":
    which = sys.argv[1] if len(sys.argv) > 1 else "both"
    out = sys.argv[2] if len(sys.argv) > 2 else None
    rows = []
    for name in (("fem", "modal") if which == "both" else (which,)):
        rows += study(name)
        if out:
            pd.DataFrame(rows).to_csv(out, index=False)
    print(pd.DataFrame(rows).to_string())
