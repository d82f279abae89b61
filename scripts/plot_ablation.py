#!/usr/bin/python3
"""Plots and tabulates a `racsim ablate` table (docs/design.md).

    /usr/bin/python3 scripts/plot_ablation.py ABLATE.csv -o FIGURE.png [--title TITLE] [--dpi 110]

Left: max |e|, RMS e and RMS u of each variant relative to the full law (log
scale; a variant that diverged or was refused is marked at the left edge).
Right: the CPU time each variant saves per control step against the full law
(whole runs, interleaved with the full law's: the median over the repeats, the
bar its 90 % bootstrap interval); a saving within the resolution (the full law
against itself, the grey band) is drawn as "unresolved", never as a number.
Prints the table as Markdown. The variants are named as in the CSV (the blocks
as in the run file: adaptive_feedback_1).
"""
import argparse
import csv
import math

import _racsim_path  # noqa: F401 (the racsim package: installed, else the source tree's python/)
import matplotlib
from racsim.display import add_dpi_option

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def number(s):
    return float(s) if s not in ("", None) else math.nan


def us(s):
    return f"{1e6 * s:.2g}" if abs(1e6 * s) < 0.1 else f"{1e6 * s:.2f}"


def timing_text(r):
    """The saving per control step as the table shows it: a number only when resolved."""
    res = number(r.get("resolution_s_per_step"))
    if math.isnan(number(r.get("run_s_per_step"))):
        return "–"
    if r["table"] == "full":
        return f"reference: {us(number(r['run_s_per_step']))} µs per step"
    if r.get("saved_resolved") != "1":
        return f"< {us(res)} (unresolved)"
    return (f"{us(number(r['saved_s_per_step_median']))} [{us(number(r['saved_s_per_step_lo']))}, "
            f"{us(number(r['saved_s_per_step_hi']))}]")


def shown_rows(rows):
    """The variants drawn and tabulated: full, each single removal, each elimination step."""
    shown = [r for r in rows if r["table"] in ("full", "single")]
    steps = [r for r in rows if r["table"] == "elimination"]
    return shown + [dict(r, variant="elim. " + str(i + 1) + ": " + r["variant"]) for i, r in enumerate(steps)]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--title", default="")
    add_dpi_option(ap, 110)
    a = ap.parse_args(argv)
    rows = list(csv.DictReader(open(a.csv)))
    full = next(r for r in rows if r["table"] == "full")
    shown = shown_rows(rows)

    # The table.
    print("| variant | status | max \\|e\\| (mrad) | RMS e (mrad) | RMS u (N·m) | objective / full "
          "| CPU time saved per control step (µs), median [90 % interval] |")
    print("|---|---|---|---|---|---|---|")
    for r in shown:
        done = r["status"] == "completed"
        status = r["status"] if r["status"] != "refused" else "refused: " + r["reason"].split(": ")[-1]
        if r["status"] == "diverged":
            status += f" ({r['reason']})"
        status = status.replace("|", "\\|")  # a Markdown cell
        cells = [f"{1e3 * number(r['max_abs_e']):.3g}", f"{1e3 * number(r['rms_e']):.3g}", f"{number(r['rms_u']):.4g}",
                 f"{number(r['objective_ratio']):.3g}"] if done else ["–"] * 4
        print(f"| {r['variant']} | {status} | " + " | ".join(cells) + f" | {timing_text(r)} |")

    # The figure.
    names = [r["variant"] for r in shown]
    y = list(range(len(shown)))[::-1]
    fig, (ax, at) = plt.subplots(1, 2, figsize=(11, 0.42 * len(shown) + 2.2), sharey=True,
                                 gridspec_kw={"width_ratios": [2.2, 1]})
    styles = [("max_abs_e", "max |e|", "tab:blue", "o"), ("rms_e", "RMS e", "tab:orange", "s"),
              ("rms_u", "RMS u", "tab:green", "^")]
    lo = 1.0
    for key, label, color, marker in styles:
        xs, ys = [], []
        for yi, r in zip(y, shown):
            if r["status"] == "completed":
                xs.append(number(r[key]) / number(full[key]))
                ys.append(yi)
        lo = min([lo] + xs)
        ax.scatter(xs, ys, label=label, color=color, marker=marker, s=36, zorder=3)
    left = lo / 1.6
    for yi, r in zip(y, shown):
        if r["status"] != "completed":
            ax.text(left * 1.05, yi, r["status"], va="center", fontsize=8, color="tab:red")
    ax.set_xscale("log")
    ax.set_xlim(left=left)
    ax.axvline(1.0, color="0.4", lw=0.8, ls="--")
    ax.set_yticks(y)
    ax.set_yticklabels(names, fontsize=8)
    ax.set_xlabel("relative to the full law (1 = same), log scale")
    ax.grid(True, axis="x", which="both", alpha=0.3)
    # Below the axes: inside, the legend would sit on the variants' marks.
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=3, fontsize=8, frameon=False)
    res = number(full.get("resolution_s_per_step"))
    if not math.isnan(res):
        at.axvspan(-1e6 * res, 1e6 * res, color="0.85", zorder=0, label="within the resolution (%s µs)" % us(res))
    drawn = False
    for yi, r in zip(y, shown):
        if r["table"] == "full" or math.isnan(number(r.get("run_s_per_step"))):
            continue
        if r.get("saved_resolved") == "1":
            t = number(r["saved_s_per_step_median"])
            lo_t, hi_t = number(r["saved_s_per_step_lo"]), number(r["saved_s_per_step_hi"])
            at.errorbar([1e6 * t], [yi], xerr=[[1e6 * (t - lo_t)], [1e6 * (hi_t - t)]], fmt="D", color="tab:purple",
                        ecolor="0.5", capsize=3, ms=5, label=None if drawn else "median over the repeats; bar: its 90 % bootstrap interval")
            drawn = True
        else:
            at.text(0, yi, f"< {us(res)} µs: unresolved", ha="center", va="center", fontsize=7.5, color="0.3",
                    bbox=dict(facecolor="white", edgecolor="none", alpha=0.8, pad=0.5))
    at.axvline(0, color="0.4", lw=0.8)
    at.set_xlabel("CPU time saved per control step (µs)\nagainst the full law (%s µs per step)"
                  % us(number(full.get("run_s_per_step"))))
    if not math.isnan(res):
        span = max([1e6 * abs(number(r.get(k))) for r in shown for k in ("saved_s_per_step_lo", "saved_s_per_step_hi")
                    if not math.isnan(number(r.get(k)))] + [2e6 * res])
        at.set_xlim(-1.15 * span, 1.15 * span)
    at.grid(True, axis="x", alpha=0.3)
    at.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), fontsize=8, frameon=False)
    if a.title:
        fig.suptitle(a.title, fontsize=10)
    fig.tight_layout()
    fig.savefig(a.output, dpi=a.dpi, bbox_inches="tight")


if __name__ == "__main__":
    main()
