#!/usr/bin/env bash
# racsim tune killed (SIGKILL) in the middle, then --resume: the same points, the same
# objectives and the same best point as an uninterrupted tune (docs/design.md).
#   tests/design/tune_resume_kill.sh RACSIM SCENARIO
set -euo pipefail
racsim=$1 scenario=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
args=(tune "$scenario" --objective quadratic --R 1e-4 --param 'controller.feedback.K1=log(1,1000)'
      --param 'controller.lambda=log(0.1,100)' --max-evals 240 -j 2)  # ~4 s here: long enough that a poll every 50 ms lands mid-tune on a faster machine
"$racsim" "${args[@]}" -q -o "$dir/whole.h5"

"$racsim" "${args[@]}" -q -o "$dir/cut.h5" &
pid=$!
journal="$dir/cut.h5.journal.csv"
for _ in $(seq 1 600); do  # until 25 runs are journaled after its two header lines (at most 30 s)
  if [[ -f $journal ]] && (( $(wc -l < "$journal") >= 27 )); then break; fi
  sleep 0.05
done
kill -KILL "$pid" 2>/dev/null || { echo "the tune ended before it could be killed"; exit 1; }
wait "$pid" 2>/dev/null || true
[[ ! -f $dir/cut.h5 ]] || { echo "a killed tune left its output"; exit 1; }
lines=$(wc -l < "$journal")
(( lines >= 27 && lines < 242 )) || { echo "journal has $lines lines"; exit 1; }
out=$("$racsim" "${args[@]}" -o "$dir/cut.h5" --resume)
echo "$out"
grep -q "replayed from the journal" <<<"$out"
[[ $(grep -o '[0-9]* replayed' <<<"$out" | cut -d' ' -f1) -ge 25 ]] || { echo "fewer than 25 runs replayed"; exit 1; }
h5diff "$dir/whole.h5" "$dir/cut.h5" /points /points
h5diff "$dir/whole.h5" "$dir/cut.h5" /best /best
echo "resumed tune equals the uninterrupted one"
