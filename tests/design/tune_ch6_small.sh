#!/usr/bin/env bash
# A cheap form of scripts/tune_ch6.sh (docs/design.md): racsim tune over three keys of
# chapter 6's case B (K_cv, lambda, P1; from the centre of their ranges, 60 runs) finds
# gains at least as good as the scenario's own, which the grid searches chose (about
# 4700 runs): max |e| no larger, the input clipped at most 1 % of the time.
#   tests/design/tune_ch6_small.sh RACSIM SCENARIO
set -euo pipefail
racsim=$1 scenario=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$racsim" tune "$scenario" --set 'expect={}' --param 'controller.flexibility.Kcv=lin(100,400)' \
  --param 'controller.lambda=lin(5,30)' --param 'controller.adaptation.P=log(0.3,10)' \
  --objective max_abs_e --saturated-max 0.01 --start centre --max-evals 60 -j 2 -q \
  -o "$dir/t.h5" --write-scenario "$dir/tuned.yaml"
"$racsim" check "$dir/tuned.yaml" >/dev/null
tuned=$("$racsim" run "$dir/tuned.yaml" --set 'expect={}' -q --json -o "$dir/tuned_run.h5")
grid=$("$racsim" run "$scenario" --set 'expect={}' -q --json -o "$dir/grid_run.h5")
/usr/bin/python3 - "$tuned" "$grid" <<'PY'
import json, math, sys
t, g = (json.loads(a) for a in sys.argv[1:3])
et, eg = max(t["max_abs_e"]), max(g["max_abs_e"])
print(f"tune (60 runs): {t['status']}, max |e| {math.degrees(et):.3f} deg, clipped {100 * t['saturated']:.2f} %; "
      f"the grid's gains: max |e| {math.degrees(eg):.3f} deg, clipped {100 * g['saturated']:.2f} %")
assert t["status"] == "completed"
assert t["saturated"] <= 0.01
assert et <= eg, "tune's gains are worse than the grid's"
PY
