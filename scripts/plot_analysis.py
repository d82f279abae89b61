#!/usr/bin/python3
"""Plot critical values of racsim bound (measured, and predicted with --predict) against the
outer grid's key, log-log.

  /usr/bin/python3 scripts/plot_analysis.py -o crit.png \\
      --series 'ONSET.csv:predicted:predicted onset (frozen-time rho = 1)' \\
      --series 'ONSET.csv:critical:measured onset (max |u| > 2000 N*m)' ... \\
      [--title T] [--xscale 1e3] [--xlabel 'feedback period (ms)'] [--ylabel ...] [--dpi 120]

COLUMN is `critical` (the bisection over runs) or `predicted` (bound --predict). Predicted
series are dashed with filled markers, measured ones solid with open markers; colours go in
pairs in the order given (predicted, then its measurement). --legend outside puts the legend
beside the axes. Needs Debian's python3-matplotlib.
"""
import argparse
import csv
import math

import matplotlib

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
    ap.add_argument("--legend", default="lower left")
    ap.add_argument("--dpi", type=int, default=120)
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
        ax.loglog([v * a.xscale for v in x], y, label=label.replace("N*m", "N·m"), **style)
        if not ylabel:
            ylabel = f"critical {param.split('.')[-1]}" + (f" ({units.replace('*', '·')})" if units else "")
    xticks = sorted({v * a.xscale for spec in a.series for v in read(spec.split(":", 2)[0], "critical")[3]
                     if math.isfinite(v)})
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
