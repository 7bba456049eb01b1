#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Prints the crossover table of docs/crossover.md from the JSON of `ordo bench --sweep
--format json`: one row per value of the first sweep, one column per value of the second, and
in each cell the cheapest method at each target error with its median time (E: explicit,
I: implicit or IMEX; "-": no method reaches the target), then the crossover lines.

  python3 validation/scripts/crossover_table.py crossover.json
"""
import json
import sys


def cell(answer):
    c = answer.get("cheapest")
    if not c:
        return "-"
    kind = "E" if c["kind"] == "explicit" else "I"
    return f"{c['method']} {kind} {c['median_s']:.3g} s"


def main():
    data = json.load(open(sys.argv[1]))
    sweeps = data["sweeps"]
    keys = [s["key"] for s in sweeps]
    rows = sweeps[0]["values"]
    cols = sweeps[1]["values"] if len(sweeps) > 1 else [None]
    by_point = {}
    for point in data["grid"]:
        params = point["params"]
        by_point[tuple(params[k] for k in keys)] = point
    for t, target in enumerate(data["target_errors"]):
        print(f"\nCheapest method at error <= {target:g} "
              f"(median time; E explicit, I implicit):\n")
        header = [keys[0]] + ([f"{keys[1]}={c:g}" for c in cols] if cols[0] is not None else ["cheapest"])
        print("| " + " | ".join(header) + " |")
        print("|" + "---|" * len(header))
        for r in rows:
            cells = []
            for c in cols:
                key = (r,) if c is None else (r, c)
                point = by_point.get(key)
                answers = point["answers"] if point else []
                cells.append(cell(answers[t]) if t < len(answers) else "not run")
            print(f"| {r:g} | " + " | ".join(cells) + " |")
    print()
    for line in data.get("crossover", []):
        fixed = ", ".join(f"{k}={v:g}" for k, v in line.get("fixed", {}).items())
        print(f"- error <= {line['target_error']:g}, {fixed}: {line['summary']}")


if __name__ == "__main__":
    main()
