"""Time solver_fem in two source trees, alternated in one session, and show that their results agree.

Not a test. Run: python benchmarks/bench_fem_ab.py OLD_TREE NEW_TREE [--case fig10_xv15_airfoils] [--speed 150]
[--repeats 3] [--out DIR]. Each run is a fresh process (PYTHONPATH = the tree) that analyzes the sub-case (at one
airspeed with --speed, else its whole sweep, warm starts as in production) and reports its own CPU time after
the imports. Runs alternate old, new, old, new, ... so both see the same load of the shared machine; the
medians and their ratio are printed. Then the last results of the two trees are compared: every root matched
one-to-one (nearest in the complex plane) at each airspeed, the largest relative frequency and absolute damping
differences among the roots below 100 Hz and among all, and the zero-damping crossings of every mode tracked
in the old tree's results (compare.tracking, the new roots assigned to the old tracks by that matching).
"""

from __future__ import annotations

import argparse
import os
import pickle
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from scipy.optimize import linear_sum_assignment

CHILD = """
import dataclasses, pickle, sys, time
from cases import resolve
import solver_fem
(subcase,) = resolve(sys.argv[1])
if sys.argv[2] != "sweep":
    operating = dataclasses.replace(subcase.model.operating, speeds_kt=(float(sys.argv[2]),))
    subcase = dataclasses.replace(subcase, model=dataclasses.replace(subcase.model, operating=operating))
started = time.process_time()
result = solver_fem.analyze(subcase)
cpu = time.process_time() - started
pickle.dump(dict(cpu=cpu, eigen=result.eigen, trim=result.trim, coordinates=result.coordinates),
            open(sys.argv[3], "wb"))
"""

LOW_FREQUENCY_HZ = 100.0


def run(tree: Path, case: str, speed: str, out: Path) -> dict:
    env = dict(os.environ, PYTHONPATH=str(tree), OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
    subprocess.run([sys.executable, "-c", CHILD, case, speed, str(out)], check=True, env=env, cwd=tree)
    with open(out, "rb") as f:
        return pickle.load(f)


def matched_roots(old, new):
    """[(speed, old rows, new rows)] with each old root paired to one new root (nearest eigenvalue)."""
    out = []
    for speed, a in old.groupby("speed_kt"):
        b = new[new["speed_kt"] == speed]
        la = a["real_per_s"].to_numpy() + 1j * a["imag_rad_per_s"].to_numpy()
        lb = b["real_per_s"].to_numpy() + 1j * b["imag_rad_per_s"].to_numpy()
        i, j = linear_sum_assignment(np.abs(la[:, None] - lb[None, :]))
        out.append((speed, a.index[i], b.index[j]))
    return out


def compare(old: dict, new: dict, case: str) -> None:
    from cases import resolve
    from compare.coordinates import coordinate_scales
    from compare.flutter import flutter_speed
    from compare.tracking import track_modes

    eo, en = old["eigen"], new["eigen"]
    counts = (len(eo), len(en))
    print(f"roots: old {counts[0]}, new {counts[1]}; trim status equal: "
          f"{list(old['trim']['status']) == list(new['trim']['status'])}")
    pairs = matched_roots(eo, en)
    rows_old = np.concatenate([p[1] for p in pairs])
    rows_new = np.concatenate([p[2] for p in pairs])
    f_old, f_new = eo.loc[rows_old, "frequency_hz"].to_numpy(), en.loc[rows_new, "frequency_hz"].to_numpy()
    z_old, z_new = eo.loc[rows_old, "damping_ratio"].to_numpy(), en.loc[rows_new, "damping_ratio"].to_numpy()
    lam_old = (eo.loc[rows_old, "real_per_s"].to_numpy() + 1j * eo.loc[rows_old, "imag_rad_per_s"].to_numpy())
    lam_new = (en.loc[rows_new, "real_per_s"].to_numpy() + 1j * en.loc[rows_new, "imag_rad_per_s"].to_numpy())
    root = np.abs(lam_new - lam_old) / np.abs(lam_old)
    relative = np.abs(f_new - f_old) / np.maximum(np.abs(f_old), 1e-3)
    low = np.abs(f_old) < LOW_FREQUENCY_HZ
    for label, keep in ((f"below {LOW_FREQUENCY_HZ:g} Hz", low), ("all", np.ones_like(low))):
        print(f"  {label}: largest relative root difference {root[keep].max():.2e}, relative frequency "
              f"difference {relative[keep].max():.2e} (at {abs(f_old[keep][relative[keep].argmax()]):.3g} Hz), "
              f"damping-ratio difference {np.abs(z_new - z_old)[keep].max():.2e}")
    trim_columns = [c for c in ("commanded_collective_deg", "thrust_lb", "pitch_075_deg") if c in old["trim"]]
    for c in trim_columns:
        print(f"  trim {c}: largest difference {np.abs(new['trim'][c] - old['trim'][c]).max():.2e}")
    (sub,) = resolve(case)
    coordinates = list(old["coordinates"])
    tracks = track_modes(eo, coordinates, coordinate_scales(sub))
    if tracks.speeds_kt.size < 2:
        return
    to_new = dict(zip(rows_old, rows_new))
    worst, crossings = 0.0, 0
    for m in range(tracks.mode_count):
        present = tracks.row[:, m] >= 0
        if present.sum() < 2:
            continue
        speeds = tracks.speeds_kt[present]
        rows = tracks.row[present, m]
        a = flutter_speed(speeds, eo.loc[rows, "damping_ratio"].to_numpy())
        b = flutter_speed(speeds, en.loc[[to_new[r] for r in rows], "damping_ratio"].to_numpy())
        if a.status != b.status:
            print(f"  mode {m}: status {a.status} (old) vs {b.status} (new)")
        elif np.isfinite(a.flutter_speed_kt):
            crossings += 1
            worst = max(worst, abs(a.flutter_speed_kt - b.flutter_speed_kt))
    print(f"  zero-damping crossings of {tracks.mode_count} tracked modes: {crossings}, largest speed difference "
          f"{worst:.2e} kt")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old", type=Path)
    parser.add_argument("new", type=Path)
    parser.add_argument("--case", default="fig10_xv15_airfoils")
    parser.add_argument("--speed", help="one airspeed (kt); default: the whole sweep")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--out", type=Path, help="keep each run's results here")
    args = parser.parse_args()
    speed = args.speed or "sweep"
    with tempfile.TemporaryDirectory() as scratch:
        out = args.out or Path(scratch)
        out.mkdir(parents=True, exist_ok=True)
        times = {"old": [], "new": []}
        last = {}
        for r in range(args.repeats):
            for label, tree in (("old", args.old), ("new", args.new)):
                last[label] = run(tree.resolve(), args.case, speed, out / f"{label}{r}.pkl")
                times[label].append(last[label]["cpu"])
                print(f"run {r} {label}: {last[label]['cpu']:.2f} s CPU", flush=True)
    med = {k: statistics.median(v) for k, v in times.items()}
    print(f"{args.case} {speed}: median CPU old {med['old']:.2f} s, new {med['new']:.2f} s "
          f"(new / old {med['new'] / med['old']:.3f}); old {[round(t, 2) for t in times['old']]}, "
          f"new {[round(t, 2) for t in times['new']]}")
    compare(last["old"], last["new"], args.case)


if __name__ == "__main__":
    main()
