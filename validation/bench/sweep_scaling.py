#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Wall time of one crossover sweep run serially, with --jobs 2, and with mpirun -n 2, in one
run of this script (the runs interleaved, repeat by repeat, so that a drift of the machine hits
each alike), and whether the three give the same report apart from timings
(tests/scaling/check_units.py). docs/scaling.md quotes its output.

  validation/bench/sweep_scaling.py --ordo build/apps/ordo/ordo [--repeats 3] [--mpiexec mpiexec]

The sweep is issue 15's: membrane N=16, a 3 x 3 grid of k and c, rk4, verlet and cvode-bdf.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "tests", "scaling"))
from check_units import same_report  # noqa: E402

SWEEP = ["bench", "--problem", "membrane", "--param", "N=16", "--t-end", "0.1",
         "--methods", "rk4,verlet,cvode-bdf", "--sweep", "k=1e3:1e5:3", "--sweep", "c=0.01:1:3",
         "--tie-budget", "1", "--format", "json"]


def timed(cmd, env=None):
    start = time.monotonic()
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    wall = time.monotonic() - start
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)}: exit {p.returncode}: {p.stderr.strip()}")
    return wall, json.loads(p.stdout)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--ordo", required=True)
    ap.add_argument("--mpiexec", default="mpiexec")
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    ways = {
        "serial": ([a.ordo] + SWEEP, None),
        "--jobs 2": ([a.ordo] + SWEEP + ["--jobs", "2"], None),
        "mpirun -n 2": ([a.mpiexec, "-n", "2", a.ordo] + SWEEP, env),
    }
    walls = {name: [] for name in ways}
    reports = {}
    for r in range(a.repeats):
        for name, (cmd, e) in ways.items():
            wall, report = timed(cmd, e)
            walls[name].append(wall)
            reports.setdefault(name, report)
            split = report["time"]
            print(f"repeat {r + 1} {name:12s} wall {wall:6.1f} s  (ordo's split: references "
                  f"{split['reference_s']:.1f} s, timed {split['timed_s']:.1f} s, warm-ups "
                  f"{split['warmup_s']:.1f} s, isolation {split['isolation_s']:.2f} s, other "
                  f"{split['other_s']:.2f} s of {split['wall_s'] * split['workers']:.1f} "
                  "worker-s)", flush=True)
    serial = statistics.median(walls["serial"])
    for name in ways:
        m = statistics.median(walls[name])
        print(f"{name:12s} median {m:6.1f} s over {a.repeats}: {m / serial:.2f} x serial")
    for name in ("--jobs 2", "mpirun -n 2"):
        same_report(reports["serial"], reports[name])
    print("reports: the same apart from timings and hosts")


if __name__ == "__main__":
    main()
