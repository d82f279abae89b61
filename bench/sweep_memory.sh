#!/usr/bin/env bash
# A sweep's peak memory and CPU against its number of runs (docs/scale.md):
#   [DURATION=s] bench/sweep_memory.sh [RACSIM] [N...]   (default build/racsim; N = 1000 10000 100000;
#                                                         also 200000, 1000000)
# N runs of the chapter 4 case (DURATION long: 1 s unless given; 0.001 for the memory alone) over
# three keys (P, lambda, P2), -j 2, summary only; GNU time's peak RSS is the largest of the
# sweep's processes (the parent).
set -euo pipefail
cd "$(dirname "$0")/.."
racsim=$(realpath "${1:-build/racsim}")
shift || true
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for n in "${@:-1000 10000 100000}"; do
  for k in $n; do
    case $k in
      1000) g=(10 10 10) ;;
      10000) g=(25 20 20) ;;
      100000) g=(50 40 50) ;;
      200000) g=(50 40 100) ;;
      1000000) g=(100 100 100) ;;
      *) echo "N is 1000, 10000, 100000, 200000 or 1000000"; exit 2 ;;
    esac
    /usr/bin/time -f "$k runs: %e s wall, %U s user, %S s sys, peak RSS %M KB" "$racsim" sweep \
      scenarios/thesis/ch4_present_P50.yaml --set duration=${DURATION:-1} --set 'expect={}' \
      --grid "controller.adaptation.P=log(1,1000,${g[0]})" --grid "controller.lambda=lin(5,40,${g[1]})" \
      --grid "controller.adaptation.P2=log(0.001,0.1,${g[2]})" -j 2 -q -o "$out/s$k.h5" 2>&1 | tail -1
  done
done
