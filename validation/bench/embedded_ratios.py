#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Runs bench_embedded with repetitions (interleaved) and prints, from the medians of the CPU
times (the machine may be shared: CPU time is what the run itself costs):
  - each method's cost per f evaluation beyond f (per_rhs time / rhs - rhs time),
  - dopri5 per f evaluation over rk4 per f evaluation on membrane N=64 (target <= 1.15),
  - arkode-erk's time to error 1e-6 on cloth N=64 over dopri5's (target >= 2).

  python3 validation/bench/embedded_ratios.py build/validation/bench/bench_embedded [repetitions]
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_medians import medians  # noqa: E402


def main():
    exe = sys.argv[1]
    reps = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    # BENCHMARK_CAPTURE names keep the spaces of their tokens ("rk4/ cloth"): dropped here.
    med = {k.replace(" ", ""): v for k, v in medians(exe, reps).items()}
    us = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}

    def cpu_us(name):
        return med[name]["cpu_time"] * us[med[name]["time_unit"]]

    per_eval = {}
    for name in med:
        if not name.startswith("per_rhs/"):
            continue
        method, scene = name.split("/")[1:3]
        method = method.replace("_", "-")
        per_eval[(method, scene)] = cpu_us(name) / med[name]["rhs"]
        rhs = cpu_us(f"rhs/{scene}")
        print(f"{method:13s} on {scene:8s}: {per_eval[(method, scene)]:7.1f} us per f evaluation, "
              f"{per_eval[(method, scene)] - rhs:6.1f} us beyond f ({rhs:.1f} us)")
    def cpu_of(kind, method, scene=None):
        key = f"{kind}/{method.replace('-', '_')}" + (f"/{scene}" if scene else "")
        return cpu_us(key), med[key]

    for m in ("dopri5", "dopri5-fixed"):
        if (m, "membrane") in per_eval and ("rk4", "membrane") in per_eval:
            ratio = per_eval[(m, "membrane")] / per_eval[("rk4", "membrane")]
            verdict = "meets" if ratio <= 1.15 else "MISSES"
            print(f"{m} / rk4 per f evaluation on membrane N=64 = {ratio:.2f} "
                  f"(target <= 1.15: {verdict})")
    if "to_error/dopri5" in med and "to_error/arkode_erk" in med:
        for m in ("dopri5", "arkode-erk"):
            t, r = cpu_of("to_error", m)
            print(f"{m:10s} to error 1e-6 on cloth N=64: {t / 1e3:8.1f} ms CPU "
                  f"(rtol {r['rtol']:.2g}, error {r['error']:.2g}, {r['rhs']:.0f} f evaluations)")
        ratio = cpu_of("to_error", "arkode-erk")[0] / cpu_of("to_error", "dopri5")[0]
        verdict = "meets" if ratio >= 2 else "MISSES"
        print(f"arkode-erk / dopri5 time to error 1e-6 = {ratio:.2f} (target >= 2: {verdict})")

if __name__ == "__main__":
    main()
