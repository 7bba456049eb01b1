#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
# The long-run energy study (issue 17): runs `ordo run` on the Kepler problem for each method at
# one fixed step, reads the trajectory CSV (--out, columns t,y0,y1,y2,y3 = q1,q2,p1,p2), computes
# the energy H = |p|^2/2 - 1/|q| of every row, and plots the largest |H - H0| within each period
# against the period (log-log: a linear drift is a line of slope 1, a bounded error is flat).
# validation/longrun/test_energy_longrun.cpp asserts the same study. The figure in docs/methods.md:
#   /usr/bin/python3 validation/scripts/plot_energy_drift.py --ordo build/apps/ordo/ordo \
#       --methods rk4,rkn4,verlet,yoshida4,yoshida6,blanes-moan,implicit-midpoint \
#       --output docs/img/energy-drift-kepler.png
# The method list is an option: add methods (gauss4, dopri5, ...) by name. Fixed-step methods run
# with --dt 2 pi / --steps-per-period; adaptive ones (`ordo methods`: adaptive) with --rtol and
# --atol instead, their rows then interpolated on the method's dense output.
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

from pyplot_fallback import import_pyplot


def find_ordo(given):
    if given:
        return given
    for candidate in ("build/apps/ordo/ordo", shutil.which("ordo")):
        if candidate and os.access(candidate, os.X_OK):
            return candidate
    sys.exit("plot_energy_drift: --ordo: no ordo executable found (give --ordo PATH)")


def per_period_error(csv_path, samples_per_period):
    """The largest |H - H0| within each period from the trajectory rows."""
    with open(csv_path, newline="") as f:
        rows = list(csv.reader(f))
    states = [[float(v) for v in row[1:5]] for row in rows[1:]]

    def energy(s):
        return 0.5 * (s[2] ** 2 + s[3] ** 2) - 1.0 / math.hypot(s[0], s[1])

    h0 = energy(states[0])
    errors = [abs(energy(s) - h0) for s in states[1:]]
    return [max(errors[k:k + samples_per_period]) for k in range(0, len(errors), samples_per_period)]


def method_table(ordo):
    """{name: adaptive} of `ordo methods --format json`."""
    try:
        done = subprocess.run([ordo, "methods", "--format", "json"], capture_output=True, text=True)
    except OSError as e:
        sys.exit(f"plot_energy_drift: --ordo: cannot run {ordo}: {e}")
    if done.returncode != 0:
        sys.exit(f"plot_energy_drift: --ordo: {ordo} methods failed: {done.stderr.strip()}")
    return {m["name"]: m["adaptive"] for m in json.loads(done.stdout)["methods"]}


def run_method(ordo, method, adaptive, args, directory):
    period = 2 * math.pi  # semi-major axis 1 for every e (docs/problems.md)
    t_end = args.periods * period
    out = os.path.join(directory, f"{method}.csv")
    step = (["--rtol", repr(args.rtol), "--atol", repr(args.atol)] if adaptive
            else ["--dt", repr(period / args.steps_per_period)])
    cmd = [ordo, "run", "--problem", "kepler", "--param", f"e={args.e}", "--method", method,
           *step, "--t-end", repr(t_end), "--out", out,
           "--times", f"0:{t_end!r}:{args.periods * args.samples_per_period + 1}"]
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        sys.exit(f"plot_energy_drift: --methods: {method}: {done.stderr.strip()}")
    return per_period_error(out, args.samples_per_period)


def main():
    ap = argparse.ArgumentParser(description="energy error of methods over many Kepler periods")
    ap.add_argument("--ordo", help="the ordo executable (default build/apps/ordo/ordo, then PATH)")
    ap.add_argument("--methods", default="rk4,rkn4,verlet,yoshida4,yoshida6,blanes-moan,"
                    "implicit-midpoint", help="comma-separated fixed-step methods")
    ap.add_argument("--e", type=float, default=0.6, help="eccentricity (default 0.6)")
    ap.add_argument("--periods", type=int, default=1000, help="number of periods (default 1000)")
    ap.add_argument("--steps-per-period", type=int, default=200, help="h = 2 pi / this (200)")
    ap.add_argument("--samples-per-period", type=int, default=20,
                    help="output rows per period (default 20; divides --steps-per-period)")
    ap.add_argument("--rtol", type=float, default=1e-8, help="adaptive methods (default 1e-8)")
    ap.add_argument("--atol", type=float, default=1e-10, help="adaptive methods (default 1e-10)")
    ap.add_argument("--output", required=True, help="image file (.png, .svg, .pdf)")
    args = ap.parse_args()
    if args.periods < 1 or args.steps_per_period < 1 or args.samples_per_period < 1:
        sys.exit("plot_energy_drift: --periods, --steps-per-period, --samples-per-period: must be >= 1")
    if args.steps_per_period % args.samples_per_period:
        sys.exit("plot_energy_drift: --samples-per-period: must divide --steps-per-period (rows at"
                 " steps, not interpolated)")
    if not 0 <= args.e < 1:
        sys.exit("plot_energy_drift: --e: must be in [0, 1)")
    out_dir = os.path.dirname(os.path.abspath(args.output))
    if not os.path.isdir(out_dir):
        sys.exit(f"plot_energy_drift: --output: the directory {out_dir} does not exist")
    methods = [m for m in args.methods.split(",") if m]
    plt = import_pyplot("plot_energy_drift")
    ordo = find_ordo(args.ordo)

    table = method_table(ordo)
    unknown = [m for m in methods if m not in table]
    if unknown:
        sys.exit(f"plot_energy_drift: --methods: unknown method {unknown[0]!r} (ordo methods lists"
                 " them)")
    adaptive = {m for m in methods if table[m]}

    fig, ax = plt.subplots(figsize=(8, 5))
    colours = plt.get_cmap("tab20").colors  # 20 distinct colours: no two methods share one
    with tempfile.TemporaryDirectory() as directory:
        for index, method in enumerate(methods):
            errors = run_method(ordo, method, method in adaptive, args, directory)
            k = list(range(1, len(errors) + 1))
            w = min(100, len(errors))
            first, last = max(errors[:w]), max(errors[-w:])
            print(f"{method:18s} max|H-H0| first {w} periods {first:.3e}, last {w} {last:.3e},"
                  f" ratio {last / first:.2f}")
            label = f"{method} (rtol {args.rtol:g})" if method in adaptive else method
            ax.loglog(k, errors, label=label, color=colours[(2 * index) % 20 + (index // 10) % 2])
    ax.set_xlabel("period")
    ax.set_ylabel("max |H - H0| within the period")
    ax.set_title(f"kepler e = {args.e}, h = T/{args.steps_per_period} (fixed-step methods),"
                 f" {args.periods} periods")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small", ncol=2)
    fig.tight_layout()
    fig.savefig(args.output, dpi=110)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
