#!/usr/bin/env bash
# scripts/parallel_sweep.sh as docs/sweeps.md shows it: a grid with parentheses,
# a relative scenario path from another folder; its merge equals the unsharded
# sweep run by run (wall time aside). Killed midway, it keeps its shards, and the
# same command again completes to the same result.
#   usage: parallel_sweep_script.sh RACSIM SCENARIO SCRIPT
set -euo pipefail
racsim=$1 scenario=$2 script=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
mkdir -p "$dir/work/in"
cp "$scenario" "$dir/work/in/s.yaml"
cd "$dir/work"
args=(--set duration=1 --grid 'controller.adaptation.P=log(1,100,6)' --grid 'controller.lambda=lin(15,20,2)')
"$racsim" sweep in/s.yaml "${args[@]}" -q -o ref.h5
strip() { sed 's/,[^,]*$//' "$1"; }   # drop the wall_time column
RACSIM=$racsim "$script" 3 out.h5 in/s.yaml "${args[@]}" > /dev/null
diff <(strip ref.csv) <(strip out.csv)
[ ! -e out.shards ]                   # removed after a good merge
# Killed midway (the whole process group, workers too): the shards stay; rerun completes.
long=(--set duration=3000 --grid 'controller.adaptation.P=log(1,100,6)')  # ~2 s a completed run: killed long before the end
"$racsim" sweep in/s.yaml "${long[@]}" -q -o ref2.h5
set +e
setsid env RACSIM="$racsim" "$script" 2 out2.h5 in/s.yaml "${long[@]}" > /dev/null 2>&1 &
pid=$!
for _ in $(seq 100); do [ -d out2.shards ] && break; sleep 0.05; done  # the shards' folder exists: it has begun
sleep 0.3
kill -KILL -- "-$pid"
wait "$pid" 2> /dev/null
set -e
[ -d out2.shards ] && [ ! -e out2.h5 ]
RACSIM=$racsim "$script" 2 out2.h5 in/s.yaml "${long[@]}" > /dev/null
diff <(strip ref2.csv) <(strip out2.csv)
# Bad input is racsim's exit status 2.
set +e
RACSIM=$racsim "$script" 2 out3.h5 in/s.yaml --grid 'controller.adaptaton.P=1,2' 2> err.txt
status=$?
set -e
[ "$status" -eq 2 ] && grep -q 'did you mean "adaptation"' err.txt
echo "parallel_sweep.sh: any grid syntax, relative paths, resumable shards"
