#!/usr/bin/python3
"""Plot critical values of racsim bound (measured, and predicted with --predict) against the
outer grid's key, log-log.

  /usr/bin/python3 scripts/plot_analysis.py -o crit.png \\
      --series 'ONSET.csv:predicted:predicted onset (frozen-time rho = 1)' \\
      --series 'ONSET.csv:critical:measured onset (max |u| > 2000 N*m)' ... \\
      [--title T] [--xscale 1e3] [--xlabel 'feedback period (ms)'] [--ylabel ...] [--dpi 120]

COLUMN is `critical` (the bisection over runs) or `predicted` (bound --predict). Series are
drawn in order: odd ones dashed with filled markers (predictions, by convention: give them
first), even ones solid with open markers, colours in pairs. Needs Debian's python3-matplotlib.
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
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    colours = ["tab:blue", "tab:red", "tab:green", "tab:purple"]
    ylabel = a.ylabel
    for i, spec in enumerate(a.series):
        path, column, label = spec.split(":", 2)
        _, param, units, x, y = read(path, column)
        c = colours[(i // 2) % len(colours)]
        style = dict(color=c, ls="--", marker="o" if i % 4 < 2 else "s") if i % 2 == 0 else \
            dict(color=c, ls="-", marker="o" if i % 4 < 2 else "s", mfc="white")
        ax.loglog([v * a.xscale for v in x], y, label=label.replace("N*m", "N·m"), **style)
        if not ylabel:
            ylabel = f"critical {param.split('.')[-1]}" + (f" ({units.replace('*', '·')})" if units else "")
    ax.set_xlabel(a.xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", alpha=0.3)
    ax.set_title(a.title, fontsize=10)
    ax.legend(fontsize=8, loc=a.legend, framealpha=0.9)
    fig.tight_layout()
    fig.savefig(a.output, dpi=a.dpi)
    print("wrote", a.output)


if __name__ == "__main__":
    main()
