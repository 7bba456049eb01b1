#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
# The dam-break figure of docs/fluids.md: the WCSPH surge front Z = x/a against T = t sqrt(2 g/a)
# (written by the program dam_break_front, validation/fluids/dam_break_front.cpp) beside Martin &
# Moyce's (1952) measurements (validation/fluids/martin_moyce_1952.csv), with a +-10% band about
# the measurements. validation/fluids/test_dam_break.cpp asserts the same comparison.
#   /usr/bin/python3 validation/scripts/plot_dam_break.py \
#       --program build/validation/fluids/dam_break_front --output docs/img/dam_break.png
# Several runs: --runs "25 0.02 20" "40 0.02 20" (particles across a, alpha, c0 in units of
# sqrt(2 g a)), one curve each.
import argparse
import csv
import os
import subprocess
import sys
import tempfile

from pyplot_fallback import import_pyplot

NAME = "plot_dam_break"


def read_rows(path):
    """(header comment, rows as dicts) of a CSV whose comment lines start with #."""
    with open(path, newline="") as f:
        lines = f.read().splitlines()
    comment = " ".join(l[1:].strip() for l in lines if l.startswith("#"))
    rows = list(csv.DictReader(l for l in lines if l and not l.startswith("#")))
    return comment, rows


def run_program(program, n, alpha, c, directory):
    out = os.path.join(directory, f"front_{n}_{alpha}_{c}.csv")
    subprocess.run([program, out, n, alpha, c], check=True)
    return read_rows(out)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description="Plot the SPH dam break against Martin & Moyce.")
    parser.add_argument("--program", required=True, help="the dam_break_front executable")
    parser.add_argument("--measurements",
                        default=os.path.join(here, "..", "fluids", "martin_moyce_1952.csv"))
    parser.add_argument("--runs", nargs="+", default=["25 0.02 20"],
                        help='"n alpha c" per curve')
    parser.add_argument("--output", required=True, help="the PNG to write")
    args = parser.parse_args()
    if not os.access(args.program, os.X_OK):
        sys.exit(f"{NAME}: --program: {args.program} is not an executable")
    if not os.path.isfile(args.measurements):
        sys.exit(f"{NAME}: --measurements: {args.measurements} does not exist")
    runs = [r.split() for r in args.runs]
    if any(len(r) != 3 for r in runs):
        sys.exit(f"{NAME}: --runs: each run is \"n alpha c\", e.g. \"25 0.02 20\"")
    plt = import_pyplot(NAME)
    _, measured = read_rows(args.measurements)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    with tempfile.TemporaryDirectory() as tmp:
        for n, alpha, c in runs:
            comment, rows = run_program(args.program, n, alpha, c, tmp)
            ax.plot([float(r["T"]) for r in rows], [float(r["Z"]) for r in rows],
                    label=f"WCSPH, {n} across a, alpha = {alpha}, c0 = {c} sqrt(g H)")
            print(f"{NAME}: {comment}", file=sys.stderr)
    for width, marker in (("1.125", "o"), ("2.25", "s")):
        pts = [r for r in measured if r["a_in"] == width]
        t = [float(r["T"]) for r in pts]
        z = [float(r["Z"]) for r in pts]
        ax.plot(t, z, marker, mfc="none", color="k", label=f"Martin & Moyce 1952, a = {width} in")
        ax.fill_between(t, [0.9 * v for v in z], [1.1 * v for v in z], color="0.5", alpha=0.12,
                        lw=0)
    ax.axvline(2.5, color="0.6", ls=":", lw=1)
    ax.set_xlim(0, 3.0)
    ax.set_ylim(1, 4.2)
    ax.set_xlabel("T = t sqrt(2 g / a)")
    ax.set_ylabel("Z = x_front / a")
    ax.set_title("Dam break, column a x 2a (n^2 = 2); grey: measurements +-10%")
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    print(f"{NAME}: wrote {args.output}", file=sys.stderr)


if __name__ == "__main__":
    main()
