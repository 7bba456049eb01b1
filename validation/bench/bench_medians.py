# SPDX-License-Identifier: BSD-3-Clause
"""Shared by the ratio scripts: runs a Google Benchmark program with interleaved repetitions and
returns the median rows by run name."""
import json
import subprocess


def medians(exe, reps, extra=()):
    out = subprocess.run(
        [exe, f"--benchmark_repetitions={reps}", "--benchmark_enable_random_interleaving=true",
         "--benchmark_format=json", "--benchmark_report_aggregates_only=true", *extra],
        check=True, capture_output=True, text=True).stdout
    rows = json.loads(out)["benchmarks"]
    return {r["run_name"]: r for r in rows if r.get("aggregate_name") == "median"}
