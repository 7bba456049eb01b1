#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Runs one `ordo bench` several times and checks that its cheapest answer is repeatable: no two
runs name two different methods as the cheapest unless at least one of them says `tie`
(docs/bench.md, "Ties"). Also reports, per contender, the run-to-run drift of the confirmed
median against the width of its within-run interval: the measurement behind the default
--tie-margin.

  python3 validation/bench/cheapest_repeatability.py build/apps/ordo/ordo [--runs 5]
      [--drift] [-- bench arguments...]

Without bench arguments it runs the acceptance case of issue 14:
  bench --problem kepler --methods euler,verlet,rk4,cvode-bdf,arkode-erk,cvode-adams
        --target-error 1e-6
--drift adds --tie-margin 1 (no difference is ever called, so every run spends its whole round
budget) to measure the intervals and the drift at full length. Exit status 1 when two runs name
different methods without a tie. Timings on a shared machine are noisy: read them as ratios.
"""
import json
import statistics
import subprocess
import sys

KEPLER = ["bench", "--problem", "kepler", "--methods",
          "euler,verlet,rk4,cvode-bdf,arkode-erk,cvode-adams", "--target-error", "1e-6"]


def parse_args(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    exe, runs, drift, bench = argv[1], 5, False, []
    rest = argv[2:]
    while rest:
        arg = rest.pop(0)
        if arg == "--runs":
            runs = int(rest.pop(0))
        elif arg == "--drift":
            drift = True
        elif arg == "--":
            bench = rest
            rest = []
        else:
            sys.exit(f"cheapest_repeatability.py: unknown argument {arg}")
    return exe, runs, drift, bench or KEPLER


def one_run(exe, bench, drift):
    args = [exe] + bench + ["--format", "json"] + (["--tie-margin", "1"] if drift else [])
    run = subprocess.run(args, capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"cheapest_repeatability.py: {' '.join(args)} failed: {run.stderr.strip()}")
    return json.loads(run.stdout)["cheapest"]


def contenders(cheapest):
    """(method, confirmed median, ci lo, ci hi) of every confirmed entry, ranked."""
    rows = []
    for entry in [cheapest] + cheapest["next"]:
        c = entry.get("confirmed")
        if c:
            rows.append((entry["method"], c["median_s"], c["ci_s"][0], c["ci_s"][1]))
    return rows


def drift_report(results):
    per_method = {}
    for cheapest in results:
        for method, median, lo, hi in contenders(cheapest):
            per_method.setdefault(method, []).append((median, lo, hi))
    print("\ncontender      runs  median of medians  run-to-run (max/min - 1)  "
          "within-run CI half-width / median")
    for method, rows in per_method.items():
        medians = [m for m, _, _ in rows]
        halves = [(hi - lo) / 2 / m for m, lo, hi in rows if lo is not None and hi is not None]
        half = f"{100 * statistics.median(halves):.1f}%" if halves else "-"
        print(f"{method:14s} {len(rows):4d}  {statistics.median(medians):.3e} s"
              f"        {100 * (max(medians) / min(medians) - 1):5.1f}%"
              f"                    {half}")
    names = list(per_method)
    if len(names) >= 2 and all(len(per_method[n]) == len(results) for n in names[:2]):
        ratios = [b[0] / a[0] for a, b in zip(per_method[names[0]], per_method[names[1]])]
        print(f"ratio {names[1]} / {names[0]} per run: " +
              ", ".join(f"{r:.3f}" for r in ratios) +
              f"  (spread {100 * (max(ratios) / min(ratios) - 1):.1f}%)")


def main():
    exe, runs, drift, bench = parse_args(sys.argv)
    results, plain = [], set()
    for i in range(runs):
        cheapest = one_run(exe, bench, drift)
        results.append(cheapest)
        conf = cheapest["confirmation"]
        verdict = ("tie: " + ", ".join(cheapest["tied"])) if cheapest["tie"] else cheapest["method"]
        if not cheapest["tie"] and cheapest["method"]:
            plain.add(cheapest["method"])
        print(f"run {i + 1}: {verdict}  ({conf['rounds']} rounds, {conf['stopped']}, "
              f"{conf['seconds']:.3g} s)")
    drift_report(results)
    if len(plain) > 1:
        print(f"FAIL: different methods named without a tie: {', '.join(sorted(plain))}")
        return 1
    print("ok: no two runs name different methods without a tie")
    return 0


if __name__ == "__main__":
    sys.exit(main())
