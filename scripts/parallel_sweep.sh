#!/usr/bin/env bash
# A racsim sweep split into N shards with GNU parallel, on this machine or on
# several hosts, then merged.
#
#   scripts/parallel_sweep.sh N OUT.h5 SCENARIO --grid PATH=VALUES ...
#   HOSTS=host1,host2 scripts/parallel_sweep.sh 8 out.h5 S.yaml --grid ...
#
# With HOSTS, GNU parallel runs the shards over ssh (--sshlogin); each host needs
# racsim at the same path and the scenario file, and the shard files come back
# with --return. Without HOSTS, the shards run here, one job per core each.
set -euo pipefail
n=$1 out=$2 scenario=$3
shift 3
racsim=${RACSIM:-$(cd "$(dirname "$0")/.." && pwd)/build/racsim}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
remote=()
if [ -n "${HOSTS:-}" ]; then
  remote=(--sshlogin "$HOSTS" --transferfile "$scenario" --return "shard_{}.h5" --cleanup)
  scenario=$(basename "$scenario")
fi
( cd "$dir" && parallel --will-cite --halt now,fail=1 "${remote[@]}" \
    "$racsim" sweep "$scenario" "$@" --shard {}/"$n" -j 1 -q -o shard_{}.h5 ::: $(seq "$n") )
"$racsim" merge "$dir"/shard_*.h5 -o "$out"
