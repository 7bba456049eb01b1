#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
# Draws a mass-point scene at a few times, one 3-D panel per time: particles as dots (pinned ones
# as black squares), springs as lines, the same equal-scaled box in every panel. `ordo run
# --snapshot FILE` runs it with the states it kept on stdin; by hand:
#   plot_scene.py snapshot.json out.png [--format png]      (or: plot_scene.py --check)
# Finds an interpreter that can import matplotlib: this one, else /usr/bin/python3 (Debian's
# python3-matplotlib installs for the system interpreter only), else says so and exits 1.
import json
import math
import os
import sys

SYSTEM_PYTHON = "/usr/bin/python3"


def import_matplotlib():
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from mpl_toolkits.mplot3d.art3d import Line3DCollection

        return plt, Line3DCollection
    except ImportError:
        if os.path.realpath(sys.executable) != os.path.realpath(SYSTEM_PYTHON) and os.access(
            SYSTEM_PYTHON, os.X_OK
        ) and not os.environ.get("ORDO_PLOT_FALLBACK"):
            os.environ["ORDO_PLOT_FALLBACK"] = "1"
            os.execv(SYSTEM_PYTHON, [SYSTEM_PYTHON] + sys.argv)
        sys.stderr.write(
            "plot_scene.py: no Python interpreter with matplotlib (tried %s and %s); "
            "install python3-matplotlib\n" % (sys.executable, SYSTEM_PYTHON)
        )
        sys.exit(1)


def common_box(frames):
    """Centre and half-width of one cube holding every frame (equal axes in every panel)."""
    lo = [min(min(f[a]) for f in frames) for a in "xyz"]
    hi = [max(max(f[a]) for f in frames) for a in "xyz"]
    half = max(h - l for l, h in zip(lo, hi)) / 2 or 0.5
    return [(l + h) / 2 for l, h in zip(lo, hi)], half * 1.05


def panel_title(frame):
    if frame["exact"]:
        return "t = %.6g" % frame["t"]
    return "t = %.6g\n(step nearest %.6g)" % (frame["t"], frame["requested"])


def draw_frame(ax, frame, snapshot, box, Line3DCollection):
    xs, ys, zs = frame["x"], frame["y"], frame["z"]
    segments = [[(xs[a], ys[a], zs[a]), (xs[b], ys[b], zs[b])] for a, b in snapshot["springs"]]
    if segments:
        ax.add_collection3d(Line3DCollection(segments, colors="C0", linewidths=0.6, alpha=0.7))
    pinned = set(snapshot["pinned"])
    free = [i for i in range(len(xs)) if i not in pinned]
    dot = max(1.0, min(12.0, 2000.0 / max(1, len(xs))))
    ax.scatter([xs[i] for i in free], [ys[i] for i in free], [zs[i] for i in free],
               s=dot, color="C3", depthshade=False)
    if pinned:
        ax.scatter([xs[i] for i in pinned], [ys[i] for i in pinned], [zs[i] for i in pinned],
                   s=4 * dot, color="black", marker="s", depthshade=False)
    centre, half = box
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.set_title(panel_title(frame), fontsize=9)


def main(argv):
    if len(argv) == 2 and argv[1] == "--check":
        import_matplotlib()
        return 0
    fmt = None
    if len(argv) == 5 and argv[3] == "--format":
        fmt = argv[4]  # ordo writes to a temporary name whose extension is not the format
    elif len(argv) != 3:
        sys.stderr.write("usage: plot_scene.py SNAPSHOT.json OUT.(png|pdf|svg) [--format F]\n")
        return 2
    with open(argv[1]) as f:
        snapshot = json.load(f)
    frames = snapshot["frames"]
    if not frames:
        sys.stderr.write("plot_scene.py: no state to draw in the snapshot\n")
        return 1
    plt, Line3DCollection = import_matplotlib()
    columns = min(4, len(frames))
    rows = int(math.ceil(len(frames) / columns))
    fig = plt.figure(figsize=(3.6 * columns, 3.6 * rows + 0.6))
    box = common_box(frames)
    for i, frame in enumerate(frames):
        ax = fig.add_subplot(rows, columns, i + 1, projection="3d")
        draw_frame(ax, frame, snapshot, box, Line3DCollection)
    fig.suptitle("%s: %d particles, %d springs" % (snapshot["problem"], snapshot["particles"],
                                                  len(snapshot["springs"])), fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.4 / fig.get_figheight()))
    fig.savefig(argv[2], format=fmt, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
