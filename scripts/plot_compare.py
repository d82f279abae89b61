#!/usr/bin/python3
"""Compare racsim runs on one figure: a signal per joint (one panel each), one
line per run, as the thesis's figures do (e.g. Slotine-Li dashed, present solid).

usage: /usr/bin/python3 scripts/plot_compare.py RUN.h5[:LABEL[:STYLE]] ... -o FIG.png
           [--signal error/e] [--norm] [--deg] [--tmax T] [--title TEXT] [--ylim LO,HI] [--logy] [--dpi 100]

--signal   dataset to plot (default error/e); --norm plots its row norm in one
           panel (e.g. controller/feedforward/x_bar for |x_bar|); --deg shows
           radians in degrees. A diverged run is drawn up to its divergence and
           marked. The legend sits below the panels, off the data; units are the file's,
           shown by racsim.display ("N*m" as N·m). Needs Debian's python3-h5py and
           python3-matplotlib.
"""
import argparse
import sys

import _racsim_path  # noqa: F401 (the racsim package: installed, else the source tree's python/)
import h5py
import matplotlib
from racsim.display import add_dpi_option, axis_label

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+", help="FILE.h5[:label[:matplotlib style, e.g. --]]")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--signal", default="error/e")
    ap.add_argument("--norm", action="store_true")
    ap.add_argument("--deg", action="store_true")
    ap.add_argument("--tmax", type=float)
    ap.add_argument("--title", default="")
    ap.add_argument("--ylim", help="LO,HI for every panel (a diverging run would flatten the rest); a run "
                    "that leaves it is marked at the edge and its legend says when")
    ap.add_argument("--logy", action="store_true", help="logarithmic y axis")
    add_dpi_option(ap, 100)
    a = ap.parse_args(argv)

    runs = []
    for spec in a.runs:
        parts = spec.split(":")
        path, label = parts[0], parts[1] if len(parts) > 1 else parts[0]
        style = parts[2] if len(parts) > 2 else "-"
        with h5py.File(path, "r") as f:
            t = f["time"][:]
            if a.signal not in f:
                sys.exit("%s: no dataset %s" % (path, a.signal))
            d = f[a.signal][:]
            unit = text(f[a.signal].attrs.get("units", ""))
            mixed = "column_units" in f[a.signal].attrs  # columns in different units (x_bar)
            if mixed and not a.norm:
                sys.exit("%s: columns in different units; plot its --norm" % a.signal)
            status = text(f.attrs["status"])
            if status == "diverged":
                label += " (diverged at %.3g s)" % f.attrs["diverged_time"]
        if d.ndim == 1:
            d = d[:, None]
        if a.norm:
            d = np.linalg.norm(d, axis=1)[:, None]
        runs.append((t, d, label, style, status))

    scale = 180 / np.pi if a.deg else 1.0
    if a.deg:
        unit = unit.replace("rad", "deg")
    ncol = runs[0][1].shape[1]
    fig, ax = plt.subplots(ncol, 1, figsize=(9, 2.6 * ncol + 0.6), sharex=True, squeeze=False)
    ylim = [float(v) for v in a.ylim.split(",")] if a.ylim else None
    for t, d, label, style, status in runs:
        keep = t <= a.tmax if a.tmax else slice(None)
        tk, dk = t[keep], scale * d[keep]
        # --ylim never hides data unsaid: where a run leaves the axis, its legend says when, and a
        # triangle marks the exit at the edge.
        exits = []
        if ylim:
            for j in range(ncol):
                out = np.flatnonzero((dk[:, j] < ylim[0]) | (dk[:, j] > ylim[1]))
                if out.size:
                    exits.append((tk[out[0]], j, dk[out[0], j] > ylim[1]))
        if exits:
            first = min(exits)[0]
            if not (status == "diverged" and first >= 0.99 * tk[-1]):  # leaving as it diverges: said already
                label += " (leaves the axis at %.3g s)" % first
            print("plot_compare: %s leaves --ylim %s at t = %.4g s (marked)" % (label, a.ylim, first), file=sys.stderr)
        for j in range(ncol):
            line, = ax[j, 0].plot(tk, dk[:, j], style, lw=1.0, label=label)
            if status == "diverged":
                ax[j, 0].plot(tk[-1:], dk[-1:, j], "x", color=line.get_color())
            for te, je, above in exits:
                if je == j:
                    ax[j, 0].plot([te], [ylim[1] if above else ylim[0]], "^" if above else "v", ms=8,
                                  color=line.get_color(), clip_on=False, zorder=5)
    name = a.signal.split("/")[-1]
    for j in range(ncol):
        label = axis_label("|%s|" % name if a.norm else "%s%d" % (name, j + 1), unit, dimensionless="omit")
        if a.norm and mixed:  # the norm of numbers in their own (SI) units: a pure number
            label = "|%s|\n(norm of its SI numbers)" % name
        ax[j, 0].set_ylabel(label)
        ax[j, 0].grid(alpha=0.3)
        if ylim:
            ax[j, 0].set_ylim(*ylim)
        if a.logy:
            ax[j, 0].set_yscale("log")
    ax[-1, 0].set_xlabel("time (s)")
    # The legend below the panels, off the data (savefig's tight box takes it in).
    handles, labels = ax[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=2 if len(labels) > 1 else 1,
               fontsize="small", frameon=False)
    if a.title:
        fig.suptitle(a.title)
    fig.tight_layout()
    fig.savefig(a.output, dpi=a.dpi, bbox_inches="tight")
    print("wrote", a.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
