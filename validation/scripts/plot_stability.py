#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
# Plots an `ordo stability --sweep ... --format json` report: the largest stable step h_max of
# each fixed-step method against the swept parameter, log-log, measured (markers), growth
# (crosses, dashed) and predicted (lines). `ordo stability --plot FILE` runs it; by hand:
#   plot_stability.py report.json out.png [--format png]      (or: plot_stability.py --check)
# Finds an interpreter that can import matplotlib: this one, else /usr/bin/python3 (Debian's
# python3-matplotlib installs for the system interpreter only), else says so and exits 1.
import json
import os
import sys

SYSTEM_PYTHON = "/usr/bin/python3"


def import_matplotlib():
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        return plt
    except ImportError:
        if os.path.realpath(sys.executable) != os.path.realpath(SYSTEM_PYTHON) and os.access(
            SYSTEM_PYTHON, os.X_OK
        ) and not os.environ.get("ORDO_PLOT_FALLBACK"):
            os.environ["ORDO_PLOT_FALLBACK"] = "1"
            os.execv(SYSTEM_PYTHON, [SYSTEM_PYTHON] + sys.argv)
        sys.stderr.write(
            "plot_stability.py: no Python interpreter with matplotlib (tried %s and %s); "
            "install python3-matplotlib\n" % (sys.executable, SYSTEM_PYTHON)
        )
        sys.exit(1)


def main(argv):
    if len(argv) == 2 and argv[1] == "--check":
        import_matplotlib()
        return 0
    fmt = None
    if len(argv) == 5 and argv[3] == "--format":
        fmt = argv[4]  # ordo writes to a temporary name whose extension is not the format
    elif len(argv) != 3:
        sys.stderr.write("usage: plot_stability.py REPORT.json OUT.(png|pdf|svg) [--format F]\n")
        return 2
    with open(argv[1]) as f:
        report = json.load(f)
    plt = import_matplotlib()
    param = report.get("sweep_param") or "parameter"
    fig, ax = plt.subplots(figsize=(7, 5))
    plotted = 0
    for i, m in enumerate(report["methods"]):
        if m["adaptive"] or not m["sweep"]:
            continue
        colour = "C%d" % (i % 10)
        pts = [(p["value"], p["measured_h_max"]) for p in m["sweep"] if p["measured_h_max"]]
        pred = [(p["value"], p["predicted_h_max"]) for p in m["sweep"] if p["predicted_h_max"]]
        growth = [(p["value"], p["growth_h_max"]) for p in m["sweep"] if p.get("growth_h_max")]
        if pts:
            ax.plot(*zip(*pts), "o", color=colour, label=m["method"] + " measured")
            plotted += 1
        if pred:
            ax.plot(*zip(*pred), "-", color=colour, label=m["method"] + " predicted")
            plotted += 1
        if growth:
            ax.plot(*zip(*growth), "x--", color=colour, label=m["method"] + " growth")
            plotted += 1
    if plotted == 0:
        sys.stderr.write("plot_stability.py: no fixed-step method with a sweep in the report\n")
        return 1
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(param)
    ax.set_ylabel("largest stable step h_max")
    c = report["criterion"]
    ax.set_title("%s: h_max against %s (%s criterion, growth %g, t_end %g)"
                 % (report["problem"], param, c["kind"], c["growth"], c["t_end"]), fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(argv[2], format=fmt)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
