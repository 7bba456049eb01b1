#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
# Plots an `ordo converge --format json` study: log-log error against step h (with reference
# slopes h^p of each method's expected order through its finest fitted point), and against work
# (RHS evaluations). Points left out of the fit are drawn hollow. `ordo converge --plot` runs this
# script itself; by hand:
#   ordo converge ... --format json > study.json
#   /usr/bin/python3 validation/scripts/plot_convergence.py study.json study.png
import argparse
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def finite(x):
    return x is not None and isinstance(x, (int, float)) and math.isfinite(x) and x > 0


def main():
    ap = argparse.ArgumentParser(description="plot an ordo convergence study")
    ap.add_argument("study", help="JSON written by ordo converge --format json")
    ap.add_argument("output", help="image file (.png, .svg, .pdf)")
    ap.add_argument("--format", default=None, help="image format (default: from the extension)")
    args = ap.parse_args()
    with open(args.study) as f:
        study = json.load(f)

    fig, (ax_h, ax_w) = plt.subplots(1, 2, figsize=(12, 5))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, m in enumerate(study["methods"]):
        c = colors[i % len(colors)]
        pts = [p for p in m["points"] if finite(p["error"]) and finite(p["h"])]
        used = [p for p in pts if p["excluded"] is None]
        left = [p for p in pts if p["excluded"] is not None]
        obs = m.get("observed_order")
        label = "%s: p=%s (expected %d, %s)" % (
            m["method"], "%.2f" % obs if obs is not None else "-", m["expected_order"],
            m["verdict"])
        tol = m.get("tolerance_proportionality")
        if tol:  # adaptive methods: judged by tolerance proportionality, the order informative
            slope = tol.get("slope")
            label = "%s: p=%s (informative); error vs rtol slope %s, %s" % (
                m["method"], "%.2f" % obs if obs is not None else "-",
                "%.2f" % slope if slope is not None else "-", tol["verdict"])
        for ax, key in ((ax_h, "h"), (ax_w, "rhs_evals")):
            ax.loglog([p[key] for p in pts], [p["error"] for p in pts], "-", color=c, lw=1,
                      alpha=0.6)
            ax.loglog([p[key] for p in used], [p["error"] for p in used], "o", color=c,
                      label=label if ax is ax_h else m["method"])
            if left:
                ax.loglog([p[key] for p in left], [p["error"] for p in left], "o", mfc="none",
                          color=c)
        if used:
            # reference slope of the expected order through the finest fitted point
            p0 = min(used, key=lambda p: p["h"])
            hs = [p["h"] for p in pts]
            lo, hi = min(hs), max(hs)
            q = m["expected_order"]
            ax_h.loglog([lo, hi], [p0["error"] * (lo / p0["h"]) ** q,
                                   p0["error"] * (hi / p0["h"]) ** q], ":", color=c, lw=1)
    norm = study.get("norm", "")
    title = "%s: %s error (%s) vs reference %s" % (
        study.get("problem", ""), study.get("error", "global"), norm, study.get("reference", ""))
    fig.suptitle(title + "\nhollow: left out of the fit; dotted: slope of the expected order")
    ax_h.set_xlabel("step h (mean step for adaptive methods)")
    ax_h.set_ylabel("error")
    ax_w.set_xlabel("RHS evaluations")
    ax_w.set_ylabel("error")
    for ax in (ax_h, ax_w):
        ax.grid(True, which="both", alpha=0.3)
    ax_h.legend(fontsize=8)
    fig.tight_layout()
    fmt = args.format or args.output.rsplit(".", 1)[-1]
    fig.savefig(args.output, format=fmt, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
