#!/usr/bin/env bash
# racsim tune against the chapter 6 grid search (docs/design.md, "Chapter 6: tune
# against the grid"). Both minimize max |e| of case B (K_c = 10 I, ch6_case_b_tuned.yaml's
# structure: prestart, rho = 0, K_nt from K_nc = K_c) with the input clipped at most 1 %
# of the time, over the same keys: K_cp, K_cv, P6, K1 (two joints), lambda, P1, K3.
#   grid: the core grid of scripts/search_ch6.sh (1296 runs of case B);
#   tune: CMA-ES from the centre of wider ranges, POINTS runs (one per point: no noise).
# Then both winners are run on case A (K_c = 100 I) too. Prints the table of docs/design.md.
#   scripts/tune_ch6.sh [JOBS] [POINTS]     # after scripts/bootstrap.sh; ~1700 runs
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${1:-$(nproc)}
points=${2:-400}
out=build/tune_ch6
mkdir -p "$out"
source scripts/ch6_grid.sh
base=(--set 'expect={}')
SECONDS=0
build/racsim sweep scenarios/thesis/ch6_case_b_tuned.yaml "${base[@]}" "${grid[@]}" -j "$jobs" -q -o "$out/grid_b.h5"
grid_s=$SECONDS
SECONDS=0
build/racsim tune scenarios/thesis/ch6_case_b_tuned.yaml "${base[@]}" \
  --param 'controller.flexibility.Kcp=log(3000,20000)' --param 'controller.flexibility.Kcv=lin(100,400)' \
  --param 'controller.flexibility.P6=log(100,1000)' --param 'controller.feedback.K1.0=log(100,1000)' \
  --param 'controller.feedback.K1.1=log(40,400)' --param 'controller.lambda=lin(5,30)' \
  --param 'controller.adaptation.P=log(0.3,10)' --param 'controller.adaptive_feedback.0.K3=log(10,300)' \
  --objective max_abs_e --saturated-max 0.01 --start centre --max-evals "$points" -j "$jobs" -q \
  -o "$out/tune_b.h5" --write-scenario "$out/tuned_b.yaml"
tune_s=$SECONDS
/usr/bin/python3 - "$out" "$grid_s" "$tune_s" <<'PY'
import csv, json, math, subprocess, sys
import h5py
import numpy as np
out, grid_s, tune_s = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
deg = math.degrees
rows = list(csv.DictReader(open(f"{out}/grid_b.csv")))
keys = [k for k in rows[0] if k.startswith("controller.")]
worst = lambda r: max(float(r["max_abs_e_1"]), float(r["max_abs_e_2"]))
ok = [r for r in rows if r["status"] == "completed" and float(r["saturated"]) <= 0.01]
g = min(ok, key=worst)
grid_sets = [f"{k}={g[k]}" for k in keys]
# The run at which each search first reached its final best, and the grid's best after as many runs as tune.
with h5py.File(f"{out}/tune_b.h5") as f:
    p = f["points"]
    feas, obj = p["feasible"][()], p["objective"][()]
    tune_sets = f["best"].attrs["assignments"].split("\n")
    n_tune = len(obj)
    tune_sat = f["runs"]["saturated"][int(f.attrs["best_point"])]  # one run per point: index = point
best, first_at = np.inf, 0
for i in range(n_tune):
    if feas[i] and obj[i] < best:
        best, first_at = obj[i], i + 1
grid_first = 1 + rows.index(g)

def on_case_a(sets):
    cmd = ["build/racsim", "run", "scenarios/thesis/ch6_case_a_tuned.yaml", "--set", "expect={}", "-q", "--json",
           "-o", f"{out}/case_a.h5"]
    for s in sets:
        cmd += ["--set", s]
    d = json.loads(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout)
    return d["status"], max(d["max_abs_e"]), d["saturated"]

print("| search | runs (case B) | best max \\|e\\| case B | clipped | runs to its best | wall | case A with its gains |")
print("|---|---|---|---|---|---|---|")
for name, n, e, sat, at, wall, sets in [
        ("grid (scripts/search_ch6.sh's core grid)", len(rows), worst(g), float(g["saturated"]), grid_first, grid_s, grid_sets),
        ("tune (CMA-ES, 8 keys from the centre)", n_tune, best, tune_sat, first_at, tune_s, tune_sets)]:
    st, ea, sa = on_case_a(sets)
    clipped = f"{100 * sat:.2f} %"
    at_text = str(at) if name.startswith("tune") else f"all {n} (row {at} of the grid)"
    print(f"| {name} | {n} | {deg(e):.3f} deg | {clipped} | {at_text} | {wall} s | {st}, {deg(ea):.3f} deg, clipped {100 * sa:.2f} % |")
print()
print("grid's best:", " ".join(grid_sets))
print("tune's best:", " ".join(tune_sets))
PY
