#!/usr/bin/env bash
# The design report's whole-loop verdict (racsim check) against full runs of the
# flexible arm, case A (docs/thesis.md, chapter 6): link-side PD with exact fixed
# estimates, no saturation, over K_cp (K_cv = K_cp / 30) x K1 x lambda. Prints one
# line per point (run status, the spectral radius at q(0) and the worst along the
# reference, the verdict) and the agreement, also of the q(0)-only reading.
#   scripts/verdict_grid_ch6.sh            # after scripts/bootstrap.sh; 48 points, ~10 s
set -euo pipefail
cd "$(dirname "$0")/.."
racsim=build/racsim
base=(scenarios/thesis/ch6_case_a_tuned.yaml --set 'expect={}' --set saturation=.inf
      --set controller.adaptation.P=0 --set controller.feedforward.x0=true --set 'controller.adaptive_feedback=[]')
agree=0 disagree=0 q0_missed=0
printf '%6s %4s %3s  %-9s %9s %9s  %s\n' K_cp K1 lam run "at q(0)" worst verdict
for kcp in 1500 3000 6000 9000; do
  for k1 in 100 200 400 600; do
    for lam in 5 10 20; do
      set_=(--set "controller.flexibility={Kcv: $((kcp / 30)), Kcp: $kcp, P6: 300, Knc: 100}"
            --set "controller.feedback.K1=[$k1, $((k1 * 2 / 5))]" --set "controller.lambda=$lam")
      status=$("$racsim" run "${base[@]}" "${set_[@]}" -q --json -o /tmp/verdict_grid_$$.h5 |
               sed 's/.*"status":"\([a-z]*\)".*/\1/')
      line=$("$racsim" check "${base[@]}" "${set_[@]}" | grep 'whole loop')
      radius=$(echo "$line" | sed 's/.*worst along the reference \([0-9.e+-]*\).*/\1/')
      radius0=$(echo "$line" | sed 's/.*spectral radius \([0-9.e+-]*\) per.*/\1/')
      if [[ $status == diverged ]] && awk "BEGIN {exit !($radius0 < 1)}"; then q0_missed=$((q0_missed + 1)); fi
      verdict=$(echo "$line" | sed 's/.*: //')
      if [[ ($status == completed && $verdict == stable) || ($status == diverged && $verdict == UNSTABLE) ]]; then
        agree=$((agree + 1)); mark=""
      else
        disagree=$((disagree + 1)); mark="  <- disagree"
      fi
      printf '%6s %4s %3s  %-9s %9s %9s  %s%s\n' "$kcp" "$k1" "$lam" "$status" "$radius0" "$radius" "$verdict" "$mark"
    done
  done
done
rm -f /tmp/verdict_grid_$$.h5
echo "agree $agree, disagree $disagree; diverged runs the q(0)-only radius called stable: $q0_missed"
