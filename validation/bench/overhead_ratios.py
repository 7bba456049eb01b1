#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Runs bench_overhead with repetitions (interleaved) and prints median times and the ratios
ordo / hand-rolled for rk4 and for CVODE + KLU.

  python3 validation/bench/overhead_ratios.py build/validation/bench/bench_overhead [repetitions]
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_medians import medians  # noqa: E402


def main():
    exe = sys.argv[1]
    reps = int(sys.argv[2]) if len(sys.argv) > 2 else 15
    median = medians(exe, reps)
    for name, r in median.items():
        extra = ", ".join(f"{k} {r[k]:.0f}" for k in ("steps", "rhs", "jac") if k in r)
        print(f"{name:18s} median {r['real_time']:9.3f} {r['time_unit']}  ({extra})")
    for ours, ref, target in (("rk4_ordo", "rk4_bare_loop", 1.10),
                              ("cvode_ordo", "cvode_raw_c_api/amd_diagonal", 1.05),
                              ("cvode_ordo", "cvode_raw_c_api/amd", 1.05),
                              ("cvode_ordo", "cvode_raw_c_api/colamd_default", 1.05)):
        ratio = median[ours]["real_time"] / median[ref]["real_time"]
        verdict = "meets" if ratio <= target else "MISSES"
        print(f"{ours} / {ref} = {ratio:.3f}  (target <= {target}: {verdict})")


if __name__ == "__main__":
    main()
