#!/usr/bin/python3
"""Plot critical values of racsim bound (measured, and predicted with --predict) against the
outer grid's key, log-log.

  /usr/bin/python3 scripts/plot_analysis.py -o crit.png \\
      --series 'ONSET.csv:predicted:predicted onset (frozen-time rho = 1)' \\
      --series 'ONSET.csv:critical:measured onset (max |u| > 2000 N*m)' ... \\
      [--title T] [--xscale 1e3] [--xlabel 'feedback period (ms)'] [--ylabel ...] [--dpi 120]
      [--linear] [--none-label TEXT]

COLUMN is `critical` (the bisection over runs) or `predicted` (bound --predict). Predicted
series are dashed with filled markers, measured ones solid with open markers; colours go in
pairs in the order given (predicted, then its measurement). The legend sits beside the axes,
off the data (--legend LOC: inside, at a matplotlib location). Units are the CSV's, shown by
racsim.display ("N*m" as N·m). --linear draws linear axes. Grid points where no series has a value (no
transition in [lo, hi]) are shaded, labelled --none-label (a \\n in it breaks the line). Needs Debian's python3-matplotlib.
"""
import argparse
import csv
import math

import _racsim_path  # noqa: F401 (the racsim package: installed, else the source tree's python/)
import matplotlib
from racsim.display import add_dpi_option, axis_label, unit_text

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def num(s):
    try:
        v = float(s)
        return v if math.isfinite(v) else float("nan")
    except ValueError:
        return float("nan")


def read(path, column):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{path}: no rows")
    key = list(rows[0].keys())[1]  # index, then the outer grid's key
    return key, rows[0]["param"], rows[0]["param_units"], [num(r[key]) for r in rows], [num(r[column]) for r in rows]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--series", action="append", required=True, help="CSV:COLUMN:LABEL")
    ap.add_argument("--title", default="")
    ap.add_argument("--xscale", type=float, default=1e3, help="multiply x by this (default 1e3: s -> ms)")
    ap.add_argument("--xlabel", default="period (ms)")
    ap.add_argument("--ylabel", default="")
    ap.add_argument("--legend", default="outside", help="outside (default: beside the axes) or a matplotlib location")
    add_dpi_option(ap, 120)
    ap.add_argument("--linear", action="store_true", help="linear axes (default log-log)")
    ap.add_argument("--none-label", default="no transition in [lo, hi]")
    a = ap.parse_args()
    outside = a.legend == "outside"
    fig, ax = plt.subplots(figsize=(9.2, 4.4) if outside else (6.4, 4.4))
    colours = ["tab:blue", "tab:red", "tab:green", "tab:purple"]
    ylabel = a.ylabel
    for i, spec in enumerate(a.series):
        path, column, label = spec.split(":", 2)
        _, param, units, x, y = read(path, column)
        c = colours[(i // 2) % len(colours)]
        marker = "os^D"[(i // 2) % 4]
        style = dict(color=c, ls="--", marker=marker) if column == "predicted" else \
            dict(color=c, ls="-", marker=marker, mfc="white")
        draw = ax.plot if a.linear else ax.loglog
        draw([v * a.xscale for v in x], y, label=label.replace("N*m", unit_text("N*m")), **style)
        if not ylabel:
            ylabel = axis_label(f"critical {param.split('.')[-1]}", units, dimensionless="omit")
    xticks = sorted({v * a.xscale for spec in a.series for v in read(spec.split(":", 2)[0], "critical")[3]
                     if math.isfinite(v)})
    # Grid points where no series found a transition: shaded, so that "none" is seen, not missed.
    values = {}
    for spec in a.series:
        path, column, _ = spec.split(":", 2)
        _, _, _, x, y = read(path, column)
        for xv, yv in zip(x, y):
            values.setdefault(xv * a.xscale, []).append(yv)
    empty = sorted(xv for xv, ys in values.items() if all(not math.isfinite(v) for v in ys))
    if empty:
        step = (xticks[-1] - xticks[0]) / max(len(xticks) - 1, 1) / 2
        ax.axvspan(empty[0] - step, empty[-1] + step, color="0.85", zorder=0, label=a.none_label.replace("\\n", "\n"))
    ax.set_xticks(xticks)
    ax.set_xticklabels([f"{v:g}" for v in xticks])
    ax.minorticks_off()
    ax.set_xlabel(a.xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", alpha=0.3)
    ax.set_title(a.title, fontsize=10)
    if outside:
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), framealpha=0.9)
    else:
        ax.legend(fontsize=8, loc=a.legend, framealpha=0.9)
    fig.tight_layout()
    fig.savefig(a.output, dpi=a.dpi)
    print("wrote", a.output)


if __name__ == "__main__":
    main()
