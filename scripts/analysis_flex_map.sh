#!/usr/bin/env bash
# Thesis 7.2, the combined effects of two unmodelled dynamics, joint flexibility and feedback
# delay: the flexible arm of chapter 6 under one fixed controller (ch6_case_b_tuned's gains, the
# torque map K_nt from the true stiffness: K_nc = Kc) over its link-side feedback period and its
# joint stiffness Kc. docs/analysis.md, "Flexible joints and delays together".
#   1. a map (racsim sweep --margin: every point run and analysed), 3-s runs;
#   2. the critical stiffness at each period (racsim bound over Kc and K_nc together, measured and
#      predicted by the Lyapunov criterion), 10-s runs at a 0.5 ms step (periods of 0.5 ms).
#   scripts/analysis_flex_map.sh [OUTDIR]     (default build/analysis; ~10 minutes on 2 cores)
set -eu
cd "$(dirname "$0")/.."
R=build/racsim
out=${1:-build/analysis}; mkdir -p "$out"
S=scenarios/thesis/ch6_case_b_tuned.yaml
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
$R sweep $S --set duration=3 --set 'expect={}' --grid controller.tasks.feedback.period=0.001,0.002,0.004,0.005 \
  --zip plant.Kc=5,7,10,14,20,50 --zip controller.flexibility.Knc=5,7,10,14,20,50 --margin -j 2 -q -o "$tmp/map.h5"
mv "$tmp/map.csv" "$out/flex_map.csv"
$R bound $S --set 'expect={}' --set integrator.step=0.0005 --param plant.Kc --param controller.flexibility.Knc \
  --lo 3 --hi 2000 --log --rtol 0.02 --grid controller.tasks.feedback.period=0.001,0.0015,0.002,0.0025,0.003,0.0035 \
  --predict lyapunov -j 2 -o "$tmp/kc.csv"
mv "$tmp/kc.csv" "$out/flex_kc.csv"
echo "wrote $out/flex_map.csv $out/flex_kc.csv"
