#!/usr/bin/python3
"""Plot racsim sweep and bound results.

  stability map:   /usr/bin/python3 scripts/plot_sweep.py SWEEP.h5 -o map.png
                       [--x PATH] [--y PATH] [--metric max_abs_e] [--logx] [--logy]
  critical curve:  /usr/bin/python3 scripts/plot_sweep.py --bound BOUND.csv [BOUND2.csv:label ...] -o crit.png
                       [--loglog [--fit-range LO,HI]]
  both:            [--dpi 100] [--title TEXT]

A map colours each run by the metric (log scale; the larger joint for per-joint
metrics) and marks diverged runs (x), failed and timed-out runs (square).
With one swept key it draws the metric against it; with none (racsim run --seeds N)
against the member. A critical curve plots the
critical value against the outer grid's key; --loglog also fits and prints
the slope, by least squares over every point or over the outer key's values in --fit-range
(the legend says which). Units are the files' (racsim.display: "N*m" as N·m). Reads the summary with the racsim Python package (racsim.read_sweep);
needs Debian's python3-pandas, python3-h5py and python3-matplotlib.
"""
import argparse
import csv
import os
import sys

import _racsim_path  # noqa: E402,F401 (the racsim package: installed, else the source tree's python/)
import racsim  # noqa: E402
from racsim.display import add_dpi_option, axis_label  # noqa: E402
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402


def stability_map(a):
    df = racsim.read_sweep(a.sweep)
    units = df.attrs["units"]
    paths = df.attrs["paths"]
    status = df["status"].to_numpy()
    per_joint = [c for c in df.columns if c.startswith(a.metric + "_") and c[len(a.metric) + 1:].isdigit()]
    if a.metric in df.columns:
        metric, unit = df[a.metric].to_numpy(dtype=float), units.get(a.metric, "")
    elif per_joint:  # a per-joint metric: the larger joint
        metric, unit = df[per_joint].to_numpy(dtype=float).max(axis=1), units.get(per_joint[0], "")
    else:
        sys.exit("no metric %s in %s" % (a.metric, a.sweep))
    vals, label = {}, {}
    for p in paths:
        if df[p].dtype.kind not in "fiu":
            sys.exit("%s is not numeric: cannot be an axis" % p)
        vals[p] = df[p].to_numpy()
        u = units.get(p, "")
        label[p] = axis_label(p, u, dimensionless="omit")  # a key without a unit (a gain) is shown as is
    if not paths:  # no swept key (racsim run --seeds N, a sweep of no --grid): the metric per run
        k = "member" if "member" in df.columns else "run"
        vals[k], label[k] = (df[k] if k in df.columns else df.index).to_numpy(), k
        paths = [k]
    x = a.x or paths[0]
    y = a.y or (paths[1] if len(paths) > 1 else None)
    ok = (status == "completed") & np.isfinite(metric) & (metric > 0)
    div = status == "diverged"
    bad = (status == "failed") | (status == "timed_out")
    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    markerscale = 1.0
    if y is None:
        ax.plot(vals[x][ok], metric[ok], "o-", label="completed")
        ax.plot(vals[x][div], np.full(div.sum(), np.nanmax(metric[ok]) if ok.any() else 1), "rx", ms=9,
                label="diverged")
        ax.set_yscale("log")
        ax.set_ylabel(axis_label(a.metric, unit))
    elif len(paths) > 2 or len(status) > 5000:
        small = cell_map(a, fig, ax, vals[x], vals[y], metric, ok, div, bad, unit, [p for p in paths if p not in (x, y)])
        markerscale = max(1.0, (60.0 / small) ** 0.5)  # the legend's markers legible
        ax.set_ylabel(label[y])
    else:
        sc = ax.scatter(vals[x][ok], vals[y][ok], c=metric[ok], cmap="viridis", s=90, marker="s",
                        norm=LogNorm() if ok.any() else None)
        if ok.any():
            fig.colorbar(sc, ax=ax, label=axis_label(a.metric, unit) + ", completed runs")
        ax.scatter(vals[x][div], vals[y][div], c="red", marker="x", s=70, label="diverged")
        ax.scatter(vals[x][bad], vals[y][bad], facecolors="none", edgecolors="k", marker="s", s=90,
                   label="failed / timed out")
        ax.set_ylabel(label[y])
        if a.logy:
            ax.set_yscale("log")
    if a.logx:
        ax.set_xscale("log")
    ax.set_xlabel(label[x])
    # Below the axes: a legend inside would hide runs.
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=3, fontsize="small", frameon=False,
              markerscale=markerscale)
    ax.grid(alpha=0.3)
    ax.set_title(a.title or "%d runs: %d completed, %d diverged" % (len(status), (status == "completed").sum(),
                                                                     div.sum()))
    fig.tight_layout()
    fig.savefig(a.output, dpi=a.dpi)


def fit_slope(xs, cs, fit_range):
    """The least-squares log-log slope of cs against xs over the finite positive points (with
    fit_range (LO, HI): those with LO <= x <= HI); None for fewer than two."""
    good = np.isfinite(cs) & (xs > 0) & (cs > 0)
    if fit_range:
        good &= (xs >= fit_range[0] * (1 - 1e-12)) & (xs <= fit_range[1] * (1 + 1e-12))
    if good.sum() < 2:
        return None
    return np.polyfit(np.log(xs[good]), np.log(cs[good]), 1)[0]


