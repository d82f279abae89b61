#!/usr/bin/python3
"""The contact force along the surface's normal against time, from run files (docs/contact.md,
"Scenarios of the contact task"): one panel per --panel, one line per run file in it.

    scripts/plot_contact.py -o fig.png --panel a.h5=label [b.h5=label ...] [--panel ...]
        [--panel-title TEXT ...] [--target 20] [--mark 3.5=payload] [--xlim 1.5 6]
        [--ylim 0 60 [--ylim ...]] [--title TEXT]

The force is plant/contact_force's column --axis (0 fx, 1 fy, 2 fz: the normal of a horizontal
table), in newtons, against time in seconds. --target draws the force to hold; --mark draws a
vertical line at an instant (an event). Lines differ in colour and in dash, so they can be told
apart in grey too.
"""
import argparse

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLES = [("C0", "-", 1.4), ("C3", "--", 1.2), ("C2", "-.", 1.2), ("C1", ":", 1.6), ("k", (0, (5, 1, 1, 1)), 1.0)]


def read(path, axis):
    with h5py.File(path, "r") as f:
        return f["time"][:].ravel(), f["plant/contact_force"][:, axis]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("-o", "--output", required=True, help="the PNG to write")
    p.add_argument("--panel", action="append", nargs="+", required=True, metavar="FILE=LABEL",
                   help="run files (each FILE=LABEL) drawn together in one panel")
    p.add_argument("--panel-title", action="append", default=[], help="one per --panel, in order")
    p.add_argument("--axis", type=int, default=2, help="column of plant/contact_force (default 2: fz)")
    p.add_argument("--target", type=float, help="N: the force to hold, drawn dotted")
    p.add_argument("--mark", action="append", default=[], metavar="T=LABEL", help="s: a vertical line")
    p.add_argument("--xlim", type=float, nargs=2, metavar=("T0", "T1"))
    p.add_argument("--ylim", type=float, nargs=2, action="append", default=[], metavar=("F0", "F1"),
                   help="N: once for every panel, or once per panel in order")
    p.add_argument("--title", default="")
    a = p.parse_args()

    rows = len(a.panel)
    fig, axes = plt.subplots(rows, 1, figsize=(8, 2.6 * rows + 0.6), sharex=True, squeeze=False)
    for i, (ax, runs) in enumerate(zip(axes[:, 0], a.panel)):
        for j, run in enumerate(runs):
            path, _, label = run.partition("=")
            t, F = read(path, a.axis)
            colour, dash, width = STYLES[j % len(STYLES)]
            ax.plot(t, F, color=colour, linestyle=dash, linewidth=width, label=label or path)
        if a.target is not None:
            ax.axhline(a.target, color="0.4", linestyle=(0, (1, 2)), linewidth=1, label=f"{a.target:g} N asked")
        for m in a.mark:
            t_m, _, label = m.partition("=")
            ax.axvline(float(t_m), color="0.5", linestyle="--", linewidth=0.8)
            ax.annotate(label, (float(t_m), 1), xycoords=("data", "axes fraction"), xytext=(3, -12),
                        textcoords="offset points", fontsize=8, color="0.3")
        if i < len(a.panel_title):
            ax.set_title(a.panel_title[i], fontsize=10)
        if a.ylim:
            ax.set_ylim(*a.ylim[i if len(a.ylim) > 1 else 0])
        if a.xlim:
            ax.set_xlim(*a.xlim)
        ax.set_ylabel("normal contact force (N)")
        ax.grid(True, linewidth=0.3)
        ax.legend(loc="center right", fontsize=8)
    axes[-1, 0].set_xlabel("time (s)")
    if a.title:
        fig.suptitle(a.title, fontsize=11)
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)


if __name__ == "__main__":
    main()
