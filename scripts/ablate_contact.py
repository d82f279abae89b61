#!/usr/bin/python3
"""The contact figures of every variant of a `racsim ablate` (docs/contact.md, "Ablation of the
adaptive hybrid law"), and the figure of the most telling ones.

    /usr/bin/python3 scripts/ablate_contact.py SCENARIO --dir OUT --target 20 --window 2.5 5 \\
        --impact 2 2.5 [--set K=V ...] [--figure FIG.png --show full,-stiffness_estimate,...]

`racsim ablate SCENARIO --repeats 0 --json` names the blocks and gives each variant's joint metrics;
its index (rms_e, max_abs_e: the joint errors) is blind to the contact. This script writes each
variant's scenario (OUT/<variant>.yaml: the resolved scenario of `racsim check --resolved` with the
block's keys deleted and scheme composite, as design/ablate.cpp's without_blocks does), runs it
(OUT/<variant>.h5) and checks that the run's max |e| and RMS e are ablate's for that variant to
1e-12 (so each file is the variant ablate ran, not a look-alike). From each run file, on the
window [T0, T1) (the contact):

  force error      RMS and max of |F − target|, F the contact force along --axis (plant/contact_force)
  free error       RMS and max of the tool's position error |p_r − p| in the other two axes (mm;
                   reference/tool_p − plant/tool_p), the directions in motion control while pressing
  impact peak      the largest F on the --impact window
  contact losses   contact-to-free transitions of plant/in_contact before T1 (every one from the
                   first touch on: the impact's bounces count)
  RMS e            ablate's own index: the joints' RMS error, the RMS over the joints (mrad)

as scripts/contact_stats.py computes them (the same columns and windows). Prints the table as
Markdown. The figure: F and the free error against time for the variants of --show.
"""
import argparse
import copy
import json
import math
import os
import subprocess
import sys

import h5py
import numpy as np
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import _racsim_path  # noqa: E402,F401 (the racsim package: installed, else the source tree's python/)
from racsim.display import add_dpi_option, axis_label, legend_outside  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PARTS = ["inertia", "coriolis", "gravity", "friction"]


def racsim(exe, args, ok=(0,)):
    p = subprocess.run([exe] + args, capture_output=True, text=True)
    if p.returncode not in ok:
        sys.exit(f"ablate_contact: racsim {' '.join(args)} exited {p.returncode}:\n{p.stderr}")
    return p.stdout


def without_blocks(resolved, removed):
    """The resolved scenario (a dict) without the named blocks, scheme composite: the edits of
    design/ablate.cpp's without_blocks for the blocks a task-space law has (the numbered blocks,
    extra_adaptation_j and adaptive_feedback_j, are refused here: not in these laws)."""
    s = copy.deepcopy(resolved)
    c = s["controller"]
    c["scheme"] = "composite"
    parts = []
    for b in removed:
        if b == "feedforward":
            for k in ("feedforward", "adaptation", "extra_adaptation"):
                c.pop(k, None)
        elif b == "adaptation":
            c["adaptation"]["P"] = 0
            c["adaptation"].pop("normalize", None)
            c.pop("extra_adaptation", None)
        elif b == "rho":
            c["feedforward"]["rho"] = 0
            c["feedforward"].pop("rho_task", None)
        elif b in PARTS:
            parts.append(b)
        elif b in ("feedback", "integral", "flexibility", "task_motion", "force", "impedance", "admittance"):
            del c[b]
        elif b == "stiffness_estimate":
            del c["force"]["stiffness"]
        elif b == "projection":
            c["task_space"]["project"] = False
        else:
            sys.exit(f"ablate_contact: block {b} is not one this script removes")
    if parts and "feedforward" in c:
        have = c["feedforward"].get("compensate") or PARTS
        c["feedforward"]["compensate"] = [p for p in have if p not in parts]
    # The tasks no block runs on go (design/ablate.cpp does the same).
    used = set()
    for k, default in (("feedforward", "feedforward"), ("feedback", "feedback"), ("integral", "feedback"),
                       ("flexibility", "flexibility"), ("task_motion", "feedback"), ("force", "feedback"),
                       ("impedance", "feedback"), ("admittance", "feedback")):
        if c.get(k) is not None:
            used.add(c[k].get("task", default))
    for k in ("adaptation",):
        if c.get(k) is not None and "task" in c[k]:
            used.add(c[k]["task"])
    if c.get("feedforward") and c["feedforward"].get("rho_task"):
        used.add(c["feedforward"]["rho_task"])
    for af in c.get("adaptive_feedback") or []:
        used.add(af.get("task", "feedback"))
    if isinstance(c.get("tasks"), dict):
        c["tasks"] = {k: v for k, v in c["tasks"].items() if k in used}
    return s


