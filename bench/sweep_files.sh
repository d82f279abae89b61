#!/usr/bin/env bash
# The sweep summaries of two racsim binaries compared, dataset by dataset (docs/performance.md,
# "The sweep's memory flat"): twelve small sweeps (a grid, --seeds with /points, --json, swept
# values that are text, three shards and their merge, --margin, --sample lhs, a --resume of a
# finished summary and one from a journal of 5 rows), each run with both binaries, then
# scripts/compare_sweeps.py on every HDF5 pair and the CSVs and CSVW sidecars compared without
# the wall-time column (the sidecars without racsim_version).
#   bench/sweep_files.sh OLD_RACSIM NEW_RACSIM
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -eq 2 ] || { echo "usage: bench/sweep_files.sh OLD_RACSIM NEW_RACSIM" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
S3=scenarios/thesis/ch3_slotine_dual_zero_P5.yaml
S4=scenarios/thesis/ch4_present_P50.yaml
grid=(--set duration=0.3 --set 'expect={}' --grid 'controller.adaptation.P=1,5,20' --grid 'controller.lambda=lin(15,25,3)' -j 2 -q)
sweeps() {  # RACSIM DIR
  local R=$1 O=$2
  mkdir -p "$O"
  "$R" sweep $S3 "${grid[@]}" -o "$O/plain.h5" || true
  "$R" sweep $S4 --set duration=0.2 --set 'expect={}' --grid 'controller.lambda=15,20' --seeds 3 -j 2 -q -o "$O/seeds.h5" || true
  "$R" sweep $S4 --set duration=0.2 --set 'expect={}' --grid 'controller.lambda=15,20' --seeds 3 -j 2 --json -o "$O/seedsj.h5" > /dev/null || true
  "$R" sweep $S3 --set duration=0.2 --set 'expect={}' --grid 'controller.feedback.K1=[360, 105],[400, 150]' \
    --grid 'controller.adaptation.P=2,4' -j 2 -q -o "$O/text.h5" || true
  for k in 1 2 3; do "$R" sweep $S3 "${grid[@]}" --shard $k/3 -o "$O/shard$k.h5" || true; done
  "$R" merge "$O/shard1.h5" "$O/shard2.h5" "$O/shard3.h5" -o "$O/merged.h5" > /dev/null || true
  "$R" sweep $S3 --set duration=0.2 --set 'expect={}' --grid 'controller.adaptation.P=2,20' --margin -j 2 -q -o "$O/margin.h5" || true
  cp "$O/plain.h5" "$O/resumed.h5"
  "$R" sweep $S3 "${grid[@]}" --resume -o "$O/resumed.h5" || true
  "$R" sweep $S3 --set duration=0.2 --set 'expect={}' --sample lhs 12 --range 'controller.lambda=lin(10,30)' \
    --range 'controller.adaptation.P=log(1,20)' -j 2 -q -o "$O/lhs.h5" || true
  { head -1 "$O/plain.csv"; sed -n 4,8p "$O/plain.csv"; } > "$O/journal.h5.journal.csv"  # an interrupted sweep's 5 rows
  "$R" sweep $S3 "${grid[@]}" --resume -o "$O/journal.h5" || true
}
sweeps "$(realpath "$1")" "$work/old"
sweeps "$(realpath "$2")" "$work/new"
bad=0
for f in "$work"/old/*.h5; do
  b=$(basename "$f")
  /usr/bin/python3 scripts/compare_sweeps.py "$f" "$work/new/$b" | sed "s#$work/##g" || bad=1
done
for f in "$work"/old/*.csv "$work"/old/*-metadata.json; do
  b=$(basename "$f")
  case $b in *.journal.csv) continue ;; esac
  if /usr/bin/python3 - "$f" "$work/new/$b" <<'PY'
import csv, json, sys
def rows(p):
    if p.endswith(".json"):  # the sidecar, but for the version of the binary that wrote it
        d = json.load(open(p))
        d.pop("racsim_version", None)
        return d
    r = list(csv.reader(open(p)))
    w = r[0].index("wall_time")
    return [x[:w] + x[w + 1:] for x in r]
sys.exit(0 if rows(sys.argv[1]) == rows(sys.argv[2]) else 1)
PY
  then echo "$b: the same"; else echo "$b: DIFFERS"; bad=1; fi
done
exit $bad
