#!/usr/bin/python3
"""The thesis's noisy claims over seed ensembles (docs/thesis.md, "Noisy claims over seeds").

Runs every noisy thesis scenario with `racsim run --seeds N`, prints the markdown table of
docs/thesis.md (P(diverged) with its Wilson 95 % interval, the divergence times, the metric
quantiles) and draws the figure: P(diverged) per scenario with its interval, and each
scenario's max |u| and max |e| over its members.

    /usr/bin/python3 scripts/thesis_ensembles.py --seeds 100 [-o FIG.png] [--dpi 110]   # default RUNS/thesis_ensembles.png

The figure's legends sit below its panels, off the data; units are shown by racsim.display.
"""
import argparse
import json
import os
import subprocess
import sys
import time

import _racsim_path  # noqa: F401 (the racsim package: installed, else the source tree's python/)
import h5py
import numpy as np
import matplotlib
import matplotlib.ticker
from racsim.display import add_dpi_option, axis_label

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

NOISE = "noise={type: uniform, q: 5e-4, qd: 5e-4, seed: 1}"
# (label, scenario, extra --set overrides)
CASES = [
    ("ch4 previous, P1 = 100", "ch4_previous", []),
    ("ch4 previous, P1 = 50", "ch4_previous_P50", []),
    ("ch4 present, P1 = 800", "ch4_present", []),
    ("ch4 present, P1 = 50, P2 = 0.02", "ch4_present_P50", []),
    ("ch4 improved (4.4.19)", "ch4_improved_abs", []),
    ("ch4 improved (4.4.20)", "ch4_improved_pos", []),
    ("ch5 PD, noise", "ch5_pd_noise", []),
    ("ch5 present, noise", "ch5_present_noise", []),
    ("ch6 case A searched, noise", "ch6_case_a_tuned_noise", []),
    ("ch6 case B searched, noise", "ch6_case_b_tuned_noise", []),
]


def run(racsim, scenario, seeds, out, sets, jobs):
    cmd = [racsim, "run", scenario, "--seeds", str(seeds), "-j", str(jobs), "--json", "--no-expect", "-o", out]
    for s in sets:
        cmd += ["--set", s]
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode not in (0, 3):
        sys.exit(f"{' '.join(cmd)}: exit {p.returncode}\n{p.stderr}")
    return json.loads(p.stdout), time.time() - t0


def members(path):
    with h5py.File(path) as f:
        status = np.array([s.decode() if isinstance(s, bytes) else s for s in f["runs/status"][:]])
        p = {"p_diverged": float(f["points/p_diverged"][0]),
             "p_diverged_interval": [float(f["points/p_diverged_lo"][0]), float(f["points/p_diverged_hi"][0])]}
        return p, status, f["runs/max_abs_u"][:], f["runs/max_abs_e"][:], f["runs/diverged_time"][:]


def fmt(x, d=3):
    if x is None or (isinstance(x, float) and not np.isfinite(x)):
        return "–" if x is None or np.isnan(x) else "∞"
    return f"{x:.{d}g}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--racsim", default="build/racsim")
    ap.add_argument("--seeds", type=int, default=100)
    ap.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--runs", default="build/thesis_ensembles", help="folder of the ensemble summaries")
    ap.add_argument("-o", "--output", help="the figure (default: RUNS/thesis_ensembles.png; docs/figures only when "
                    "asked: scripts/make_figures.sh thesis)")
    ap.add_argument("--extra", action="store_true", help="also the ch. 6 cases at noise 2e-3 (table only)")
    ap.add_argument("--plot-only", action="store_true", help="draw from the summaries in --runs, run nothing")
    add_dpi_option(ap, 110)
    a = ap.parse_args()
    os.makedirs(a.runs, exist_ok=True)
    a.output = a.output or os.path.join(a.runs, "thesis_ensembles.png")
    rows = []
    cases = CASES + ([("ch6 case A searched, noise 2e-3", "ch6_case_a_tuned_noise", ["noise.q=2e-3", "noise.qd=2e-3"]),
                      ("ch6 case B searched, noise 2e-3", "ch6_case_b_tuned_noise", ["noise.q=2e-3", "noise.qd=2e-3"])]
                     if a.extra else [])
    for label, name, sets in cases:
        out = os.path.join(a.runs, name + ("_2e-3" if sets else "") + "_seeds.h5")
        if a.plot_only:
            p, status, u, e, td = members(out)
            rows.append((label, name, p, status, u, e, td))
            continue
        j, dt = run(a.racsim, f"scenarios/thesis/{name}.yaml", a.seeds, out, sets, a.jobs)
        _, status, u, e, td = members(out)
        rows.append((label, name, j, status, u, e, td))
        print(f"{name}: {j['diverged']}/{j['completed'] + j['diverged']} diverged, {dt:.1f} s", file=sys.stderr)
    if not a.plot_only:
        table(rows, a.seeds)
    plot(rows, a.seeds, a.output, a.dpi)


