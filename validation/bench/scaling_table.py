#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Runs bench_scaling (repetitions interleaved) and prints the time per step of rk4 and of
cvode-bdf with klu, reduced-klu and reduced-cg on membrane N = 16..256, normalised by the particle count (rk4: expected flat)
and by N^2 log N (klu: expected flat or falling), with the local growth exponent in N.

  python3 validation/bench/scaling_table.py build/validation/bench/bench_scaling [repetitions]
      [filter]
"""
import json
import math
import subprocess
import sys


def main():
    exe = sys.argv[1]
    reps = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    args = [exe, f"--benchmark_repetitions={reps}", "--benchmark_enable_random_interleaving=true",
            "--benchmark_format=json", "--benchmark_report_aggregates_only=true"]
    if len(sys.argv) > 3:
        args.append(f"--benchmark_filter={sys.argv[3]}")
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    rows = json.loads(out)["benchmarks"]
    median = {r["run_name"]: r for r in rows if r.get("aggregate_name") == "median"}
    for method, norm_name, norm in (
            ("rk4", "per particle", lambda r: r["particles"]),
            ("cvode/klu", "per N^2 log N", lambda r: r["N"] ** 2 * math.log(r["N"])),
            ("cvode/reduced_klu", "per N^2 log N", lambda r: r["N"] ** 2 * math.log(r["N"])),
            ("cvode/reduced_cg", "per N^2 log N", lambda r: r["N"] ** 2 * math.log(r["N"]))):
        entries = sorted((r["N"], r) for k, r in median.items() if k.startswith(method + "/"))
        if not entries:
            continue
        print(f"{method}: time per step")
        print(f"{'N':>5} {'particles':>9} {'unknowns':>9} {'steps':>6} {'s/step':>11} "
              f"{norm_name + ' (rel.)':>22} {'exponent in N':>14}")
        base = entries[0][1]["s_per_step"] / norm(entries[0][1])
        prev = None
        worst = 0.0
        for n, r in entries:
            rel = r["s_per_step"] / norm(r) / base
            worst = max(worst, rel)
            exponent = ""
            if prev is not None:
                exponent = f"{math.log(r['s_per_step'] / prev[1]) / math.log(n / prev[0]):.2f}"
            print(f"{n:5.0f} {r['particles']:9.0f} {r['unknowns']:9.0f} {r['steps']:6.0f} "
                  f"{r['s_per_step']:11.3e} {rel:22.2f} {exponent:>14}")
            prev = (n, r["s_per_step"])
        bound = "linear in particles" if method == "rk4" else "N^2 log N"
        verdict = "meets" if worst <= 1.25 else "MISSES"
        print(f"largest normalised time {worst:.2f} x the N=16 value: {bound} "
              f"({verdict}, 25% allowance for cache effects)\n")


if __name__ == "__main__":
    main()
