#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
# Plots an `ordo bench --format json` work-precision diagram: log-log error (or, with --accuracy,
# the largest energy or invariant drift) against median wall time and against RHS evaluations,
# one line per method; the Pareto front circled and the target of the `cheapest` answer dashed. `ordo bench --plot` runs this script itself; by hand:
#   ordo bench ... --format json > bench.json
#   /usr/bin/python3 validation/scripts/plot_work_precision.py bench.json bench.png
import argparse
import json
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def positive(x):
    return isinstance(x, (int, float)) and math.isfinite(x) and x > 0


def main():
    ap = argparse.ArgumentParser(description="plot an ordo work-precision diagram")
    ap.add_argument("bench", help="JSON written by ordo bench --format json")
    ap.add_argument("output", help="image file (.png, .svg, .pdf)")
    ap.add_argument("--format", default=None, help="image format (default: from the extension)")
    args = ap.parse_args()
    with open(args.bench) as f:
        bench = json.load(f)

    # The accuracy axis: the final error, or the largest drift of the energy or of an invariant
    # (`--accuracy`); older JSON has no "accuracy" and plots the error.
    axis = bench.get("accuracy", "error")
    problem = bench["problem"]

    def y_of(p):
        return p.get("accuracy", p["error"]) if axis != "error" else p["error"]

    if axis == "error":
        what, ylabel = "error", "error (%s)" % problem["norm"]
    else:
        name = "energy" if axis == "energy" else axis.split(":", 1)[1]
        what, ylabel = name + " drift", "max |%s(t) - %s(t0)| over the output times" % (name, name)

    fig, (ax_t, ax_f) = plt.subplots(1, 2, figsize=(12, 5))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    on_front = {(p["method"], p["setting"]) for p in bench["pareto"]}
    for i, m in enumerate(bench["methods"]):
        c = colors[i % len(colors)]
        pts = [p for p in m["points"] if positive(y_of(p)) and positive(p["median_s"])]
        key = "rtol" if "rtol" in (pts[0] if pts else {}) else "dt"
        label = "%s (%s)" % (m["method"], key)
        err = [y_of(p) for p in pts]
        ax_t.loglog([p["median_s"] for p in pts], err, "o-", color=c, label=label)
        ax_f.loglog([p["rhs_evals"] for p in pts], err, "o-", color=c, label=label)
        for p in pts:
            setting = "%s=%.6g" % (key, p[key])
            if (m["method"], setting) in on_front:
                ax_t.loglog([p["median_s"]], [y_of(p)], "o", ms=13, mfc="none", mec="k")
    target = bench["cheapest"]["target_error"]
    params = " ".join("%s=%g" % kv for kv in sorted(problem.get("params", {}).items()))
    for ax, xlabel in ((ax_t, "median wall time [s]"), (ax_f, "RHS evaluations")):
        if positive(target):
            ax.axhline(target, ls="--", color="gray", lw=1, label="target %.2g" % target)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("%s %s" % (problem["name"], params))
    ax_t.set_title("%s vs time (circled: Pareto front)" % what)
    ax_f.set_title("%s vs work" % what)
    fig.tight_layout()
    fig.savefig(args.output, format=args.format)


if __name__ == "__main__":
    main()
