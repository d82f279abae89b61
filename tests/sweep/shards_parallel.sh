#!/usr/bin/env bash
# Shards 1/3, 2/3, 3/3 run through GNU parallel and merged equal the unsharded
# sweep row for row, bit for bit in the metrics (wall time aside). Shards of
# another sweep are refused.   usage: shards_parallel.sh RACSIM SCENARIO
set -euo pipefail
racsim=$1 scenario=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$dir"
grid=(--set duration=2 --grid controller.adaptation.P=1,3,5,7,9 --grid controller.lambda=15,20 -q)
"$racsim" sweep "$scenario" "${grid[@]}" -j 2 -o full.h5
parallel --will-cite "$racsim" sweep "$scenario" "${grid[@]}" -j 1 --shard {}/3 -o shard{}.h5 ::: 1 2 3
"$racsim" merge shard1.h5 shard2.h5 shard3.h5 -o merged.h5 > /dev/null
strip() { sed 's/,[^,]*$//' "$1"; }   # drop the wall_time column
diff <(strip full.csv) <(strip merged.csv)
[ "$(wc -l < merged.csv)" -eq 11 ]
# Every shard holds its own runs only.
[ "$(($(wc -l < shard1.csv) + $(wc -l < shard2.csv) + $(wc -l < shard3.csv)))" -eq 13 ]
# A shard of a different sweep is refused with exit status 2.
"$racsim" sweep "$scenario" --set duration=2 --grid controller.adaptation.P=2,4 -q --shard 1/3 -o other.h5
set +e
"$racsim" merge shard1.h5 other.h5 -o bad.h5 2> err.txt
status=$?
set -e
[ "$status" -eq 2 ] && grep -q "another sweep" err.txt && [ ! -e bad.h5 ]
echo "shards merged equal the unsharded sweep"
