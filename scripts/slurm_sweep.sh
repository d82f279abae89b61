#!/usr/bin/env bash
# A racsim sweep as a Slurm job array: task i of N runs shard i/N, then one
# dependent job merges the shards.
#
#   sbatch --array=1-16 scripts/slurm_sweep.sh SCENARIO OUTDIR --grid PATH=VALUES ...
#   sbatch --dependency=afterok:<array job id> --wrap \
#       "build/racsim merge OUTDIR/shard_*.h5 -o OUTDIR/sweep.h5"
#
# Every task must see the same scenario file, the same grid and the same racsim
# build (a shared file system); shards of different sweeps are refused by merge.
# A task that was cut short resumes where it stopped: rerun it, --resume keeps
# the runs its journal holds.
#SBATCH --job-name=racsim-sweep
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --output=racsim-sweep-%A_%a.log
set -euo pipefail
scenario=$1 outdir=$2
shift 2
i=${SLURM_ARRAY_TASK_ID:?run me with sbatch --array=1-N}
n=${SLURM_ARRAY_TASK_COUNT:?run me with sbatch --array=1-N}
mkdir -p "$outdir"
exec "${RACSIM:-build/racsim}" sweep "$scenario" "$@" --shard "$i/$n" \
  -j "${SLURM_CPUS_PER_TASK:-1}" --resume -q -o "$outdir/shard_$i.h5"
