#!/usr/bin/python3
"""Plots and tabulates a `racsim ablate` table (docs/design.md).

    /usr/bin/python3 scripts/plot_ablation.py ABLATE.csv -o FIGURE.png [--title TITLE]

Left: max |e|, RMS e and RMS u of each variant relative to the full law (log
scale; a variant that diverged or was refused is marked at the left edge).
Right: the controller's CPU time per control step (median of the timing
runs, the bar from the fastest to the slowest). Prints the table as Markdown.
"""
import argparse
import csv
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def number(s):
    return float(s) if s not in ("", None) else math.nan


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    rows = list(csv.DictReader(open(a.csv)))
    full = next(r for r in rows if r["table"] == "full")
    shown = [r for r in rows if r["table"] in ("full", "single")]
    steps = [r for r in rows if r["table"] == "elimination"]
    shown += [dict(r, variant="elim. " + str(i + 1) + ": " + r["variant"]) for i, r in enumerate(steps)]

    # The table.
    print("| variant | status | max \\|e\\| (mrad) | RMS e (mrad) | RMS u (N·m) | objective / full | controller µs/step, median [range] |")
    print("|---|---|---|---|---|---|---|")
    for r in shown:
        done = r["status"] == "completed"
        t = number(r["controller_s_per_step_median"])
        timing = (f"{1e6 * t:.2f} [{1e6 * number(r['controller_s_per_step_min']):.2f}, "
                  f"{1e6 * number(r['controller_s_per_step_max']):.2f}]") if not math.isnan(t) else "–"
        status = r["status"] if r["status"] != "refused" else "refused: " + r["reason"].split(": ")[-1]
        if r["status"] == "diverged":
            status += f" ({r['reason']})"
        cells = [f"{1e3 * number(r['max_abs_e']):.3g}", f"{1e3 * number(r['rms_e']):.3g}", f"{number(r['rms_u']):.4g}",
                 f"{number(r['objective_ratio']):.3g}"] if done else ["–"] * 4
        print(f"| {r['variant']} | {status} | " + " | ".join(cells) + f" | {timing} |")

    # The figure.
    names = [r["variant"] for r in shown]
    y = list(range(len(shown)))[::-1]
    fig, (ax, at) = plt.subplots(1, 2, figsize=(11, 0.42 * len(shown) + 1.8), sharey=True,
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
    ax.legend(loc="lower right", fontsize=8)
    for yi, r in zip(y, shown):
        t = number(r["controller_s_per_step_median"])
        if math.isnan(t):
            continue
        lo_t, hi_t = number(r["controller_s_per_step_min"]), number(r["controller_s_per_step_max"])
        at.errorbar([1e6 * t], [yi], xerr=[[1e6 * (t - lo_t)], [1e6 * (hi_t - t)]], fmt="D", color="tab:purple",
                    ecolor="0.5", capsize=3, ms=5)
    at.set_xlabel("controller CPU time per control step (µs)\nmedian; bar: fastest to slowest run")
    at.set_xlim(left=0)
    at.grid(True, axis="x", alpha=0.3)
    if a.title:
        fig.suptitle(a.title, fontsize=10)
    fig.tight_layout()
    fig.savefig(a.output, dpi=110, bbox_inches="tight")


if __name__ == "__main__":
    main()
