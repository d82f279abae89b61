#!/usr/bin/env bash
# Thesis 7.2, the combined effects of two unmodelled dynamics: the flexible arm of chapter 6
# (ch6_case_b_tuned, 3 s) over its link-side feedback period and its joint stiffness Kc, each
# point analysed (racsim analyze) and run (racsim run). docs/analysis.md.
#   scripts/analysis_flex_map.sh [OUTCSV]     (default build/analysis/flex_map.csv; ~3 minutes)
set -eu
cd "$(dirname "$0")/.."
R=build/racsim
out=${1:-build/analysis/flex_map.csv}; mkdir -p "$(dirname "$out")"
S=scenarios/thesis/ch6_case_b_tuned.yaml
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
echo "period,Kc,lambda_star,lambda_loop,rho_max,resolution,analysis_diverged,status,max_abs_e1,max_abs_e2,max_abs_u1,max_abs_u2" > "$tmp/map.csv"
for T in 0.001 0.002 0.004 0.005; do
  for Kc in 5 10 20 50 100 200; do
    sets=(--set duration=3 --set 'expect={}' --set controller.tasks.feedback.period=$T --set plant.Kc=$Kc)
    a=$($R analyze $S "${sets[@]}" --json -q -o "$tmp/a.h5")
    r=$($R run $S "${sets[@]}" --json -q -o "$tmp/r.h5")
    /usr/bin/python3 - "$T" "$Kc" "$a" "$r" >> "$tmp/map.csv" <<'PY'
import json, sys
T, Kc, a, r = sys.argv[1], sys.argv[2], json.loads(sys.argv[3]), json.loads(sys.argv[4])
f = lambda x: "" if x is None else repr(x)
print(",".join([T, Kc, f(a["lambda_star"]), f(a["lambda_loop"]), f(a["rho_max"]), f(a["resolution"]),
                str(int(a["diverged"])), r["status"], f(r["max_abs_e"][0]), f(r["max_abs_e"][1]),
                f(r["max_abs_u"][0]), f(r["max_abs_u"][1])]))
PY
  done
done
mv "$tmp/map.csv" "$out"
echo "wrote $out"
