#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Runs bench_nvector with repetitions (interleaved) and prints, from the medians, the speed-up
of ordo's N_Vector over NVECTOR_SERIAL for each integrator on membrane N=64, with the counters
of both (they must agree) and the end-state difference.

  python3 validation/bench/nvector_speedup.py build/validation/bench/bench_nvector [repetitions]
"""
import json
import subprocess
import sys

TARGETS = {"arkode-erk": 2.0, "cvode-bdf+gmres": 2.0}


def main():
    exe = sys.argv[1]
    reps = int(sys.argv[2]) if len(sys.argv) > 2 else 9
    args = [exe, f"--benchmark_repetitions={reps}", "--benchmark_enable_random_interleaving=true",
            "--benchmark_format=json", "--benchmark_report_aggregates_only=true",
            "--benchmark_min_time=0.2"]
    if len(sys.argv) > 3:
        args.append(f"--benchmark_filter={sys.argv[3]}")
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    rows = json.loads(out)["benchmarks"]
    median = {r["run_name"]: r for r in rows if r.get("aggregate_name") == "median"}
    cases = sorted({k.rsplit("/", 1)[0] for k in median})
    for case in cases:
        o, s = median.get(case + "/ordo"), median.get(case + "/serial")
        if o is None or s is None:
            continue
        speedup = s["real_time"] / o["real_time"]
        same = all(o[c] == s[c] for c in ("steps", "rhs", "newton"))
        line = (f"{case:18s} ordo {o['real_time']:8.2f} {o['time_unit']}  serial "
                f"{s['real_time']:8.2f} {s['time_unit']}  speed-up {speedup:5.2f}x  "
                f"steps {o['steps']:.0f}/{s['steps']:.0f} rhs {o['rhs']:.0f}/{s['rhs']:.0f} "
                f"newton {o['newton']:.0f}/{s['newton']:.0f} "
                f"({'same' if same else 'DIFFERENT'}), max|y-y_serial| {o['end_diff']:.1e}")
        if case in TARGETS:
            line += f"  (target >= {TARGETS[case]}x: " + (
                "meets)" if speedup >= TARGETS[case] and same else "MISSES)")
        print(line)


if __name__ == "__main__":
    main()
