"""Time solver_fem's analysis (rotor assembled from solver_fem.fe elements): one operating point of the rigid
cases, of the elastic Fig. 7 rotor (quasi-steady, linear sections), of Fig. 9 (thin-airfoil states) and of
Fig. 10 (states and C81 tables), with the cost the aerodynamic states add (Fig. 9 / Fig. 7 point), the 18-speed
Fig. 7 sweep on one process, and the Fig. 3 sweep.

Not a test. Run: python benchmarks/bench_fem_rotor.py [--repeats 5] [--processes 2] [--skip-rigid] [--skip-sweeps]
Targets (elastic stage): one Fig. 7 operating point (trim + stability) <= 1.5 s median on one core, hard
ceiling 3 s; the 18-speed Fig. 7 sweep (speeds in order, warm starts) <= 30 s on one process. The rigid
stage's: median <= 2 s per operating point, Fig. 3 sweep (four delta3 values x 13 airspeeds) <= 60 s on 2 cores.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import statistics
import time
from concurrent.futures import ProcessPoolExecutor

os.environ.setdefault("OMP_NUM_THREADS", "1")        # one core per process: numpy's BLAS stays single-threaded
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

from cases import resolve  # noqa: E402

FIG7 = "fig07_elastic_rotor"
FIG9 = "fig09_unsteady_aero"
FIG10 = "fig10_xv15_airfoils"


def one_point(subcase_id: str, speed_kt: float):
    import solver_fem

    (subcase,) = resolve(subcase_id)
    model = dataclasses.replace(subcase.model, operating=dataclasses.replace(subcase.model.operating,
                                                                             speeds_kt=(speed_kt,)))
    started = time.perf_counter()
    result = solver_fem.analyze(dataclasses.replace(subcase, model=model))
    return time.perf_counter() - started, int(result.trim["revolutions"].iloc[0]), result.trim["status"].iloc[0]


def sweep_member(subcase_id: str):
    import solver_fem

    (subcase,) = resolve(subcase_id)
    started = time.perf_counter()
    result = solver_fem.analyze(subcase)
    return subcase_id, time.perf_counter() - started, result.trim["revolutions"].tolist()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--processes", type=int, default=2)
    parser.add_argument("--skip-rigid", action="store_true")
    parser.add_argument("--skip-sweeps", action="store_true")
    args = parser.parse_args()

    points = [(FIG7, 150.0), (FIG9, 150.0), (FIG10, 150.0)]
    if not args.skip_rigid:
        points = [("fig03_single_load_path[delta3_deg=-15]", 120.0), ("fig04_dual_load_path[delta3_deg=-15]", 120.0),
                  ("fig06_rigid_rotor_wing[rotor_mass_accounting=remove_lumped_mass]", 120.0)] + points
    medians = {}
    for subcase_id, speed in points:
        one_point(subcase_id, speed)  # warm-up (imports, caches)
        runs = [one_point(subcase_id, speed) for _ in range(args.repeats)]
        times = [r[0] for r in runs]
        medians[subcase_id] = statistics.median(times)
        print(f"{subcase_id} at {speed:g} kt: median {statistics.median(times):.3f} s over {args.repeats} runs "
              f"(min {min(times):.3f}, max {max(times):.3f}); revolutions to converge {runs[0][1]}, "
              f"status {runs[0][2]}")
    print(f"aerodynamic states (3 x 17 x 2 = 102): the Fig. 9 point costs {medians[FIG9] / medians[FIG7]:.2f} x the "
          f"quasi-steady Fig. 7 point; with C81 tables too (Fig. 10) {medians[FIG10] / medians[FIG7]:.2f} x")
    if args.skip_sweeps:
        return

    _, seconds, revolutions = sweep_member(FIG7)
    print(f"{FIG7} sweep (18 speeds, warm starts) on one process: {seconds:.2f} s, "
          f"revolutions {sorted(set(revolutions))}")

    if not args.skip_rigid:
        members = [s.id for s in resolve("fig03_single_load_path")]
        started = time.perf_counter()
        with ProcessPoolExecutor(max_workers=args.processes) as pool:
            done = list(pool.map(sweep_member, members))
        wall = time.perf_counter() - started
        for subcase_id, seconds, revolutions in done:
            print(f"  {subcase_id}: {seconds:.2f} s, revolutions {sorted(set(revolutions))}")
        print(f"Fig. 3 sweep ({len(members)} sub-cases x 13 speeds) on {args.processes} processes: {wall:.2f} s wall")


if __name__ == "__main__":
    main()
