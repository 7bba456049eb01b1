#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Prints the crossover tables of docs/crossover.md from the JSON of `ordo bench --sweep
--format json`: one row per value of the first sweep, one column per value of the second, and

  - in each cell the cheapest method at each target error with its median time (E: explicit,
    I: implicit or IMEX; "-": no method reaches the target; "not run": no such point; "a = b":
    a tie, the confirmation could not separate them, docs/bench.md "Ties");
  - the time of the best implicit method over the best explicit one at each point (< 1: the
    implicit one wins; "-": one of the two kinds reaches no target);
  - the crossover lines along the first sweep, one per value of the second and target error.

Several files of the same sweeps (the grid run in parts, for example one process per row) are
merged into one table; their points must not overlap.

  python3 validation/scripts/crossover_table.py crossover.json [more.json ...]
"""
import json
import sys


def num(v):
    """A parameter value as the docs write it: 0.01, 10, 1e3, 2.5e4."""
    if abs(v) < 1e3:
        return f"{v:g}"
    mantissa, exponent = f"{v:e}".split("e")
    return f"{mantissa.rstrip('0').rstrip('.')}e{int(exponent)}"


def kind_letter(kind):
    return "E" if kind == "explicit" else "I"


def cell(answer):
    c = answer.get("cheapest")
    if not c:
        return "-"
    name = " = ".join(answer["tied"]) if answer.get("tie") else c["method"]
    return f"{name} {kind_letter(c['kind'])} {c['median_s']:.3g} s"


def answer_letter(point, answer):
    """E or I, "-" for no answer, "=" for a tie between an explicit and an implicit method."""
    if not answer.get("cheapest"):
        return "-"
    if answer.get("tie"):
        kinds = {m["method"]: m["settings"].get("kind") == "explicit" for m in point["methods"]}
        if len({kinds[name] for name in answer["tied"]}) > 1:
            return "="
    return kind_letter(answer["cheapest"]["kind"])


def best_time(point, target, explicit):
    """The smallest median time of a point reaching `target` among the methods of one kind
    (bench's own rule: the cheapest kept setting with error <= target)."""
    best = None
    for m in point["methods"]:
        if (m["settings"].get("kind") == "explicit") != explicit:
            continue
        for p in m["points"]:
            if p["error"] is not None and p["error"] <= target:
                best = p["median_s"] if best is None else min(best, p["median_s"])
    return best


def ratio(point, target):
    imp, exp = best_time(point, target, False), best_time(point, target, True)
    if imp is None or exp is None:
        return "-"
    r = imp / exp
    text = f"{r:.2g}" if r < 10 else f"{r:.0f}"
    return f"**{text}**" if r < 1 else text


def line_summary(key, axis, letters):
    """As `ordo bench` words its crossover lines (lib/src/studies/crossover.cpp)."""
    sequence = ", ".join(f"{key}={num(v)} {l}" for v, l in zip(axis, letters))
    reached = [(v, l) for v, l in zip(axis, letters) if l in "EI"]
    kinds = "".join(l for _, l in reached)
    gaps, ties = "-" in letters, "=" in letters
    every = (f"at every {key}" + (" where a method reaches it" if gaps else "") +
             ((" and" if gaps else " where") + " no kinds tie" if ties else ""))
    if not reached:
        summary = (f"explicit and implicit tie at every {key}" +
                   (" where a method reaches it" if gaps else "")) if ties else "no method reaches it"
    elif "I" not in kinds:
        summary = "explicit " + every
    elif "E" not in kinds:
        summary = "implicit " + every
    elif "E" not in kinds[kinds.index("I"):]:
        i = kinds.index("I")
        summary = (f"explicit up to {key} = {num(reached[i - 1][0])}, "
                   f"implicit from {key} = {num(reached[i][0])}")
    else:
        summary = "mixed"
    return f"{summary} ({sequence})"


def load(paths):
    """The sweeps' keys, the values of each sweep over all files, the target errors and the
    points by their parameter values."""
    keys, targets, values, by_point = None, None, None, {}
    for path in paths:
        with open(path) as f:
            data = json.load(f)
        file_keys = [s["key"] for s in data["sweeps"]]
        if keys is None:
            keys, targets = file_keys, data["target_errors"]
            values = [set() for _ in keys]
        elif file_keys != keys or data["target_errors"] != targets:
            sys.exit(f"{path}: sweeps {file_keys} or target errors {data['target_errors']} "
                     f"differ from the first file's {keys}, {targets}")
        for s, sweep in enumerate(data["sweeps"]):
            values[s].update(sweep["values"])
        for point in data["grid"]:
            at = tuple(point["params"][k] for k in keys)
            if at in by_point:
                sys.exit(f"{path}: the point {dict(zip(keys, at))} is in two files")
            by_point[at] = point
    return keys, targets, [sorted(v) for v in values], by_point


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    keys, targets, values, by_point = load(sys.argv[1:])
    rows = values[0]
    cols = values[1] if len(values) > 1 else [None]
    head = f"{keys[0]} \\ {keys[1]}" if len(keys) > 1 else keys[0]

    def table(title, text_of):
        print(f"\n{title}\n")
        header = [head] + ([num(c) for c in cols] if cols[0] is not None else ["-"])
        print("| " + " | ".join(header) + " |")
        print("|" + "---|" * len(header))
        for r in rows:
            cells = []
            for c in cols:
                point = by_point.get((r,) if c is None else (r, c))
                cells.append(text_of(point) if point else "not run")
            print(f"| {num(r)} | " + " | ".join(cells) + " |")

    for t, target in enumerate(targets):
        table(f"Cheapest method at error <= {target:g} (median time; E explicit, I implicit):",
              lambda p, t=t: cell(p["answers"][t]) if t < len(p["answers"]) else "not run")
    table("Time of the best implicit method over the best explicit one (< 1: implicit wins), "
          "error " + " / ".join(f"{e:g}" for e in targets) + ":",
          lambda p: " / ".join(ratio(p, e) for e in targets))
    print()
    for t, target in enumerate(targets):
        for c in cols:
            letters = []
            for r in rows:
                point = by_point.get((r,) if c is None else (r, c))
                answer = point["answers"][t] if point else None
                letters.append("?" if answer is None else answer_letter(point, answer))
            fixed = f", {keys[1]}={num(c)}" if c is not None else ""
            print(f"- error <= {target:g}{fixed}: {line_summary(keys[0], rows, letters)}")


if __name__ == "__main__":
    main()
