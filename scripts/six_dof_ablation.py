#!/usr/bin/python3
"""Which compensators of the centralized chapter 4 scheme can be removed on six joints?

    /usr/bin/python3 scripts/six_dof_ablation.py [--racsim build/racsim] [--out docs] [--dpi 110]
    /usr/bin/python3 scripts/six_dof_ablation.py --plot-only docs/six_dof/ablation.csv -o FIG.png

Runs scenarios/serial/puma560_robust.yaml (the PUMA 560, the chapter 4 present
scheme) in full and with each block removed in turn -- the adaptive feedback
K3 Y_f h, the model feedback rho M y, the adaptation (the model frozen at x_bar(0)),
each part of the model W x_bar (inertia M a, Coriolis and centripetal C v,
gravity g, friction f), the whole model (the chapter 5 scheme), the PD feedback
K1 y -- without and with the thesis's sensor noise (uniform, 5e-4 on q and q').
Writes OUT/six_dof/ablation.csv, the figure OUT/figures/six_dof_ablation.png and
prints the tables of docs/six_dof.md: max |e| and RMS u per joint, and their
ratios to the full scheme. --plot-only draws the figure from such a CSV and runs nothing.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import _racsim_path  # noqa: E402,F401 (the racsim package: installed, else the source tree's python/)
from racsim.display import add_dpi_option, axis_label  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # the repository, whatever the working folder
SCENARIO = os.path.join(ROOT, "scenarios/serial/puma560_robust.yaml")
ALL = ["inertia", "coriolis", "gravity", "friction"]

VARIANTS = [  # (name, what is removed, --set overrides)
    ("full", "nothing (the chapter 4 present scheme)", []),
    ("-adaptive_feedback_1", "the adaptive feedback block K3 Y_f h",
     ["controller.adaptive_feedback=[]"]),
    ("-rho", "the model feedback rho M y (rho = 0)", ["controller.feedforward.rho=0"]),
    ("-adaptation", "the adaptation: the model held at x_bar(0) (1/2, 1/4, ... of true)", ["controller.adaptation.P=0"]),
    ("-inertia", "the inertia compensation M a (and with it rho M y)",
     ["controller.feedforward.compensate=[coriolis, gravity, friction]"]),
    ("-coriolis", "the Coriolis and centripetal compensation C v",
     ["controller.feedforward.compensate=[inertia, gravity, friction]"]),
    ("-gravity", "the gravity compensation g", ["controller.feedforward.compensate=[inertia, coriolis, friction]"]),
    ("-friction", "the friction compensation f (viscous, Coulomb)",
     ["controller.feedforward.compensate=[inertia, coriolis, gravity]"]),
    ("-model", "the whole model W x_bar (the chapter 5 decentralized scheme)",
     ["controller.scheme=decentralized"]),
    ("-feedback", "the PD feedback K1 y", ["controller.feedback.K1=0"]),
]

NOISE = ["noise={type: uniform, q: 5e-4, qd: 5e-4, seed: 1}"]


def run(racsim, sets, out):
    cmd = [racsim, "run", SCENARIO, "-q", "--json", "-o", out, "--set", "expect={}"]
    for s in sets:
        cmd += ["--set", s]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode not in (0, 3):
        sys.exit(f"six_dof_ablation: {' '.join(cmd)} failed:\n{p.stderr}")
    summary = json.loads(p.stdout)
    with h5py.File(out) as f:
        u = f["input/u"][()]
        rms_u = np.sqrt(np.mean(u ** 2, axis=0))
    return summary, rms_u


def decentralized_sets(sets):
    # The chapter 5 scheme keeps the feedback and the adaptive feedback of the full scheme.
    if sets == ["controller.scheme=decentralized"]:
        return ["controller={scheme: decentralized, lambda: 20, tasks: {feedback: {period: 0.001}}, "
                "feedback: {K1: [240, 400, 90, 12, 10, 12]}, "
                "adaptive_feedback: [{Pf: 20, K3: [400, 600, 150, 30, 30, 30], P4: 0.5}]}"]
    return sets


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--racsim", default=os.path.join(ROOT, "build/racsim"))
    ap.add_argument("--out", default=os.path.join(ROOT, "docs"), help="folder for six_dof/ablation.csv and "
                    "figures/six_dof_ablation.png (default: the repository's docs/)")
    ap.add_argument("--plot-only", metavar="CSV", help="draw the figure from this ablation.csv; run nothing")
    ap.add_argument("-o", "--output", help="the figure (default: OUT/figures/six_dof_ablation.png)")
    add_dpi_option(ap, 110)
    a = ap.parse_args()
    output = a.output or os.path.join(a.out, "figures", "six_dof_ablation.png")
    if a.plot_only:
        figure(read_rows(a.plot_only), output, a.dpi)
        return
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for noise in (False, True):
            for name, what, sets in VARIANTS:
                sets = decentralized_sets(sets) + (NOISE if noise else [])
                summary, rms_u = run(a.racsim, sets, os.path.join(tmp, "run.h5"))
                rows.append({"variant": name, "removed": what, "noise": noise, "status": summary["status"],
                             "diverged_time": summary["diverged_time"], "max_abs_e": summary["max_abs_e"],
                             "rms_u": list(rms_u)})
                print(f"{'noise' if noise else 'clean'} {name:20s} {summary['status']:9s} "
                      f"max|e| mrad {np.round(np.array(summary['max_abs_e']) * 1e3, 2)}", file=sys.stderr)
                # A part of the model removed and the loop diverges: is it the adaptation's gain? Again at P = 20.
                if summary["status"] != "completed" and name not in ("-feedback",):
                    summary, rms_u = run(a.racsim, sets + ["controller.adaptation.P=20"], os.path.join(tmp, "run.h5"))
                    rows.append({"variant": name + "@P20", "removed": what + ", adaptation gain P = 20",
                                 "noise": noise, "status": summary["status"],
                                 "diverged_time": summary["diverged_time"], "max_abs_e": summary["max_abs_e"],
                                 "rms_u": list(rms_u)})
    os.makedirs(os.path.join(a.out, "six_dof"), exist_ok=True)
    with open(os.path.join(a.out, "six_dof", "ablation.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["variant", "noise", "status", "diverged_time"] + [f"max_abs_e_{j} [rad]" for j in range(1, 7)] +
                   [f"rms_u_{j} [N*m]" for j in range(1, 7)])
        for r in rows:
            w.writerow([r["variant"], int(r["noise"]), r["status"], r["diverged_time"] if r["diverged_time"] else ""] +
                       [repr(x) for x in r["max_abs_e"]] + [repr(float(x)) for x in r["rms_u"]])
    figure(rows, output, a.dpi)
    tables(rows)


def read_rows(path):
    """The rows of an ablation.csv this script wrote (what the figure needs)."""
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            rows.append({"variant": r["variant"], "noise": r["noise"] == "1", "status": r["status"],
                         "diverged_time": float(r["diverged_time"]) if r["diverged_time"] else None,
                         "max_abs_e": [float(r[f"max_abs_e_{j} [rad]"]) for j in range(1, 7)],
                         "rms_u": [float(r[f"rms_u_{j} [N*m]"]) for j in range(1, 7)]})
    return rows


def tables(rows):
    for noise in (False, True):
        full = next(r for r in rows if r["variant"] == "full" and r["noise"] == noise)
        print(f"\n### {'With sensor noise (uniform, 5e-4 rad and rad/s)' if noise else 'Without noise'}\n")
        print("| removed | status | max \\|e\\| per joint (mrad) | worst max \\|e\\| / full | RMS u per joint (N·m) "
              "| RMS u / full (joints 1-3, 4-6) |")
        print("|---|---|---|---|---|---|")
        for r in (r for r in rows if r["noise"] == noise):
            e = np.array(r["max_abs_e"]) * 1e3
            u = np.array(r["rms_u"])
            ratio_e = np.max(np.array(r["max_abs_e"]) / np.array(full["max_abs_e"]))
            ru = u / np.array(full["rms_u"])
            status = r["status"] + (f" at {r['diverged_time']:.3g} s" if r["diverged_time"] else "")
            print(f"| {r['removed']} | {status} | {', '.join(f'{x:.3g}' for x in e)} | {ratio_e:.3g} | "
                  f"{', '.join(f'{x:.3g}' for x in u)} | {np.mean(ru[:3]):.3g}, {np.mean(ru[3:]):.3g} |")


def figure(rows, path, dpi=110):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    names = [v[0] for v in VARIANTS]
    fig, axes = plt.subplots(2, 1, figsize=(10, 7.5), sharex=True)
    width = 0.13
    x = np.arange(len(names))
    colors = plt.cm.tab10(np.arange(6))
    for ax, noise in zip(axes, (False, True)):
        sel = [next(r for r in rows if r["variant"] == n and r["noise"] == noise) for n in names]
        for j in range(6):
            # A diverged run's error past the divergence limit (|e| > pi rad) is the burst, not a
            # tracking error: its bar stops at the limit (the tables give the value).
            vals = [min(r["max_abs_e"][j] * 1e3, 1e3 * np.pi) for r in sel]
            ax.bar(x + (j - 2.5) * width, vals, width, color=colors[j], label=f"joint {j + 1}",
                   hatch="//" if j >= 3 else None, edgecolor="white", linewidth=0.3)
        for i, r in enumerate(sel):
            if r["status"] != "completed":
                ax.text(i, 9e3, f"diverged at {r['diverged_time']:.2g} s", ha="center", va="top", fontsize=7.5,
                        bbox=dict(facecolor="white", edgecolor="none", pad=1.0))
        ax.set_yscale("log")
        ax.set_ylim(0.1, 1e4)
        ax.axhline(1e3 * np.pi, color="0.4", linestyle=":", linewidth=0.8)
        ax.set_ylabel(axis_label("max |e|", "mrad"))
        ax.set_title("without sensor noise" if not noise else "with sensor noise (uniform, 5e-4 rad, rad/s)",
                     fontsize=10)
        ax.grid(axis="y", alpha=0.3)
    handles, leg = axes[0].get_legend_handles_labels()
    handles.append(plt.Line2D([], [], color="0.4", linestyle=":", linewidth=0.8))
    leg.append("divergence limit π rad (bars stop there)")
    fig.legend(handles, leg, ncol=7, fontsize=8, loc="upper center", bbox_to_anchor=(0.5, 0.962))
    axes[1].set_xticks(x)
    labels = {"full": "full scheme", "-adaptive_feedback_1": "without K3 Y_f h", "-rho": "without ρ M y",
              "-adaptation": "without adaptation", "-inertia": "without M a", "-coriolis": "without C v",
              "-gravity": "without g", "-friction": "without friction", "-model": "without W x̄ (ch. 5)",
              "-feedback": "without K1 y"}
    axes[1].set_xticklabels([labels[n] for n in names], rotation=30, ha="right", fontsize=9)
    fig.suptitle("PUMA 560, chapter 4 present scheme: each block removed in turn (10 s, 2 kg payload on [2, 5) s)")
    fig.tight_layout(rect=(0, 0, 1, 0.945))
    os.makedirs(os.path.dirname(path), exist_ok=True)
    fig.savefig(path, dpi=dpi)


if __name__ == "__main__":
    main()
