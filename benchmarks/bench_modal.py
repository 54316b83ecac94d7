"""Speed of solver_modal, medians of repeated runs on one core: the Fig. 3 rigid-pylon case (delta3 = -15 deg)
and the Fig. 7 elastic rotor, and Fig. 9 (Fig. 7 with unsteady aerodynamics: 408 aerodynamic states join the
stability equations), one operating point and the whole sweep each. Not a test: run
`python benchmarks/bench_modal.py` (add `--profile` for the elastic point's cProfile summary)."""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")          # one core, before numpy loads its BLAS

import argparse
import cProfile
import functools
import pstats
import statistics
import time

import solver_modal
from cases.catalog import resolve
from cases.results import coordinate_names
from solver_modal.elastic_blade import trim_on_modes
from solver_modal.geometry import build_model
from solver_modal.trim import solve_trim

RIGID = "fig03_single_load_path[delta3_deg=-15]"
ELASTIC = "fig07_elastic_rotor"
UNSTEADY = "fig09_unsteady_aero"
TARGETS = {RIGID: (10.0, 0.2), ELASTIC: (20.0, 0.5), UNSTEADY: (None, None)}
"""Per case: one operating point (ms) and the sweep (s) set as targets."""


def _median_time(fn, repeats: int) -> tuple[float, float]:
    """Median wall-clock and median process CPU time (the latter is less disturbed by other load)."""
    fn()                                       # warm-up (imports, caches)
    wall, cpu = [], []
    for _ in range(repeats):
        start, start_cpu = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
    return statistics.median(wall), statistics.median(cpu)


def point_function(name: str, speed_kt: float):
    """A cold operating point: trim from the starting guess, then stability (for the elastic rotor: trim on the
    reference modes, modes about that trim, trim again on them, stability)."""
    (subcase,) = resolve(name)
    num = subcase.numerics.modal
    model = build_model(subcase)
    names = coordinate_names(subcase)
    speed = model.speeds_in_per_s[model.speeds_kt.index(speed_kt)]
    if model.beam is None:
        def one_point():
            trim = solve_trim(model, speed, num.trim_max_harmonic, num.trim_azimuths, num.trim_tolerance,
                              num.trim_max_iterations)
            return solver_modal.analyze_point(model, trim, names, num.stability_azimuths, num.floquet)[0]
        return subcase, one_point
    blade = model.rotor.blade
    states = num.aero_states if subcase.model.aero.unsteady_model == "thin_airfoil" else 0

    def one_point():
        import math
        collective = math.atan2(speed, model.rotor.omega * 0.75 * model.rotor.radius_in) - blade.twist_075_rad
        found = trim_on_modes(model, subcase, speed, blade.nodal(blade.rest(collective), collective), collective,
                              0.0, blade)
        return solver_modal.analyze_point(model.with_blade(found.blade), found.trim, names, num.stability_azimuths,
                                          num.floquet, states)[0]
    return subcase, one_point


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeats", type=int, default=15)
    parser.add_argument("--speed-kt", type=float, default=120.0)
    parser.add_argument("--profile", action="store_true",
                        help="print where the elastic operating point spends its time")
    args = parser.parse_args()
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"{os.cpu_count()} cpus visible, BLAS threads 1, load average {load:.2f}; medians: wall clock / process CPU")
    for name in (RIGID, ELASTIC, UNSTEADY):
        subcase, one_point = point_function(name, args.speed_kt)
        point = _median_time(one_point, args.repeats)
        sweep = _median_time(functools.partial(solver_modal.analyze, subcase), max(3, args.repeats // 5))
        n = len(subcase.model.operating.speeds_kt)
        point_target, sweep_target = TARGETS[name]
        targets = ((f" (target <= {point_target:g} ms)", f" (target <= {sweep_target:g} s)") if point_target
                   else ("", ""))
        print(f"{name}: one operating point at {args.speed_kt:g} kt {point[0] * 1e3:7.1f} / {point[1] * 1e3:7.1f} ms"
              f"{targets[0]}; {n}-speed sweep {sweep[0]:6.3f} / {sweep[1]:6.3f} s = "
              f"{sweep[0] / n * 1e3:.1f} ms per speed{targets[1]}")
        if args.profile and name == ELASTIC:
            profile = cProfile.Profile()
            profile.runcall(solver_modal.analyze, subcase)
            pstats.Stats(profile).sort_stats("cumulative").print_stats(25)


if __name__ == "__main__":
    main()
