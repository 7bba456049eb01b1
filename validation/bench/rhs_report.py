#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Runs bench_rhs with repetitions (interleaved) and prints, from the medians: this machine's
triad bandwidth, the membrane RHS time at N = 16..256 against the bandwidth floor (bytes one
evaluation must move / triad bandwidth), the damped/undamped, drag/no-drag and general/stencil
time ratios, the Jacobian refill and one step of each hand-written method.

  python3 validation/bench/rhs_report.py build/validation/bench/bench_rhs [repetitions]
"""
import json
import subprocess
import sys

VARIANTS = {0: "undamped", 1: "damped", 2: "drag", 3: "damped+drag", 5: "damped, general path"}


def run(exe, reps):
    out = subprocess.run(
        [exe, f"--benchmark_repetitions={reps}", "--benchmark_enable_random_interleaving=true",
         "--benchmark_format=json", "--benchmark_report_aggregates_only=true",
         "--benchmark_min_time=0.05"],
        check=True, capture_output=True, text=True).stdout
    rows = json.loads(out)["benchmarks"]
    return {r["run_name"]: r for r in rows if r.get("aggregate_name") == "median"}


def seconds(row):
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[row["time_unit"]]
    return row["real_time"] * scale


def main():
    exe = sys.argv[1]
    reps = int(sys.argv[2]) if len(sys.argv) > 2 else 9
    m = run(exe, reps)
    triads = sorted((int(k.split("/")[1]), v) for k, v in m.items() if k.startswith("triad/"))
    print("STREAM-like triad a = b + s c (24 bytes per element):")
    for elements, r in triads:
        print(f"  {24 * elements / 2**20:8.1f} MiB  {r['bytes'] / seconds(r) / 1e9:6.2f} GB/s")
    big = triads[-1][1]
    bandwidth = big["bytes"] / seconds(big)
    print(f"bandwidth floor uses {bandwidth / 1e9:.2f} GB/s (largest triad, beyond the caches)\n")

    print(f"{'N':>4} {'variant':22s} {'time us':>9} {'ns/spring':>9} {'bytes':>10} "
          f"{'floor us':>9} {'fraction':>8}")
    sizes = sorted({int(k.split("/")[1]) for k in m if k.startswith("rhs/")})
    for n in sizes:
        for code, label in VARIANTS.items():
            r = m.get(f"rhs/{n}/{code}")
            if r is None:
                continue
            t = seconds(r)
            floor = r["bytes"] / bandwidth
            print(f"{n:4d} {label:22s} {t * 1e6:9.1f} {t / r['springs'] * 1e9:9.2f} "
                  f"{r['bytes']:10.0f} {floor * 1e6:9.1f} {floor / t:8.1%}")
    print()
    for n in sizes:
        t = {c: seconds(m[f"rhs/{n}/{c}"]) for c in VARIANTS if f"rhs/{n}/{c}" in m}
        print(f"N={n:3d}: damped/undamped {t[1] / t[0]:.3f}, drag/no drag {t[2] / t[0]:.3f}, "
              f"general/stencil (damped) {t[5] / t[1]:.2f}")
    if 256 in sizes:
        r = m["rhs/256/1"]
        fraction = r["bytes"] / bandwidth / seconds(r)
        verdict = "meets" if fraction >= 0.40 else "MISSES"
        print(f"\nN=256 damped (the default membrane): {fraction:.1%} of the bandwidth floor "
              f"(target >= 40%: {verdict})")
    print("\nJacobian refill (damped membrane):")
    for k, r in sorted(m.items(), key=lambda kv: kv[1].get("unknowns", 0)):
        if k.startswith("jacobian_fill/"):
            print(f"  N={k.split('/')[1]:>4}  {seconds(r) * 1e6:9.1f} us  nnz {r['nnz']:.0f}  "
                  f"{seconds(r) / r['nnz'] * 1e9:.2f} ns/nonzero")
    print("\nOne step, damped membrane N=64:")
    for k, r in m.items():
        if k.startswith("step/"):
            name = k.split("/")[1]
            print(f"  {name:18s} {seconds(r) * 1e6:9.1f} us  ({r['stages']:.0f} stages)")


if __name__ == "__main__":
    main()
