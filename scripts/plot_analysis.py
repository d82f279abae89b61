#!/usr/bin/python3
"""Plot the predicted critical values of racsim bound --predict beside the measured ones.

  /usr/bin/python3 scripts/plot_analysis.py ONSET.csv RUNAWAY.csv -o crit.png [--title T]

ONSET.csv: a bound --predict frozen run with an onset criterion (--u-max or --u-ratio);
RUNAWAY.csv: a bound --predict lyapunov run with the default (runaway) criterion. Both
over the same outer grid key (the x axis, log-log). Needs Debian's python3-matplotlib.
"""
import argparse
import csv
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    key = [k for k in rows[0].keys() if k not in ("index",) and not k.startswith(("grid_units",))][0]
    units = rows[0]["grid_units"]
    def num(s):
        try:
            v = float(s)
            return v if math.isfinite(v) else float("nan")
        except ValueError:
            return float("nan")
    x = [num(r[key]) for r in rows]
    return key, units, rows[0]["param"], rows[0]["param_units"], x, [num(r["critical"]) for r in rows], \
        [num(r["predicted"]) for r in rows]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("onset")
    ap.add_argument("runaway")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--title", default="")
    ap.add_argument("--xscale", type=float, default=1e3, help="multiply x by this (default 1e3: s -> ms)")
    ap.add_argument("--xlabel", default="feedback period (ms)")
    ap.add_argument("--dpi", type=int, default=120)
    a = ap.parse_args()
    key, _, param, punits, x, onset_m, onset_p = read(a.onset)
    _, _, _, _, x2, run_m, run_p = read(a.runaway)
    xs = [v * a.xscale for v in x]
    xs2 = [v * a.xscale for v in x2]
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.loglog(xs, onset_p, "o--", color="tab:blue", label="predicted onset: frozen-time ρ reaches 1")
    ax.loglog(xs, onset_m, "o-", color="tab:blue", mfc="white", label="measured onset: max |u| > 2000 N·m")
    ax.loglog(xs2, run_p, "s--", color="tab:red", label="predicted: Lyapunov λ* crosses 0")
    ax.loglog(xs2, run_m, "s-", color="tab:red", mfc="white", label="measured runaway: |e| > π")
    ax.set_xlabel(a.xlabel)
    ax.set_ylabel(f"critical {param.split('.')[-1]} ({punits.replace('*', '·')})")
    ax.grid(True, which="both", alpha=0.3)
    ax.set_title(a.title, fontsize=10)
    ax.legend(fontsize=8, loc="lower left", framealpha=0.9)
    fig.tight_layout()
    fig.savefig(a.output, dpi=a.dpi)
    print("wrote", a.output)


if __name__ == "__main__":
    main()
