#!/usr/bin/python3
"""Accuracy and cost of integrating the flexible-joint arm (issue 5, part 4).

Runs one scenario (default: scenarios/thesis/ch6_case_a_tuned.yaml) with
rk45_adaptive at several tolerances and with fixed-step rk45 at several steps,
and compares every run's logged link and actuator states (1 ms rows) with a
reference run (fixed rk45 at 0.5 us, 20 s of CPU). Prints one table row per run:
wall time (median of --repeat), sub-steps, and the largest deviation of ql and
qa' from the reference.

    /usr/bin/python3 scripts/accuracy_flexible.py [SCENARIO] [--duration 10] [--repeat 3]
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
import json

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RACSIM = os.path.join(ROOT, "build", "racsim")


def run(scenario, out, sets, repeat):
    cmd = [RACSIM, "run", scenario, "--json", "-o", out, "--set", "expect={}", "--set", "logging.period=0.001"]
    for s in sets:
        cmd += ["--set", s]
    times, summary = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        p = subprocess.run(cmd, capture_output=True, text=True)
        times.append(time.perf_counter() - t0)
        if p.returncode != 0:
            sys.exit(f"racsim failed: {' '.join(cmd)}\n{p.stderr}")
        summary = json.loads(p.stdout.strip().splitlines()[-1])
    return statistics.median(times), summary


def states(path):
    with h5py.File(path, "r") as f:
        return f["time"][:], f["plant/q"][:], f["plant/qad"][:]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenario", nargs="?", default=os.path.join(ROOT, "scenarios/thesis/ch6_case_a_tuned.yaml"))
    ap.add_argument("--duration", type=float, default=10)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--reference-step", type=float, default=5e-7)
    a = ap.parse_args()
    base = [f"duration={a.duration}"]
    with tempfile.TemporaryDirectory() as tmp:
        ref = os.path.join(tmp, "ref.h5")
        run(a.scenario, ref, base + ["integrator.method=rk45", f"integrator.step={a.reference_step}"], 1)
        t_ref, q_ref, qad_ref = states(ref)
        cases = [("rk45_adaptive", f"rtol {rt:g}, atol {rt * 1e-2:g}",
                  ["integrator.method=rk45_adaptive", "integrator.step=0.001", f"integrator.rtol={rt}",
                   f"integrator.atol={rt * 1e-2}"]) for rt in (1e-5, 1e-6, 1e-7, 1e-8, 1e-10)]
        cases += [("rk45", f"fixed step {h * 1e6:g} us", ["integrator.method=rk45", f"integrator.step={h}"])
                  for h in (1e-3, 5e-6, 2e-6, 1e-6)]
        print(f"reference: fixed rk45, step {a.reference_step * 1e6:g} us; {a.scenario}, {a.duration:g} s")
        print(f"{'method':14} {'setting':26} {'wall s':>8} {'sub-steps':>10} {'max|dql| rad':>13} {'max|dqa_dot| rad/s':>19}"
              f" {'max|e1| rad':>12}")
        for method, label, sets in cases:
            out = os.path.join(tmp, "run.h5")
            wall, summary = run(a.scenario, out, base + sets, a.repeat)
            t, q, qad = states(out)
            if summary["status"] != "completed" or len(t) != len(t_ref):
                print(f"{method:14} {label:26} {wall:8.3f} {summary['substeps']:10d} {summary['status']}")
                continue
            print(f"{method:14} {label:26} {wall:8.3f} {summary['substeps']:10d} {np.abs(q - q_ref).max():13.2e}"
                  f" {np.abs(qad - qad_ref).max():19.2e} {summary['max_abs_e'][0]:12.7f}")


if __name__ == "__main__":
    main()
