"""Time the main job: `whirlpair reproduce` over every paper case, both solvers, on a cold cache.

Run: python benchmarks/bench_reproduce.py [--workers 2] [--keep DIR] [--check parity]. Not a test: it runs the
whole paper (tens of minutes on two cores) in a fresh cache and output directory, then prints the wall time, its
phases (the solver runs; the discretization check's refined runs, compare.truncation; the comparison and report),
the split of solver time between the solvers (the sum of each run's own wall time, so it exceeds the job's wall
time by about the worker count) and the slowest runs, from the job's runs.csv.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--keep", type=Path, help="write the report here instead of a temporary directory")
    parser.add_argument("--check", choices=("all", "parity", "paper"), help="passed on to reproduce")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        out = args.keep or Path(scratch) / "report"
        command = [sys.executable, "-m", "compare.cli", "reproduce", "--out", str(out), "--force",
                   "--cache-dir", str(Path(scratch) / "cache"), "--workers", str(args.workers)]
        command += [f"--check={args.check}"] if args.check else []
        start = time.perf_counter()
        marks: dict[str, float] = {}
        with subprocess.Popen(command, stdout=subprocess.PIPE, text=True) as job:
            for line in job.stdout:                     # the job's own lines, and when its phases begin
                print(line, end="")
                for phase, lead in (("solver runs done", "runs: "),
                                    ("discretization check begun", "discretization check"),
                                    ("report written", "report: ")):
                    if line.startswith(lead):
                        marks.setdefault(phase, time.perf_counter() - start)
        wall = time.perf_counter() - start
        runs = pd.read_csv(out / "runs.csv")
    # sub-cases with one model share one run (its row repeats, same wall time): count each model once
    computed = runs[~runs["cached"].astype(bool) & (runs["wall_time_s"] > 0)]   # a cut sweep took no time
    computed = computed.drop_duplicates(["solver", "model_hash", "solver_hash"])
    print(f"whirlpair reproduce, cold cache, {args.workers} workers: {wall / 60:.1f} min wall "
          f"(exit {job.returncode}); {len(runs)} solver runs, {len(computed)} computed "
          f"(the rest share a model with a computed one or are cut from a longer sweep)")
    print("  phases (minutes from the start): " + ", ".join(f"{phase} {t / 60:.1f} min" for phase, t in marks.items()))
    for solver, group in computed.groupby("solver"):
        print(f"  {solver}: {group['wall_time_s'].sum() / 60:.1f} min of solver time over {len(group)} runs "
              f"(median {group['wall_time_s'].median():.1f} s)")
    slowest = computed.nlargest(8, "wall_time_s")[["subcase_id", "solver", "wall_time_s"]]
    print("slowest runs:\n" + slowest.to_string(index=False))


if __name__ == "__main__":
    main()