def cell_map(a, fig, ax, xs, ys, metric, ok, div, bad, unit, rest):
    """A map of many runs, or of more than two keys: one cell per (x, y) value pair, coloured by
    the largest metric of its completed runs over the other keys and seeds (the worst case), a
    cross where any of its runs diverged, a square where any failed. Runs on a full grid of
    (x, y) are drawn as an image (pcolormesh), any others as one marker per pair."""
    import pandas as pd
    cells = pd.DataFrame({"x": xs, "y": ys, "m": np.where(ok, metric, np.nan), "div": div, "bad": bad})
    g = cells.groupby(["x", "y"], sort=True).agg(m=("m", "max"), div=("div", "any"), bad=("bad", "any"))
    cx = g.index.get_level_values("x").to_numpy(dtype=float)
    cy = g.index.get_level_values("y").to_numpy(dtype=float)
    m, cdiv, cbad = g["m"].to_numpy(), g["div"].to_numpy(), g["bad"].to_numpy()
    good = np.isfinite(m) & (m > 0)
    ux, uy = np.unique(cx), np.unique(cy)
    norm = LogNorm(vmin=m[good].min(), vmax=m[good].max()) if good.any() else None
    over = "\nlargest over %s" % ", ".join(rest) if rest else "\nlargest over the seeds"
    if len(ux) * len(uy) == len(g) and len(ux) > 1 and len(uy) > 1:  # a full grid: an image
        grid = np.full((len(uy), len(ux)), np.nan)
        grid[np.searchsorted(uy, cy), np.searchsorted(ux, cx)] = np.where(good, m, np.nan)
        sc = ax.pcolormesh(ux, uy, np.ma.masked_invalid(grid), cmap="viridis", norm=norm, shading="nearest")
    else:
        sc = ax.scatter(cx[good], cy[good], c=m[good], cmap="viridis", s=20, marker="s", norm=norm)
    if good.any():
        fig.colorbar(sc, ax=ax, label="%s of the completed runs,%s" % (axis_label(a.metric, unit), over))
    small = max(4.0, 3000.0 / max(len(g), 1))  # markers that stay inside their cells
    ax.scatter(cx[cdiv], cy[cdiv], c="red", marker="x", s=small, linewidths=0.8, label="a run diverged")
    ax.scatter(cx[cbad], cy[cbad], facecolors="none", edgecolors="k", marker="s", s=small,
               label="a run failed / timed out")
    return small


def critical_curves(a):
    fig, ax = plt.subplots(figsize=(7.5, 5))
    searched, searched_units = "", ""
    for spec in a.bound:
        path, _, label = spec.partition(":")
        rows = list(csv.DictReader(open(path)))
        keys = [k for k in rows[0].keys() if k not in
                ("index", "grid_units", "param", "param_units", "critical", "bounded", "unbounded", "rising", "runs", "failed",
                 "note")]
        searched = rows[0].get("param", "")
        searched_units = rows[0].get("param_units", "")
        xk = keys[0] if keys else None
        xs = np.array([float(r[xk]) for r in rows]) if xk else np.zeros(len(rows))
        cs = np.array([float(r["critical"]) if r["critical"] else np.nan for r in rows])
        lo = np.array([float(r["bounded"]) if r["bounded"] else np.nan for r in rows])
        hi = np.array([float(r["unbounded"]) if r["unbounded"] else np.nan for r in rows])
        line, = ax.plot(xs, cs, "o-", label=label or path)
        ax.fill_between(xs, lo, hi, color=line.get_color(), alpha=0.2)
        xunit = a.xunits or (rows[0].get("grid_units") or "").split(";")[0]
        if a.loglog:
            fit = [float(v) for v in a.fit_range.split(",")] if a.fit_range else None
            slope = fit_slope(xs, cs, fit)
            if slope is not None:
                where = " over %g–%g %s" % (fit[0], fit[1], xunit) if fit else ""
                print("%s: log-log slope %.3f%s (least squares)" % (label or path, slope, where))
                line.set_label("%s (slope %s%s)" % (label or path, ("%.2f" % slope).replace("-", "−"), where))
        # The outer key with its unit (the CSV's grid_units; files from before it: --xunits).
        ax.set_xlabel(axis_label(xk or "", xunit, dimensionless="omit"))
    if a.loglog:
        ax.set_xscale("log")
        ax.set_yscale("log")
    # The searched key (from the CSV's param column; files from before it say only "critical value").
    ax.set_ylabel(axis_label("critical %s" % (searched or "value"), searched_units, dimensionless="omit"))
    ax.grid(alpha=0.3, which="both")
    # Below the axes: a legend inside would hide points.
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, fontsize="small", frameon=False)
    if a.title:
        ax.set_title(a.title)
    fig.tight_layout()
    fig.savefig(a.output, dpi=a.dpi)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("sweep", nargs="?", help="sweep summary HDF5")
    ap.add_argument("--bound", nargs="+", help="bound CSV files (FILE[:label])")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--x")
    ap.add_argument("--y")
    ap.add_argument("--metric", default="max_abs_e")
    ap.add_argument("--logx", action="store_true")
    ap.add_argument("--logy", action="store_true")
    ap.add_argument("--loglog", action="store_true")
    ap.add_argument("--fit-range", help="--bound --loglog: fit the slope over the outer key's values in LO,HI only")
    add_dpi_option(ap, 100)
    ap.add_argument("--title", default="")
    ap.add_argument("--xunits", default="", help="--bound: the outer key's unit, for a CSV without grid_units")
    a = ap.parse_args(argv)
    if a.bound:
        critical_curves(a)
    elif a.sweep:
        stability_map(a)
    else:
        ap.error("give a SWEEP.h5 or --bound BOUND.csv")
    print("wrote", a.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
