#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Runs bench_grains with repetitions (interleaved) and prints the median time per grain of the
grain RHS and of the neighbour search alone at 1e3, 1e4 and 1e5 grains, and for each the ratio
max / min of the time per grain (acceptance: <= 1.5, flat cost per grain, docs/grains.md).
The ratio is taken on CPU time (the process's own time: on a shared, loaded machine the wall
time also counts the time the process waited for a core); wall times are printed beside it.

  python3 validation/bench/grain_ratios.py build/validation/bench/bench_grains [repetitions]
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_medians import medians  # noqa: E402


UNIT_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}


def main():
    exe = sys.argv[1]
    reps = int(sys.argv[2]) if len(sys.argv) > 2 else 9
    median = medians(exe, reps)
    for kind in ("grains_rhs", "neighbour_search"):
        rows = sorted((r for name, r in median.items() if name.startswith(kind + "/")),
                      key=lambda r: r["grains"])
        per_grain = []
        for r in rows:
            unit = UNIT_NS[r["time_unit"]]
            cpu = r["cpu_time"] * unit / r["grains"]
            wall = r["real_time"] * unit / r["grains"]
            per_grain.append(cpu)
            print(f"{kind:17s} {int(r['grains']):7d} grains  {int(r['contacts']):8d} pairs  "
                  f"{cpu:7.1f} ns/grain CPU  ({wall:7.1f} wall)")
        ratio = max(per_grain) / min(per_grain)
        verdict = "meets" if ratio <= 1.5 else "MISSES"
        print(f"{kind}: max/min time per grain = {ratio:.2f}  (target <= 1.5: {verdict})")


if __name__ == "__main__":
    main()
