#!/usr/bin/env bash
# Sweep throughput and parallel efficiency: N runs of the 10-s chapter 4 case
# (robust sigma-mod, dual timing, noise), summary only, with -j 1 and -j 2.
#   scripts/bench_sweep.sh [N]        (default 1000)
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-1000}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
run() {  # jobs -> seconds
  local t0 t1
  t0=$(date +%s%N)
  build/racsim sweep scenarios/thesis/ch4_present_P50.yaml --set duration=10 \
    --grid "controller.adaptation.P=lin(10,50,$n)" -j "$1" -q -o "$out/s$1.h5"
  t1=$(date +%s%N)
  echo "scale=3; ($t1 - $t0) / 1000000000" | bc
}
t1=$(run 1)
t2=$(run 2)
echo "$n runs: -j 1 ${t1} s ($(echo "scale=1; $n / $t1" | bc) runs/s), -j 2 ${t2} s ($(echo "scale=1; $n / $t2" | bc) runs/s), efficiency $(echo "scale=3; $t1 / (2 * $t2)" | bc)"
