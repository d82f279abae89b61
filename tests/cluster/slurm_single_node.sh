#!/usr/bin/env bash
# A sweep on a real Slurm: starts munged, slurmctld and slurmd on this machine
# (Debian's munge and slurm-wlm, as root, every file in a temporary folder,
# ports of its own), submits sweeps through scripts/slurm_sweep.sh with a
# 0-based and with a non-contiguous array, and checks that each merged summary
# equals the unsharded sweep run by run (wall time aside). Stops the daemons it
# started, by pid.      usage: slurm_single_node.sh RACSIM SCENARIO SCRIPT [ARRAYS [LAMBDAS]]
# ARRAYS: the --array values, one submission each (default "0-2 1,4,6"); LAMBDAS: the grid's
# controller.lambda values (default 15,20; times 5 values of P): the 100-task variant is
# "0-99" with lin(15,25,40), 200 runs, two per task.
set -euo pipefail
racsim=$1 scenario=$2 script=$3 arrays=${4:-0-2 1,4,6} lambdas=${5:-15,20}
for cmd in munged slurmctld slurmd sbatch squeue sinfo; do
  command -v "$cmd" > /dev/null || { echo "slurm test: $cmd missing (scripts/bootstrap.sh installs munge and slurm-wlm)"; exit 1; }
done
[ "$(id -u)" -eq 0 ] || { echo "slurm test: needs root (slurmd runs the jobs as SlurmdUser=root)"; exit 1; }
tmp=$(mktemp -d /tmp/racsim-slurm.XXXXXX)
chmod 755 "$tmp"
pids=()
cleanup() {
  for f in "$tmp/slurmd.pid" "$tmp/slurmctld.pid" "$tmp/munge/munged.pid"; do
    [ -s "$f" ] && kill "$(cat "$f")" 2> /dev/null || true
  done
  sleep 1
  for f in "$tmp/slurmd.pid" "$tmp/slurmctld.pid" "$tmp/munge/munged.pid"; do
    [ -s "$f" ] && kill -9 "$(cat "$f")" 2> /dev/null || true
  done
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() {
  echo "slurm test: $*"
  for log in "$tmp"/*.log "$tmp"/munge/*.log; do [ -f "$log" ] && { echo "--- $log"; tail -20 "$log"; }; done
  exit 1
}

# munge: its own key, socket, pid and log, run as the munge user.
mkdir -p "$tmp/munge"
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chown -R munge:munge "$tmp/munge"
chmod 700 "$tmp/munge" && chmod 400 "$tmp/munge/munge.key"
runuser -u munge -- munged --force --key-file="$tmp/munge/munge.key" --socket="$tmp/munge/munge.socket" \
  --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/munge/munged.log" --seed-file="$tmp/munge/munged.seed" \
  || fail "munged did not start"
chmod 755 "$tmp/munge"  # clients reach the socket

host=$(hostname -s)
export SLURM_CONF=$tmp/slurm.conf
cat > "$SLURM_CONF" << CONF
ClusterName=racsim-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=16917
SlurmdPort=16918
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/munge.socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
ReturnToService=2
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
mkdir -p "$tmp/state" "$tmp/spool"
slurmctld || fail "slurmctld did not start"
slurmd || fail "slurmd did not start"
for _ in $(seq 240); do
  state=$(sinfo -h -o %t 2> /dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || fail "the node is not idle (state '$state')"

cd "$tmp"
cp "$scenario" s.yaml
args=(--set duration=1 --grid 'controller.adaptation.P=log(1,100,5)' --grid "controller.lambda=$lambdas")
"$racsim" sweep s.yaml "${args[@]}" -q -o ref.h5
strip() { sed 's/,[^,]*$//' "$1"; }   # drop the wall_time column
for array in $arrays; do
  t0=$(date +%s)
  out=out_${array//,/_}
  line=$(RACSIM=$racsim "$script" --array "$array" "$out" s.yaml "${args[@]}")
  echo "$line"
  jobs=$(sed -E 's/.*array job ([0-9]+).*merge job ([0-9]+).*/\1,\2/' <<< "$line")
  for _ in $(seq 1200); do
    [ -z "$(squeue -h -j "$jobs" 2> /dev/null)" ] && break
    sleep 0.5
  done
  [ -z "$(squeue -h -j "$jobs" 2> /dev/null)" ] || fail "jobs $jobs still queued after 600 s"
  [ -f "$out/sweep.csv" ] || { cat "$out"/slurm-*.log 2> /dev/null; fail "array $array: no merged summary"; }
  diff <(strip ref.csv) <(strip "$out/sweep.csv") || fail "array $array: the merged summary differs from the unsharded sweep"
  n=$(ls "$out"/shard_*.h5 | wc -l)
  want=$(tr ',' '\n' <<< "$array" | sed -E 's/^([0-9]+)-([0-9]+)$/seq \1 \2/e' | wc -l)
  [ "$n" -eq "$want" ] || fail "array $array: $n shards, expected $want"
  echo "array $array: $n shards merged equal the unsharded sweep ($(( $(date +%s) - t0 )) s from its submission to its merge)"
done
# Bad input is refused at submission, before anything is queued.
if RACSIM=$racsim "$script" --array 0-1 bad s.yaml --grid 'controller.adaptaton.P=1,2' 2> err.txt; then
  fail "a misspelt key was submitted"
fi
grep -q 'did you mean "adaptation"' err.txt || fail "no did-you-mean at submission"
echo "slurm: 0-based and non-contiguous arrays, merged by a dependent job, equal the unsharded sweep"