def figures(path, target, window, impact, axis):
    with h5py.File(path, "r") as f:
        t = f["time"][:].ravel()
        F = f["plant/contact_force"][:, axis]
        c = f["plant/in_contact"][:].ravel()
        e = f["reference/tool_p"][:] - f["plant/tool_p"][:]
    free = [i for i in range(3) if i != axis]
    e_free = np.hypot(e[:, free[0]], e[:, free[1]])
    w = (t >= window[0]) & (t < window[1])
    m = (t >= impact[0]) & (t < impact[1])
    err = np.abs(F[w] - target)
    lost = t[1:][(c[:-1] > 0) & (c[1:] == 0)]
    return {
        "t": t, "F": F, "e_free": e_free,
        "force_rms": float(np.sqrt(np.mean(err ** 2))), "force_max": float(err.max()),
        "free_rms": float(np.sqrt(np.mean(e_free[w] ** 2))), "free_max": float(e_free[w].max()),
        "impact": float(F[m].max()) if m.any() else math.nan,
        "losses": int(np.sum(lost < window[1])),
    }


def same(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return a.shape == b.shape and np.all(np.abs(a - b) <= 1e-12 * np.maximum(1e-300, np.abs(b)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenario")
    ap.add_argument("--dir", required=True, help="the variants' scenarios and run files go here")
    ap.add_argument("--racsim", default=os.environ.get("RACSIM", os.path.join(ROOT, "build", "racsim")))
    ap.add_argument("--set", action="append", default=[], help="as racsim's --set (the ablate's and every run's)")
    ap.add_argument("--target", type=float, required=True, help="N: the force to hold (its magnitude)")
    ap.add_argument("--window", type=float, nargs=2, required=True, metavar=("T0", "T1"), help="s: the contact")
    ap.add_argument("--impact", type=float, nargs=2, required=True, metavar=("T0", "T1"), help="s")
    ap.add_argument("--axis", type=int, default=2, help="the force axis: column of plant/contact_force")
    ap.add_argument("--jobs", "-j", type=int, default=2)
    ap.add_argument("--figure", help="PNG: F and the free error against time")
    ap.add_argument("--show", default="", help="the variants drawn, comma-separated (default: all)")
    ap.add_argument("--xlim", type=float, nargs=2, default=None, metavar=("T0", "T1"))
    add_dpi_option(ap, 110)
    a = ap.parse_args()
    os.makedirs(a.dir, exist_ok=True)
    sets = sum((["--set", s] for s in a.set), [])

    ab = json.loads(racsim(a.racsim, ["ablate", a.scenario, "--repeats", "0", "--json", "-q", "-j", str(a.jobs)] + sets))
    resolved = yaml.safe_load(json.loads(racsim(a.racsim, ["check", a.scenario, "--resolved", "--json"] + sets))["resolved"])
    variants = [ab["full"]] + ab["single"]
    rows = []
    for v in variants:
        name = v["variant"]
        stem = os.path.join(a.dir, name.lstrip("-") if name != "full" else "full")
        row = {"variant": name, "status": v["status"]}
        rows.append(row)
        if v["status"] == "refused":
            row["why"] = v["refused"]
            continue
        with open(stem + ".yaml", "w") as f:
            f.write(f"# racsim ablate {os.path.relpath(a.scenario)}: variant {name} (scripts/ablate_contact.py)\n")
            yaml.safe_dump(without_blocks(resolved, v["removed"]), f, sort_keys=False, width=120)
        out = json.loads(racsim(a.racsim, ["run", stem + ".yaml", "-q", "--json", "-o", stem + ".h5",
                                           "--set", "expect={}"], ok=(0, 3)))
        if out["status"] != v["status"] or (v["status"] == "completed" and not (
                same(out["max_abs_e"], v["max_abs_e"]) and same(out["rms_e"], v["rms_e"]))):
            sys.exit(f"ablate_contact: {stem}.yaml does not run as ablate's variant {name}: "
                     f"{out['status']} {out.get('rms_e')} against {v['status']} {v.get('rms_e')}")
        row.update(figures(stem + ".h5", a.target, a.window, a.impact, a.axis))
        row["max_abs_u"] = out["max_abs_u"]
        row["diverged_time"] = out.get("diverged_time")
        row["rms_e"] = v.get("rms_e")

    full = rows[0]
    print(f"| variant | status | force error RMS / max (N) | free error RMS / max (mm) | impact peak (N) | "
          f"contact losses before {a.window[1]:g} s | RMS e (joints, mrad) |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        if r["status"] == "refused":
            print(f"| {r['variant']} | refused ({r['why']}) | | | | | |")
            continue
        status = r["status"] if r["status"] == "completed" else f"{r['status']} at {r['diverged_time']:.3f} s"
        rms_e = f"{1e3 * math.sqrt(np.mean(np.square(r['rms_e']))):.3g}" if r.get("rms_e") else "–"
        ratio = "" if r is full else f" (×{r['force_rms'] / full['force_rms']:.2g})"
        print(f"| {r['variant']} | {status} | {r['force_rms']:.2f}{ratio} / {r['force_max']:.1f} | "
              f"{1e3 * r['free_rms']:.2f} / {1e3 * r['free_max']:.2f} | {r['impact']:.1f} | {r['losses']} | {rms_e} |")
    print(f"\nablate's own index ({ab['objective']}), greedy elimination: "
          + ", ".join(f"{v['variant']} (×{v['ratio']:.3g})" for v in ab["elimination"]) + f"; stop: {ab['stop_reason']}")

    if a.figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        show = [s for s in a.show.split(",") if s] or [r["variant"] for r in rows if "t" in r]
        styles = [("black", "-", 1.6), ("tab:red", "--", 1.2), ("tab:blue", "-.", 1.2), ("tab:green", ":", 1.6),
                  ("tab:orange", (0, (5, 1, 1, 1, 1, 1)), 1.2), ("tab:purple", (0, (1, 1)), 1.2)]
        fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(8, 5.6))
        for k, name in enumerate(show):
            r = next((r for r in rows if r["variant"] == name and "t" in r), None)
            if r is None:
                sys.exit(f"ablate_contact: --show {name}: no such variant with a run file")
            col, ls, lw = styles[k % len(styles)]
            label = "full law" if name == "full" else "without " + name.lstrip("-")
            ax1.plot(r["t"], r["F"], color=col, ls=ls, lw=lw, label=label)
            ax2.plot(r["t"], 1e3 * r["e_free"], color=col, ls=ls, lw=lw, label=label)
        ax1.axhline(a.target, color="grey", lw=0.6)
        ax1.set_ylabel(axis_label("contact force F_z", "N"))
        ax2.set_ylabel(axis_label("free-direction error |e_xy|", "mm"))
        ax2.set_xlabel(axis_label("time", "s"))
        for ax in (ax1, ax2):
            ax.axvspan(*a.window, color="0.93", zorder=0)
            ax.grid(True, lw=0.3)
        if a.xlim:
            ax2.set_xlim(*a.xlim)
        legend_outside(ax1)
        fig.suptitle(os.path.basename(a.scenario) + ": the full law and single removals (grey: the contact window)", fontsize=10)
        fig.savefig(a.figure, dpi=a.dpi, bbox_inches="tight")
        print(f"-> wrote {a.figure}")


if __name__ == "__main__":
    main()