def table(rows, seeds):
    print(f"| case ({seeds} seeds) | diverged | P(diverged), Wilson 95 % | divergence time min / median / max (s) "
          "| max \\|u\\| q05 / q50 / q95 (N·m), completed | max \\|e\\| q50 / max (mrad), completed "
          "| clipped q50 / max (%) | expect |")
    print("|---|---|---|---|---|---|---|---|")
    for label, name, j, status, u, e, td in rows:
        n = j["completed"] + j["diverged"]
        div = td[status == "diverged"]
        tdt = f"{div.min():.3g} / {np.median(div):.3g} / {div.max():.3g}" if div.size else "–"
        if j["completed"]:
            uq = " ; ".join(f"{fmt(j['q05']['max_abs_u'][k], 4)} / {fmt(j['q50']['max_abs_u'][k], 4)} / "
                            f"{fmt(j['q95']['max_abs_u'][k], 4)}" for k in range(2))
            eq = " ; ".join(f"{1e3 * j['q50']['max_abs_e'][k]:.3g} / {1e3 * j['max']['max_abs_e'][k]:.3g}"
                            for k in range(2))
            sq = f"{100 * j['q50']['saturated']:.3g} / {100 * j['max']['saturated']:.3g}"
        else:
            uq = eq = sq = "–"
        ok = "passes" if j["expect"] and j["expect"]["passed"] else ("fails" if j["expect"] else "–")
        print(f"| {label} (`{name}`) | {j['diverged']} of {n} | {fmt(j['p_diverged'])} "
              f"[{j['p_diverged_interval'][0]:.3f}, {j['p_diverged_interval'][1]:.3f}] | {tdt} | {uq} | {eq} | {sq} | {ok} |")



def plot(rows, seeds, output, dpi=110):
    rows = [r for r in rows if "2e-3" not in r[0]]  # the figure: the scenarios as shipped
    fig, ax = plt.subplots(1, 3, figsize=(15, 5.6), gridspec_kw={"width_ratios": [1.1, 1, 1]})
    y = np.arange(len(rows))[::-1]
    for yi, (label, name, j, *_rest) in zip(y, rows):
        lo, hi = j["p_diverged_interval"]
        ax[0].plot([lo, hi], [yi, yi], "-", color="tab:blue", lw=3, solid_capstyle="butt")
        ax[0].plot([j["p_diverged"]], [yi], "o", color="black", ms=5)
    ax[0].set_yticks(y)
    ax[0].set_yticklabels([r[0] for r in rows], fontsize=8)
    ax[0].set_xlim(-0.02, 1.02)
    ax[0].set_xlabel("P(diverged)\ndot: estimate, bar: Wilson 95 % interval")
    ax[0].set_title(f"divergence over {seeds} seeds")
    ax[0].grid(axis="x", alpha=0.3)
    # max |u| and max |e| of the completed members, per joint (joint 1 circles, joint 2 crosses).
    panels = [(4, "max |u|", 1, "N*m", "ch. 6: actuator input ua, at its limit"),
              (5, "max |e|", 1e3, "mrad", "after metrics.settle_time")]
    for col, (k, what, scale, unit, note) in enumerate(panels, start=1):
        labelled = False
        for yi, r in zip(y, rows):
            status, vals = r[3], r[k]
            done = vals[status == "completed"]
            if not done.size:
                continue
            jit = (np.arange(done.shape[0]) % 9 - 4) * 0.025
            ax[col].plot(done[:, 0] * scale, yi + 0.15 + jit, "o", ms=2.5, mfc="none", color="tab:blue",
                         label=None if labelled else "joint 1")
            ax[col].plot(done[:, 1] * scale, yi - 0.15 + jit, "x", ms=2.5, color="tab:red",
                         label=None if labelled else "joint 2")
            labelled = True
        ax[col].set_yticks(y)
        ax[col].set_yticklabels([])
        ax[col].set_xscale("log")
        ax[col].set_xlabel(axis_label(what, unit) + f" of each completed member\n({note})")
        ax[col].set_title(f"{what}: one mark per member")
        lo, hi = ax[col].get_xlim()
        ax[col].set_xticks([t for t in (1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000) if lo <= t <= hi])
        ax[col].xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
        ax[col].xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax[col].grid(axis="x", which="both", alpha=0.3)
        ax[col].legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2, frameon=False)
    ax[1].set_title("max |u|: one mark per member\n(rows without marks: every member diverged)", fontsize=10)
    fig.tight_layout()
    fig.savefig(output, dpi=dpi, bbox_inches="tight")
    print(f"wrote {output}", file=sys.stderr)


if __name__ == "__main__":
    main()
