#!/usr/bin/env bash
# The gain search behind scenarios/thesis/ch6_case_{a,b}_tuned.yaml (docs/thesis.md,
# chapter 6): one sweep per stiffness case over the compensator (K_cv, K_cp, P6) and
# the link side (K1, lambda, P1, K3), every task keeping its one-sample delay, then
# the gain sets that complete in both cases, ranked by the larger max |e|.
#   scripts/search_ch6.sh [JOBS]          # after scripts/bootstrap.sh; ~2600 runs
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${1:-$(nproc)}
out=build/search_ch6
mkdir -p "$out"
source scripts/ch6_grid.sh
for c in a b; do
  # Knc follows each case's stiffness (P_u = I); expect={} keeps the gates out of the search.
  build/racsim sweep "scenarios/thesis/ch6_case_${c}_tuned.yaml" --set 'expect={}' "${grid[@]}" \
    -j "$jobs" -o "$out/case_$c.h5"
done
/usr/bin/python3 - "$out/case_a.csv" "$out/case_b.csv" <<'EOF'
import csv, math, sys
a, b = ([r for r in csv.DictReader(open(p))] for p in sys.argv[1:3])
keys = [k for k in a[0] if k.startswith("controller.")]
worst = lambda r: max(float(r["max_abs_e_1"]), float(r["max_abs_e_2"]))
both = [(ra, rb) for ra, rb in zip(a, b) if ra["status"] == rb["status"] == "completed"]
print(f"{len(a)} gain sets; completed: case A {sum(r['status'] == 'completed' for r in a)}, "
      f"case B {sum(r['status'] == 'completed' for r in b)}, both {len(both)}")
def show(title, pairs):
    print(title)
    for ra, rb in sorted(pairs, key=lambda p: max(worst(p[0]), worst(p[1])))[:12]:
        vals = " ".join(ra[k] for k in keys)
        print(f"  {math.degrees(max(worst(ra), worst(rb))):.3f}  clipped {float(ra['saturated']):.4f} "
              f"{float(rb['saturated']):.4f}  {vals}")
show("best by the larger max |e| of the two cases (deg), with the clipped fraction of each:", both)
# A loop ringing at the limits completes too: keep the sets whose input is clipped <= 1 % in both.
show("the same, input clipped at most 1 % of the time in both cases:",
     [p for p in both if float(p[0]["saturated"]) <= 0.01 and float(p[1]["saturated"]) <= 0.01])
print("columns:", " ".join(keys))
chosen = {"controller.flexibility.Kcp": "9000", "controller.flexibility.Kcv": "220", "controller.flexibility.P6": "300",
          "controller.feedback.K1": "[300,120]", "controller.lambda": "18", "controller.adaptation.P": "2",
          "controller.adaptive_feedback": "[{K3: 50, Pf: 20, P4: 0.5}]"}
ranked = sorted(both, key=lambda p: max(worst(p[0]), worst(p[1])))
for n, (ra, rb) in enumerate(ranked):
    if all(ra[k] == v for k, v in chosen.items()):
        print(f"the scenarios' set ranks {n + 1} of {len(ranked)}: {math.degrees(max(worst(ra), worst(rb))):.3f} deg")
EOF
